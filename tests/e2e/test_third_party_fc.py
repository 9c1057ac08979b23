"""A third-party flight computer flies the Phoenix-1A plant from a plain ROS shell.

``examples/minimal_fc.py`` imports nothing of hybrid-sitl: it runs with the environment of
``source ros2_ws/install/setup.bash`` only, and replaces our flight computer with
``--without flight_computer --participant /minimal_fc``.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest
from user_node import run_with_user_node

from conftest_graph import REPO, assert_no_orphans

SCENARIO = REPO / "params" / "phoenix_1a_flight.yaml"


def setup_bash_env(base: dict[str, str]) -> dict[str, str]:
    """The environment a user's shell has after sourcing the workspace, and nothing else."""
    keep = {k: base[k] for k in ("HOME", "ROS_DOMAIN_ID", "HYBRID_SITL_TEST_TAG", "ROS_LOG_DIR")}
    keep["PATH"] = "/usr/bin:/bin"
    out = subprocess.run(["bash", "-c", f"source {REPO}/ros2_ws/install/setup.bash && env -0"],
                         env=keep, capture_output=True, check=True).stdout
    return dict(kv.split("=", 1) for kv in out.decode().split("\0") if "=" in kv)


@pytest.mark.slow
def test_minimal_fc_flies_phoenix(tmp_path: Path, graph_env: dict) -> None:
    """Pad to landing with the example FC: its events drive the run and end it (LANDED)."""
    user_env = setup_bash_env(graph_env)
    # The shipped scenario, with a stall timeout that tolerates a heavily loaded CI machine.
    scenario = tmp_path / SCENARIO.name
    scenario.write_text(SCENARIO.read_text().replace("stall_timeout_s: 20.0",
                                                     "stall_timeout_s: 120.0"))
    summary = tmp_path / "summary.json"
    res, out = run_with_user_node(
        REPO / "examples" / "minimal_fc.py", scenario, graph_env, user_env, tmp_path,
        ["--without", "flight_computer", "--participant", "/minimal_fc", "--record",
         str(tmp_path / "bag"), "--no-report", "--quiet", "--summary-json", str(summary)])
    assert res.returncode == 0, res.stdout + res.stderr
    data = json.loads(summary.read_text())
    names = [e["name"] for e in data["events"]]
    assert names == ["LAUNCH_DETECTED", "APOGEE", "MAIN_DEPLOYED", "LANDED"], (names, out)
    assert data["end_reason"] == "event LANDED"
    events = {e["name"]: e for e in data["events"]}
    # The example's crude baro apogee (5 m below the maximum) comes within 2 s and 2 % of
    # the true apogee; its main opens below 457.2 m above the pad.
    assert abs(events["APOGEE"]["time_s"] - data["apogee_time_s"]) < 2.0
    assert events["APOGEE"]["altitude_m"] == pytest.approx(data["apogee_m"], rel=0.02)
    assert 350.0 < events["MAIN_DEPLOYED"]["altitude_m"] < 457.2
    assert data["apogee_m"] > 3000.0 and data["touchdown_speed_m_s"] < 10.0
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
    assert os.path.exists(tmp_path / "bag" / "metadata.yaml")


@pytest.mark.slow
def test_naive_fc_flight_ends_on_touchdown(tmp_path: Path, graph_env: dict) -> None:
    """A README-contract flight computer that sends commands and StepDone every tick, never
    waits for acknowledgements and reports no events flies Phoenix-1A, and the run ends on
    the plant's touchdown plus the grace period instead of the 900 s backstop; the summary
    says the flight computer never reported LANDED, and late messages are counted, with one
    warning at most."""
    user_env = setup_bash_env(graph_env)
    summary = tmp_path / "summary.json"
    res, _ = run_with_user_node(
        REPO / "tests" / "e2e" / "naive_fc.py", SCENARIO, graph_env, user_env, tmp_path,
        ["--without", "flight_computer", "--participant", "/naive_fc", "--no-record",
         "--no-report", "--quiet", "--summary-json", str(summary)])
    assert res.returncode == 0, res.stdout + res.stderr
    data = json.loads(summary.read_text())
    assert data["end_reason"] == "touchdown"
    assert data["fc_landed_time_s"] is None and data["events"] == []
    grace = 5.0   # sim_clock.touchdown_grace_s (default)
    assert grace <= data["sim_time_s"] - data["touchdown_time_s"] <= grace + 0.02
    assert data["apogee_m"] > 3000.0 and data["touchdown_speed_m_s"] < 10.0
    assert sum("late message" in line for line in res.stdout.splitlines()) <= 1
    assert all(isinstance(n, int) for by_topic in data["late_messages"].values()
               for n in by_topic.values())
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
