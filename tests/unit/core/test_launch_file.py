"""The generated ROS 2 YAML launch file: the subset of the format in REFERENCES.md, every
node of the run, the scenario as a parameter file, the graph file beside it."""

from __future__ import annotations

import json
from pathlib import Path

import yaml

from hybrid_sitl.cli import main

REPO = Path(__file__).resolve().parents[3]
TOY = REPO / "tests/integration/data/toy.yaml"


def test_launch_file_is_the_container(tmp_path: Path) -> None:
    """By default one entry: the container (no ``name``: it would rename every node of the
    process), with the scenario, the graph file and the bag; the graph file says it holds
    every node."""
    out = tmp_path / "toy.launch.yaml"
    assert main(["launch-file", str(TOY), "--out", str(out), "--bag", str(tmp_path / "b")]) == 0
    data = yaml.safe_load(out.read_text())
    [entry] = [entry["node"] for entry in data["launch"]]
    assert entry["pkg"] == "hybrid_sitl" and entry["exec"] == "container"
    assert set(entry) == {"pkg", "exec", "param"}
    overrides = out.with_suffix(".overrides.yaml")
    assert entry["param"] == [{"from": str(TOY.resolve())}, {"from": str(overrides)}]
    extra = yaml.safe_load(overrides.read_text())
    assert extra["/**"]["ros__parameters"]["use_sim_time"] is True
    assert extra["/**"]["ros__parameters"]["lockstep_graph"] == str(
        out.with_suffix(".graph.json"))
    assert extra["bag_recorder"]["ros__parameters"]["bag_path"] == str(tmp_path / "b")
    graph = json.loads(out.with_suffix(".graph.json").read_text())
    assert graph["participants"] == ["toy_plant", "toy_fc", "bag_recorder"]
    assert graph["container"]["nodes"] == ["toy_plant", "toy_fc"]


def test_launch_file_lists_every_isolated_node(tmp_path: Path) -> None:
    out = tmp_path / "toy.launch.yaml"
    assert main(["launch-file", str(TOY), "--out", str(out), "--bag", str(tmp_path / "b"),
                 "--isolate", "all"]) == 0
    nodes = [entry["node"] for entry in yaml.safe_load(out.read_text())["launch"]]
    assert [n.get("name") for n in nodes] == ["bag_recorder", "toy_fc", "toy_plant", None]
    for n in nodes:
        assert n["pkg"] == "hybrid_sitl"
        assert n["param"] == [{"from": str(TOY.resolve())},
                              {"from": str(out.with_suffix(".overrides.yaml"))}]
    assert [n["exec"] for n in nodes] == ["bag_recorder", "component_node", "component_node",
                                          "container"]
