"""sim_clock: owns simulated time and conducts the lockstep.

Subscribes:
- ``/sim/step_done`` (hybrid_msgs/StepDone): each participant's report for a step.
- ``/fc/events``, ``/sim/events`` (hybrid_msgs/FlightEvent): end conditions.
Publishes:
- ``/clock`` (rosgraph_msgs/Clock): tick k at t_k = k * step_s, only after every participant
  reported step k-1.
Parameters (section ``sim_clock`` plus ``/**``):
- ``step_s`` [s] bus period (``/**``), ``seed`` [1] (``/**``).
- ``t_end_s`` [s], ``end_on_events`` [names], ``end_delay_s`` [s], ``real_time_factor`` [1]
  (0 = as fast as possible), ``stall_timeout_s`` [s] wall, ``startup_timeout_s`` [s] wall,
  ``participants`` [node names] to wait for besides the launcher's graph file.
- ``lockstep_graph`` (path, set by the launcher): the participants this run started.
Prints ``PROGRESS sim_time_s=.. rtf=..`` lines for the launcher and exits 0 at the end,
3 on a stall (naming who did not report), 4 when participants never came up.
"""

from __future__ import annotations

import sys
import time
from typing import Any

from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from hybrid_sitl import exit_codes, topics
from hybrid_sitl.engine.conductor import Conductor, RunParams, SimClockParams
from hybrid_sitl.nodes import qos
from hybrid_sitl.nodes.convert import message_class
from hybrid_sitl.nodes.lockstep import READY_STEP, adopt_time_source, load_graph, stamp_ns
from hybrid_sitl.nodes.runtime import node_parameters, run
from hybrid_sitl.params import build
from hybrid_sitl.timebase import NS_PER_S, ns_to_s


class SimClock(Node):
    """The lockstep conductor node."""

    def __init__(self) -> None:
        super().__init__("sim_clock", automatically_declare_parameters_from_overrides=True)
        mapping = node_parameters(self)
        graph = load_graph(mapping.pop("lockstep_graph", ""))
        self.run_params = build(RunParams, {k: mapping.pop(k) for k in ("step_s", "seed")
                                            if k in mapping})
        self.params = build(SimClockParams, mapping)
        self.conductor = Conductor(self.run_params, self.params)
        ours = [f"/{n}" for n in graph.get("participants", [])]
        theirs = [n if n.startswith("/") else f"/{n}" for n in self.params.participants]
        self.participants = frozenset(ours + theirs)
        self.announcing = frozenset(ours)    # ours say "ready"; user nodes are discovered
        self.ready: set[str] = set()
        self.done: dict[int, set[str]] = {}
        self.events: list[tuple[int, str]] = []
        self.clock_cls = message_class("rosgraph_msgs/msg/Clock")
        self.clock_pub = self.create_publisher(self.clock_cls, topics.CLOCK_TOPIC, qos.CLOCK)
        self._set_ros_time = adopt_time_source(self)   # our own clock: no /clock round trip
        self.create_subscription(message_class("hybrid_msgs/msg/StepDone"), topics.STEP_DONE,
                                 self._on_done, qos.CONTROL)
        for name in (topics.FC_EVENTS, topics.SIM_EVENTS):
            self.create_subscription(message_class("hybrid_msgs/msg/FlightEvent"), name,
                                     self._on_event, qos.for_topic(name))
        self.step = -1
        self.exit_code = 0
        self.finished = False

    def _on_done(self, msg: Any) -> None:
        if msg.step == READY_STEP:
            self.ready.add(msg.node)
        else:
            self.done.setdefault(msg.step, set()).add(msg.node)

    def _on_event(self, msg: Any) -> None:
        self.events.append((stamp_ns(msg), msg.name))

    def missing(self, step: int) -> list[str]:
        """Participants that have not reported ``step``."""
        return sorted(self.participants - self.done.get(step, set()))

    def all_up(self) -> bool:
        """Ours announced ready; user participants are on the graph and hear /clock."""
        if not self.announcing <= self.ready:
            return False
        theirs = self.participants - self.announcing
        if not theirs:
            return True
        names = {f"{ns.rstrip('/')}/{n}" for n, ns in self.get_node_names_and_namespaces()}
        return theirs <= names and self.clock_pub.get_subscription_count() >= len(
            self.participants)

    def tick(self, step: int) -> None:
        """Publish /clock for ``step``."""
        msg = self.clock_cls()
        msg.clock.sec, msg.clock.nanosec = divmod(self.conductor.time_ns(step), NS_PER_S)
        self.step = step
        self.clock_pub.publish(msg)
        self._set_ros_time(msg)


def spin(node: SimClock, executor: SingleThreadedExecutor) -> None:
    """Start-up barrier, then tick / wait-for-all / end-check until the run ends."""
    log = node.get_logger()
    deadline = time.monotonic() + node.params.startup_timeout_s
    next_note = time.monotonic() + 5.0
    while not node.all_up():
        executor.spin_once(timeout_sec=0.05)
        if time.monotonic() > next_note:
            next_note += 5.0
            log.info("waiting for participants: "
                     f"{', '.join(sorted(node.participants - node.ready)) or '(discovery)'}")
        if time.monotonic() > deadline:
            absent = sorted(node.announcing - node.ready) or sorted(node.participants)
            log.error(f"participants never came up: {', '.join(absent)}")
            node.exit_code = exit_codes.STARTUP
            return
    if node.participants - node.announcing:
        settle = time.monotonic() + 0.5   # let user nodes finish matching their endpoints
        while time.monotonic() < settle:
            executor.spin_once(timeout_sec=0.05)
    rtf = node.params.real_time_factor
    wall0 = time.monotonic()
    last_report = wall0
    step = 0
    node.tick(step)
    stall_at = time.monotonic() + node.params.stall_timeout_s
    while True:
        executor.spin_once(timeout_sec=0.01)
        now = time.monotonic()
        if node.missing(step):
            if now > stall_at:
                t_s = ns_to_s(node.conductor.time_ns(step))
                log.error(f"stall: no StepDone for step {step} (t = {t_s:.3f} s) "
                          f"within {node.params.stall_timeout_s:g} s from: "
                          f"{', '.join(node.missing(step))}")
                node.exit_code = exit_codes.STALL
                return
            continue
        node.done.pop(step, None)
        t_ns = node.conductor.time_ns(step)
        node.conductor.observe_events(step, [n for t, n in node.events if t == t_ns])
        node.events = [(t, n) for t, n in node.events if t > t_ns]
        if now - last_report >= 0.5:
            last_report = now
            print(f"PROGRESS sim_time_s={ns_to_s(t_ns):.3f} "
                  f"rtf={ns_to_s(t_ns) / max(now - wall0, 1e-9):.2f}", flush=True)
        if node.conductor.is_last(step):
            wall = time.monotonic() - wall0
            print(f"END step={step} sim_time_s={ns_to_s(t_ns):.6f} wall_time_s={wall:.3f} "
                  f"reason={node.conductor.end_reason}", flush=True)
            node.finished = True
            return
        step += 1
        if rtf > 0.0:
            target = wall0 + ns_to_s(node.conductor.time_ns(step)) / rtf
            while time.monotonic() < target:
                executor.spin_once(timeout_sec=max(0.0, min(0.01, target - time.monotonic())))
        node.tick(step)
        stall_at = time.monotonic() + node.params.stall_timeout_s


def main() -> None:
    """Entry point ``sim_clock``."""
    run(SimClock, spin)


if __name__ == "__main__":
    main()
    sys.exit(0)
