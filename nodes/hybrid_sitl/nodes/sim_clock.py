"""sim_clock: owns simulated time and conducts the lockstep.

Subscribes:
- ``/sim/step_done`` (hybrid_msgs/StepDone): each participant's report for a step, with the
  messages it counted (version 2).
- ``/fc/events``, ``/sim/events`` (hybrid_msgs/FlightEvent; through its container): the
  end conditions.
Publishes:
- ``/clock`` (rosgraph_msgs/Clock): tick k at t_k = k * step_s, only after every participant
  reported step k-1.
Parameters (section ``sim_clock`` plus ``/**``; ``engine.conductor.SimClockParams``):
- ``step_s`` [s] bus period (``/**``), ``seed`` [1] (``/**``).
- ``t_end_s`` [s], ``end_on_events`` [names], ``end_delay_s`` [s], ``touchdown_grace_s``
  [s], ``real_time_factor`` [1] (0 = as fast as possible), ``stall_timeout_s`` [s] wall,
  ``startup_timeout_s`` [s] wall, ``strict_lockstep`` [bool], ``isolate`` [node names],
  ``participants`` [node names] to wait for besides the launcher's graph file,
  ``scenario_name``, ``summary_path`` (set by the launcher).
- ``lockstep_graph`` (path, set by the launcher): the participants this run started.
The loop is the container's (``nodes/container.py``): it prints ``PROGRESS``/``END`` lines
for the launcher and exits 0 at the end, 3 on a stall (naming who did not report), 4 when
participants never came up.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from rclpy.node import Node

from hybrid_sitl import topics
from hybrid_sitl.engine.conductor import Conductor, RunParams, SimClockParams
from hybrid_sitl.nodes import qos
from hybrid_sitl.nodes.convert import message_class
from hybrid_sitl.nodes.lockstep import READY_STEP, adopt_time_source, load_graph
from hybrid_sitl.nodes.runtime import node_parameters
from hybrid_sitl.params import build
from hybrid_sitl.timebase import ns_to_stamp


class SimClock(Node):
    """The lockstep conductor node: participants, their reports, the ticks. Its loop (and
    the events it hears) is the container's (``nodes/container.py``)."""

    def __init__(self) -> None:
        super().__init__("sim_clock", automatically_declare_parameters_from_overrides=True)
        mapping = node_parameters(self)
        self.graph = graph = load_graph(mapping.pop("lockstep_graph", ""))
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
        self.clock_cls = message_class("rosgraph_msgs/msg/Clock")
        self.clock_pub = self.create_publisher(self.clock_cls, topics.CLOCK_TOPIC, qos.CLOCK)
        self._set_ros_time = adopt_time_source(self)   # our own clock: no /clock round trip
        self.create_subscription(message_class("hybrid_msgs/msg/StepDone"), topics.STEP_DONE,
                                 self._on_done, qos.CONTROL)
        self.event_cls = message_class("hybrid_msgs/msg/FlightEvent")
        # (node, step, [(topic, count)]) of every StepDone that counts its messages
        self.on_done_counts: Callable[[str, int, list[tuple[str, int]]], None] | None = None
        self.step = -1
        self.exit_code = 0
        self.finished = False

    def _on_done(self, msg: Any) -> None:
        if msg.step == READY_STEP:
            self.ready.add(msg.node)
            return
        if self.on_done_counts is not None and len(msg.topics):
            self.on_done_counts(msg.node, msg.step, list(zip(msg.topics, msg.counts,
                                                             strict=False)))
        self.done.setdefault(msg.step, set()).add(msg.node)

    def missing(self, step: int) -> list[str]:
        """Participants that have not reported ``step``."""
        return sorted(self.participants - self.done.get(step, set()))

    def all_up(self) -> bool:
        """Ours announced ready, user participants are on the graph, and our /clock writer
        has matched a reader of each (discovery is not symmetric: a participant's reader
        may see our writer before our writer sees it, and tick 0 must not go into the
        void)."""
        if not self.announcing <= self.ready:
            return False
        if self.clock_pub.get_subscription_count() < len(self.participants):
            return False
        theirs = self.participants - self.announcing
        if not theirs:
            return True
        names = {f"{ns.rstrip('/')}/{n}" for n, ns in self.get_node_names_and_namespaces()}
        return theirs <= names

    def tick(self, step: int) -> Any:
        """Publish /clock for ``step``; return the message."""
        msg = self.clock_cls()
        msg.clock.sec, msg.clock.nanosec = ns_to_stamp(self.conductor.time_ns(step))
        self.step = step
        self.clock_pub.publish(msg)
        self._set_ros_time(msg)
        return msg


def main() -> None:
    """Entry point ``sim_clock``: the conductor alone, in a container holding no other node
    (``nodes/container.py`` runs the lockstep loop)."""
    from hybrid_sitl.nodes.container import main as container_main

    container_main()


if __name__ == "__main__":
    main()
