"""Our attitude controller in the ROS graph equals the batch engine message for message:
USU case 4 for 3 s with ``acs_controller`` in a process of its own (its node module over DDS,
the lockstep of nodes/lockstep.py) against the batch engine."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.batch import run_batch
from hybrid_sitl.io import read_bag
from hybrid_sitl.params import load_yaml
from hybrid_sitl.summary import physical

from conftest_graph import REPO, assert_no_orphans, cli

SCENARIO = REPO / "params" / "usu_acs_case4.yaml"
CURVE = "data/usu_main_engine_off.eng"


@pytest.mark.slow
def test_isolated_acs_controller_graph_equals_batch(tmp_path: Path, graph_env: dict) -> None:
    """Every message of /acs/state, /acs/thruster_cmd, /acs/thruster_state and the vehicle's
    topics, and the summary, are the batch engine's (the first burns start at step 1)."""
    scenario = tmp_path / SCENARIO.name
    scenario.write_text(SCENARIO.read_text().replace(CURVE, str(REPO / "params" / CURVE)))
    bag, summary = tmp_path / "bag", tmp_path / "summary.json"
    res = cli(["run", str(scenario), "--t-end", "3", "--isolate", "acs_controller",
               "--record", str(bag), "--no-report", "--quiet", "--summary-json", str(summary)],
              graph_env, timeout=900)
    assert res.returncode == 0, res.stdout + res.stderr
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
    graph = list(read_bag(bag))
    batch = run_batch(load_yaml(scenario), t_end_s=3, scenario_name=scenario.stem)
    for topic in (topics.ACS_STATE, topics.THRUSTER_CMD, topics.THRUSTER_STATE, topics.ODOM,
                  topics.MASS, topics.MOTOR_STATE):
        g = [(r.t_ns, r.msg) for r in graph if r.topic == topic]
        b = [(r.t_ns, r.msg) for r in batch.records if r.topic == topic]
        assert g and g == b, topic
    assert physical(json.loads(summary.read_text())) == physical(
        json.loads(json.dumps(batch.summary)))
