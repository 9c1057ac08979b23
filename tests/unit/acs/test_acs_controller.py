"""The acs_controller component: its messages, the law at its own rate, the attitude
sources and the target topic (components/acs_controller.py)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from hybrid_sitl import topics
from hybrid_sitl.components.acs_controller import AcsController
from hybrid_sitl.components.acs_controller_params import AcsControllerParams
from hybrid_sitl.components.base import header
from hybrid_sitl.messages import canonical
from hybrid_sitl.models.frames import quaternion_from_euler
from hybrid_sitl.params import build, load_yaml

REPO = Path(__file__).resolve().parents[3]
MSG = REPO / "hybrid_msgs" / "msg" / "AcsState.msg"
DEG = math.pi / 180.0
MS = 1_000_000
CASE4 = load_yaml(REPO / "params" / "usu_acs_case4.yaml")["acs_controller"]


def controller(**overrides) -> AcsController:
    mapping = {**CASE4, **overrides}
    return AcsController(build(AcsControllerParams, mapping))


def odom(t_ns: int, q: tuple[float, float, float, float], w: tuple[float, float, float]
         ) -> dict:
    return {"header": header(t_ns, "world"),
            "pose": {"pose": {"orientation": dict(zip("wxyz", q, strict=True))}},
            "twist": {"twist": {"angular": dict(zip("xyz", w, strict=True))}}}


LEVEL_EAST = quaternion_from_euler(0.0, 0.0, 90 * DEG)   # the USU start (identity)


def test_state_message_matches_its_msg_file() -> None:
    """Every AcsState field, in the .msg's types, canonical as built; one [unit] per numeric
    field of the .msg."""
    fields = {}
    for line in MSG.read_text().splitlines():
        body, _, comment = line.partition("#")
        parts = body.split()
        if len(parts) == 2 and "=" not in parts[1]:
            fields[parts[1]] = (parts[0], comment)
    c = controller()
    out = c.step(0, {})
    st = out[topics.ACS_STATE][0]
    assert set(st) == set(fields)
    assert canonical("hybrid_msgs/msg/AcsState", st) == st
    for name, (ftype, comment) in fields.items():
        numeric = ftype.rstrip("[]") not in ("bool", "string", "std_msgs/Header")
        assert len(re.findall(r"\[[^\]]+\]", comment)) == (1 if numeric else 0), name
    for key in ("angle_error_rad", "rate_error_rad_s", "upper_switching_rad_s",
                "torque_direction", "axis_enabled"):
        assert len(st[key]) == 3, key
    assert st["attitude_source"] == 0 and len(st["thruster_on"]) == 6
    cmd = out[topics.THRUSTER_CMD][0]
    assert cmd["on"] == [False] * 6 and canonical("hybrid_msgs/msg/ThrusterCommand", cmd) == cmd


def test_case4_start_fires_pitch_and_yaw_for_at_least_the_minimum_time() -> None:
    """Rates -5 deg/s about FLU y and z (eq. 6.1) outside the band: thrusters 0 (pitch +)
    and 2 (yaw +) fire at the first tick with a measurement; a rate inside the band after
    0.5 s does not stop them; at 1 s (the minimum activation time) they stop, and the
    command goes out once per change."""
    c = controller()
    c.step(0, {})
    w = (0.0, -5 * DEG, -5 * DEG)
    out = c.step(MS, {topics.ODOM: [odom(0, LEVEL_EAST, w)]})
    assert out[topics.THRUSTER_CMD][0]["on"] == [True, False, True, False, False, False]
    st = out[topics.ACS_STATE][0]
    assert st["torque_direction"] == [0, 1, 1] and st["attitude_source"] == 1
    assert st["rate_error_rad_s"][1] == pytest.approx(-5 * DEG)
    assert st["lower_switching_rad_s"][1] > -5 * DEG    # below the lower line
    calm = {topics.ODOM: [odom(0, LEVEL_EAST, (0.0, 0.0, 0.0))]}
    for k in range(2, 1001):
        out = c.step(k * MS, calm)
        assert topics.THRUSTER_CMD not in out, k
    out = c.step(1001 * MS, calm)
    assert out[topics.THRUSTER_CMD][0]["on"] == [False] * 6


def test_control_slower_than_the_bus_holds_between_ticks() -> None:
    """100 Hz on a 1 ms bus: a state every 10 steps, stamped at the tick."""
    c = controller(control_rate_hz=100.0)
    stamps = []
    for k in range(50):
        out = c.step(k * MS, {topics.ODOM: [odom(0, LEVEL_EAST, (0.0, 0.0, 0.0))]})
        stamps += [m["header"]["stamp"] for m in out[topics.ACS_STATE]]
    assert stamps == [10 * MS * i for i in range(5)]


def test_control_faster_than_the_bus_sees_the_bus_rate() -> None:
    """1 kHz on a 5 ms bus: five ticks a step, all on the one measurement of the step."""
    c = controller()
    c.step(0, {})
    out = c.step(5 * MS, {topics.ODOM: [odom(0, LEVEL_EAST, (0.0, 1 * DEG, 0.0))]})
    states = out[topics.ACS_STATE]
    assert [m["header"]["stamp"] for m in states] == [i * MS for i in range(1, 6)]
    assert {m["measurement_stamp_ns"] for m in states} == {0}


def test_estimate_source_reads_the_flight_computer() -> None:
    """attitude_source estimate: /fc/state's attitude and body rates, odometry ignored."""
    c = controller(attitude_source="estimate")
    fc = {"header": header(0), "attitude_w": 1.0, "attitude_x": 0.0, "attitude_y": 0.0,
          "attitude_z": 0.0, "body_rate_x_rad_s": 0.0, "body_rate_y_rad_s": -5 * DEG,
          "body_rate_z_rad_s": 0.0}
    out = c.step(0, {topics.ODOM: [odom(0, LEVEL_EAST, (0.0, 5 * DEG, 5 * DEG))],
                     topics.FC_STATE: [fc]})
    st = out[topics.ACS_STATE][0]
    assert st["attitude_source"] == 2
    assert st["rate_error_rad_s"] == [0.0, -5 * DEG, 0.0]
    assert out[topics.THRUSTER_CMD][0]["on"][0]      # pitch + fires on the estimate


def test_target_topic_replaces_the_parameter_target() -> None:
    """A body already 2 deg off a level-east target has the error of eq. 3.5; a new target
    on /acs/target at that attitude makes it zero."""
    c = controller()
    off = quaternion_from_euler(0.0, 2 * DEG, 90 * DEG)      # nose 2 deg up
    st = c.step(0, {topics.ODOM: [odom(0, off, (0.0, 0.0, 0.0))]})[topics.ACS_STATE][0]
    assert st["angle_error_rad"][1] == pytest.approx(-2 * DEG, abs=1e-12)  # FLU y: -theta'
    target = {"header": header(0, "world"), "quaternion": dict(zip("wxyz", off, strict=True))}
    st = c.step(MS, {topics.ODOM: [odom(0, off, (0.0, 0.0, 0.0))],
                     topics.ACS_TARGET: [target]})[topics.ACS_STATE][0]
    assert abs(st["angle_error_rad"][1]) < 1e-12
    assert st["target_elevation_rad"] == pytest.approx(2 * DEG)
