"""Who talks to whom in a run: the graph file the launcher hands every node.

From the component classes (what each node subscribes and publishes) the plan derives, per
node, the PER_STEP inputs it must wait for (only topics some node of this run publishes)
and how many readers and writers each of its topics must have matched before it may say
"ready" (so no step-0 message is published into the void).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from hybrid_sitl import topics
from hybrid_sitl.components.registry import component_class

RECORDER = "bag_recorder"
CLOCK_NODE = "sim_clock"
CLOCK_SUBSCRIBES = (topics.FC_EVENTS, topics.SIM_EVENTS)


def plan(scenario: Mapping[str, Any], nodes: tuple[str, ...], *, record_topics: bool = True
         ) -> dict[str, Any]:
    """The graph of ``nodes`` (component nodes) plus sim_clock and the recorder."""
    io: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {}
    for name in nodes:
        cls = component_class(name, scenario.get(name, {}).get("component_class"))
        io[name] = (tuple(cls.subscribes), tuple(cls.publishes))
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
            "per_step_inputs": [t for t in subs
                                if topics.topic(t).kind == topics.PER_STEP and t in published],
            "subscribers": {t: readers.get(t, 0) + (1 if record_topics else 0) for t in pubs},
            "publishers": {t: 1 for t in subs if t in published},
        }
    out_nodes[RECORDER] = {
        "per_step_inputs": [t for t in recorded
                            if topics.topic(t).kind == topics.PER_STEP and t in published],
        "subscribers": {},
        "publishers": {t: 1 for t in recorded if t in published},
    }
    return {
        "participants": [*nodes, RECORDER],
        "nodes": out_nodes,
        "topics": {t: topics.topic(t).type for t in recorded},
    }
