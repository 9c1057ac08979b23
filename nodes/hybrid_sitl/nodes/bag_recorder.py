"""bag_recorder: records every topic of the run into a rosbag2 bag (MCAP by default).

A lockstep participant, so the run never outpaces it and no message is lost: at tick k it
waits for every PER_STEP message stamped t_{k-1}, writes what it holds and reports StepDone.
Log time is the sim time of the step that published the message, as rosbag2's receive time
on a sim clock would be: the header stamp rounded up to the step grid (a sensor sample
stamped between steps was published at the next step).

Subscribes: every topic of the graph file (serialized, ``raw=True``), ``/clock``.
Publishes: ``/sim/step_done``.
Parameters: ``bag_path`` (directory to create), ``storage`` ("mcap" | "sqlite3"),
``custom_data`` (JSON object of strings for the bag's metadata),
``step_s`` [s] (``/**``), ``lockstep_graph`` (path, set by the launcher).
On SIGINT/SIGTERM it drains the last step (up to ``drain_timeout_s`` [s], default 3) and
finalises the bag (metadata.yaml, MCAP summary). After SIGKILL, ``hybrid-sitl bag recover``
restores everything up to the last flushed chunk.
"""

from __future__ import annotations

import time
from typing import Any

from rclpy.executors import Executor
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.serialization import serialize_message

from hybrid_sitl import topics
from hybrid_sitl.engine.record import recorder_params
from hybrid_sitl.io.bags import BagWriter
from hybrid_sitl.nodes import qos
from hybrid_sitl.nodes.component_node import spin_lockstep
from hybrid_sitl.nodes.convert import clock_ns, message_class
from hybrid_sitl.nodes.lockstep import Lockstep, load_graph
from hybrid_sitl.nodes.runtime import node_parameters, run


class BagRecorder(Node):
    """Lockstep recorder node."""

    def __init__(self) -> None:
        super().__init__("bag_recorder", automatically_declare_parameters_from_overrides=True)
        mapping = node_parameters(self)
        graph = load_graph(mapping.get("lockstep_graph", ""))
        run_params, own = recorder_params(mapping)
        self.drain_timeout_s = own.drain_timeout_s
        recorded = dict(graph.get("topics", {}))
        self.writer = BagWriter(own.bag_path, storage=own.storage, topics=recorded,
                                custom_data=own.custom)
        subs = tuple(t for t in recorded if t != topics.CLOCK_TOPIC)
        self.create_subscription(message_class("rosgraph_msgs/msg/Clock"), topics.CLOCK_TOPIC,
                                 self._on_clock, qos.CLOCK)
        self.lockstep = Lockstep(self, subscribes=subs, publishes=(), step_fn=self.step,
                                 step_ns=run_params.step_ns, graph=graph, raw=True)
        self.exit_code = 0
        self.last_tick = -1

    def _on_clock(self, msg: Any) -> None:
        t_ns = clock_ns(msg)
        self.last_tick = max(self.last_tick, t_ns // self.lockstep.step_ns)
        self.writer.write(topics.CLOCK_TOPIC, t_ns, serialize_message(msg))

    def step(self, step: int, t_ns: int, inputs: dict[str, list[bytes]]) -> dict[str, list]:
        """Write everything stamped up to the previous step."""
        self._write(inputs)
        return {}

    def _write(self, inputs: dict[str, list[bytes]]) -> None:
        from hybrid_sitl.nodes.lockstep import raw_stamp_ns

        step_ns = self.lockstep.step_ns
        for topic, msgs in inputs.items():
            for data in msgs:
                log_ns = -(-raw_stamp_ns(data) // step_ns) * step_ns
                self.writer.write(topic, log_ns, bytes(data))

    def close(self) -> None:
        """Drain the final step, write what is left and finalise the bag."""
        ls = self.lockstep
        final = self.last_tick
        executor = EventsExecutor()
        executor.add_node(self)
        deadline = time.monotonic() + self.drain_timeout_s
        try:
            while final >= 0 and not ls.inputs_complete(final + 1) and \
                    time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.05)
            for _ in range(5):   # whatever sporadic data is still queued
                executor.spin_once(timeout_sec=0.01)
        except Exception:  # noqa: BLE001 - the bag must be finalised whatever happens
            pass
        self._write({t: [m for _, m in buf] for t, buf in ls.buffers.items()})
        ls.buffers.clear()
        self.writer.close()


def main() -> None:
    """Entry point ``bag_recorder``."""
    run(BagRecorder, spin)


def spin(node: BagRecorder, executor: Executor) -> None:
    """The lockstep loop."""
    spin_lockstep(node, executor)


if __name__ == "__main__":
    main()
