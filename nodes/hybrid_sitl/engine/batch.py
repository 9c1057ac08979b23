"""The batch engine: every component in one process, no ROS, same order, same delays.

Step k (time t_k) feeds each component everything published during step k-1 on the topics
it subscribes, exactly as the lockstep graph does (``nodes/lockstep.py``), so for the same
scenario and seed the batch engine records the same messages and gives the same summary.
It is the engine for sweeps, Monte Carlo and optimisation.
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from hybrid_sitl import topics
from hybrid_sitl.components.base import Component, header
from hybrid_sitl.components.registry import ORDER, component_class
from hybrid_sitl.engine.conductor import Conductor, RunParams, SimClockParams
from hybrid_sitl.engine.record import Record
from hybrid_sitl.messages import canonical
from hybrid_sitl.params import ALL_NODES, build, node_params
from hybrid_sitl.summary import summarize
from hybrid_sitl.timebase import ns_to_s

EVENT_TOPICS = (topics.FC_EVENTS, topics.SIM_EVENTS)


@dataclass(frozen=True, slots=True)
class BatchResult:
    """What a batch run produced."""

    records: list[Record]
    summary: dict[str, Any]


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
    previous: dict[str, list[dict[str, Any]]] = {}
    # per component: its published topics with their types, looked up once
    plan = [(comp, comp.subscribes, [(name, topics.topic(name).type) for name in comp.publishes],
             f"/{comp.name}") for comp in comps]
    wall0 = time.perf_counter()
    step = 0
    while True:
        t_ns = conductor.time_ns(step)
        records.append(Record(topics.CLOCK_TOPIC, t_ns, {"clock": t_ns}))
        current: dict[str, list[dict[str, Any]]] = defaultdict(list)
        for comp, subscribes, publishes, node in plan:
            inputs = {name: previous.get(name, []) for name in subscribes}
            outputs = comp.step(t_ns, inputs)
            for name, typename in publishes:
                raws = outputs.get(name)
                if not raws:
                    continue
                msgs = current[name]
                for raw in raws:
                    msg = canonical(typename, raw)   # what the graph's ROS round trip gives
                    msgs.append(msg)
                    records.append(Record(name, t_ns, msg))
            records.append(Record(topics.STEP_DONE, t_ns, {
                "header": header(t_ns), "node": node, "step": step}))
        conductor.observe_events(step, (m["name"] for name in EVENT_TOPICS
                                        for m in current.get(name, ())))
        if progress is not None and step % 200 == 0:
            progress(ns_to_s(t_ns))
        if conductor.is_last(step):
            break
        previous = current
        step += 1
    wall = time.perf_counter() - wall0
    sim_time_s = ns_to_s(conductor.time_ns(step))
    summary = summarize(
        records, scenario=scenario_name, engine="batch", seed=run.seed,
        sim_time_s=sim_time_s, wall_time_s=wall, steps=step + 1,
        real_time_factor=sim_time_s / wall if wall > 0 else float("inf"),
        end_reason=conductor.end_reason)
    return BatchResult(records, summary)
