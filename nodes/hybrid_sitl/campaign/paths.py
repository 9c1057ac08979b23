"""Scenario parameters by dotted path: check that one exists, read its nominal value, and
write sampled values into a copy of the scenario.

A path is ``node.field.field...`` as the node's ``ros__parameters`` nest it (the ROS dotted
name), optionally ending in a list index: ``vehicle.mass.dry_mass_kg``,
``motor.grain.port_diameter_m``, ``vehicle.aero.cd_power_off[3]``. A path names a
parameter when the node runs in the scenario and its ``Params`` dataclass has that field,
whether or not the file sets it (the default is then its nominal value). Only real-valued
parameters can be varied (``float``, or ``int`` rounded to the nearest integer).
"""

from __future__ import annotations

import copy
import dataclasses
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from hybrid_sitl.engine.batch import build_components, build_run, scenario_nodes
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.params import ScenarioError, to_mapping

__all__ = ["ParamPath", "apply", "resolve"]

_PART = re.compile(r"^([a-z_][a-z0-9_]*)(?:\[(\d+)\])?$")


@dataclass(frozen=True, slots=True)
class ParamPath:
    """One scenario parameter: its node, its keys below the node, and its nominal value."""

    path: str
    node: str
    keys: tuple[str, ...]
    index: int | None
    nominal: float
    integer: bool
    # the whole list when ``index`` is set (written back in full if the file lacks it)
    nominal_list: tuple[Any, ...] | None = None


def _split(path: str) -> tuple[str, tuple[str, ...], int | None]:
    parts = path.split(".")
    if len(parts) < 2:
        raise ScenarioError(f"{path}: a parameter path is node.parameter "
                            "(e.g. vehicle.mass.dry_mass_kg)")
    keys, index = [], None
    for i, part in enumerate(parts[1:]):
        m = _PART.match(part)
        if m is None or (m.group(2) is not None and i != len(parts) - 2):
            raise ScenarioError(f"{path}: '{part}' is not a parameter name "
                                "(lower-case names, an [index] only at the end)")
        keys.append(m.group(1))
        if m.group(2) is not None:
            index = int(m.group(2))
    return parts[0], tuple(keys), index


def _node_params(scenario: Mapping[str, Any], node: str) -> Any:
    run, _ = build_run(scenario)
    try:
        return build_components(scenario, (node,), run)[0].params
    except ParameterError as exc:   # the scenario itself was checked by scenario.load
        raise ScenarioError(f"{node}.{exc}") from None


def resolve(scenario: Mapping[str, Any], paths: Iterable[str],
            nodes: tuple[str, ...] | None = None) -> dict[str, ParamPath]:
    """Check every path against the scenario and read its nominal value; one-line
    :class:`ScenarioError` naming the path otherwise."""
    nodes = scenario_nodes(scenario) if nodes is None else nodes
    built: dict[str, Any] = {}
    out = {}
    for path in paths:
        node, keys, index = _split(path)
        if node not in nodes:
            raise ScenarioError(f"{path}: the scenario runs no node '{node}' "
                                f"(it runs: {', '.join(nodes)})")
        if node not in built:
            built[node] = _node_params(scenario, node)
        value: Any = built[node]
        for depth, key in enumerate(keys):
            where = ".".join((node, *keys[:depth]))
            if value is None:
                raise ScenarioError(f"{path}: {where} is not set in the scenario, so it has "
                                    "no parameters to vary")
            if not dataclasses.is_dataclass(value):
                raise ScenarioError(f"{path}: {where} is a value, not a section")
            names = [f.name for f in dataclasses.fields(value)]
            if key not in names:
                raise ScenarioError(f"{path}: no parameter '{key}' in {where} "
                                    f"(known: {', '.join(sorted(names))})")
            value = getattr(value, key)
        nominal_list = None
        if index is not None:
            if not isinstance(value, tuple):
                raise ScenarioError(f"{path}: {node}.{'.'.join(keys)} is not a list")
            if index >= len(value):
                raise ScenarioError(f"{path}: index {index} outside the list of "
                                    f"{len(value)} entries")
            nominal_list = tuple(to_mapping(value))
            value = value[index]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ScenarioError(f"{path}: = {value!r} is not a number; only real-valued "
                                "parameters can be varied")
        out[path] = ParamPath(path, node, keys, index, float(value), isinstance(value, int),
                              nominal_list)
    return out


def _value(p: ParamPath, value: float) -> float | int:
    return int(round(value)) if p.integer else float(value)


def apply(scenario: Mapping[str, Any], params: Mapping[str, ParamPath],
          values: Mapping[str, Any]) -> dict[str, Any]:
    """A deep copy of ``scenario`` with ``values`` (by path) written in. A value for a path
    not in ``params`` is written as given (lists, e.g. a wind profile): its path must name
    a section key (``vehicle.wind.speed_m_s``)."""
    out = copy.deepcopy(dict(scenario))
    for path, value in values.items():
        p = params.get(path)
        if p is None:
            node, keys, index = _split(path)
            if index is not None:
                raise ScenarioError(f"{path}: unknown indexed path")
            p = ParamPath(path, node, keys, None, 0.0, False)
            written: Any = value
        else:
            written = _value(p, value)
        section = out.setdefault(p.node, {})
        for key in p.keys[:-1]:
            section = section.setdefault(key, {})
        if p.index is None:
            section[p.keys[-1]] = written
        else:
            current = section.get(p.keys[-1])
            items = list(current) if isinstance(current, list) else list(p.nominal_list or ())
            items[p.index] = written
            section[p.keys[-1]] = items
    return out
