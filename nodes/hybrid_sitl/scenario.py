"""Load and fully validate a scenario before anything runs (one-line errors, exit 2)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hybrid_sitl.components.registry import COMPONENTS, node_component
from hybrid_sitl.engine.batch import build_params, build_run, scenario_nodes
from hybrid_sitl.engine.conductor import RunParams, SimClockParams
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.params import ALL_NODES, ScenarioError, load_yaml

INFRASTRUCTURE = frozenset({"sim_clock", "bag_recorder", "mavlink_bridge", "bag_player"})


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: the parsed file, its nodes and its run parameters."""

    path: Path
    data: dict[str, Any]
    nodes: tuple[str, ...]
    run: RunParams
    clock: SimClockParams

    @property
    def name(self) -> str:
        """The scenario's name (file stem)."""
        return self.path.stem


def load(path: str | Path, *, seed: int | None = None, t_end_s: float | None = None,
         without: tuple[str, ...] = ()) -> Scenario:
    """Parse and validate every parameter of every node; raise ScenarioError (one line).

    Validation builds each node's parameters and runs its component's model checks
    (``Component.check``: an overfilled tank, an unreadable thrust curve); the components
    themselves, with their tables, are built once by the engine that runs them."""
    path = Path(path)
    data = load_yaml(path)
    for section in data:
        if section == ALL_NODES or section in COMPONENTS or section in INFRASTRUCTURE:
            continue
        if isinstance(data[section], Mapping) and "component_class" in data[section]:
            continue
        known = ", ".join(sorted(set(COMPONENTS) | INFRASTRUCTURE))
        raise ScenarioError(f"{path}: unknown node section '{section}' (known: {known})")
    nodes = scenario_nodes(data)
    for name in without:
        if name not in nodes:
            raise ScenarioError(f"{path}: --without {name}: the scenario runs no such node "
                                f"(it runs: {', '.join(nodes)})")
    nodes = tuple(n for n in nodes if n not in without)
    resolve_paths(path, data, nodes)
    where = "sim_clock"
    try:
        run, clock = build_run(data, seed, t_end_s)
        for name in nodes:   # parameters only: the run builds the components, once
            where = name
            build_params(data, name, run)
    except ParameterError as exc:
        section = where if where in data or where == "sim_clock" else ALL_NODES
        if exc.param in ("step_s", "seed"):
            section = ALL_NODES
        raise ScenarioError(f"{path}: {section}.{exc}") from None
    check_thruster_counts(path, data, nodes)
    return Scenario(path, data, nodes, run, clock)


def load_data(path: str | Path, text: str | None = None) -> dict[str, Any]:
    """A scenario file's parameters (``params.load_yaml``) with its file-path parameters made
    absolute (:func:`resolve_paths`), unvalidated: for the tools that edit a scenario before
    running it (validation cases, studies, replays)."""
    path = Path(path)
    data = load_yaml(path, text)
    resolve_paths(path, data, scenario_nodes(data))
    return data


def resolve_paths(path: Path, data: dict[str, Any], nodes: tuple[str, ...]) -> None:
    """Make every file-path parameter (``Component.path_parameters``) absolute, a relative
    one taken from the scenario file's directory, so the scenario runs from anywhere (the
    launcher hands the resolved values to the graph's nodes)."""
    for name in nodes:
        section = data.get(name)
        if not isinstance(section, dict):
            continue
        cls = node_component(name, section)
        for dotted in getattr(cls, "path_parameters", ()):
            *parents, leaf = dotted.split(".")
            node: Any = section
            for part in parents:
                node = node.get(part) if isinstance(node, dict) else None
            if isinstance(node, dict) and isinstance(node.get(leaf), str) and node[leaf] \
                    and not Path(node[leaf]).is_absolute():
                node[leaf] = str((path.parent / node[leaf]).resolve())


def path_overrides(data: Mapping[str, Any], nodes: tuple[str, ...]) -> dict[str, Any]:
    """The resolved file-path parameters per node, as nested ``ros__parameters`` mappings."""
    out: dict[str, Any] = {}
    for name in nodes:
        section = data.get(name)
        cls = node_component(name, section) if isinstance(section, dict) else None
        for dotted in getattr(cls, "path_parameters", ()):
            *parents, leaf = dotted.split(".")
            node: Any = section
            for part in parents:
                node = node.get(part) if isinstance(node, dict) else None
            if isinstance(node, dict) and leaf in node:
                target = out.setdefault(name, {})
                for part in parents:
                    target = target.setdefault(part, {})
                target[leaf] = node[leaf]
    return out


def _thruster_count(data: Mapping[str, Any], node: str) -> int | None:
    """How many ACS thrusters ``node`` of the scenario has (its parameters are valid)."""
    section = data.get(node, {})
    if node == "motor":
        return int(section.get("acs", {}).get("count", 0))
    if node == "vehicle":
        return len(section.get("thrusters", {}).get("position_from_nose_m", ()))
    return int(section.get("thruster_count", 6))   # AcsControllerParams' default


def check_thruster_counts(path: Path, data: Mapping[str, Any], nodes: tuple[str, ...]) -> None:
    """The controller, the motor's thruster bank and the vehicle's layout index the same
    thrusters (ThrusterCommand and ThrusterState arrays): their counts must agree among the
    nodes that run. Raises ScenarioError (one line) otherwise."""
    names = {"acs_controller": "acs_controller.thruster_count", "motor": "motor.acs.count",
             "vehicle": "the number of vehicle.thrusters"}
    counts = {n: _thruster_count(data, n) for n in names if n in nodes}
    if len(set(counts.values())) <= 1:
        return
    first, *rest = counts
    others = " and ".join(f"{names[n]} ({counts[n]})" for n in rest)
    raise ScenarioError(f"{path}: {names[first]} = {counts[first]}: must equal {others} "
                        "(one entry per ACS thruster in every node)")
