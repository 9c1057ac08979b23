"""The one registry of topics: name, message type, lockstep kind and publishing node.

Nodes, the batch engine, the recorder and the launcher all read this table; no topic string
is written anywhere else.

Lockstep kinds:
- ``PER_STEP``: the publisher sends exactly one message every step, stamped with the step
  time. A consumer waits for it before stepping (docs/design.md: "a participant that receives
  tick k+1 before all its step-k inputs waits for them").
- ``SPORADIC``: zero or more messages per step (commands published on change, sensors at
  their own rates, events). A consumer applies every message stamped within the previous
  step. Determinism does not rely on DDS ordering between writers (it has none): see
  ``hybrid_sitl.nodes.lockstep`` for the fence that makes a sporadic message stamped in
  step k-1 present at every consumer before tick k is published.
- ``CLOCK``: ``/clock`` itself; ``CONTROL``: lockstep bookkeeping (``/sim/step_done``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Kind = Literal["per_step", "sporadic", "clock", "control"]
PER_STEP: Kind = "per_step"
SPORADIC: Kind = "sporadic"
CLOCK: Kind = "clock"
CONTROL: Kind = "control"


# History depth (KEEP_LAST, RELIABLE, VOLATILE) per kind: every message a consumer can hold
# unconsumed (at most two steps of one topic, sensors at up to 10 samples per step; the
# lockstep bookkeeping of many participants). nodes/qos.py builds the rclpy profiles from it
# and the recorders record it as each topic's offered QoS.
QOS_DEPTH: dict[str, int] = {"per_step": 100, "sporadic": 100, "clock": 10, "control": 1000}


@dataclass(frozen=True, slots=True)
class Topic:
    """One entry of the topic contract."""

    name: str
    type: str          # ROS type name, 'pkg/msg/Type'
    kind: Kind
    publisher: str     # node name of the (default) publisher
    frame_id: str = ""  # frame stamped in the header, if any


CLOCK_TOPIC = "/clock"
STEP_DONE = "/sim/step_done"
SIM_EVENTS = "/sim/events"
FEED_STATE = "/feed/state"
MOTOR_STATE = "/motor/state"
THRUSTER_CMD = "/acs/thruster_cmd"
THRUSTER_STATE = "/acs/thruster_state"
ACS_STATE = "/acs/state"
ACS_TARGET = "/acs/target"
ODOM = "/vehicle/odom"
MASS = "/vehicle/mass"
ENVIRONMENT = "/vehicle/environment"
IMU = "/sensors/imu"
BARO = "/sensors/baro"
GPS = "/sensors/gps"
TANK_PRESSURE = "/sensors/tank_pressure"
CHAMBER_PRESSURE = "/sensors/chamber_pressure"
VALVE_CMD = "/fc/valve_cmd"
IGNITER_CMD = "/fc/igniter_cmd"
RECOVERY_CMD = "/fc/recovery_cmd"
FC_STATE = "/fc/state"
FC_EVENTS = "/fc/events"

_ALL = (
    Topic(CLOCK_TOPIC, "rosgraph_msgs/msg/Clock", CLOCK, "sim_clock"),
    Topic(STEP_DONE, "hybrid_msgs/msg/StepDone", CONTROL, "*"),
    Topic(SIM_EVENTS, "hybrid_msgs/msg/FlightEvent", SPORADIC, "*"),
    Topic(FEED_STATE, "hybrid_msgs/msg/FeedState", PER_STEP, "oxidiser_feed"),
    Topic(MOTOR_STATE, "hybrid_msgs/msg/MotorState", PER_STEP, "motor"),
    Topic(THRUSTER_CMD, "hybrid_msgs/msg/ThrusterCommand", SPORADIC, "acs_controller"),
    Topic(THRUSTER_STATE, "hybrid_msgs/msg/ThrusterState", PER_STEP, "motor"),
    # the controller's internal state, one message per control tick (its own rate)
    Topic(ACS_STATE, "hybrid_msgs/msg/AcsState", SPORADIC, "acs_controller", "base_link"),
    # a new target attitude (body FLU -> world ENU) for the controller, from anyone
    Topic(ACS_TARGET, "geometry_msgs/msg/QuaternionStamped", SPORADIC, "*", "world"),
    Topic(ODOM, "nav_msgs/msg/Odometry", PER_STEP, "vehicle", "world"),
    Topic(MASS, "hybrid_msgs/msg/MassProperties", PER_STEP, "vehicle", "base_link"),
    Topic(ENVIRONMENT, "hybrid_msgs/msg/Environment", PER_STEP, "vehicle", "world"),
    Topic(IMU, "sensor_msgs/msg/Imu", SPORADIC, "vehicle", "base_link"),
    Topic(BARO, "sensor_msgs/msg/FluidPressure", SPORADIC, "vehicle", "base_link"),
    Topic(GPS, "sensor_msgs/msg/NavSatFix", SPORADIC, "vehicle", "gps"),
    Topic(TANK_PRESSURE, "sensor_msgs/msg/FluidPressure", SPORADIC, "oxidiser_feed", "tank"),
    Topic(CHAMBER_PRESSURE, "sensor_msgs/msg/FluidPressure", SPORADIC, "motor", "chamber"),
    Topic(VALVE_CMD, "hybrid_msgs/msg/ValveCommand", SPORADIC, "flight_computer"),
    Topic(IGNITER_CMD, "hybrid_msgs/msg/IgniterCommand", SPORADIC, "flight_computer"),
    Topic(RECOVERY_CMD, "hybrid_msgs/msg/RecoveryCommand", SPORADIC, "flight_computer"),
    Topic(FC_STATE, "hybrid_msgs/msg/FlightState", SPORADIC, "flight_computer"),
    Topic(FC_EVENTS, "hybrid_msgs/msg/FlightEvent", SPORADIC, "flight_computer"),
)

TOPICS: dict[str, Topic] = {t.name: t for t in _ALL}


def topic(name: str) -> Topic:
    """Look a topic up; KeyError names the unknown topic."""
    try:
        return TOPICS[name]
    except KeyError:
        raise KeyError(f"unknown topic {name!r}; add it to hybrid_sitl.topics") from None
