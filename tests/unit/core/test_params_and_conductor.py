"""The parameter mapping, the conductor's end conditions, canonical messages, the graph plan."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.conductor import Conductor, RunParams, SimClockParams
from hybrid_sitl.engine.graph_plan import plan
from hybrid_sitl.messages import canonical
from hybrid_sitl.models.errors import ParameterError, require_positive
from hybrid_sitl.params import build, unflatten


@dataclass(frozen=True, slots=True)
class Inner:
    length_m: float = 1.0

    def __post_init__(self) -> None:
        require_positive("length_m", self.length_m)


@dataclass(frozen=True, slots=True)
class Outer:
    mode: Literal["a", "b"] = "a"
    inner: Inner = field(default_factory=Inner)
    maybe: Inner | None = None
    table: tuple[float, ...] = (1.0, 2.0)
    count: int = 3


def test_build_nested_and_types() -> None:
    out = build(Outer, {"mode": "b", "inner": {"length_m": 2}, "table": [1, 2.5], "count": 4})
    assert out == Outer("b", Inner(2.0), None, (1.0, 2.5), 4)
    assert isinstance(out.inner.length_m, float)


@pytest.mark.parametrize("mapping, text", [
    ({"mode": "c"}, "mode = 'c': must be one of 'a', 'b'"),
    ({"inner": {"length_m": -1}}, "inner.length_m = -1.0: must be > 0"),
    ({"maybe": {"length_m": 0}}, "maybe.length_m = 0.0: must be > 0"),
    ({"inner": {"width_m": 1}}, "inner.width_m = 1: unknown parameter (known: length_m)"),
    ({"table": 3}, "table = 3: must be a list"),
    ({"table": [1, "x"]}, "table[1] = 'x': must be a number"),
    ({"count": 2.5}, "count = 2.5: must be an integer"),
    ({"count": True}, "count = True: must be an integer"),
])
def test_build_errors_name_the_parameter(mapping: dict, text: str) -> None:
    with pytest.raises(ParameterError) as err:
        build(Outer, mapping)
    assert str(err.value) == text


def test_unflatten_dotted_ros_names() -> None:
    assert unflatten({"a.b.c": 1, "a.d": 2, "e": 3}) == {"a": {"b": {"c": 1}, "d": 2}, "e": 3}


def test_conductor_ends_at_t_end_and_on_events() -> None:
    run = RunParams(step_s=0.01)
    c = Conductor(run, SimClockParams(t_end_s=1.0))
    assert c.time_ns(7) == 70_000_000
    assert not c.is_last(99) and c.is_last(100)
    c = Conductor(run, SimClockParams(t_end_s=1.0, end_on_events=("LANDED",), end_delay_s=0.05))
    c.observe_events(10, ["APOGEE"])
    assert not c.is_last(14)
    c.observe_events(10, ["LANDED"])
    assert not c.is_last(14) and c.is_last(15) and c.end_reason == "event LANDED"


def test_touchdown_ends_the_run_after_the_grace_period() -> None:
    """The plant's TOUCHDOWN ends a run the flight computer never declares LANDED in, after
    touchdown_grace_s; a LANDED inside the grace period ends it first."""
    run = RunParams(step_s=0.01)
    c = Conductor(run, SimClockParams(t_end_s=900.0, touchdown_grace_s=2.0))
    c.observe(100, [{"name": "TOUCHDOWN"}])
    assert not c.is_last(299) and c.is_last(300) and c.end_reason == "touchdown"
    c = Conductor(run, SimClockParams(t_end_s=900.0, touchdown_grace_s=2.0))
    c.observe(100, [{"name": "TOUCHDOWN"}])
    c.observe(150, [{"name": "LANDED"}])
    assert c.is_last(150) and c.end_reason == "event LANDED"
    with pytest.raises(ParameterError):
        SimClockParams(touchdown_grace_s=-1.0)


def test_canonical_fills_defaults_and_coerces() -> None:
    msg = canonical("sensor_msgs/msg/Imu", {"header": {"stamp": 5}, "angular_velocity": {"x": 1}})
    assert msg["header"] == {"stamp": 5, "frame_id": ""}
    assert msg["angular_velocity"] == {"x": 1.0, "y": 0.0, "z": 0.0}
    assert isinstance(msg["angular_velocity"]["x"], float)
    assert msg["orientation_covariance"] == [0.0] * 9
    with pytest.raises(KeyError):
        canonical("hybrid_msgs/msg/ValveCommand", {"positon": 1.0})


def test_graph_plan_counts_readers_and_per_step_inputs() -> None:
    scen = {"toy_plant": {"component_class": "toys:ToyPlant"},
            "toy_fc": {"component_class": "toys:ToyFc"}}
    g = plan(scen, ("toy_plant", "toy_fc"))
    assert g["participants"] == ["toy_plant", "toy_fc", "bag_recorder"]
    assert g["container"] == {"nodes": ["toy_plant", "toy_fc"], "recorder": True,
                              "outside_readers": {}}
    assert g["isolated"] == []
    mixed = plan(scen, ("toy_plant", "toy_fc"), isolate=["toy_fc"])
    assert mixed["container"]["nodes"] == ["toy_plant"]
    # toy_fc reads odom and baro from toy_plant, which stays in the container
    assert mixed["container"]["outside_readers"] == {topics.ODOM: 1, topics.BARO: 1}
    alone = plan(scen, ("toy_plant", "toy_fc"), isolate=["all"])
    assert alone["container"] == {"nodes": [], "recorder": False, "outside_readers": {}}
    assert alone["isolated"] == ["bag_recorder", "toy_fc", "toy_plant"]
    assert g["nodes"]["toy_fc"]["per_step_inputs"] == [topics.ODOM]
    # odom: toy_fc + recorder; events: sim_clock + recorder
    assert g["nodes"]["toy_plant"]["subscribers"][topics.ODOM] == 2
    assert g["nodes"]["toy_fc"]["subscribers"][topics.FC_EVENTS] == 2
    assert topics.CLOCK_TOPIC in g["topics"] and topics.STEP_DONE in g["topics"]


def test_relative_file_parameters_follow_the_scenario_file(tmp_path: Path) -> None:
    """A relative thrust-curve path is read from the scenario file's directory, whatever
    the current directory; the launcher hands the resolved path to the graph's motor."""
    from hybrid_sitl.scenario import load, path_overrides

    (tmp_path / "curves").mkdir()
    (tmp_path / "curves" / "m.eng").write_text("T 75 500 0 1.5 3.0 X\n0.5 1000.0\n1.0 0.0\n")
    scenario = tmp_path / "s.yaml"
    scenario.write_text("motor:\n  ros__parameters:\n    mode: thrust_curve\n"
                        "    thrust_curve:\n      file: curves/m.eng\n")
    scen = load(scenario)
    want = str(tmp_path / "curves" / "m.eng")
    assert scen.data["motor"]["thrust_curve"]["file"] == want
    assert path_overrides(scen.data, scen.nodes) == {"motor": {"thrust_curve": {"file": want}}}
