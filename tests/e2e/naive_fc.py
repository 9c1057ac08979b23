#!/usr/bin/env python3
"""A flight computer as a new user writes it from the README's contract alone.

Plain rclpy and our messages. On every /clock tick it publishes its igniter, valve and
(after apogee) recovery commands and then its StepDone, with no acknowledgement wait and
nothing counted in StepDone, and it reports no events at all (no LANDED): the run must still
end on the plant's touchdown, and anything that arrives late must be reported, not applied
silently.
"""

from __future__ import annotations

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure

from hybrid_msgs.msg import IgniterCommand, RecoveryCommand, StepDone, ValveCommand

QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


class NaiveFc(Node):
    def __init__(self) -> None:
        super().__init__("naive_fc")
        self.step_s = self.declare_parameter("step_s", 0.01).value
        self.igniter = self.create_publisher(IgniterCommand, "/fc/igniter_cmd", QOS)
        self.valve = self.create_publisher(ValveCommand, "/fc/valve_cmd", QOS)
        self.recovery = self.create_publisher(RecoveryCommand, "/fc/recovery_cmd", QOS)
        self.done = self.create_publisher(StepDone, "/sim/step_done", QOS)
        self.create_subscription(FluidPressure, "/sensors/baro", self.on_baro, QOS)
        self.create_subscription(Clock, "/clock", self.on_tick, QOS)
        self.p0 = None
        self.alt = self.max_alt = 0.0
        self.stage = 0

    def on_baro(self, msg: FluidPressure) -> None:
        self.p0 = self.p0 or msg.fluid_pressure
        self.alt = 44330.8 * (1.0 - (msg.fluid_pressure / self.p0) ** 0.190263)
        self.max_alt = max(self.max_alt, self.alt)

    def on_tick(self, msg: Clock) -> None:
        t = msg.clock.sec + msg.clock.nanosec * 1e-9
        if self.stage == 0 and self.max_alt > 50.0 and self.alt < self.max_alt - 5.0:
            self.stage = RecoveryCommand.DROGUE
        elif self.stage == RecoveryCommand.DROGUE and self.alt < 457.2:
            self.stage = RecoveryCommand.MAIN
        ign = IgniterCommand(fire=2.0 <= t < 4.0)
        valve = ValveCommand(position=1.0 if 2.5 <= t and self.stage == 0 else 0.0)
        for m in (ign, valve):
            m.header.stamp = msg.clock
        self.igniter.publish(ign)
        self.valve.publish(valve)
        if self.stage:
            rec = RecoveryCommand(stage=self.stage)
            rec.header.stamp = msg.clock
            self.recovery.publish(rec)
        done = StepDone(node=self.get_fully_qualified_name(), step=round(t / self.step_s))
        done.header.stamp = msg.clock
        self.done.publish(done)


def main() -> None:
    rclpy.init()
    node = NaiveFc()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
