"""Scenario files (ROS 2 parameter YAML) mapped onto frozen parameter dataclasses.

The core never reads YAML; this module does, once, for the launcher and the batch engine,
and the ROS nodes pass their (unflattened) parameter overrides through :func:`build`.

Mapping rules: a nested dataclass field takes a nested mapping (ROS flattens it to dotted
names, :func:`unflatten` undoes that); ``tuple[float, ...]`` takes a list of numbers; a
``Literal[...]`` field takes one of its values; unknown keys are errors; a field without
a default is required. ``ParameterError`` from ``__post_init__`` gets the full dotted path.
"""

from __future__ import annotations

import dataclasses
import math
import re
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from hybrid_sitl.models.errors import ParameterError

ALL_NODES = "/**"


class _Loader(yaml.SafeLoader):
    """YAML 1.2 floats: ``6.5e6`` is a number, as ROS's own parameter parser reads it."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                |\.[0-9_]+(?:[eE][-+][0-9]+)?
                |[-+]?\.(?:inf|Inf|INF)
                |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."))
# Keys every node accepts from the ROS side and that are not physics parameters.
ROS_KEYS = frozenset({"use_sim_time", "step_s", "seed", "qos_overrides", "component_class",
                      "lockstep_graph"})


class ScenarioError(Exception):
    """A scenario file is missing, unparsable or has a bad parameter. One line, exit 2."""


def read_yaml(path: Path, kind: str = "scenario", text: str | None = None) -> tuple[str, Any]:
    """(text, parsed YAML 1.2) of a ``kind`` file; one-line ScenarioError if it cannot be
    read or parsed. ``text``: its content when it does not come from the file (a bag's
    stored scenario); ``path`` then only names it in errors."""
    if text is None:
        try:
            text = path.read_text()
        except OSError as exc:
            raise ScenarioError(f"{path}: cannot read {kind} file ({exc.strerror})") from None
    try:
        return text, yaml.load(text, Loader=_Loader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise ScenarioError(f"{path}: not valid YAML{where}") from None


def load_yaml(path: Path, text: str | None = None) -> dict[str, Any]:
    """Read a ROS 2 parameter file: ``{node: {ros__parameters: {...}}}``; ``text``: its
    content when it does not come from the file (a bag's stored scenario)."""
    _, data = read_yaml(path, text=text)
    if not isinstance(data, dict):
        raise ScenarioError(f"{path}: expected a mapping of node names to ros__parameters")
    out: dict[str, Any] = {}
    for node, body in data.items():
        if not isinstance(body, dict) or set(body) != {"ros__parameters"}:
            raise ScenarioError(f"{path}: {node}: expected exactly one key 'ros__parameters'")
        params = body["ros__parameters"] or {}
        if not isinstance(params, dict):
            raise ScenarioError(f"{path}: {node}.ros__parameters must be a mapping")
        out[str(node).lstrip("/") if node != ALL_NODES else ALL_NODES] = unflatten(params)
    return out


def parse_value(text: str) -> Any:
    """One parameter value written as in a scenario file (``300``, ``6.5e6``, ``true``,
    ``[1, 2]``, ``flight``), read as the scenario files are read."""
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError:
        raise ScenarioError(f"{text!r}: not a YAML value") from None


def unflatten(params: Mapping[str, Any]) -> dict[str, Any]:
    """Turn ROS dotted names (``tank.volume_m3``) into nested dicts; nested input passes."""
    out: dict[str, Any] = {}
    for key, value in params.items():
        if isinstance(value, Mapping):
            value = unflatten(value)
        parts = str(key).split(".")
        node = out
        for part in parts[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise ParameterError(str(key), value, "conflicts with a scalar of the same name")
        if parts[-1] in node and isinstance(node[parts[-1]], dict) and isinstance(value, dict):
            node[parts[-1]].update(value)
        else:
            node[parts[-1]] = value
    return out


def node_params(scenario: Mapping[str, Any], node: str) -> dict[str, Any]:
    """The node's parameters with the ``/**`` section merged underneath."""
    merged = dict(scenario.get(ALL_NODES, {}))
    merged.update(scenario.get(node, {}))
    return merged


def _type_name(tp: Any) -> str:
    return getattr(tp, "__name__", str(tp))


def _coerce(tp: Any, value: Any, name: str) -> Any:
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if isinstance(tp, type) and dataclasses.is_dataclass(tp):
        if not isinstance(value, Mapping):
            raise ParameterError(name, value, f"must be a mapping of {_type_name(tp)} fields")
        return build(tp, value, prefix=name)
    if origin is typing.Literal:
        if value not in args:
            raise ParameterError(name, value, f"must be one of {', '.join(map(repr, args))}")
        return value
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        real = [a for a in args if a is not type(None)]
        if len(real) == 1:   # Optional[X]: errors inside X keep their full dotted name
            return _coerce(real[0], value, name)
        errors = []
        for arg in args:
            if arg is type(None):
                continue
            try:
                return _coerce(arg, value, name)
            except ParameterError as exc:
                errors.append(exc.allowed)
        raise ParameterError(name, value, " or ".join(errors))
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise ParameterError(name, value, "must be a list")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_coerce(args[0], v, f"{name}[{i}]") for i, v in enumerate(value))
        if len(args) != len(value):
            raise ParameterError(name, value, f"must be a list of {len(args)} values")
        return tuple(_coerce(a, v, f"{name}[{i}]")
                     for i, (a, v) in enumerate(zip(args, value, strict=True)))
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(name, value, "must be a number")
        if not math.isfinite(value):
            raise ParameterError(name, value, "must be a finite number (not inf or NaN)")
        return float(value)
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParameterError(name, value, "must be an integer")
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ParameterError(name, value, "must be true or false")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ParameterError(name, value, "must be a string")
        return value
    if tp is Any:
        return value
    raise TypeError(f"unsupported parameter type {tp!r} for {name}")


def build(cls: type, mapping: Mapping[str, Any], prefix: str = "") -> Any:
    """Build the frozen dataclass ``cls`` from ``mapping`` with full range checking."""
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    dotted = (lambda n: f"{prefix}.{n}") if prefix else (lambda n: n)
    for key in mapping:
        if key not in fields and not (not prefix and key in ROS_KEYS):
            allowed = ", ".join(sorted(fields)) or "none"
            raise ParameterError(dotted(key), mapping[key],
                                 f"unknown parameter (known: {allowed})")
    kwargs = {}
    for fname, field in fields.items():
        if fname in mapping:
            kwargs[fname] = _coerce(hints[fname], mapping[fname], dotted(fname))
        elif (field.default is dataclasses.MISSING
              and field.default_factory is dataclasses.MISSING):
            raise ParameterError(dotted(fname), None, "required parameter is missing")
    try:
        return cls(**kwargs)
    except ParameterError as exc:
        raise exc.prefixed(prefix) if prefix else exc from None


def to_mapping(obj: Any) -> Any:
    """A parameter dataclass back to plain YAML-able data (inverse of :func:`build`)."""
    if dataclasses.is_dataclass(obj):
        return {f.name: to_mapping(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, tuple):
        return [to_mapping(v) for v in obj]
    return obj
