"""The generated ROS 2 YAML launch file: the subset of the format in REFERENCES.md, every
node of the run, the scenario as a parameter file, the graph file beside it."""

from __future__ import annotations

import json
from pathlib import Path

import yaml

from hybrid_sitl.cli import main

REPO = Path(__file__).resolve().parents[3]
TOY = REPO / "tests/integration/data/toy.yaml"


def test_launch_file_lists_every_node(tmp_path: Path) -> None:
    out = tmp_path / "toy.launch.yaml"
    assert main(["launch-file", str(TOY), "--out", str(out), "--bag", str(tmp_path / "b")]) == 0
    data = yaml.safe_load(out.read_text())
    nodes = [entry["node"] for entry in data["launch"]]
    assert [n["name"] for n in nodes] == ["bag_recorder", "toy_plant", "toy_fc", "sim_clock"]
    for n in nodes:
        assert n["pkg"] == "hybrid_sitl" and set(n) == {"pkg", "exec", "name", "param"}
        assert {"from": str(TOY.resolve())} in n["param"]
        assert {"name": "use_sim_time", "value": True} in n["param"]
    assert nodes[1]["exec"] == "component_node" and nodes[3]["exec"] == "sim_clock"
    graph = json.loads(out.with_suffix(".graph.json").read_text())
    assert graph["participants"] == ["toy_plant", "toy_fc", "bag_recorder"]
