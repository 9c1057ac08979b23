"""The MAVLink parameter protocol's view of the flight computer's ROS parameters.

A documented subset of ``components/flight_computer_params.py``: the deploy altitude and
delays (``recovery.*``), the abort limits (``aborts.*``) and the countdown
(``countdown.*``), each under a MAVLink id of at most 16 characters, all sent as
MAV_PARAM_TYPE_REAL32 in SI units (``CD_MANUAL``: 0 or 1). The values come from the
flight computer node's parameters (rcl_interfaces GetParameters); one the node does not
declare (not in the scenario file) has the component's default, which is then the value in
force. A new value is checked with the component's own range checks before it is sent.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from pymavlink.dialects.v20 import common as mav

from hybrid_sitl.components.flight_computer_params import Params
from hybrid_sitl.models.errors import ParameterError

ID_LEN = 16


@dataclass(frozen=True, slots=True)
class FcParam:
    """One parameter of the set."""

    mavlink_id: str
    ros_name: str      # the flight computer's dotted ROS parameter name
    unit: str
    description: str


FC_PARAMS = (
    FcParam("RCV_MAIN_ALT", "recovery.main_altitude_m", "m",
            "main parachute deploy height above the pad"),
    FcParam("RCV_DROGUE_DLY", "recovery.drogue_delay_s", "s", "drogue delay after apogee"),
    FcParam("RCV_MAIN_MINDLY", "recovery.main_min_delay_s", "s",
            "least time from drogue to main"),
    FcParam("ABT_PC_MAX", "aborts.chamber_pressure_limit_pa", "Pa",
            "chamber over-pressure abort limit"),
    FcParam("ABT_PT_MAX", "aborts.tank_pressure_limit_pa", "Pa",
            "tank over-pressure abort limit"),
    FcParam("ABT_OVP_HOLD", "aborts.overpressure_hold_s", "s",
            "time over a pressure limit before the abort"),
    FcParam("ABT_TILT_MAX", "aborts.tilt_limit_rad", "rad", "tilt abort limit (powered flight)"),
    FcParam("ABT_TILT_HOLD", "aborts.tilt_hold_s", "s",
            "time over the tilt limit before the abort"),
    FcParam("CD_MANUAL", "countdown.manual", "0/1", "1: wait for arm and launch commands"),
    FcParam("CD_ARM_T", "countdown.arm_time_s", "s", "automatic countdown: arm at"),
    FcParam("CD_LAUNCH_T", "countdown.launch_time_s", "s", "automatic countdown: launch at"),
)
ROS_NAMES = tuple(p.ros_name for p in FC_PARAMS)
_BY_ID = {p.mavlink_id: i for i, p in enumerate(FC_PARAMS)}


def _group_field(ros_name: str) -> tuple[str, str]:
    group, _, name = ros_name.partition(".")
    return group, name


def defaults() -> dict[str, float]:
    """The component's defaults of every parameter of the set, as floats."""
    p = Params()
    out = {}
    for ros_name in ROS_NAMES:
        group, name = _group_field(ros_name)
        out[ros_name] = float(getattr(getattr(p, group), name))
    return out


def index_of(param_id: bytes | str, index: int) -> int | None:
    """The index of a PARAM_REQUEST_READ/PARAM_SET target: by id, or by index when it is
    >= 0 (as the protocol says); None when there is no such parameter."""
    if index >= 0:
        return index if index < len(FC_PARAMS) else None
    if isinstance(param_id, bytes):
        param_id = param_id.split(b"\0", 1)[0].decode("ascii", "replace")
    return _BY_ID.get(param_id.strip())


def typed(ros_name: str, value: float) -> bool | float:
    """A float from MAVLink as the ROS parameter's type (``countdown.manual`` is a bool)."""
    return value >= 0.5 if ros_name == "countdown.manual" else float(value)


def check(values: dict[str, float], ros_name: str, value: float) -> str | None:
    """Why ``value`` is not allowed for ``ros_name`` (the component's own checks on its
    group, with the other values in force), or None when it is."""
    if not math.isfinite(value):
        return f"{ros_name} = {value}: must be finite"
    if ros_name == "countdown.manual" and value not in (0.0, 1.0):
        return f"{ros_name} = {value:g}: must be 0 or 1"
    group, name = _group_field(ros_name)
    cls = type(getattr(Params(), group))
    fields = {f.name for f in dataclasses.fields(cls)}
    kwargs = {_group_field(r)[1]: typed(r, v) for r, v in values.items()
              if _group_field(r)[0] == group and _group_field(r)[1] in fields}
    kwargs[name] = typed(ros_name, value)
    try:
        cls(**kwargs)
    except ParameterError as exc:
        return f"{group}.{exc}"
    return None


def param_value(index: int, value: float) -> Any:
    """PARAM_VALUE of parameter ``index``."""
    p = FC_PARAMS[index]
    return mav.MAVLink_param_value_message(p.mavlink_id.encode()[:ID_LEN], float(value),
                                           mav.MAV_PARAM_TYPE_REAL32, len(FC_PARAMS), index)
