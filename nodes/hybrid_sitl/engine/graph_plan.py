"""Who talks to whom in a run, and in which process: the graph file the launcher hands out.

Process layout: by default one container process (``nodes/container.py``) holds
``sim_clock``, ``bag_recorder`` and every component node, and messages between them stay
in the process. ``isolate`` takes nodes out into processes of their own (``"all"``: every
node and the recorder, the container keeping only ``sim_clock``), which then talk over
DDS with the classic lockstep of ``nodes/lockstep.py``.

From the component classes (what each node subscribes and publishes) the plan derives, per
isolated node, the PER_STEP inputs it must wait for (only topics some node of this run
publishes) and how many readers and writers each of its topics must have matched before it
may say "ready" (so no step-0 message is published into the void), and for the container
how many readers outside it must have matched on each of its topics before tick 0.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from hybrid_sitl import topics
from hybrid_sitl.components.registry import component_class

RECORDER = "bag_recorder"
CLOCK_NODE = "sim_clock"
CONTAINER = "container"
ALL = "all"
CLOCK_SUBSCRIBES = (topics.FC_EVENTS, topics.SIM_EVENTS)


def isolated_set(nodes: Iterable[str], isolate: Iterable[str], record: bool) -> frozenset[str]:
    """The nodes (and the recorder) that run in processes of their own."""
    wanted = set(isolate)
    if ALL in wanted:
        return frozenset([*nodes, *([RECORDER] if record else [])])
    return frozenset(n for n in wanted if n in nodes or (n == RECORDER and record))


def plan(scenario: Mapping[str, Any], nodes: tuple[str, ...], *, record: bool = True,
         isolate: Iterable[str] = ()) -> dict[str, Any]:
    """The graph of ``nodes`` (component nodes) plus sim_clock and the recorder."""
    io: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {}
    for name in nodes:
        cls = component_class(name, scenario.get(name, {}).get("component_class"))
        io[name] = (tuple(cls.subscribes), tuple(cls.publishes))
    alone = isolated_set(nodes, isolate, record)
    published = {t for _, pubs in io.values() for t in pubs}
    # Every topic of the contract, whoever publishes it: a user's node started with
    # --participant (replacing ours) is recorded too.
    recorded = sorted(topics.TOPICS)
    readers: dict[str, int] = {}
    for subs, _ in io.values():
        for t in subs:
            readers[t] = readers.get(t, 0) + 1
    for t in CLOCK_SUBSCRIBES:
        readers[t] = readers.get(t, 0) + 1
    out_nodes: dict[str, Any] = {}
    for name, (subs, pubs) in io.items():
        out_nodes[name] = {
            "subscribes": list(subs), "publishes": list(pubs),
            "per_step_inputs": [t for t in subs
                                if topics.topic(t).kind == topics.PER_STEP and t in published],
            "subscribers": {t: readers.get(t, 0) + (1 if record else 0) for t in pubs},
            "publishers": {t: 1 for t in subs if t in published},
        }
    if record:
        out_nodes[RECORDER] = {
            "subscribes": recorded, "publishes": [],
            "per_step_inputs": [t for t in recorded
                                if topics.topic(t).kind == topics.PER_STEP and t in published],
            "subscribers": {},
            "publishers": {t: 1 for t in recorded if t in published},
        }
    hosted = [n for n in nodes if n not in alone]
    outside: dict[str, int] = {}
    for name in alone:
        for t in out_nodes[name]["subscribes"]:
            if any(t in io[h][1] for h in hosted):
                outside[t] = outside.get(t, 0) + 1
    return {
        "participants": [*nodes, *([RECORDER] if record else [])],
        "nodes": out_nodes,
        "topics": {t: topics.topic(t).type for t in recorded},
        CONTAINER: {"nodes": hosted, "recorder": record and RECORDER not in alone,
                    "outside_readers": outside},
        "isolated": sorted(alone),
    }
