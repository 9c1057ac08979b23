"""The lockstep protocol for one participant in its own process (docs/design.md "Time and
lockstep": an isolated node; the container steps its nodes with engine/stepper.py).

Step k, for every participant:
1. wait for tick k on ``/clock`` (t_k) and for every PER_STEP input stamped t_{k-1};
2. hand the component every buffered input message stamped <= t_{k-1} (per topic in
   arrival order, which DDS preserves for one writer), compute, publish the step-k outputs
   stamped t_k;
3. publish ``StepDone(step=k)`` on ``/sim/step_done``.
``sim_clock`` publishes tick k+1 only after every participant's StepDone k.

Why the result cannot depend on delivery order, sporadic messages included: DDS orders
messages of one writer but not across writers, so a consumer must never decide by arrival
order *between* topics. PER_STEP inputs are counted: the consumer waits until the message
stamped t_{k-1} is there. SPORADIC inputs (commands published on change, sensors at their
own rates, events) cannot be counted, so they are fenced instead: a producer publishes them
before its StepDone, and with a RELIABLE writer it then waits until every matched reader
has acknowledged them (``Publisher.wait_for_all_acked``) before sending StepDone. So when
``sim_clock`` has all StepDone k, every sporadic message of step k is already in each
consumer's reader cache, before tick k+1 even exists. The consumer takes all pending
messages before it acts on a tick: the step runs outside the callbacks, and right before it
every input subscription is drained of everything its reader holds (the executor takes only
one message per subscription and wait, so two IMU samples in one step would otherwise be
split across steps). A message that still arrives stamped in a step
already computed is counted, applied at the next step and reported as a determinism
violation (``late_messages``), never silently.
"""

from __future__ import annotations

import json
import time
from collections import defaultdict
from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path
from typing import Any, Literal

from rclpy.duration import Duration
from rclpy.node import Node

from hybrid_sitl import topics
from hybrid_sitl.nodes import qos
from hybrid_sitl.nodes.convert import clock_ns, from_ros, message_class, to_ros
from hybrid_sitl.timebase import ns_to_stamp, stamp_to_ns

READY_STEP = 2**64 - 1          # StepDone.step value that announces "ready for tick 0"
READY_PERIOD_S = 0.25           # how often a ready participant repeats its announcement
ACK_TIMEOUT_S = 5.0             # longest wait for readers to acknowledge a sporadic message

# (step, t_ns, inputs by topic) -> outputs by topic; raw nodes get and give serialized bytes
StepFn = Callable[[int, int, dict[str, list[Any]]], dict[str, list[Any]]]


def adopt_time_source(node: Node) -> Callable[[Any], None]:
    """Drive the node's ROS clock from our own /clock subscription.

    With ``use_sim_time`` rclpy's TimeSource subscribes to /clock a second time (best
    effort); in lockstep that doubles the per-tick traffic for nothing. We remove that
    subscription and feed the TimeSource from the lockstep's RELIABLE one, so
    ``node.get_clock()`` still follows sim time exactly as with rclpy's own.
    """
    source = getattr(node, "_time_source", None)
    if source is None or getattr(source, "_clock_sub", None) is None:
        return lambda msg: None
    node.destroy_subscription(source._clock_sub)
    source._clock_sub = None
    return source.clock_callback


def wait_acked(pub: Any, timeout_s: float = ACK_TIMEOUT_S) -> bool:
    """``pub.wait_for_all_acked`` in short slices, so a signal is handled within 50 ms (a
    reader that died holds the wait until DDS unmatches it)."""
    deadline = time.monotonic() + timeout_s
    while not pub.wait_for_all_acked(Duration(seconds=0.05)):
        if time.monotonic() > deadline:
            return False
    return True


def load_graph(path: str) -> dict[str, Any]:
    """The run's graph file written by the launcher ({} when run by hand)."""
    return json.loads(Path(path).read_text()) if path else {}


def stamp_ns(msg: Any) -> int:
    """Header stamp of an rclpy message (every message of the contract has one first)."""
    stamp = msg.header.stamp
    return stamp_to_ns(stamp.sec, stamp.nanosec)


class Lockstep:
    """Lockstep bookkeeping of one node: input buffers, readiness, step execution."""

    def __init__(self, node: Node, *, subscribes: tuple[str, ...], publishes: tuple[str, ...],
                 step_fn: StepFn, step_ns: int, graph: dict[str, Any],
                 raw: bool = False) -> None:
        self.node = node
        self.step_fn = step_fn
        self.step_ns = step_ns
        self.raw = raw
        self.name = node.get_fully_qualified_name()
        me = graph.get("nodes", {}).get(node.get_name(), {})
        per_step = [t for t in subscribes if topics.topic(t).kind == topics.PER_STEP]
        self.expect_inputs = tuple(me.get("per_step_inputs", per_step))
        self.expect_subscribers: dict[str, int] = me.get("subscribers", {})
        self.expect_publishers: dict[str, int] = me.get("publishers", {})
        self.buffers: dict[str, list[tuple[int, Any]]] = defaultdict(list)
        self.pubs = {t: node.create_publisher(message_class(topics.topic(t).type), t,
                                              qos.for_topic(t)) for t in publishes}
        self.subs = {t: node.create_subscription(
            message_class(topics.topic(t).type), t,
            partial(self._on_input, t), qos.for_topic(t), raw=raw)
            for t in subscribes}
        self.done_pub = node.create_publisher(message_class(topics.topic(topics.STEP_DONE).type),
                                              topics.STEP_DONE, qos.CONTROL)
        self._set_ros_time = adopt_time_source(node)
        # Created last: see the module docstring.
        self.clock_sub = node.create_subscription(
            message_class("rosgraph_msgs/msg/Clock"), topics.CLOCK_TOPIC, self._on_clock,
            qos.CLOCK)
        self.pending_tick: int | None = None   # step index of a tick not yet computed
        self.last_step = -1
        self.started = False
        self.late_messages = 0
        self._last_ready = 0.0
        self._last_note = 0.0
        self._created = time.monotonic()
        self._step_done_cls = message_class(topics.topic(topics.STEP_DONE).type)

    # -- callbacks: only buffer -------------------------------------------------------------
    def _on_input(self, topic: str, msg: Any) -> None:
        t_ns = raw_stamp_ns(msg) if self.raw else stamp_ns(msg)
        if (self.last_step >= 0 and t_ns <= (self.last_step - 1) * self.step_ns
                and topics.topic(topic).kind != topics.CONTROL):
            self.late_messages += 1
            self.node.get_logger().warning(
                f"late message on {topic} stamped {t_ns} ns after step {self.last_step} was "
                "computed: this run is not deterministic (see nodes/lockstep.py)")
        self.buffers[topic].append((t_ns, msg))

    def _on_clock(self, msg: Any) -> None:
        self._set_ros_time(msg)
        t_ns = clock_ns(msg)
        step = t_ns // self.step_ns
        if step > self.last_step:
            self.pending_tick = step
            self.started = True

    # -- the step ---------------------------------------------------------------------------
    def inputs_complete(self, step: int) -> bool:
        """True when every PER_STEP input stamped t_{step-1} has arrived."""
        if step == 0:
            return True
        want = (step - 1) * self.step_ns
        return all(any(t == want for t, _ in self.buffers.get(topic, ()))
                   for topic in self.expect_inputs)

    def poll(self) -> bool:
        """Announce readiness or run a pending step. Returns True if a step ran."""
        if not self.started:
            self._announce_ready()
            return False
        step = self.pending_tick
        if step is None:
            return False
        self.drain()
        if not self.inputs_complete(step):
            return False
        limit = (step - 1) * self.step_ns
        inputs: dict[str, list[Any]] = {}
        for topic, buf in self.buffers.items():
            take = [m for t, m in buf if t <= limit]
            if take:
                buf[:] = [(t, m) for t, m in buf if t > limit]
                inputs[topic] = take if self.raw else [from_ros(m) for m in take]
        self.pending_tick = None
        self.last_step = step
        outputs = self.step_fn(step, step * self.step_ns, inputs)
        self.publish(step, outputs)
        return True

    def drain(self) -> None:
        """Take every message the input readers hold right now (see the module docstring)."""
        for topic, sub in self.subs.items():
            take_all(sub, partial(self._on_input, topic))

    def publish(self, step: int, outputs: dict[str, list[dict[str, Any]]]) -> None:
        """Publish a step's outputs, fence the sporadic ones, then StepDone (counting them,
        in ``publishes`` order, as the batch engine's StepDone records do)."""
        fence = []
        counted = []
        for topic, pub in self.pubs.items():
            msgs = outputs.get(topic)
            if not msgs:
                continue
            typename = topics.topic(topic).type
            for msg in msgs:
                pub.publish(to_ros(typename, msg))
            counted.append((topic, len(msgs)))
            if topics.topic(topic).kind == topics.SPORADIC:
                fence.append(pub)
        for pub in fence:
            if pub.get_subscription_count() and not wait_acked(pub):
                self.node.get_logger().warning(f"{pub.topic_name}: readers did not acknowledge")
        self.send_done(step, counted)

    def send_done(self, step: int, counted: Sequence[tuple[str, int]] = ()) -> None:
        """Publish StepDone for ``step`` with the (topic, count) of its messages."""
        done = self._step_done_cls()
        done.header.stamp.sec, done.header.stamp.nanosec = ns_to_stamp(
            0 if step == READY_STEP else step * self.step_ns)
        done.node = self.name
        done.step = step
        done.topics = [t for t, _ in counted]
        done.counts = [n for _, n in counted]
        self.done_pub.publish(done)

    # -- start-up -----------------------------------------------------------------------------
    def unmatched(self) -> list[str]:
        """What is not matched yet: expected readers/writers of our topics, sim_clock."""
        out = []
        for topic, count in self.expect_subscribers.items():
            pub = self.pubs.get(topic)
            if pub is not None and pub.get_subscription_count() < count:
                out.append(f"{topic} readers {pub.get_subscription_count()}/{count}")
        for topic, count in self.expect_publishers.items():
            sub = self.subs.get(topic)
            if sub is not None and sub.get_publisher_count() < count:
                out.append(f"{topic} writers {sub.get_publisher_count()}/{count}")
        if self.done_pub.get_subscription_count() < 1:
            out.append(f"{topics.STEP_DONE} readers 0/1")
        if self.clock_sub.get_publisher_count() < 1:
            out.append(f"{topics.CLOCK_TOPIC} writers 0/1")
        return out

    def _announce_ready(self) -> None:
        now = time.monotonic()
        if now - self._last_ready < READY_PERIOD_S:
            return
        self._last_ready = now
        missing = self.unmatched()
        if not missing:
            self.send_done(READY_STEP)
        elif now - self._created > 10.0 and now - self._last_note > 5.0:
            self._last_note = now
            self.node.get_logger().info(f"waiting for: {'; '.join(missing)}")


def take_all(sub: Any, callback: Callable[[Any], None]) -> None:
    """Hand ``callback`` every message ``sub``'s reader holds right now, without an executor
    (the executor takes one message per subscription and wait)."""
    with sub.handle:
        while True:
            taken = sub.handle.take_message(sub.msg_type, sub.raw)
            if taken is None:
                return
            callback(taken[0])


def raw_stamp_ns(data: bytes) -> int:
    """Header stamp straight from a serialized CDR message (header is the first field)."""
    order: Literal["little", "big"] = "little" if data[1] & 1 else "big"
    sec = int.from_bytes(data[4:8], order, signed=True)
    nsec = int.from_bytes(data[8:12], order)
    return stamp_to_ns(sec, nsec)
