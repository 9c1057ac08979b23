"""Open-loop replay of one component on a recorded bag: ``hybrid-sitl replay BAG --into NODE``.

A fresh component (ours by the node's name, the scenario section's ``component_class``,
or ``--component module:Class``) is built from the parameters of the recorded run: the
scenario text the bag carries in its ``custom_data`` (``io.bags.metadata.run_custom_data``)
or ``--scenario FILE``, the run's seed, and the changes given with ``--set
NODE.PARAM=VALUE`` (validated as the scenario's parameters are: one line naming the
parameter and what is allowed). It is stepped with the engines' own
:class:`~hybrid_sitl.engine.stepper.Stepper`, on the recorded messages of the topics it
subscribes: step k gets everything logged at step k-1 (the recorder logs a message at the
step that published it), in the recorded order, which is exactly what the component got
in the recorded run, batch or graph. So an unchanged component reproduces its recorded
outputs bit for bit, and a changed one shows what the change does on the same flight
(open loop: the plant does not react to it). :mod:`hybrid_sitl.engine.replay_compare`
compares the outputs with the recorded ones.

A user's node instead of a component joins the same replay over DDS (``--participant``):
the player publishes the inputs in lockstep and records its outputs
(``nodes/bag_player.py``); :func:`plan_into` with ``build=False`` then only checks the bag.
"""

from __future__ import annotations

import copy
import math
import shlex
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hybrid_sitl.components.base import Component
from hybrid_sitl.components.registry import COMPONENTS, component_class
from hybrid_sitl.engine.batch import build_components, build_run, gc_paused
from hybrid_sitl.engine.record import Record
from hybrid_sitl.engine.stepper import Stepper
from hybrid_sitl.io.bags import BagError, BagInfo, bag_info, read_bag
from hybrid_sitl.io.bags.metadata import COMMAND_LINE, SCENARIO_FILE, SCENARIO_YAML, SEED
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.params import ScenarioError, parse_value
from hybrid_sitl.scenario import load_data
from hybrid_sitl.timebase import NS_PER_S, s_to_ns
from hybrid_sitl.topics import CLOCK_TOPIC

__all__ = ["IntoPlan", "parse_set", "plan_into", "run_open_loop"]


@dataclass(frozen=True)
class IntoPlan:
    """A component (or a participant standing in for it) and the bag it replays on."""

    bag: Path
    info: BagInfo
    node: str
    cls: type[Component]
    inputs: tuple[str, ...]          # the component's subscribes (fed from the bag)
    outputs: tuple[str, ...]         # its publishes (compared with the bag's)
    types: dict[str, str]            # topic -> type of inputs and outputs (as recorded)
    end_ns: int                      # last step's time
    step_ns: int                     # the recorded run's step [ns]
    scenario: dict[str, Any] | None = None   # the scenario, --set changes applied
    seed: int = 0
    changes: tuple[str, ...] = ()    # the --set assignments, as given
    source: str = ""                 # where the parameters came from

    def build(self) -> Component:
        """A fresh component with the plan's parameters (validated when the plan was made)."""
        if self.scenario is None:
            raise ScenarioError(f"--into {self.node}: no component to build (a participant)")
        run, _ = build_run(self.scenario, self.seed)
        return build_components(self.scenario, (self.node,), run)[0]


def parse_set(text: str) -> tuple[str, str, Any]:
    """``NODE.PARAM=VALUE`` (PARAM dotted: ``recovery.main_altitude_m``) -> (node, param,
    value); the value is read as a scenario file reads it."""
    name, sep, value = text.partition("=")
    node, dot, param = name.strip().partition(".")
    if not sep or not dot or not node or not param or not value.strip():
        raise ScenarioError(f"--set {text}: expected NODE.PARAM=VALUE, e.g. "
                            "flight_computer.recovery.main_altitude_m=300")
    parsed = parse_value(value.strip())
    numbers = parsed if isinstance(parsed, list) else [parsed]
    if any(isinstance(v, float) and not math.isfinite(v) for v in numbers):
        raise ScenarioError(f"--set {node}.{param} = {parsed!r}: must be finite")
    return node, param, parsed


def _assign(section: dict[str, Any], param: str, value: Any) -> None:
    node = section
    parts = param.split(".")
    for i, part in enumerate(parts[:-1]):
        nxt = node.setdefault(part, {})
        if not isinstance(nxt, dict):
            raise ParameterError(".".join(parts[:i + 1]), nxt, "is a value, not a group "
                                 f"(cannot set {param})")
        node = nxt
    node[parts[-1]] = value


def _component(node: str, override: str | None) -> type[Component]:
    """The component class (one line if it cannot be had)."""
    if override is None and node not in COMPONENTS:
        raise ScenarioError(f"--into {node}: no such component (registered: "
                            f"{', '.join(COMPONENTS)}); give --component module:Class")
    spec = override or COMPONENTS[node]
    try:
        cls = component_class(node, override)
    except (ImportError, AttributeError, ValueError) as exc:
        if override is None:
            raise ScenarioError(f"--into {node}: no component is registered for it yet "
                                f"({spec.partition(':')[0]} does not exist); give "
                                "--component module:Class") from None
        raise ScenarioError(f"--component {spec}: cannot load it ({type(exc).__name__}: "
                            f"{exc})") from None
    if not (isinstance(cls, type) and issubclass(cls, Component)):
        raise ScenarioError(f"--component {spec}: not a hybrid_sitl Component subclass")
    return cls


def _scenario(info: BagInfo, scenario: Path | None) -> tuple[dict[str, Any], str]:
    """The recorded run's scenario (from --scenario or the bag) and a name for errors."""
    if scenario is not None:
        return load_data(scenario), str(scenario)
    text = info.custom_data.get(SCENARIO_YAML)
    if not text:
        raise ScenarioError(f"{info.path}: the bag carries no scenario (custom_data "
                            f"{SCENARIO_YAML}); give the run's parameters with --scenario FILE")
    name = info.custom_data.get(SCENARIO_FILE) or "scenario"
    where = f"{info.path} (recorded {name})"
    return load_data(Path(where), text), where


def _check_topics(info: BagInfo, node: str, inputs: Iterable[str],
                  outputs: Iterable[str]) -> dict[str, str]:
    recorded = {t.name: t for t in info.topics}
    inputs, outputs = tuple(inputs), tuple(outputs)
    missing = [t for t in inputs if t not in recorded]
    if missing:
        raise BagError(f"{info.path}: no {', '.join(missing)} in the bag, which {node} "
                       f"subscribes to (a replay into {node} needs {', '.join(inputs)})")
    if inputs and not any(recorded[t].message_count for t in inputs):
        raise BagError(f"{info.path}: no message on any of {node}'s inputs "
                       f"({', '.join(inputs)})")
    missing = [t for t in outputs if t not in recorded]
    if missing:
        raise BagError(f"{info.path}: no {', '.join(missing)} in the bag to compare "
                       f"{node}'s outputs with")
    return {t: recorded[t].type for t in (*inputs, *outputs)}


def _tick_ns(info: BagInfo) -> int | None:
    """The spacing of the bag's first two /clock ticks (None: fewer than two)."""
    if not any(t.name == CLOCK_TOPIC and t.message_count > 1 for t in info.topics):
        return None
    first = [r.t_ns for _, r in zip(range(2), read_bag(info.path, [CLOCK_TOPIC]), strict=False)]
    return first[1] - first[0] if len(first) == 2 else None


def _clock_step_ns(info: BagInfo, scenario: Path | None) -> int:
    """The recorded run's step: its scenario's ``step_s``, else the bag's /clock spacing."""
    if scenario is not None or info.custom_data.get(SCENARIO_YAML):
        scen, where = _scenario(info, scenario)
        try:
            return build_run(scen)[0].step_ns
        except ParameterError as exc:
            raise ScenarioError(f"{where}: {exc}") from None
    tick = _tick_ns(info)
    if tick is None:
        raise ScenarioError(f"{info.path}: the step of the recorded run is not known (no "
                            "scenario, fewer than two /clock ticks); give --scenario FILE")
    return tick


def plan_into(bag: str | Path, node: str, *, component: str | None = None,
              sets: Iterable[str] = (), scenario: Path | None = None,
              end_s: float | None = None, build: bool = True) -> IntoPlan:
    """Check the bag and build the component once (every parameter validated); one line
    (ScenarioError or BagError) on anything wrong. ``build=False``: a participant stands
    in for the component, only its class's topics are used."""
    info = bag_info(bag)
    end_ns = info.end_ns if end_s is None else min(info.end_ns, s_to_ns(end_s))
    command = shlex.split(info.custom_data.get(COMMAND_LINE, ""))
    if build and "--manual" in command:
        raise ScenarioError(f"{info.path}: the run was flown with --manual: the service "
                            "calls that armed and launched it are not in the bag, so a "
                            "replay cannot repeat them")
    if not build:
        cls = _component(node, component)
        types = _check_topics(info, node, cls.subscribes, cls.publishes)
        return IntoPlan(Path(bag), info, node, cls, tuple(cls.subscribes),
                        tuple(cls.publishes), types, end_ns, _clock_step_ns(info, scenario))
    scen, where = _scenario(info, scenario)
    section = copy.deepcopy(scen.get(node))
    cls = _component(node, component or (section or {}).get("component_class"))
    if section is None and component is None:
        raise ScenarioError(f"{where}: no {node} section: the parameters of {node} are "
                            "not known; give them with --scenario FILE")
    section = section or {}
    if component is not None:
        section["component_class"] = component
    sets = tuple(sets)
    set_params = []
    try:
        for text in sets:
            target, param, value = parse_set(text)
            if target != node:
                raise ScenarioError(f"--set {text}: only the parameters of {node} can "
                                    "change (the rest of the run is the recording)")
            _assign(section, param, value)
            set_params.append(param)
    except ParameterError as exc:
        raise ScenarioError(f"--set {node}.{exc}") from None
    scen = {**scen, node: section}
    recorded_seed = info.custom_data.get(SEED, "")
    if recorded_seed and not recorded_seed.isdigit():
        raise BagError(f"{info.path}: custom_data {SEED} = {recorded_seed!r} is not a seed")
    seed = int(recorded_seed) if recorded_seed else None
    try:
        run, _ = build_run(scen, seed)
        build_components(scen, (node,), run)
    except ParameterError as exc:
        origin = "--set" if any(exc.param == p or exc.param.startswith(p + ".")
                                for p in set_params) else where
        raise ScenarioError(f"{origin}: {node}.{exc}") from None
    types = _check_topics(info, node, cls.subscribes, cls.publishes)
    tick = _tick_ns(info)
    if tick is not None and tick != run.step_ns:
        raise ScenarioError(f"{where}: step_s = {run.step_s:g} s, but the bag's /clock ticks "
                            f"every {tick / NS_PER_S:g} s (is it the run's scenario?)")
    return IntoPlan(Path(bag), info, node, cls, tuple(cls.subscribes), tuple(cls.publishes),
                    types, end_ns, run.step_ns, scen, run.seed, sets, where)


def run_open_loop(plan: IntoPlan, progress: Callable[[float], None] | None = None,
                  keep: Iterable[str] = ()) -> tuple[list[Record], list[Record]]:
    """Step a fresh component from t = 0 to the plan's end on the recorded inputs. Returns
    its outputs as records (log time = the step that published them) and the bag's records
    of ``keep`` up to the end (the recorded outputs, say), read in the same pass: reading
    a bag costs more than stepping a flight computer."""
    step_ns = plan.step_ns
    stepper = Stepper([plan.build()])
    wanted, inputs = frozenset(plan.outputs), frozenset(plan.inputs)
    kept_topics = frozenset(keep)
    source = read_bag(plan.bag, [*plan.inputs, *(t for t in kept_topics if t not in inputs)])
    nxt = next(source, None)
    out: list[Record] = []
    kept: list[Record] = []
    records: list[Record] = []
    previous: dict[str, list[dict[str, Any]]] | None = None
    with gc_paused():   # the records live to the end (engine/batch.py: why)
        for step in range(plan.end_ns // step_ns + 1):
            t_ns = step * step_ns
            current: dict[str, list[dict[str, Any]]] = {}
            while nxt is not None and nxt.t_ns <= t_ns:
                if nxt.topic in kept_topics:
                    kept.append(nxt)
                if nxt.topic in inputs:
                    if nxt.t_ns % step_ns:
                        raise BagError(f"{plan.bag}: {nxt.topic} logged at {nxt.t_ns} ns, off "
                                       f"the recorded run's {step_ns / NS_PER_S:g} s step "
                                       "grid (is --scenario the run's?)")
                    current.setdefault(nxt.topic, []).append(nxt.msg)
                nxt = next(source, None)
            stepper.step(step, t_ns, records, previous)
            out += [r for r in records if r.topic in wanted]
            records.clear()
            previous = current
            if progress is not None and step % 500 == 0:
                progress(t_ns / NS_PER_S)
    return out, kept
