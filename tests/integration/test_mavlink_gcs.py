"""The MAVLink bridge end to end: ``hybrid-sitl run --mavlink`` with a pymavlink ground
station (heartbeat, attitude on the rail, parameters from the flight computer node, arm and
launch through MAVLink start a ``--manual`` flight, a refused launch is DENIED, the .tlog),
a second bridge started on its own next to the run (parameters set through SetParameters),
and MAVProxy headless (connects, falls back from FTP at once, downloads the parameters,
logs ATTITUDE at the wall-clock rate)."""

from __future__ import annotations

import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from conftest_graph import REPO, assert_no_orphans, cli, cli_popen

os.environ.setdefault("MAVLINK20", "1")
from pymavlink import mavutil  # noqa: E402

FLIGHT = REPO / "params" / "phoenix_1a_flight.yaml"
START_UP_S = 120.0      # wall time the graph may take to come up on a loaded machine


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Gcs:
    """A pymavlink ground station on ``url``; ``wait`` reads until a message matches."""

    def __init__(self, url: str) -> None:
        self.c = mavutil.mavlink_connection(url, source_system=255, source_component=190)
        self.seen: list[Any] = []

    def wait(self, kind: str, timeout_s: float, check: Callable[[Any], bool] = bool) -> Any:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            m = self.c.recv_match(blocking=True, timeout=0.2)
            if m is None or m.get_type() == "BAD_DATA":
                continue
            self.seen.append(m)
            if m.get_type() == kind and check(m):
                return m
        raise AssertionError(f"no {kind} within {timeout_s} s")

    def command(self, command: int, p1: float = 0.0, timeout_s: float = 15.0) -> int:
        self.c.mav.command_long_send(1, 1, command, 0, p1, 0, 0, 0, 0, 0, 0)
        return self.wait("COMMAND_ACK", timeout_s, lambda m: m.command == command).result

    def params(self, timeout_s: float = 15.0) -> dict[str, float]:
        self.c.mav.param_request_list_send(1, 1)
        got: dict[str, float] = {}
        first = self.wait("PARAM_VALUE", timeout_s)
        got[first.param_id] = first.param_value
        while len(got) < first.param_count:
            m = self.wait("PARAM_VALUE", timeout_s)
            got[m.param_id] = m.param_value
        return got


def stop(proc: subprocess.Popen, timeout_s: float = 30.0) -> tuple[str, str]:
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        return proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        return proc.communicate()


def read_tlog(path: Path) -> list[tuple[float, Any]]:
    log = mavutil.mavlink_connection(str(path))
    out = []
    while (m := log.recv_match()) is not None:
        if m.get_type() != "BAD_DATA":
            out.append((m._timestamp, m))
    return out


@pytest.mark.slow
def test_gcs_arms_and_launches_a_manual_flight(tmp_path: Path, graph_env: dict) -> None:
    """At the wall clock (--manual's default): a container that falls behind a faster
    --rtf answers services only once per 20 ms, behind the queue of its recorder's /clock
    events, so a ground station's commands can wait for ever; --t-end leaves the ground
    station (this test) 25 s on the pad and in the air (sim time runs from tick 0,
    launched or not)."""
    port, port2 = free_udp_port(), free_udp_port()
    gcs = Gcs(f"udpin:127.0.0.1:{port}")
    bag = tmp_path / "bag"
    summary = tmp_path / "summary.json"
    run = cli_popen(["run", str(FLIGHT), "--manual", "--t-end", "25",
                     "--mavlink", f"udpout:127.0.0.1:{port}", "--record", str(bag),
                     "--no-report", "--quiet", "--summary-json", str(summary)], graph_env)
    # a second bridge on its own next to the run, forwarding PARAM_SET to SetParameters
    alone = subprocess.Popen(
        [sys.executable, "-m", "hybrid_sitl.nodes.mavlink_bridge", "--ros-args",
         "-r", "__node:=bridge2", "-p", f"url:=udpin:127.0.0.1:{port2}",
         "-p", "live_parameters:=true"], env=graph_env,
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        hb = gcs.wait("HEARTBEAT", START_UP_S)
        assert (hb.type, hb.autopilot) == (9, 0) and not hb.base_mode & 128
        # on the Overberg rail: 85 deg up, towards the east (MAVLink NED/FRD)
        att = gcs.wait("ATTITUDE", START_UP_S)
        assert math.degrees(att.pitch) == pytest.approx(85.0, abs=0.2)
        assert math.degrees(att.yaw) == pytest.approx(90.0, abs=0.2)
        assert gcs.command(22) == 2                      # launch before arming: DENIED
        assert "refused" in gcs.wait("STATUSTEXT", 5.0).text
        values = gcs.params()
        assert values["CD_LAUNCH_T"] == pytest.approx(2.0)     # the scenario's, not 3 s
        assert values["RCV_MAIN_ALT"] == pytest.approx(457.2)
        assert values["ABT_PC_MAX"] == pytest.approx(6.0e6)

        gcs2 = Gcs(f"udpout:127.0.0.1:{port2}")
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            gcs2.c.mav.heartbeat_send(6, 8, 0, 0, 0)
            if gcs2.c.recv_match(type="HEARTBEAT", blocking=True, timeout=0.5):
                break
        gcs2.c.mav.param_set_send(1, 1, b"RCV_MAIN_ALT", 300.0, 9)
        assert gcs2.wait("PARAM_VALUE", 20.0).param_value == pytest.approx(300.0)

        assert gcs.command(400, 1.0) == 0                # arm: ACCEPTED
        gcs.wait("HEARTBEAT", 5.0, lambda m: m.base_mode & 128)
        assert gcs.command(22) == 0                      # launch: ACCEPTED
        gcs.wait("STATUSTEXT", 60.0, lambda m: "LAUNCH_DETECTED" in m.text)
        gcs.wait("GLOBAL_POSITION_INT", 60.0, lambda m: m.relative_alt > 100_000)
        out, err = run.communicate(timeout=300)
        assert run.returncode == 0, out + err
    finally:
        if run.poll() is None:
            stop(run)
        alone_out, _ = stop(alone)
    assert "dropped 0 unsigned" in alone_out, alone_out
    events = [e["name"] for e in json.loads(summary.read_text())["events"]]
    assert events.index("ARMED") < events.index("LAUNCH_COMMANDED") \
        < events.index("LAUNCH_DETECTED")
    log = [m for _, m in read_tlog(Path(f"{bag}.tlog"))]
    assert any(m.get_type() == "COMMAND_LONG" and m.get_srcSystem() == 255 for m in log)
    assert sum(m.get_type() == "ATTITUDE" for m in log) > 20
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])


@pytest.mark.slow
def test_mavproxy_headless(tmp_path: Path, graph_env: dict) -> None:
    """MAVProxy connects, gets the FTP NAK, downloads the 11 parameters and logs ATTITUDE;
    the run is paced at the wall clock (--rtf 1), so ATTITUDE comes at its 20 Hz."""
    port = free_udp_port()
    state = tmp_path / "mavproxy"
    state.mkdir()
    mavproxy = subprocess.Popen(
        [sys.executable, str(Path(sys.executable).parent / "mavproxy.py"),
         f"--master=udpin:127.0.0.1:{port}", "--non-interactive", f"--state-basedir={state}"],
        env=graph_env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT, text=True, cwd=tmp_path)
    try:
        run = cli_popen(["run", str(FLIGHT), "--rtf", "1", "--t-end", "12", "--mavlink",
                         f"udpout:127.0.0.1:{port}", "--record", str(tmp_path / "bag"),
                         "--no-report", "--quiet"], graph_env)
        out, err = run.communicate(timeout=300)
        assert run.returncode == 0, out + err
        deadline = time.monotonic() + 10.0
        while not (state / "mav.parm").exists() and time.monotonic() < deadline:
            time.sleep(0.2)
    finally:
        mp_out, _ = stop(mavproxy, 10.0)
    assert "Received 11 parameters" in mp_out, mp_out[-3000:]
    parm = (state / "mav.parm").read_text()
    assert any(line.split()[:2] == ["RCV_MAIN_ALT", "457.200012"] for line in
               parm.splitlines()), parm
    log = read_tlog(state / "mav.tlog")
    first_hb = min(t for t, m in log if m.get_type() == "HEARTBEAT" and m.get_srcSystem() == 1)
    first_param = min(t for t, m in log if m.get_type() == "PARAM_VALUE")
    assert first_param - first_hb < 8.0      # FTP refused at once (MAVProxy waits ~15 s else)
    att = [t for t, m in log if m.get_type() == "ATTITUDE"]
    rate = (len(att) - 1) / (att[-1] - att[0])
    print(f"MAVProxy: parameters {first_param - first_hb:.2f} s after the first heartbeat, "
          f"{len(att)} ATTITUDE at {rate:.2f} Hz")
    assert len(att) > 100 and 12.0 <= rate <= 21.0, (len(att), rate)
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])


@pytest.mark.slow
def test_replay_shows_a_recorded_flight(tmp_path: Path, graph_env: dict) -> None:
    """``replay BAG --mavlink URL``: the recorded flight in a ground station as a live run
    shows it (rocket heartbeat, the pad's site from the scenario in the bag, the climb,
    the flight's events as STATUSTEXT), its tlog BAG.replay.tlog beside the bag and the
    run's own tlog name left alone."""
    bag = tmp_path / "bag"
    res = cli(["run", str(FLIGHT), "--engine", "batch", "--t-end", "9", "--record", str(bag),
               "--no-report", "--quiet"], graph_env, timeout=240)
    assert res.returncode == 0, res.stdout + res.stderr
    port = free_udp_port()
    gcs = Gcs(f"udpin:127.0.0.1:{port}")
    replay = cli_popen(["replay", str(bag), "--rate", "2", "--mavlink",
                        f"udpout:127.0.0.1:{port}"], graph_env)
    try:
        hb = gcs.wait("HEARTBEAT", START_UP_S)
        assert hb.type == 9
        pos = gcs.wait("GLOBAL_POSITION_INT", 30.0, lambda m: m.relative_alt > 200_000)
        # Overberg (the scenario's gps.latitude_deg/longitude_deg): near 34.6 S, 20.3 E
        assert pos.lat / 1e7 == pytest.approx(-34.6, abs=0.2)
        assert pos.lon / 1e7 == pytest.approx(20.3, abs=0.2)
        out, err = replay.communicate(timeout=120)
        assert replay.returncode == 0, out + err
    finally:
        if replay.poll() is None:
            stop(replay)
    texts = [m.text for m in gcs.seen if m.get_type() == "STATUSTEXT"]
    assert any("LAUNCH_DETECTED" in t for t in texts), texts
    assert not Path(f"{bag}.tlog").exists()
    log = [m for _, m in read_tlog(Path(f"{bag}.replay.tlog"))]
    assert sum(m.get_type() == "ATTITUDE" for m in log) > 20
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
