#!/usr/bin/env python3
"""A third-party participant for the lockstep tests, in plain rclpy (no hybrid_sitl).

It replaces ``toy_fc`` (``--without toy_fc --participant /late_fc``): at tick k it decides
the valve from the toy plant's odometry of step k-1 and publishes its StepDone FIRST and the
ValveCommand 20 ms LATER, so the command always arrives after its StepDone.

    late_fc.py counted     StepDone lists /fc/valve_cmd with its count (version 2): the
                           container waits for it, the run is deterministic;
    late_fc.py uncounted   StepDone lists nothing: the command arrives late.
It reports LANDED at 1.0 s (ending the run).
"""

from __future__ import annotations

import sys
import time

import rclpy
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from hybrid_msgs.msg import FlightEvent, StepDone, ValveCommand

QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
STEP_NS = 5_000_000


class LateFc(Node):
    def __init__(self, counted: bool) -> None:
        super().__init__("late_fc")
        self.counted = counted
        self.valve_pub = self.create_publisher(ValveCommand, "/fc/valve_cmd", QOS)
        self.event_pub = self.create_publisher(FlightEvent, "/fc/events", QOS)
        self.done_pub = self.create_publisher(StepDone, "/sim/step_done", QOS)
        self.odom: dict[int, float] = {}
        self.create_subscription(Odometry, "/vehicle/odom", self.on_odom, QOS)
        self.ticks: list[int] = []
        self.create_subscription(Clock, "/clock", self.on_tick, QOS)
        self.acc = 0.0
        self.valve = -1.0
        self.landed = False

    def on_odom(self, msg: Odometry) -> None:
        t = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        self.odom[t] = msg.pose.pose.position.z

    def on_tick(self, msg: Clock) -> None:
        self.ticks.append(msg.clock.sec * 1_000_000_000 + msg.clock.nanosec)

    def step(self, t_ns: int) -> None:
        if t_ns > 0:
            while t_ns - STEP_NS not in self.odom:   # the plant's odometry of step k-1
                rclpy.spin_once(self, timeout_sec=0.01)
            self.acc = 0.9 * self.acc + self.odom.pop(t_ns - STEP_NS)
        want = 1.0 if self.acc < 0.0 else 0.0
        out = []
        if want != self.valve:
            self.valve = want
            cmd = ValveCommand(position=want)
            cmd.header.stamp.sec, cmd.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
            out.append((self.valve_pub, cmd, "/fc/valve_cmd"))
        if not self.landed and t_ns >= 1_000_000_000:
            self.landed = True
            ev = FlightEvent(name="LANDED", detail="late_fc")
            ev.header.stamp.sec, ev.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
            self.event_pub.publish(ev)
            self.event_pub.wait_for_all_acked()
        done = StepDone(node=self.get_fully_qualified_name(), step=t_ns // STEP_NS)
        done.header.stamp.sec, done.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
        if self.counted and out:
            done.topics = [name for _, _, name in out]
            done.counts = [1 for _ in out]
        self.done_pub.publish(done)
        if out:
            time.sleep(0.02)
            for pub, msg, _ in out:
                pub.publish(msg)


def main() -> None:
    rclpy.init()
    node = LateFc(sys.argv[1] == "counted")
    try:
        while rclpy.ok():
            rclpy.spin_once(node, timeout_sec=0.05)
            while node.ticks:
                node.step(node.ticks.pop(0))
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
