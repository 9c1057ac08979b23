#!/usr/bin/env python3
"""A minimal third-party attitude controller that replaces ours in the lockstep graph.

It uses nothing of hybrid-sitl but its messages: plain rclpy, hybrid_msgs, nav_msgs and
rosgraph_msgs, from a shell that ran only ``source ros2_ws/install/setup.bash``.

    python3 examples/minimal_acs.py --ros-args --params-file params/usu_acs_case4.yaml &
    ./hybrid-sitl run params/usu_acs_case4.yaml --without acs_controller \
        --participant /minimal_acs

The lockstep contract it follows (README "Bring your own attitude controller"):
1. Subscribe to ``/vehicle/odom`` RELIABLE; create the ``/clock`` subscription LAST, so the
   odometry of step k-1 is handled before tick k.
2. On each ``/clock`` tick (sim time t_k): decide from the odometry stamped before t_k
   (step k-1's: the plant's step k may already be arriving, and using it would make the
   run depend on message timing), publish
   ``hybrid_msgs/ThrusterCommand`` (only when it changes, one bool per thruster), then
   ``hybrid_msgs/StepDone`` version 2 with ``step = t_k / step_s``, this node's full name
   and the count of commands it published this step (``topics``/``counts``): consumers
   wait for those, so no acknowledgement wait is needed.
3. sim_clock sends tick k+1 only when every participant has reported step k.

Control law (deliberately compact, the USU thesis' phase plane, ch. 3): hold the attitude
of the first odometry; per body axis (FLU y pitch, z yaw) the angle error is twice the
vector part of the error quaternion (small angles), the rate error the body rate; fire
against the rate above the switching line ``-e/tau + (w_te + e_te/tau)`` or below its
mirror, coast in between, never stop a burn before ``min_on_s``. The defaults are the
thesis' case 4 (1.51 N, thrusters 0/1 pitch +/-, 2/3 yaw +/- of params/usu_acs_case4.yaml).
"""

from __future__ import annotations

import math

import rclpy
from nav_msgs.msg import Odometry
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from hybrid_msgs.msg import StepDone, ThrusterCommand

QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
CMD_TOPIC = "/acs/thruster_cmd"


class MinimalAcs(Node):
    """Phase-plane bang-bang control of pitch and yaw (module docstring)."""

    def __init__(self) -> None:
        super().__init__("minimal_acs")
        p = self.declare_parameter
        self.step_s = p("step_s", 0.001).value
        self.count = p("thruster_count", 6).value
        self.thrusters = {1: (p("pitch_positive", 0).value, p("pitch_negative", 1).value),
                          2: (p("yaw_positive", 2).value, p("yaw_negative", 3).value)}
        self.tau = p("tau_s", 2.5).value
        self.e_te = math.radians(p("angle_limit_deg", 3.0).value)
        self.min_on_s = p("min_on_s", 1.0).value
        torque, inertia = p("torque_nm", 0.41148).value, p("inertia_kg_m2", 14.79).value
        self.w_te = torque * self.min_on_s / inertia        # envelope height, eq. 3.11
        self.pub_cmd = self.create_publisher(ThrusterCommand, CMD_TOPIC, QOS)
        self.pub_done = self.create_publisher(StepDone, "/sim/step_done", QOS)
        self.create_subscription(Odometry, "/vehicle/odom", self.on_odom, QOS)
        self.create_subscription(Clock, "/clock", self.on_tick, QOS)   # last: see docstring
        self.odoms: list[Odometry] = []          # received, oldest first
        self.odom: Odometry | None = None        # the one this tick uses
        self.target = None
        self.burns = {1: (0, 0.0), 2: (0, 0.0)}    # axis -> (torque sign, start time)
        self.sent: list[bool] | None = None

    def on_odom(self, msg: Odometry) -> None:
        self.odoms.append(msg)

    def on_tick(self, msg: Clock) -> None:
        t_ns = msg.clock.sec * 1_000_000_000 + msg.clock.nanosec
        t = t_ns * 1e-9
        while self.odoms:      # the latest odometry stamped before this tick
            s = self.odoms[0].header.stamp
            if s.sec * 1_000_000_000 + s.nanosec >= t_ns:
                break
            self.odom = self.odoms.pop(0)
        on = self.decide(t)
        count = 0
        if on != self.sent:
            cmd = ThrusterCommand(on=on)
            cmd.header.stamp = msg.clock
            self.pub_cmd.publish(cmd)
            self.sent, count = on, 1
        done = StepDone(node=self.get_fully_qualified_name(), step=round(t / self.step_s))
        done.header.stamp = msg.clock
        if count:
            done.topics, done.counts = [CMD_TOPIC], [count]
        self.pub_done.publish(done)

    def errors(self) -> tuple[list[float], list[float]]:
        """Angle errors (2 x the error quaternion's vector part) and body rates, FLU."""
        o = self.odom.pose.pose.orientation
        q = (o.w, o.x, o.y, o.z)
        if self.target is None:
            self.target = q
        w0, x0, y0, z0 = self.target[0], -self.target[1], -self.target[2], -self.target[3]
        w, x, y, z = q
        ew = w0 * w - x0 * x - y0 * y - z0 * z                  # conj(target) * q
        ev = (w0 * x + x0 * w + y0 * z - z0 * y, w0 * y - x0 * z + y0 * w + z0 * x,
              w0 * z + x0 * y - y0 * x + z0 * w)
        sign = 1.0 if ew >= 0.0 else -1.0
        a = self.odom.twist.twist.angular
        return [2.0 * sign * e for e in ev], [a.x, a.y, a.z]

    def decide(self, t: float) -> list[bool]:
        on = [False] * self.count
        if self.odom is None:
            return on
        angle, rate = self.errors()
        b = self.w_te + self.e_te / self.tau
        for axis, (positive, negative) in self.thrusters.items():
            sign, since = self.burns[axis]
            if sign == 0 or t - since >= self.min_on_s - 1e-9:
                line = -angle[axis] / self.tau
                want = -1 if rate[axis] > line + b else (1 if rate[axis] < line - b else 0)
                if want != sign:
                    sign, since = want, t
                self.burns[axis] = (sign, since)
            if sign:
                on[positive if sign > 0 else negative] = True
        return on


def main() -> None:
    rclpy.init()
    node = MinimalAcs()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
