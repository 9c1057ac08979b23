#!/usr/bin/env python3
"""A minimal third-party flight computer that replaces ours in the lockstep graph.

It uses nothing of hybrid-sitl but its messages: plain rclpy, hybrid_msgs, sensor_msgs and
rosgraph_msgs, from a shell that ran only ``source ros2_ws/install/setup.bash``.

    python3 examples/minimal_fc.py --ros-args --params-file params/phoenix_1a_flight.yaml &
    ./hybrid-sitl run params/phoenix_1a_flight.yaml --without flight_computer \
        --participant /minimal_fc

The lockstep contract it follows (README "Fly your own avionics"):
1. Subscribe to the sensors RELIABLE; create the ``/clock`` subscription LAST, so every
   sensor message that arrived with a tick is handled before the tick itself.
2. On each ``/clock`` tick (sim time t_k): decide from the samples received so far, publish
   commands (only when they change), wait until readers acknowledged them, then publish
   ``hybrid_msgs/StepDone`` with ``step = t_k / step_s`` and this node's full name.
3. sim_clock sends tick k+1 only when every participant has reported step k.

Flight logic (deliberately simple): igniter at ``ignite_s``, valve open ``valve_delay_s``
later (Stanford Table 1 order), launch when the accelerometer reads > 3 g, apogee when the
baro altitude has fallen 5 m below its maximum (drogue), main below ``main_altitude_m``
above the pad, landed when the altitude has changed < 2 m in 3 s.
"""

from __future__ import annotations

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, Imu

from hybrid_msgs.msg import FlightEvent, IgniterCommand, RecoveryCommand, StepDone, ValveCommand

QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


class MinimalFc(Node):
    """Ignite, open the valve, deploy drogue at apogee and main at 1500 ft, detect landing."""

    def __init__(self) -> None:
        super().__init__("minimal_fc")
        self.step_s = self.declare_parameter("step_s", 0.005).value
        self.ignite_s = self.declare_parameter("ignite_s", 2.0).value
        self.valve_delay_s = self.declare_parameter("valve_delay_s", 0.5).value
        self.main_altitude_m = self.declare_parameter("main_altitude_m", 457.2).value
        self.pub_valve = self.create_publisher(ValveCommand, "/fc/valve_cmd", QOS)
        self.pub_igniter = self.create_publisher(IgniterCommand, "/fc/igniter_cmd", QOS)
        self.pub_recovery = self.create_publisher(RecoveryCommand, "/fc/recovery_cmd", QOS)
        self.pub_event = self.create_publisher(FlightEvent, "/fc/events", QOS)
        self.pub_done = self.create_publisher(StepDone, "/sim/step_done", QOS)
        self.create_subscription(FluidPressure, "/sensors/baro", self.on_baro, QOS)
        self.create_subscription(Imu, "/sensors/imu", self.on_imu, QOS)
        self.create_subscription(Clock, "/clock", self.on_tick, QOS)   # last: see docstring
        self.p0 = None
        self.altitude_m = 0.0
        self.max_altitude_m = 0.0
        self.history: list[tuple[float, float]] = []
        self.accel_x = 0.0
        self.state = "PAD"
        self.igniter = None
        self.valve = None

    def on_baro(self, msg: FluidPressure) -> None:
        if self.p0 is None:
            self.p0 = msg.fluid_pressure
        self.altitude_m = 44330.8 * (1.0 - (msg.fluid_pressure / self.p0) ** 0.190263)
        self.max_altitude_m = max(self.max_altitude_m, self.altitude_m)

    def on_imu(self, msg: Imu) -> None:
        self.accel_x = msg.linear_acceleration.x

    def on_tick(self, msg: Clock) -> None:
        t = msg.clock.sec + msg.clock.nanosec * 1e-9
        stamp = msg.clock
        used = self.decide(t, stamp)
        for pub in used:   # fence: sporadic commands are in every reader before StepDone
            pub.wait_for_all_acked(Duration(seconds=5))
        done = StepDone()
        done.header.stamp = stamp
        done.node = self.get_fully_qualified_name()
        done.step = round(t / self.step_s)
        self.pub_done.publish(done)

    def decide(self, t: float, stamp) -> list:
        used = []

        def send(pub, msg) -> None:
            msg.header.stamp = stamp
            pub.publish(msg)
            used.append(pub)

        def event(name: str) -> None:
            self.get_logger().info(
                f"{name} at t = {t:.2f} s, baro altitude {self.altitude_m:.1f} m")
            send(self.pub_event, FlightEvent(name=name, detail="minimal_fc"))

        igniter = self.ignite_s <= t < self.ignite_s + 2.0
        if igniter != self.igniter:
            self.igniter = igniter
            send(self.pub_igniter, IgniterCommand(fire=igniter))
        opened = t >= self.ignite_s + self.valve_delay_s
        valve = 1.0 if opened and self.state not in ("DESCENT", "MAIN", "LANDED") else 0.0
        if valve != self.valve:
            self.valve = valve
            send(self.pub_valve, ValveCommand(position=valve))
        self.history = [(tt, a) for tt, a in self.history if tt > t - 3.0]
        self.history.append((t, self.altitude_m))
        if self.state == "PAD" and self.accel_x > 3 * 9.81:
            self.state = "ASCENT"
            event("LAUNCH_DETECTED")
        elif self.state == "ASCENT" and self.max_altitude_m > 50.0 and \
                self.altitude_m < self.max_altitude_m - 5.0:
            self.state = "DESCENT"
            event("APOGEE")
            send(self.pub_recovery, RecoveryCommand(stage=RecoveryCommand.DROGUE))
        elif self.state == "DESCENT" and self.altitude_m < self.main_altitude_m:
            self.state = "MAIN"
            event("MAIN_DEPLOYED")
            send(self.pub_recovery, RecoveryCommand(stage=RecoveryCommand.MAIN))
        elif self.state == "MAIN" and t - self.history[0][0] > 2.9 and \
                max(a for _, a in self.history) - min(a for _, a in self.history) < 2.0:
            self.state = "LANDED"
            event("LANDED")
        return used


def main() -> None:
    rclpy.init()
    node = MinimalFc()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
