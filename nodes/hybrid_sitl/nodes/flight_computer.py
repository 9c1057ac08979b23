"""flight_computer: the simulated avionics under test (``components/flight_computer.py``).

Reads only what real avionics read. Replace it with your own node:
``hybrid-sitl run SCENARIO --without flight_computer --participant /your_fc``.

Subscribes (sporadic, at the sensors' rates): ``/sensors/imu`` (sensor_msgs/Imu, FLU
specific force [m/s2] and rate [rad/s]), ``/sensors/baro`` (sensor_msgs/FluidPressure
[Pa]), ``/sensors/gps`` (sensor_msgs/NavSatFix), ``/sensors/tank_pressure`` and
``/sensors/chamber_pressure`` (sensor_msgs/FluidPressure [Pa]).
Publishes: ``/fc/valve_cmd`` (position [1]), ``/fc/igniter_cmd``, ``/fc/recovery_cmd``
(on change), ``/fc/events`` (hybrid_msgs/FlightEvent), ``/fc/state`` (hybrid_msgs/
FlightState, every step: phase, estimated altitude [m], vertical velocity [m/s], ...).
Services (std_srvs/Trigger): ``/fc/arm`` (only on the pad), ``/fc/disarm``, ``/fc/launch``
(only when armed), ``/fc/abort``; a refused request says why.
Parameters (section ``flight_computer``; ranges in ``components.flight_computer``):
``countdown.*`` (manual, arm and launch times [s]), ``ignition.*`` (valve delay [s],
timeout [s], chamber-pressure threshold [Pa]), ``aborts.*`` (pressure limits [Pa], tilt
limit [rad]), ``recovery.*`` (main altitude [m] above the pad, default 457.2 = 1500 ft),
``estimator.*`` (Kalman noise), ``mission.*`` (flight | static_fire); ``step_s``, ``seed``.
"""

from __future__ import annotations

from hybrid_sitl.nodes.component_node import ComponentNode, spin_lockstep
from hybrid_sitl.nodes.runtime import run


class FlightComputerNode(ComponentNode):
    """The flight computer behind the lockstep protocol, with its four services
    (``FlightComputer.services``)."""

    component_name = "flight_computer"


def main() -> None:
    """Entry point ``flight_computer``."""
    run(FlightComputerNode, spin_lockstep)


if __name__ == "__main__":
    main()
