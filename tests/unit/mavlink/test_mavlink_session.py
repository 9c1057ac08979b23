"""The MAVLink session against a pymavlink ground station on loopback, without ROS: wall-
clock rates (decimation), commands and their real outcome, parameters, signing, the fuzz
test and the .tlog."""

from __future__ import annotations

import math
import os
import random
import socket
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

os.environ.setdefault("MAVLINK20", "1")
from pymavlink import mavutil  # noqa: E402
from pymavlink.dialects.v20 import common as mav  # noqa: E402

from hybrid_sitl import messages, topics  # noqa: E402
from hybrid_sitl.io import mavlink_params as mp  # noqa: E402
from hybrid_sitl.io.mavlink_frames import Site  # noqa: E402
from hybrid_sitl.io.mavlink_link import open_link, parse_url  # noqa: E402
from hybrid_sitl.io.mavlink_session import Session, SessionConfig  # noqa: E402
from hybrid_sitl.io.mavlink_signing import timestamp_now  # noqa: E402

KEY = bytes(range(100, 132))


class FakeHost:
    """Answers like the flight computer would; ``answer`` None leaves calls unanswered."""

    def __init__(self) -> None:
        self.calls: list[str] = []
        self.answers = {"/fc/arm": (True, "armed"), "/fc/launch": (False, "refused: not armed")}
        self.values: dict[str, Any] = {"recovery.main_altitude_m": 300.0,
                                       "countdown.manual": True}   # the rest: not declared
        self.sets: list[tuple[str, Any]] = []
        self.deferred: list[Callable[[], None]] = []

    def call_trigger(self, service: str, done: Callable[[bool | None, str], None]) -> None:
        self.calls.append(service)
        answer = self.answers.get(service)
        if answer is None:
            self.deferred.append(lambda: done(None, f"no answer from {service}"))
        else:
            done(*answer)

    def read_fc_parameters(self, names, done) -> None:
        done({n: self.values.get(n) for n in names})

    def write_fc_parameter(self, name: str, value: Any, done) -> None:
        self.sets.append((name, value))
        self.values[name] = value
        done(True, "")


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def odom() -> dict[str, Any]:
    d = messages.template(topics.topic(topics.ODOM).type)
    d["pose"]["pose"]["position"].update(x=10.0, y=20.0, z=300.0)
    d["pose"]["pose"]["orientation"].update(w=math.cos(-math.pi / 8), y=math.sin(-math.pi / 8))
    return d


class Rig:
    """A session on udpin and a ground station talking to it; one thread drives both."""

    def __init__(self, tmp: Path, **config: Any) -> None:
        self.port = free_port()
        self.host = FakeHost()
        self.session = Session(open_link(parse_url(f"udpin:{self.port}")), self.host,
                               SessionConfig(tlog_base=str(tmp / "run"), **config))
        self.session.telemetry.site = Site(-34.61, 20.30, 30.0, 30.0)
        self.session.update(topics.ODOM, odom())
        self.gcs = mavutil.mavlink_connection(f"udpout:127.0.0.1:{self.port}",
                                              source_system=255, source_component=190)
        self.raw = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)   # for hand-made bytes
        self.got: list[Any] = []

    def pump(self, seconds: float, until: Callable[[list[Any]], bool] | None = None,
             feed: Callable[[], None] | None = None) -> list[Any]:
        """Run the session and collect what the ground station receives."""
        start = len(self.got)
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if feed is not None:
                feed()
            self.session.poll(0.002)
            while (m := self.gcs.recv_match(blocking=False)) is not None:
                if m.get_type() != "BAD_DATA":
                    self.got.append(m)
            if until is not None and until(self.got[start:]):
                break
        return self.got[start:]

    def connect(self) -> None:
        self.gcs.mav.heartbeat_send(mav.MAV_TYPE_GCS, mav.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        got = self.pump(3.0, lambda ms: any(m.get_type() == "HEARTBEAT" for m in ms))
        assert got, "no telemetry"

    def command(self, command: int, p1: float = 0.0) -> None:
        self.gcs.mav.command_long_send(1, 1, command, 0, p1, 0, 0, 0, 0, 0, 0)

    def acks(self, seconds: float = 1.0, n: int = 1) -> list[Any]:
        got = self.pump(seconds, lambda ms: len(of(ms, "COMMAND_ACK")) >= n)
        return of(got, "COMMAND_ACK")

    def close(self) -> None:
        self.session.close()
        self.raw.close()
        self.gcs.close()


def of(msgs: list[Any], kind: str) -> list[Any]:
    return [m for m in msgs if m.get_type() == kind]


@pytest.fixture
def rig(tmp_path: Path):
    r = Rig(tmp_path)
    r.connect()
    yield r
    r.close()


def test_heartbeat_and_rates_in_wall_time(rig: Rig) -> None:
    """Data arriving 2000 times a second (a fast run) still gives ATTITUDE at 20 Hz and
    HEARTBEAT at 1 Hz of wall time: decimated, not flooded."""
    fresh = odom()

    def fast_run() -> None:
        for _ in range(4):
            rig.session.update(topics.ODOM, fresh)

    t0 = time.monotonic()
    got = rig.pump(3.0, feed=fast_run)
    span = time.monotonic() - t0
    hb = of(got, "HEARTBEAT")
    assert hb and all(m.type == mav.MAV_TYPE_ROCKET == 9 for m in hb)
    assert 2 <= len(hb) <= math.ceil(span) + 1
    n_att = len(of(got, "ATTITUDE"))
    assert 10 * span <= n_att <= 20 * span + 2, n_att
    assert of(got, "ATTITUDE")[-1].pitch == pytest.approx(math.pi / 4, abs=1e-6)
    assert len(of(got, "GLOBAL_POSITION_INT")) <= 10 * span + 2


def test_commands_carry_the_real_outcome(rig: Rig) -> None:
    rig.command(mav.MAV_CMD_COMPONENT_ARM_DISARM, 1.0)
    assert [(a.command, a.result) for a in rig.acks()] == [(400, mav.MAV_RESULT_ACCEPTED)]
    rig.command(mav.MAV_CMD_NAV_TAKEOFF)
    got = rig.pump(1.0, lambda ms: of(ms, "COMMAND_ACK") and of(ms, "STATUSTEXT"))
    assert [(a.command, a.result) for a in of(got, "COMMAND_ACK")] == \
        [(22, mav.MAV_RESULT_DENIED)]                    # refused: not ACCEPTED
    assert "refused: not armed" in of(got, "STATUSTEXT")[0].text
    # an abort the flight computer does not answer: one call however often it is sent
    rig.command(mav.MAV_CMD_DO_FLIGHTTERMINATION, 1.0)
    rig.command(mav.MAV_CMD_DO_FLIGHTTERMINATION, 1.0)
    rig.pump(0.3)
    assert rig.host.calls == ["/fc/arm", "/fc/launch", "/fc/abort"]
    rig.host.deferred.pop()()
    assert [a.result for a in rig.acks()] == [mav.MAV_RESULT_FAILED]
    rig.command(mav.MAV_CMD_NAV_LAND)
    assert [a.result for a in rig.acks()] == [mav.MAV_RESULT_UNSUPPORTED]


def test_connect_sequence_answers(rig: Rig) -> None:
    """AUTOPILOT_VERSION on request, no missions, FTP refused at once."""
    rig.command(mav.MAV_CMD_REQUEST_MESSAGE, mav.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
    got = rig.pump(1.0, lambda ms: of(ms, "COMMAND_ACK") and of(ms, "AUTOPILOT_VERSION"))
    assert of(got, "COMMAND_ACK")[0].result == mav.MAV_RESULT_ACCEPTED
    assert of(got, "AUTOPILOT_VERSION")[0].capabilities & mav.MAV_PROTOCOL_CAPABILITY_MAVLINK2
    rig.gcs.mav.mission_request_list_send(1, 1)
    got = rig.pump(1.0, lambda ms: of(ms, "MISSION_COUNT"))
    assert of(got, "MISSION_COUNT")[0].count == 0
    request = (7).to_bytes(2, "little") + bytes([0, 4, 16, 0, 0, 0]) + bytes(4) + b"@PARAM/p"
    rig.gcs.mav.file_transfer_protocol_send(0, 1, 1, list(request.ljust(251, b"\0")))
    got = rig.pump(1.0, lambda ms: of(ms, "FILE_TRANSFER_PROTOCOL"))
    reply = bytes(of(got, "FILE_TRANSFER_PROTOCOL")[0].payload)
    assert (int.from_bytes(reply[:2], "little"), reply[3], reply[5]) == (8, 129, 4)   # NAK
    rig.command(mav.MAV_CMD_SET_MESSAGE_INTERVAL, mav.MAVLINK_MSG_ID_ATTITUDE)
    rig.gcs.mav.command_long_send(1, 1, mav.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                  mav.MAVLINK_MSG_ID_ATTITUDE, 500_000, 0, 0, 0, 0, 0)
    assert [a.result for a in rig.acks(n=2)] == [mav.MAV_RESULT_ACCEPTED] * 2
    assert rig.session.periods["ATTITUDE"] == 0.5


def test_parameters_read_at_start_up(rig: Rig) -> None:
    rig.gcs.mav.param_request_list_send(1, 1)
    got = rig.pump(1.0, lambda ms: len(of(ms, "PARAM_VALUE")) >= len(mp.FC_PARAMS))
    values = {m.param_id: m.param_value for m in of(got, "PARAM_VALUE")}
    assert len(values) == len(mp.FC_PARAMS) == of(got, "PARAM_VALUE")[0].param_count
    assert values["RCV_MAIN_ALT"] == pytest.approx(300.0)          # the node's value
    assert values["CD_MANUAL"] == 1.0
    assert values["ABT_PC_MAX"] == pytest.approx(60.0e5)           # undeclared: default
    rig.gcs.mav.param_set_send(1, 1, b"RCV_MAIN_ALT", 250.0, mav.MAV_PARAM_TYPE_REAL32)
    got = rig.pump(1.0, lambda ms: of(ms, "PARAM_VALUE") and of(ms, "STATUSTEXT"))
    assert of(got, "PARAM_VALUE")[0].param_value == pytest.approx(300.0)   # value in force
    assert "read at start-up" in of(got, "STATUSTEXT")[0].text
    assert rig.host.sets == []


def test_parameters_live(tmp_path: Path) -> None:
    rig = Rig(tmp_path, live_parameters=True)
    try:
        rig.connect()
        rig.gcs.mav.param_set_send(1, 1, b"RCV_MAIN_ALT", 250.0, mav.MAV_PARAM_TYPE_REAL32)
        got = rig.pump(1.0, lambda ms: of(ms, "PARAM_VALUE"))
        assert of(got, "PARAM_VALUE")[0].param_value == pytest.approx(250.0)
        rig.gcs.mav.param_set_send(1, 1, b"CD_MANUAL", 0.0, mav.MAV_PARAM_TYPE_REAL32)
        rig.gcs.mav.param_set_send(1, 1, b"CD_LAUNCH_T", 0.5, mav.MAV_PARAM_TYPE_REAL32)
        got = rig.pump(1.0, lambda ms: len(of(ms, "PARAM_VALUE")) >= 2
                       and len(of(ms, "STATUSTEXT")) >= 2)
        assert rig.host.sets == [("recovery.main_altitude_m", 250.0), ("countdown.manual", False)]
        text = "".join(m.text for m in of(got, "STATUSTEXT"))
        assert "launch_time_s = 0.5: must be > arm_time_s" in text   # never sent
        assert of(got, "PARAM_VALUE")[-1].param_value == pytest.approx(3.0)   # in force
    finally:
        rig.close()


def signed_gcs(port: int, key: bytes, link_id: int = 0) -> Any:
    gcs = mavutil.mavlink_connection(f"udpout:127.0.0.1:{port}", source_system=255,
                                     source_component=190)
    gcs.setup_signing(key, sign_outgoing=True, link_id=link_id,
                      initial_timestamp=timestamp_now())
    return gcs


def test_signing_drops_and_counts_while_telemetry_flows(tmp_path: Path) -> None:
    rig = Rig(tmp_path, signing_key=KEY)
    try:
        rig.connect()                       # an unsigned heartbeat: dropped, still served
        got = rig.pump(1.2, lambda ms: len(of(ms, "HEARTBEAT")) >= 1)
        assert of(got, "HEARTBEAT")                                    # we sign what we send
        assert all(bytes(m.get_msgbuf())[2] & 0x01 for m in got)
        rig.command(mav.MAV_CMD_COMPONENT_ARM_DISARM, 1.0)         # unsigned
        wrong = signed_gcs(rig.port, b"\x07" * 32)
        wrong.mav.command_long_send(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0)
        assert rig.acks(0.5) == [] and rig.host.calls == []
        good = signed_gcs(rig.port, KEY)
        frames: list[bytes] = []
        good.mav.set_send_callback(lambda m, *a: frames.append(bytes(m.get_msgbuf())))
        good.mav.command_long_send(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0)
        rig.pump(0.5, lambda ms: rig.host.calls)
        rig.raw.sendto(frames[0], ("127.0.0.1", rig.port))          # replayed
        rig.pump(0.5)
        assert rig.host.calls == ["/fc/arm"]
        c = rig.session.counts
        assert (c["unsigned"] >= 2, c["bad_signature"], c["replayed"]) == (True, 1, 1)
        status = rig.pump(1.2, lambda ms: of(ms, "SYS_STATUS"))
        s = of(status, "SYS_STATUS")[-1]
        assert (s.errors_count1, s.errors_count2, s.errors_count3) == \
            (c["unsigned"], 1, 1)
        wrong.close()
        good.close()
    finally:
        rig.close()


def mutations(frame: bytes, rnd: random.Random) -> bytes:
    """A malformed variant of a valid frame."""
    kind = rnd.randrange(6)
    b = bytearray(frame)
    if kind == 0:                                       # a flipped byte (bad CRC mostly)
        i = rnd.randrange(len(b))
        b[i] ^= 1 << rnd.randrange(8)
    elif kind == 1:                                     # truncated
        b = b[:rnd.randrange(1, len(b))]
    elif kind == 2:                                     # a lying length field
        b[1] = rnd.randrange(256)
    elif kind == 3:                                     # unknown incompat flags
        b[2] = rnd.randrange(2, 256)
    elif kind == 4:                                     # a MAVLink 1 start on v2 bytes
        b[0] = 0xFE
    else:                                               # two frames glued, one cut
        b = b + b[:rnd.randrange(1, len(b))]
    return bytes(b)


def test_fuzz_then_telemetry_and_commands_still_work(rig: Rig) -> None:
    """Random bytes and malformed frames (bounded: 3000 datagrams, 10 s, loopback only)."""
    rnd = random.Random(1234)
    out = mav.MAVLink(None, 255, 190)
    valid = [bytes(m.pack(out)) for m in (
        mav.MAVLink_command_long_message(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0),
        mav.MAVLink_param_request_list_message(1, 1),
        mav.MAVLink_param_set_message(1, 1, b"RCV_MAIN_ALT", 1.0, 9),
        mav.MAVLink_file_transfer_protocol_message(0, 1, 1, [0] * 251),
        mav.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3))]
    deadline = time.monotonic() + 10.0
    sent = 0
    while sent < 3000 and time.monotonic() < deadline:
        if rnd.random() < 0.5:
            data = bytes(rnd.randrange(256) for _ in range(rnd.randrange(1, 300)))
            if rnd.random() < 0.3:
                data = bytes([0xFD]) + data                  # starts like a frame
        else:
            data = mutations(rnd.choice(valid), rnd)
        rig.raw.sendto(data, ("127.0.0.1", rig.port))
        sent += 1
        if sent % 50 == 0:
            rig.session.poll(0.0)
    rig.pump(0.5)
    took = 10.0 - (deadline - time.monotonic())
    print(f"fuzz: {sent} datagrams in {took:.1f} s, counts {rig.session.counts}")
    assert sent == 3000
    assert rig.session.counts["malformed"] > 500
    rig.host.calls.clear()
    got = rig.pump(2.5, lambda ms: len(of(ms, "HEARTBEAT")) >= 2)
    assert len(of(got, "HEARTBEAT")) >= 2 and of(got, "ATTITUDE")
    rig.command(mav.MAV_CMD_COMPONENT_ARM_DISARM, 1.0)
    assert [a.result for a in rig.acks()] == [mav.MAV_RESULT_ACCEPTED]


def test_tcp_stream_resynchronises_after_garbage(tmp_path: Path) -> None:
    port = free_port()
    host = FakeHost()
    session = Session(open_link(parse_url(f"tcpin:{port}")), host,
                      SessionConfig(tlog_base=str(tmp_path / "tcp")))
    gcs = mav.MAVLink(None, 255, 190)
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=2.0) as c:
            frame = bytes(mav.MAVLink_command_long_message(1, 1, 400, 0, 1, 0, 0, 0, 0, 0,
                                                           0).pack(gcs))
            c.sendall(b"\xfd\x09garbage" + frame[:7] + frame)
            deadline = time.monotonic() + 3.0
            while not host.calls and time.monotonic() < deadline:
                session.poll(0.01)
        assert host.calls == ["/fc/arm"]
    finally:
        session.close()
    assert (tmp_path / "tcp.tlog").exists()


def test_tlog_of_the_connection(tmp_path: Path) -> None:
    rig = Rig(tmp_path)
    try:
        rig.connect()
        rig.command(mav.MAV_CMD_COMPONENT_ARM_DISARM, 1.0)
        rig.acks()
    finally:
        rig.close()
    log = mavutil.mavlink_connection(str(tmp_path / "run.tlog"))
    kinds = []
    while (m := log.recv_match()) is not None:
        kinds.append((m.get_srcSystem(), m.get_type()))
    assert (1, "HEARTBEAT") in kinds and (1, "ATTITUDE") in kinds      # what we sent
    assert (255, "COMMAND_LONG") in kinds and (1, "COMMAND_ACK") in kinds   # and received
    assert not (tmp_path / "run.2.tlog").exists()
