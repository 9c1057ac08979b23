"""A plain rclpy node outside the run that timestamps every /clock tick on the wall clock.

    python clock_listener.py OUT.json SECONDS

It writes ``[[sim_time_s, wall_time_s], ...]`` (wall from time.monotonic()) after SECONDS
of ticks, or when the ticks stop for 2 s. At --rtf 5 the ticks come at 1 kHz: the listener
takes them with the EventsExecutor (no wait set rebuilt per message) and with the cyclic
garbage collector off (its list of ticks grows to 20,000 pairs), so that its own delays do
not show as the run's.
"""

from __future__ import annotations

import gc
import json
import sys
import time

import rclpy
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock


def main() -> None:
    out, seconds = sys.argv[1], float(sys.argv[2])
    rclpy.init()
    node = Node("clock_listener")
    ticks: list[tuple[float, float]] = []
    node.create_subscription(
        Clock, "/clock", lambda m: ticks.append(
            (m.clock.sec + m.clock.nanosec * 1e-9, time.monotonic())),
        QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    executor = EventsExecutor()
    executor.add_node(node)
    gc.disable()
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
        if ticks and (ticks[-1][1] - ticks[0][1] > seconds
                      or time.monotonic() - ticks[-1][1] > 2.0):
            break
    with open(out, "w") as fh:
        json.dump(ticks, fh)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
