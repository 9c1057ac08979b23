#!/usr/bin/env python3
"""A plain rclpy node (nothing of hybrid_sitl) that listens to a replay.

    replay_listener.py listen OUT.json TOPIC TYPE [NAME]        subscriber only
    replay_listener.py participant OUT.json TOPIC TYPE [NAME]   lockstep participant
    replay_listener.py fast OUT.json TOPIC TYPE [NAME]          the same without the sleeps

NAME is the node's name (default ``replay_listener``).
It subscribes to ``/clock`` and TOPIC (TYPE ``pkg/msg/Name``, header stamp first), prints
READY, and writes ``{"ticks": [[sim_ns, published_ns, received_ns], ...], "messages":
[[stamp_ns, received_ns], ...], "seen_at_tick": [[tick_ns, messages received so far], ...],
"done_at": [[tick_ns, published_ns], ...]}`` once nothing has arrived for 3 s (wall times
in ns of the system clock: DDS's source and reception timestamps, ``time.time_ns()`` for
our StepDone). As a participant it handles each tick after taking every message its reader
holds and publishes ``hybrid_msgs/StepDone`` stamped with the tick (sleeping 20 ms before
it on every 25th tick, so a player that did not wait would run ahead).
"""

from __future__ import annotations

import importlib
import json
import sys
import time

import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from hybrid_msgs.msg import StepDone

QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


def ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class Listener(Node):
    def __init__(self, mode: str, topic: str, typename: str, name: str) -> None:
        super().__init__(name)
        pkg, _, name = typename.split("/")
        cls = getattr(importlib.import_module(f"{pkg}.msg"), name)
        self.mode = mode
        self.ticks: list[tuple[int, int, int]] = []
        self.messages: list[tuple[int, int]] = []
        self.seen_at_tick: list[tuple[int, int]] = []
        self.done_at: list[tuple[int, int]] = []
        self.last = time.monotonic()
        self.done_pub = self.create_publisher(StepDone, "/sim/step_done", QOS)
        self.sub = self.create_subscription(cls, topic, self.on_msg, QOS)
        self.create_subscription(Clock, "/clock", self.on_tick, QOS)   # last

    def on_msg(self, msg, info=None) -> None:
        self.last = time.monotonic()
        received = info["received_timestamp"] if info else time.time_ns()
        self.messages.append((ns(msg.header.stamp), received))

    def on_tick(self, msg: Clock, info) -> None:
        self.last = time.monotonic()
        t = ns(msg.clock)
        self.ticks.append((t, info["source_timestamp"], info["received_timestamp"]))
        if self.mode not in ("participant", "fast"):
            return
        with self.sub.handle:   # everything the reader holds now
            while (taken := self.sub.handle.take_message(self.sub.msg_type, False)):
                self.on_msg(taken[0], taken[1])
        self.seen_at_tick.append((t, len(self.messages)))
        if self.mode == "participant" and len(self.ticks) % 25 == 0:
            time.sleep(0.02)
        done = StepDone(node=self.get_fully_qualified_name(), step=len(self.ticks) - 1)
        done.header.stamp = msg.clock
        self.done_at.append((t, time.time_ns()))   # before: the next tick must come after
        self.done_pub.publish(done)


def main() -> None:
    mode, out, topic, typename = sys.argv[1:5]
    name = sys.argv[5] if len(sys.argv) > 5 else "replay_listener"
    rclpy.init()
    node = Listener(mode, topic, typename, name)
    print("READY", flush=True)
    deadline = time.monotonic() + 120.0
    try:
        while time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
            if node.ticks and time.monotonic() - node.last > 3.0:
                break
    finally:
        with open(out, "w") as fh:
            json.dump({"ticks": node.ticks, "messages": node.messages,
                       "seen_at_tick": node.seen_at_tick, "done_at": node.done_at}, fh)
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
