"""Starting the bridge: its command line, the pad's site from a scenario, the readers the
container waits for, the .tlog names."""

from __future__ import annotations

import json
import stat
from pathlib import Path

import yaml

from hybrid_sitl import scenario, topics
from hybrid_sitl.engine.graph_plan import plan
from hybrid_sitl.io import mavlink_launch as ml
from hybrid_sitl.io.mavlink_tlog import tlog_path

REPO = Path(__file__).resolve().parents[3]
FLIGHT = REPO / "params" / "phoenix_1a_flight.yaml"


def test_site_from_the_scenario_loaded_or_as_text() -> None:
    expected = {"pad_latitude_deg": -34.61, "pad_longitude_deg": 20.30,
                "pad_ellipsoid_height_m": 30.0, "pad_altitude_msl_m": 30.0}
    assert ml.site_parameters(scenario.load(FLIGHT).data) == expected
    assert ml.site_parameters(yaml.safe_load(FLIGHT.read_text())) == expected
    assert ml.site_parameters({"motor": {}}) == {}                 # a static fire
    defaults = ml.site_parameters({"vehicle": {}})                 # the models' defaults
    assert (defaults["pad_latitude_deg"], defaults["pad_altitude_msl_m"]) == (35.0, 0.0)


def test_command_line_values_survive_ros_yaml() -> None:
    cmd = ml.bridge_command("udpout:127.0.0.1:14550", tlog="/tmp/a b/bag", key_file="/k",
                            scenario={"vehicle": {"gps": {"latitude_deg": 10}}})
    assert cmd[1:6] == ["-m", ml.MODULE, "--ros-args", "-r", f"__node:={ml.NODE}"]
    values = dict(arg.split(":=", 1) for arg in cmd[6:] if ":=" in arg and arg != cmd[5])
    parsed = {k: yaml.safe_load(v) for k, v in values.items()}   # what rcl reads
    assert parsed["url"] == "udpout:127.0.0.1:14550" and parsed["tlog"] == "/tmp/a b/bag"
    assert parsed["pad_latitude_deg"] == 10.0 and isinstance(parsed["pad_latitude_deg"], float)
    assert parsed["signing_key_file"] == "/k"
    assert all(json.loads(v) == parsed[k] for k, v in values.items())


def test_the_container_waits_for_the_bridges_readers() -> None:
    scen = scenario.load(FLIGHT)
    graph = plan(scen.data, scen.nodes)
    before = dict(graph["container"]["outside_readers"])
    ml.add_bridge_readers(graph)
    after = graph["container"]["outside_readers"]
    assert after[topics.ODOM] == before.get(topics.ODOM, 0) + 1
    assert after[topics.FC_EVENTS] == before.get(topics.FC_EVENTS, 0) + 1
    assert set(after) - set(before) <= set(ml.BRIDGE_TOPICS)


def test_key_file_is_private(tmp_path: Path) -> None:
    path = ml.write_key(b"k" * 32, tmp_path)
    assert path.read_bytes() == b"k" * 32
    assert stat.S_IMODE(path.stat().st_mode) == 0o600


def test_tlog_names() -> None:
    assert tlog_path("bags/run", 1) == Path("bags/run.tlog")
    assert tlog_path("bags/run", 3) == Path("bags/run.3.tlog")
    assert tlog_path("bags/run.replay", 1) == Path("bags/run.replay.tlog")
    assert tlog_path("x.tlog", 2) == Path("x.2.tlog")
