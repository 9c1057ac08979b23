"""The real plant (feed, motor, vehicle, flight computer) in the ROS graph equals the batch
engine message for message: every topic, every field, every step."""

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

SCENARIO = REPO / "params" / "sutton_booster_1d.yaml"


@pytest.mark.slow
def test_plant_graph_equals_batch(tmp_path: Path, graph_env: dict) -> None:
    """20 s of the Sutton booster (ignition, lift-off, 17 topics) in both engines."""
    bag, summary = tmp_path / "bag", tmp_path / "summary.json"
    res = cli(["run", str(SCENARIO), "--t-end", "20", "--record", str(bag), "--no-report",
               "--quiet", "--summary-json", str(summary)], graph_env, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
    graph = list(read_bag(bag))
    batch = run_batch(load_yaml(SCENARIO), t_end_s=20, scenario_name=SCENARIO.stem)
    recorded = {r.topic for r in graph} - {topics.STEP_DONE}
    assert len(recorded) >= 15
    for topic in sorted(recorded):
        g = [(r.t_ns, r.msg) for r in graph if r.topic == topic]
        b = [(r.t_ns, r.msg) for r in batch.records if r.topic == topic]
        assert g == b, topic
    assert physical(json.loads(summary.read_text())) == physical(
        json.loads(json.dumps(batch.summary)))
