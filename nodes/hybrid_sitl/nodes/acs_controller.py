"""acs_controller: the phase-plane bang-bang attitude controller of the USU thesis, ch. 3
(``components/acs_controller.py``; the law in ``models/phase_plane.py``).

Subscribes:
- ``/vehicle/odom`` (nav_msgs/Odometry, per step; ``attitude_source: truth``): attitude
  body FLU -> world ENU, body rates FLU [rad/s].
- ``/fc/state`` (hybrid_msgs/FlightState v2, sporadic, one per step; ``attitude_source:
  estimate``): the flight computer's attitude and body rates [rad/s].
- ``/acs/target`` (geometry_msgs/QuaternionStamped, sporadic): a new target attitude.
Publishes:
- ``/acs/thruster_cmd`` (hybrid_msgs/ThrusterCommand, on change): thrusters on/off.
- ``/acs/state`` (hybrid_msgs/AcsState, one per control tick): errors [rad, rad/s],
  switching lines [rad/s], envelope [rad/s, rad], torque signs, thrusters, target [rad].
Parameters (section ``acs_controller``; full list with ranges in
``components.acs_controller_params.AcsControllerParams``): ``pitch.*`` / ``yaw.*`` /
``roll.*`` (``enabled``, ``positive_thruster``, ``negative_thruster``, ``torque_nm`` [N m],
``inertia_kg_m2`` [kg m^2]), ``thruster_count`` [1], ``time_constant_s`` [s],
``angle_limit_deg`` [deg], ``min_activation_time_s`` [s], ``control_rate_hz`` [Hz],
``error_model``, ``attitude_source``, ``target.*`` [deg]; ``step_s`` [s] and ``seed`` from
``/**``.
"""

from __future__ import annotations

from hybrid_sitl.nodes.component_node import ComponentNode, spin_lockstep
from hybrid_sitl.nodes.runtime import run


class AcsControllerNode(ComponentNode):
    """The attitude controller behind the lockstep protocol."""

    component_name = "acs_controller"


def main() -> None:
    """Entry point ``acs_controller``."""
    run(AcsControllerNode, spin_lockstep)


if __name__ == "__main__":
    main()
