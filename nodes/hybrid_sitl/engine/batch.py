"""The batch engine: every component in one process, no ROS, same order, same delays.

Step k (time t_k) feeds each component everything published during step k-1 on the topics
it subscribes, exactly as the lockstep graph does (``nodes/lockstep.py``), so for the same
scenario and seed the batch engine records the same messages and gives the same summary.
It is the engine for sweeps, Monte Carlo and optimisation.

Messages are canonicalised (``hybrid_sitl.messages.canonical``: what the graph's ROS round
trip gives) unless their component declares ``canonical_outputs``; with the environment
variable ``HYBRID_SITL_CHECK_MESSAGES=1`` (the test suite sets it) those are canonicalised
too and any difference stops the run with :class:`NonCanonicalMessage`.

The cyclic garbage collector is paused while the steps run (:func:`gc_paused`): the records
are tens of thousands of dicts that live to the end of the run, and each full collection
walks them all (about 40 ms each, three per 20 s flight); the step loop makes no reference
cycles, so reference counting frees everything it drops.
"""

from __future__ import annotations

import gc
import os
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from functools import partial
from typing import Any

from hybrid_sitl import topics
from hybrid_sitl.components.base import Component
from hybrid_sitl.components.registry import ORDER, component_class
from hybrid_sitl.engine.conductor import Conductor, RunParams, SimClockParams
from hybrid_sitl.engine.record import Record
from hybrid_sitl.messages import canonical
from hybrid_sitl.params import ALL_NODES, build, node_params
from hybrid_sitl.summary import summarize
from hybrid_sitl.timebase import ns_to_s

EVENT_TOPICS = (topics.FC_EVENTS, topics.SIM_EVENTS)
CHECK_ENV = "HYBRID_SITL_CHECK_MESSAGES"


class NonCanonicalMessage(RuntimeError):
    """A component that declares ``canonical_outputs`` published a message that is not."""


def _same(a: Any, b: Any) -> bool:
    """Equal values of the same types all the way down (1 and 1.0, or a numpy float and a
    float, print differently: a graph consumer would see the float)."""
    if type(a) is not type(b):
        return False
    if type(a) is dict:
        return a.keys() == b.keys() and all(_same(v, b[k]) for k, v in a.items())
    if type(a) is list:
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return a is b or a == b or (a != a and b != b)   # NaN is NaN


def _checked(node: str, topic: str, typename: str, raw: dict[str, Any]) -> dict[str, Any]:
    try:
        msg = canonical(typename, raw)
    except (KeyError, TypeError, ValueError) as exc:
        raise NonCanonicalMessage(f"{node} declares canonical_outputs but its {topic} "
                                  f"message is not a {typename}: {exc}") from None
    if not _same(msg, raw):
        diff = sorted(k for k in set(msg) | set(raw) if not _same(msg.get(k), raw.get(k)))
        raise NonCanonicalMessage(f"{node} declares canonical_outputs but its {topic} "
                                  f"message differs from canonical({typename}) in {diff}")
    return raw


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


def build_components(scenario: Mapping[str, Any], nodes: tuple[str, ...],
                     run: RunParams) -> list[Component]:
    """Instantiate each node's component from its parameters (validates them)."""
    comps = []
    for name in nodes:
        mapping = node_params(scenario, name)
        cls = component_class(name, mapping.pop("component_class", None))
        mapping["step_s"] = run.step_s
        mapping.pop("seed", None)
        mapping.pop("use_sim_time", None)
        params = build(cls.Params, mapping)
        comps.append(cls(params, seed=run.seed))
    return comps


def _step_loop(plan: list[tuple[Component, tuple[str, ...], list[tuple[str, Any]], str]],
               conductor: Conductor, records: list[Record],
               progress: Callable[[float], None] | None) -> int:
    """Step every component until the conductor ends the run; returns the last step."""
    previous: dict[str, list[dict[str, Any]]] = {}
    empty: list[dict[str, Any]] = []
    append = records.append
    clock_topic, step_done = topics.CLOCK_TOPIC, topics.STEP_DONE
    time_ns, is_last = conductor.time_ns, conductor.is_last
    step = 0
    while True:
        t_ns = time_ns(step)
        append(Record(clock_topic, t_ns, {"clock": t_ns}))
        current: dict[str, list[dict[str, Any]]] = {}
        for comp, subscribes, publishes, node in plan:
            outputs = comp.step(t_ns, {name: previous.get(name, empty) for name in subscribes})
            for name, convert in publishes:
                raws = outputs.get(name)
                if not raws:
                    continue
                msgs = list(raws) if convert is None else [convert(raw) for raw in raws]
                if name in current:
                    current[name] = current[name] + msgs
                else:
                    current[name] = msgs
                for msg in msgs:
                    append(Record(name, t_ns, msg))
            append(Record(step_done, t_ns, {
                "header": {"stamp": t_ns, "frame_id": ""}, "node": node, "step": step}))
        for name in EVENT_TOPICS:
            if name in current:
                conductor.observe_events(step, [m["name"] for m in current[name]])
        if progress is not None and step % 200 == 0:
            progress(ns_to_s(t_ns))
        if is_last(step):
            break
        previous = current
        step += 1
    return step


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
    check = os.environ.get(CHECK_ENV) == "1"
    # per component: its inputs, its published topics (with their types and how a message
    # becomes what the graph delivers), looked up once
    plan = []
    for comp in comps:
        node = f"/{comp.name}"
        pubs = []
        for name in comp.publishes:
            typename = topics.topic(name).type
            if not comp.canonical_outputs:
                convert: Callable[[dict[str, Any]], dict[str, Any]] | None = partial(
                    canonical, typename)
            elif check:
                convert = partial(_checked, node, name, typename)
            else:
                convert = None
            pubs.append((name, convert))
        plan.append((comp, comp.subscribes, pubs, node))
    wall0 = time.perf_counter()
    with gc_paused():
        step = _step_loop(plan, conductor, records, progress)
    wall = time.perf_counter() - wall0
    sim_time_s = ns_to_s(conductor.time_ns(step))
    summary = summarize(
        records, scenario=scenario_name, engine="batch", seed=run.seed,
        sim_time_s=sim_time_s, wall_time_s=wall, steps=step + 1,
        real_time_factor=sim_time_s / wall if wall > 0 else float("inf"),
        end_reason=conductor.end_reason)
    return BatchResult(records, summary)
