"""Core message dicts <-> rclpy message objects, the one place where the two meet.

Core dicts are canonical (``hybrid_sitl.messages.canonical``): every field present, Time as
integer nanoseconds. ``to_ros(from_ros(m)) == m`` and ``from_ros(to_ros(d)) == d`` exactly.
"""

from __future__ import annotations

import importlib
from functools import cache
from typing import Any

from hybrid_sitl.messages import canonical
from hybrid_sitl.timebase import ns_to_stamp, stamp_to_ns

_ROS_TIME = {"builtin_interfaces/Time", "builtin_interfaces/Duration"}


@cache
def message_class(typename: str) -> type:
    """The rclpy class of 'pkg/msg/Type'."""
    pkg, _, name = typename.split("/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def _full(ros_type: str) -> str:
    pkg, _, name = ros_type.rpartition("/")
    return f"{pkg}/msg/{name}"


@cache
def _plan(cls: Any) -> list[tuple[str, str, Any]]:
    """(field, kind, arg) per field: kind in time|msg|msgseq|plain."""
    plan: list[tuple[str, str, Any]] = []
    for name, ftype in cls.get_fields_and_field_types().items():
        inner = ftype
        seq = False
        if ftype.startswith("sequence<"):
            inner, seq = ftype[len("sequence<"):].split(">")[0].split(",")[0], True
        elif "[" in ftype:
            inner, seq = ftype.split("[")[0], True
        if "/" in inner:
            if inner in _ROS_TIME and not seq:
                plan.append((name, "time", None))
            else:
                sub = message_class(_full(inner))
                plan.append((name, "msgseq" if seq else "msg", sub))
        else:
            plan.append((name, "plain", None))
    return plan


def _set(obj: Any, data: dict[str, Any]) -> Any:
    cls: type = type(obj)   # (type[Any] is not Hashable to the type checker; a type is)
    for name, kind, sub in _plan(cls):
        value = data[name]
        if kind == "time":
            t = getattr(obj, name)
            t.sec, t.nanosec = ns_to_stamp(int(value))
        elif kind == "msg":
            _set(getattr(obj, name), value)
        elif kind == "msgseq":
            setattr(obj, name, [_set(sub(), v) for v in value])
        else:
            setattr(obj, name, value)
    return obj


def to_ros(typename: str, msg: dict[str, Any]) -> Any:
    """A core dict (canonicalised here) as an rclpy message of ``typename``."""
    return _set(message_class(typename)(), canonical(typename, msg))


def _get(obj: Any) -> dict[str, Any]:
    out: dict[str, Any] = {}
    cls: type = type(obj)
    for name, kind, _sub in _plan(cls):
        value = getattr(obj, name)
        if kind == "time":
            out[name] = stamp_to_ns(value.sec, value.nanosec)
        elif kind == "msg":
            out[name] = _get(value)
        elif kind == "msgseq":
            out[name] = [_get(v) for v in value]
        elif isinstance(value, (str, bool, int, float)):
            out[name] = value
        else:  # numpy arrays, array.array, lists, bytes
            out[name] = [v.item() if hasattr(v, "item") else v for v in value]
    return out


def from_ros(msg: Any) -> dict[str, Any]:
    """An rclpy message as a canonical core dict."""
    return _get(msg)


def clock_ns(msg: Any) -> int:
    """Sim time of a rosgraph_msgs/Clock message in integer nanoseconds."""
    return stamp_to_ns(msg.clock.sec, msg.clock.nanosec)

