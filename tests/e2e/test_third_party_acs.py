"""A third-party attitude controller flies the USU case 4 plant from a plain ROS shell.

``examples/minimal_acs.py`` imports nothing of hybrid-sitl: it runs with the environment of
``source ros2_ws/install/setup.bash`` only and replaces our controller with ``--without
acs_controller --participant /minimal_acs``, reporting its commands through StepDone
version 2 (no acknowledgement wait). 12 s of the case (1 ms bus): the first burns and the
coast that follows.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from test_third_party_fc import setup_bash_env
from user_node import run_with_user_node

from hybrid_sitl import topics
from hybrid_sitl.io import read_bag

from conftest_graph import REPO, assert_no_orphans

SCENARIO = REPO / "params" / "usu_acs_case4.yaml"
CURVE = "data/usu_main_engine_off.eng"


@pytest.mark.slow
def test_minimal_acs_flies_usu_case4(tmp_path: Path, graph_env: dict) -> None:
    """The example stops the 5 deg/s pitch and yaw rates of eq. 6.1 with one burn per axis
    (the thesis' case 4: about 9 deg of deviation, ours 7.6 deg with our controller), and
    the lockstep sees no late message: its counted commands were all waited for."""
    user_env = setup_bash_env(graph_env)
    scenario = tmp_path / SCENARIO.name            # the thrust curve found from anywhere
    scenario.write_text(SCENARIO.read_text().replace(CURVE, str(REPO / "params" / CURVE)))
    summary = tmp_path / "summary.json"
    res, out = run_with_user_node(
        REPO / "examples" / "minimal_acs.py", scenario, graph_env, user_env, tmp_path,
        ["--without", "acs_controller", "--participant", "/minimal_acs", "--t-end", "12",
         "--record", str(tmp_path / "bag"), "--no-report", "--quiet", "--summary-json",
         str(summary)])
    assert res.returncode == 0, res.stdout + res.stderr + out
    data = json.loads(summary.read_text())
    assert data["late_messages"] == {}, data["late_messages"]
    assert data["acs_burns"] == 2 and 5.0 < data["max_attitude_deviation_deg"] < 13.5
    recs = list(read_bag(tmp_path / "bag"))
    cmds = [(r.t_ns, r.msg["on"]) for r in recs if r.topic == topics.THRUSTER_CMD]
    assert cmds[0] == (0, [False] * 6)                          # step 0: no odometry yet
    assert cmds[1] == (1_000_000, [True, False, True, False, False, False])  # pitch +, yaw +
    assert topics.ACS_STATE not in {r.topic for r in recs}              # ours did not run
    odom = [r.msg for r in recs if r.topic == topics.ODOM]
    late = [o["twist"]["twist"]["angular"] for o in odom[-1000:]]
    assert max(math.hypot(w["y"], w["z"]) for w in late) < math.radians(0.5)
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
