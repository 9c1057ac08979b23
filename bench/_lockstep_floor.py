"""The raw rclpy lockstep floor: a conductor and trivial participants, nothing else.

Run by bench/lockstep.py: ``python _lockstep_floor.py conductor N STEPS`` or
``python _lockstep_floor.py participant NAME``. The conductor publishes /clock, waits for
one StepDone per participant, repeats; participants answer each tick from the callback.
"""

from __future__ import annotations

import sys
import time

import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from hybrid_msgs.msg import StepDone

QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


def participant(name: str) -> None:
    rclpy.init()
    node = rclpy.create_node(name)
    pub = node.create_publisher(StepDone, "/bench/step_done", QOS)

    def on_tick(msg: Clock) -> None:
        done = StepDone()
        done.header.stamp = msg.clock
        done.node = name
        done.step = msg.clock.sec * 1000 + msg.clock.nanosec // 1_000_000
        pub.publish(done)

    node.create_subscription(Clock, "/bench/clock", on_tick, QOS)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass


def conductor(n: int, steps: int) -> None:
    rclpy.init()
    node = rclpy.create_node("floor_conductor")
    pub = node.create_publisher(Clock, "/bench/clock", QOS)
    count = {"n": 0}
    node.create_subscription(StepDone, "/bench/step_done",
                             lambda m: count.__setitem__("n", count["n"] + 1), QOS)
    while pub.get_subscription_count() < n:
        rclpy.spin_once(node, timeout_sec=0.05)
    time.sleep(1.0)
    t0 = 0.0
    for k in range(steps):
        if k == 100:
            t0 = time.perf_counter()
        msg = Clock()
        msg.clock.sec, ms = divmod(k, 1000)
        msg.clock.nanosec = ms * 1_000_000
        count["n"] = 0
        pub.publish(msg)
        while count["n"] < n:
            rclpy.spin_once(node, timeout_sec=1.0)
    print(f"FLOOR {(steps - 100) / (time.perf_counter() - t0):.1f}", flush=True)


if __name__ == "__main__":
    if sys.argv[1] == "conductor":
        conductor(int(sys.argv[2]), int(sys.argv[3]))
    else:
        participant(sys.argv[2])
