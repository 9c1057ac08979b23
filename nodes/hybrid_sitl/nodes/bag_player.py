"""bag_player: a recorded bag back on the sim clock, as ``ros2 bag play --clock`` plays it.

Any node (a user's flight computer, a plotting tool, ``ros2 topic echo``) then runs against
the recorded flight with ``use_sim_time``. What is published when is decided ROS-free in
``engine/replay.py``; this node only publishes, as the serialized bytes stored in the bag
(rclpy's ``Publisher.publish`` takes them: no conversion per message).

Publishes:
- ``/clock`` (rosgraph_msgs/Clock): the bag's own ticks (one made at each log time for a
  bag without ``/clock``);
- every replayed topic of the bag (``topics``; default all but ``/sim/step_done``), its
  recorded type, with the QoS it was recorded with (``engine.replay.playback_qos``), each
  message at its recorded log time.
Subscribes (lockstep with ``participants`` only):
- ``/sim/step_done`` (hybrid_msgs/StepDone): a participant's report of tick k, recognised
  by its header stamp (tick k's time), with the messages it counts (version 2);
- ``collect_topics`` (serialized): the participants' outputs, recorded in ``collect_bag``
  at the tick during which they arrived (``hybrid-sitl replay --into`` compares them).
Parameters (``engine.replay.PlayerParams``): ``bag`` (directory), ``rate`` [1] (1 as
recorded, 2 twice as fast, 0 lockstep as fast as the subscribers take it), ``topics``
[names], ``start_s`` [s], ``end_s`` [s] (bag times), ``loop`` [bool], ``participants``
[full node names], ``wait_for`` [full node names], ``collect_topics`` [names],
``collect_bag`` (new directory), ``stall_timeout_s`` [s] wall, ``startup_timeout_s`` [s]
wall.

Modes. ``rate`` > 0 without participants: each group of messages goes out when it is due
on the wall clock. Lockstep (``rate`` 0, or participants): tick k (its ``/clock`` message)
and the messages logged at step k go out, the readers' acknowledgements are awaited
(``Publisher.wait_for_all_acked``), then every participant's StepDone of tick k and every
message it counts; a ``rate`` > 0 paces the ticks as well. Before the first message the
player waits until the subscribers it has discovered have matched (discovery takes up to
about a second on a loaded machine: a node started just before may miss the first
messages) and until each of ``participants`` and ``wait_for`` is on the graph and hears
``/clock``.

Prints ``PROGRESS`` and ``END`` lines for the launcher (``engine/launcher.py``,
``ReplayLauncher``). Exit codes: 0 end of the bag, 2 bad parameter or bag, 3 a participant
did not report a tick within ``stall_timeout_s`` (named), 4 participants never came up.
"""

from __future__ import annotations

import time
from collections import Counter, defaultdict
from functools import partial
from typing import Any

from rclpy.executors import Executor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from hybrid_sitl import exit_codes, topics
from hybrid_sitl.engine.replay import Pacer, PlayerParams, Tick, plan_replay, ticks
from hybrid_sitl.io.bags import BagError, BagWriter, QosProfile
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.nodes import qos
from hybrid_sitl.nodes.convert import message_class
from hybrid_sitl.nodes.lockstep import READY_STEP, raw_stamp_ns, stamp_ns, take_all, wait_acked
from hybrid_sitl.nodes.runtime import node_parameters, raise_if_stopped, run
from hybrid_sitl.params import build
from hybrid_sitl.timebase import NS_PER_S

PROGRESS_PERIOD_S = 0.5
DISCOVERY_S = 1.0          # [s] wall: let the graph's subscribers be discovered
MATCH_TIMEOUT_S = 3.0      # [s] wall: longest wait for them to match our publishers


class Stall(Exception):
    """A participant did not report a tick in time."""


def _ros_qos(profile: QosProfile) -> QoSProfile:
    keep_all = profile.history == "keep_all"
    return QoSProfile(
        history=HistoryPolicy.KEEP_ALL if keep_all else HistoryPolicy.KEEP_LAST,
        depth=max(1, profile.depth),
        reliability=ReliabilityPolicy.RELIABLE if profile.reliability == "reliable"
        else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if profile.durability == "transient_local"
        else DurabilityPolicy.VOLATILE)


class BagPlayer(Node):
    """Publishes a bag; see the module docstring."""

    def __init__(self) -> None:
        super().__init__("bag_player", automatically_declare_parameters_from_overrides=True)
        self.params = p = build(PlayerParams, node_parameters(self))
        try:
            self.plan = plan_replay(p)
        except BagError as exc:
            raise ParameterError("bag", p.bag, " ".join(str(exc).split())) from None
        for line in self.plan.warnings:
            self.get_logger().warning(line)
        self.pubs = {t: self.create_publisher(self._class(t, typ), t, _ros_qos(self.plan.qos[t]))
                     for t, typ in self.plan.types.items()}
        self.clock_pub = self.create_publisher(
            message_class("rosgraph_msgs/msg/Clock"), topics.CLOCK_TOPIC,
            _ros_qos(self.plan.qos[topics.CLOCK_TOPIC]))
        self.participants = frozenset(p.participants)
        self.done: dict[int, set[str]] = defaultdict(set)
        self.expected: Counter[str] = Counter()
        self.received: Counter[str] = Counter()
        self.inbox: list[tuple[str, bytes]] = []
        self.late = 0
        self.previous_tick_ns: int | None = None
        self.collect = []
        self.writer: BagWriter | None = None
        if self.participants:
            self.create_subscription(message_class(topics.topic(topics.STEP_DONE).type),
                                     topics.STEP_DONE, self._on_done, qos.CONTROL)
        if p.collect_topics:
            types = {}
            for t in p.collect_topics:
                try:
                    types[t] = topics.topic(t).type
                except KeyError as exc:
                    raise ParameterError("collect_topics", t, str(exc)) from None
            self.collect = [self.create_subscription(
                self._class(t, typ), t, partial(self._on_output, t),
                qos.for_topic(t), raw=True) for t, typ in types.items()]
            try:
                self.writer = BagWriter(p.collect_bag, topics=types)
            except BagError as exc:
                raise ParameterError("collect_bag", p.collect_bag, str(exc)) from None
        self.exit_code = exit_codes.OK
        self.ticks_played = 0
        self.messages_played = 0
        self.pacer: Pacer | None = None

    @staticmethod
    def _class(topic: str, typename: str) -> type:
        try:
            return message_class(typename)
        except (ImportError, AttributeError, ValueError):
            raise ParameterError("topics", topic, f"its type {typename} is not installed "
                                 "(source the workspace that builds it)") from None

    # -- callbacks --------------------------------------------------------------------------
    def _on_done(self, msg: Any) -> None:
        if msg.step == READY_STEP:
            return
        self.done[stamp_ns(msg)].add(msg.node)
        for topic, n in zip(msg.topics, msg.counts, strict=False):
            if topic in self.params.collect_topics:
                self.expected[topic] += int(n)

    def _on_output(self, topic: str, data: bytes) -> None:
        self.received[topic] += 1
        self.inbox.append((topic, data))

    # -- the replay -------------------------------------------------------------------------
    def play(self, executor: Executor) -> None:
        """Wait for the subscribers and participants, then play (again, with ``loop``)."""
        if not self._startup(executor):
            return
        wall0 = time.monotonic()
        try:
            while True:
                self._play_once(executor, wall0)
                if not self.params.loop:
                    break
        except Stall:
            self.exit_code = exit_codes.STALL
            return
        except BagError as exc:   # a chunk that fails its CRC, a damaged database
            self.get_logger().error(" ".join(str(exc).split()))
            self.exit_code = exit_codes.BAD_INPUT
            return
        wall = time.monotonic() - wall0
        last = self.plan.end_ns if self.ticks_played else self.plan.start_ns
        log = self.get_logger()
        timing = ""
        if self.pacer is not None and self.pacer.groups:
            timing = (f"; lag behind the bag's times at rate {self.params.rate:g}: max "
                      f"{1e3 * self.pacer.max_lag_s:.2f} ms, mean "
                      f"{1e3 * self.pacer.total_lag_s / self.pacer.groups:.3f} ms")
        log.info(f"played {self.ticks_played} ticks, {self.messages_played} messages in "
                 f"{wall:.3f} s ({self.ticks_played / max(wall, 1e-9):.0f} ticks/s){timing}")
        if self.late:
            log.warning(f"{self.late} participant messages arrived after the tick they were "
                        "stamped for (publish before StepDone, or count them in it)")
        print(f"END step={max(self.ticks_played - 1, 0)} "
              f"sim_time_s={last / NS_PER_S:.6f} wall_time_s={wall:.3f} reason=end of bag",
              flush=True)

    def _play_once(self, executor: Executor, wall0: float) -> None:
        p = self.params
        lockstep = p.lockstep
        self.pacer = Pacer(p.rate, self.plan.start_ns) if p.rate > 0.0 else None
        next_progress = time.monotonic()
        for tick in ticks(self.plan, by_clock=lockstep):
            raise_if_stopped()
            if self.pacer is not None:
                self._wait_due(self.pacer.due(tick.t_ns), executor)
            self._publish(tick, fence=lockstep)
            if self.pacer is not None:
                self.pacer.sent(tick.t_ns)
            if self.participants and tick.clock is not None:
                self._wait_participants(tick.t_ns, executor)
            now = time.monotonic()
            if now >= next_progress:
                next_progress = now + PROGRESS_PERIOD_S
                played_s = (tick.t_ns - self.plan.start_ns) / NS_PER_S
                print(f"PROGRESS sim_time_s={tick.t_ns / NS_PER_S:.3f} "
                      f"rtf={played_s / max(now - wall0, 1e-9):.2f}", flush=True)

    def _wait_due(self, due: float, executor: Executor) -> None:
        while True:
            wait = due - time.monotonic()
            if wait <= 0.0:
                return
            if self.participants:
                executor.spin_once(timeout_sec=min(wait, 0.01))
            else:
                time.sleep(min(wait, 0.01))
            raise_if_stopped()

    def _publish(self, tick: Tick, fence: bool) -> None:
        used = []
        if tick.clock is not None:
            self.clock_pub.publish(tick.clock)
            used.append(self.clock_pub)
            self.ticks_played += 1
        for topic, data in tick.messages:
            pub = self.pubs[topic]
            pub.publish(data)
            used.append(pub)
        self.messages_played += len(tick.messages)
        if not fence:
            return
        for pub in dict.fromkeys(used):
            if pub.get_subscription_count() and not wait_acked(pub):
                self.get_logger().warning(f"{pub.topic_name}: readers did not acknowledge")

    def _wait_participants(self, t_ns: int, executor: Executor) -> None:
        """Until every participant reported tick ``t_ns`` and its counted messages came."""
        deadline = time.monotonic() + self.params.stall_timeout_s
        while True:
            missing = sorted(self.participants - self.done.get(t_ns, set()))
            short = sorted(t for t, n in self.expected.items() if self.received[t] < n)
            if not missing and not short:
                break
            if time.monotonic() > deadline:
                what = ", ".join(missing) if missing else \
                    "counted messages on " + ", ".join(short)
                self.get_logger().error(
                    f"stall: no StepDone for the tick at t = {t_ns / NS_PER_S:.3f} s within "
                    f"{self.params.stall_timeout_s:g} s from: {what}")
                raise Stall(what)
            executor.spin_once(timeout_sec=0.01)
            raise_if_stopped()
        self.done.pop(t_ns, None)
        for sub in self.collect:   # what a participant sent without counting it
            take_all(sub, sub.callback)
        self._write(t_ns)
        self.previous_tick_ns = t_ns

    def _write(self, t_ns: int) -> None:
        """Record the participants' messages that came during the tick at ``t_ns``; one
        stamped at or before the previous tick came late (counted)."""
        if self.writer is not None:
            for topic, data in self.inbox:
                if self.previous_tick_ns is not None and \
                        raw_stamp_ns(data) <= self.previous_tick_ns:
                    self.late += 1
                self.writer.write(topic, t_ns, bytes(data))
        self.inbox.clear()

    def _startup(self, executor: Executor) -> bool:
        """Participants up and hearing /clock; subscribers on the graph matched."""
        log = self.get_logger()
        required = self.participants | frozenset(self.params.wait_for)
        t0 = time.monotonic()
        deadline = t0 + self.params.startup_timeout_s
        next_note = t0 + 5.0
        while True:
            executor.spin_once(timeout_sec=0.05)
            raise_if_stopped()
            now = time.monotonic()
            if now - t0 < DISCOVERY_S:
                continue
            names = {f"{ns.rstrip('/')}/{n}" for n, ns in self.get_node_names_and_namespaces()}
            absent = sorted(required - names)
            deaf = self.clock_pub.get_subscription_count() < len(required)
            unmatched = [t for t, pub in self.pubs.items()
                         if pub.get_subscription_count() < self.count_subscribers(t)]
            if not absent and not deaf and (not unmatched or now - t0 > MATCH_TIMEOUT_S):
                break
            if now > deadline:
                log.error(f"never came up: {', '.join(absent) or '(hearing /clock)'}")
                self.exit_code = exit_codes.STARTUP
                return False
            if now > next_note:
                next_note += 5.0
                log.info(f"waiting for: {', '.join(absent) or '(hearing /clock)'}")
        if self.participants:   # let them finish matching their other endpoints
            settle = time.monotonic() + 0.5
            while time.monotonic() < settle:
                executor.spin_once(timeout_sec=0.05)
        return True

    def close(self) -> None:
        """Record what is left and finalise the collected bag."""
        if self.writer is not None:
            for sub in self.collect:
                take_all(sub, sub.callback)
            self._write(self.previous_tick_ns or 0)
            self.writer.close()


def main() -> None:
    """Entry point ``bag_player``."""
    run(BagPlayer, lambda node, executor: node.play(executor))


if __name__ == "__main__":
    main()
