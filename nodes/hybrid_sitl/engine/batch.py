"""The batch engine: every component in one process, no ROS, same order, same delays.

The step itself is :class:`hybrid_sitl.engine.stepper.Stepper`, the same code the graph's
container process runs (step k feeds each component everything published during step k-1
on the topics it subscribes), so for the same scenario and seed the batch engine records
the same messages and gives the same summary as the graph. It is the engine for sweeps,
Monte Carlo and optimisation.

The cyclic garbage collector is paused while the steps run (:func:`gc_paused`): the records
are tens of thousands of dicts that live to the end of the run, and each full collection
walks them all (about 40 ms each, three per 20 s flight); the step loop makes no reference
cycles, so reference counting frees everything it drops.
"""

from __future__ import annotations

import gc
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from hybrid_sitl import topics
from hybrid_sitl.components.base import Component
from hybrid_sitl.components.registry import ORDER, component_class
from hybrid_sitl.engine.conductor import Conductor, RunParams, SimClockParams
from hybrid_sitl.engine.record import Record
from hybrid_sitl.engine.stepper import CHECK_ENV, NonCanonicalMessage, Stepper
from hybrid_sitl.notices import attribute
from hybrid_sitl.params import ALL_NODES, build, node_params
from hybrid_sitl.summary import summarize
from hybrid_sitl.timebase import ns_to_s

EVENT_TOPICS = (topics.FC_EVENTS, topics.SIM_EVENTS)
__all__ = ["CHECK_ENV", "BatchResult", "NonCanonicalMessage", "build_components",
           "build_params", "build_run", "run_batch", "scenario_nodes"]


@dataclass(frozen=True, slots=True)
class BatchResult:
    """What a batch run produced."""

    records: list[Record]
    summary: dict[str, Any]


@contextmanager
def gc_paused() -> Iterator[None]:
    """Pause the cyclic garbage collector (if it runs) for the block; restore it after."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def scenario_nodes(scenario: Mapping[str, Any]) -> tuple[str, ...]:
    """The component nodes a scenario runs (a node runs when its section exists), ours in
    ``ORDER`` first, then sections naming a ``component_class`` in file order."""
    ours = [n for n in ORDER if n in scenario]
    custom = [n for n, sec in scenario.items()
              if n not in ours and isinstance(sec, Mapping) and "component_class" in sec]
    return tuple(ours + custom)


def build_run(scenario: Mapping[str, Any], seed: int | None = None,
              t_end_s: float | None = None) -> tuple[RunParams, SimClockParams]:
    """The shared and sim_clock parameters, with CLI overrides applied."""
    shared = dict(scenario.get(ALL_NODES, {}))
    if seed is not None:
        shared["seed"] = seed
    run = build(RunParams, {k: v for k, v in shared.items() if k in ("step_s", "seed")})
    clock = dict(scenario.get("sim_clock", {}))
    clock.pop("use_sim_time", None)
    if t_end_s is not None:
        clock["t_end_s"] = t_end_s
    return run, build(SimClockParams, clock)


def build_params(scenario: Mapping[str, Any], name: str, run: RunParams
                 ) -> tuple[type[Component], Any]:
    """(component class, parameters) of node ``name``, fully validated: every parameter's
    range and the checks that need the component's models (``Component.check``), without
    building the component (ParameterError)."""
    mapping = node_params(scenario, name)
    cls = component_class(name, mapping.pop("component_class", None))
    mapping["step_s"] = run.step_s
    mapping.pop("seed", None)
    mapping.pop("use_sim_time", None)
    params = build(cls.Params, mapping)
    cls.check(params)
    return cls, params


def build_components(scenario: Mapping[str, Any], nodes: tuple[str, ...],
                     run: RunParams) -> list[Component]:
    """Instantiate each node's component from its parameters (validates them)."""
    comps = []
    for name in nodes:
        attribute(name)   # a warning while building names this node
        cls, params = build_params(scenario, name, run)
        comps.append(cls(params, seed=run.seed))
    return comps


def _step_loop(stepper: Stepper, conductor: Conductor, records: list[Record],
               progress: Callable[[float], None] | None) -> int:
    """Step every component until the conductor ends the run; returns the last step."""
    time_ns, is_last, run_step = conductor.time_ns, conductor.is_last, stepper.step
    step = 0
    while True:
        t_ns = time_ns(step)
        current = run_step(step, t_ns, records, before=attribute)
        for name in EVENT_TOPICS:
            if name in current:
                conductor.observe(step, current[name])
        if progress is not None and step % 200 == 0:
            progress(ns_to_s(t_ns))
        if is_last(step):
            return step
        step += 1


def run_batch(scenario: Mapping[str, Any], *, seed: int | None = None,
              t_end_s: float | None = None, nodes: tuple[str, ...] | None = None,
              scenario_name: str = "", progress: Callable[[float], None] | None = None
              ) -> BatchResult:
    """Run ``scenario`` (as returned by ``params.load_yaml``) in-process; see module doc."""
    run, clock = build_run(scenario, seed, t_end_s)
    nodes = scenario_nodes(scenario) if nodes is None else nodes
    comps = build_components(scenario, nodes, run)
    conductor = Conductor(run, clock)
    records: list[Record] = []
    stepper = Stepper(comps)
    wall0 = time.perf_counter()
    with gc_paused():
        step = _step_loop(stepper, conductor, records, progress)
    wall = time.perf_counter() - wall0
    sim_time_s = ns_to_s(conductor.time_ns(step))
    summary = summarize(
        records, scenario=scenario_name, engine="batch", seed=run.seed,
        sim_time_s=sim_time_s, wall_time_s=wall, steps=step + 1,
        real_time_factor=sim_time_s / wall if wall > 0 else float("inf"),
        end_reason=conductor.end_reason, late_messages={})
    return BatchResult(records, summary)
