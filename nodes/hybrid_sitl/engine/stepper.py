"""One lockstep step of a set of components, without ROS: the code both engines run.

Step k (time t_k) hands each component everything published during step k-1 on the topics
it subscribes (the components of this set, then whatever ``external`` brings from outside:
the graph's other participants), calls ``step(t_k, inputs)`` in the set's fixed order and
collects its outputs on this step's bus. The batch engine (``engine/batch.py``) is a
Stepper over every component; the graph's container process (``nodes/container.py``) is a
Stepper over the components it hosts plus the ROS edges. So for the same scenario and seed
both give the same messages, and the same records in the same order:
``/clock``, then per component its messages (per topic in ``publishes`` order) and its
``/sim/step_done``.

Messages are canonicalised (``hybrid_sitl.messages.canonical``: what the graph's ROS round
trip gives) unless their component declares ``canonical_outputs``; with the environment
variable ``HYBRID_SITL_CHECK_MESSAGES=1`` (the test suite sets it) those are canonicalised
too and any difference stops the run with :class:`NonCanonicalMessage`.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from functools import partial
from typing import Any

from hybrid_sitl import topics
from hybrid_sitl.components.base import Component
from hybrid_sitl.engine.record import Record
from hybrid_sitl.messages import canonical

CHECK_ENV = "HYBRID_SITL_CHECK_MESSAGES"
Bus = dict[str, list[dict[str, Any]]]
_EMPTY: list[dict[str, Any]] = []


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


def step_done_msg(t_ns: int, node: str, step: int, counted: Sequence[tuple[str, int]]
                  ) -> dict[str, Any]:
    """A hybrid_msgs/StepDone dict: ``counted`` lists (topic, messages) published this step."""
    return {"header": {"stamp": t_ns, "frame_id": ""}, "node": node, "step": step,
            "topics": [t for t, _ in counted], "counts": [n for _, n in counted]}


Convert = Callable[[dict[str, Any]], dict[str, Any]] | None


class Stepper:
    """Steps ``components`` in their order; see the module docstring."""

    def __init__(self, components: Sequence[Component], *, node_prefix: str = "/") -> None:
        check = os.environ.get(CHECK_ENV) == "1"
        self.components = tuple(components)
        self.plan: list[tuple[Component, tuple[str, ...], list[tuple[str, Convert]], str]] = []
        for comp in self.components:
            node = f"{node_prefix}{comp.name}"
            pubs: list[tuple[str, Convert]] = []
            for name in comp.publishes:
                typename = topics.topic(name).type
                if not comp.canonical_outputs:
                    convert: Convert = partial(canonical, typename)
                elif check:
                    convert = partial(_checked, node, name, typename)
                else:
                    convert = None
                pubs.append((name, convert))
                if convert is not None:   # compile its canonicaliser now, not in step 0
                    canonical(typename, {})
            self.plan.append((comp, comp.subscribes, pubs, node))
        self.previous: Bus = {}

    def step(self, step: int, t_ns: int, records: list[Record],
             external: Mapping[str, list[dict[str, Any]]] | None = None,
             before: Callable[[str], None] | None = None) -> Bus:
        """Run step ``step`` at ``t_ns``; append its records; return this step's bus.

        ``external``: messages from outside this set published during the previous step
        (canonical dicts), delivered after this set's own. ``before(node)`` is called before
        each component steps (the graph's watchdog names a component stuck in its step).
        """
        previous = self.previous
        if external:
            previous = dict(previous)
            for name, msgs in external.items():
                previous[name] = previous[name] + msgs if name in previous else list(msgs)
        append = records.append
        current: Bus = {}
        clock_topic, step_done = topics.CLOCK_TOPIC, topics.STEP_DONE
        append(Record(clock_topic, t_ns, {"clock": t_ns}))
        for comp, subscribes, publishes, node in self.plan:
            if before is not None:
                before(node)
            outputs = comp.step(t_ns, {name: previous.get(name, _EMPTY) for name in subscribes})
            counted = []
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
                counted.append((name, len(msgs)))
            append(Record(step_done, t_ns, step_done_msg(t_ns, node, step, counted)))
        self.previous = current
        return current
