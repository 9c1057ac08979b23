"""The bag recorder inside a container process (``nodes/container.py``).

It records what the container's stepper hands it each step (``/clock``, every message of
the hosted nodes, their ``/sim/step_done``), already in step order and on sim time, and
everything that comes from outside the container (serialized, ``raw=True``: stored as it
arrived, logged at its header stamp rounded up to the step grid, as the isolated recorder
``nodes/bag_recorder.py`` logs every message). Same bag either way: rosbag2 MCAP (default)
or sqlite3, finalised on the end of the run, Ctrl-C, SIGTERM or a component's exception;
after SIGKILL ``hybrid-sitl bag recover`` keeps every complete chunk. With ``keep=True`` it
also keeps every record in memory (the container computes the run's summary from them, as
from the bag, without reading the bag back); with an empty ``bag_path`` (``--no-record``)
memory is all it writes to.

Subscribes: every topic of the run that no node of the container publishes (raw).
Publishes: nothing. Parameters: ``bag_path`` (directory to create; empty: no bag),
``storage`` ("mcap" | "sqlite3"), ``custom_data`` (JSON object of strings: the run's
scenario and command line, stored in the bag's metadata), ``step_s`` [s] (``/**``).
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import partial

from rclpy.node import Node
from rclpy.serialization import deserialize_message

from hybrid_sitl import topics
from hybrid_sitl.engine.record import Record, recorder_params
from hybrid_sitl.io.bags import BagWriter
from hybrid_sitl.nodes import qos
from hybrid_sitl.nodes.convert import from_ros, message_class
from hybrid_sitl.nodes.lockstep import raw_stamp_ns
from hybrid_sitl.nodes.runtime import node_parameters


class HostedRecorder(Node):
    """Records the container's steps and the raw messages from outside it."""

    def __init__(self, recorded: dict[str, str], internal_topics: frozenset[str], *,
                 keep: bool) -> None:
        super().__init__("bag_recorder", automatically_declare_parameters_from_overrides=True)
        run, own = recorder_params(node_parameters(self))
        self.step_ns = run.step_ns
        self.writer = BagWriter(own.bag_path, storage=own.storage, topics=recorded,
                                custom_data=own.custom) if own.bag_path else None
        self.memory: list[Record] | None = [] if keep else None
        self.outside: list[tuple[str, bytes]] = []
        self.classes = {t: message_class(typ) for t, typ in recorded.items()}
        for t in recorded:
            if t in internal_topics or t == topics.CLOCK_TOPIC:
                continue
            self.create_subscription(self.classes[t], t,
                                     partial(self._on_raw, t), qos.for_topic(t), raw=True)

    def _on_raw(self, topic: str, data: bytes) -> None:
        self.outside.append((topic, data))

    def record(self, records: Iterable[Record]) -> None:
        """Write one step's records and whatever arrived from outside since the last step."""
        if self.writer is not None:
            write_msg = self.writer.write_msg
            for rec in records:
                write_msg(rec.topic, rec.t_ns, rec.msg)
        if self.memory is not None:
            self.memory.extend(records)
        if self.outside:
            self.write_outside()

    def write_outside(self) -> None:
        """Write the raw messages from outside, logged at their stamp on the step grid."""
        step_ns = self.step_ns
        for topic, data in self.outside:
            log_ns = -(-raw_stamp_ns(data) // step_ns) * step_ns
            if self.writer is not None:
                self.writer.write(topic, log_ns, bytes(data))
            if self.memory is not None:
                msg = from_ros(deserialize_message(bytes(data), self.classes[topic]))
                self.memory.append(Record(topic, log_ns, msg))
        self.outside.clear()

    def close(self) -> None:
        """Write what is left and finalise the bag (idempotent)."""
        try:
            self.write_outside()
        finally:
            if self.writer is not None:
                self.writer.close()
