"""vehicle: 6-DOF / 1-DOF / 3-DOF-attitude dynamics, atmosphere, aerodynamics, mass properties,
rail, parachutes and sensors (``components/vehicle.py``).

Subscribes:
- ``/feed/state`` (hybrid_msgs/FeedState, per step): propellant masses [kg], liquid column.
- ``/motor/state`` (hybrid_msgs/MotorState, per step): ``thrust_n`` [N], grain mass [kg].
- ``/acs/thruster_state`` (hybrid_msgs/ThrusterState, per step): thrust per thruster [N].
- ``/fc/recovery_cmd`` (hybrid_msgs/RecoveryCommand, sporadic): ``stage`` DROGUE / MAIN.
Publishes (every step): ``/vehicle/odom`` (nav_msgs/Odometry, truth: ENU position [m] and
attitude in ``world``, FLU body rates [rad/s] and velocity [m/s] in ``base_link``),
``/vehicle/mass`` (hybrid_msgs/MassProperties: mass [kg], CG [m], inertia [kg m2]),
``/vehicle/environment`` (hybrid_msgs/Environment: altitude [m], ambient pressure [Pa],
density [kg/m3], temperature [K], speed of sound [m/s], Mach [1], q [Pa], wind [m/s]).
At their own rates: ``/sensors/imu`` (sensor_msgs/Imu: specific force [m/s2] and rate
[rad/s] in FLU), ``/sensors/baro`` (sensor_msgs/FluidPressure [Pa]), ``/sensors/gps``
(sensor_msgs/NavSatFix [deg, m]). Truth events on ``/sim/events``.
Parameters (section ``vehicle``; full list with ranges in ``components.vehicle``):
``mode`` ("6dof" | "1dof" | "3dof_attitude"), ``substep_s`` [s] (internal RK4 step),
``mass.*`` [kg, m, kg m2], ``aero.*`` (geometry [m], Cd(Mach) tables [1]; absent = vacuum),
``rail.*`` (length [m], elevation and azimuth [deg]), ``gravity.*`` (constant or inverse
square [m/s2, m]), ``atmosphere.*`` (launch altitude [m]), ``wind.*`` [m/s, deg],
``drogue.*`` / ``main.*`` (Cd*S [m2], lag [s], inflation [s]), ``thrusters.*`` (ACS
positions [m] and unit directions [1]), ``imu.*``, ``baro.*``, ``gps.*`` (rates [Hz],
noise), ``slosh.*`` (fuel slosh, USU ch. 5: fluid mass [kg], density [kg/m3], tank radius
and length [m], fluid CG [m], damping [1], modes [1], settling acceleration [m/s2]),
``attitude_only.*`` (3-DOF mode: CG height [m], initial attitude [deg]); ``step_s`` [s] and
``seed`` from ``/**``.
"""

from __future__ import annotations

from hybrid_sitl.nodes.component_node import ComponentNode, spin_lockstep
from hybrid_sitl.nodes.runtime import run


class VehicleNode(ComponentNode):
    """The vehicle behind the lockstep protocol."""

    component_name = "vehicle"


def main() -> None:
    """Entry point ``vehicle``."""
    run(VehicleNode, spin_lockstep)


if __name__ == "__main__":
    main()
