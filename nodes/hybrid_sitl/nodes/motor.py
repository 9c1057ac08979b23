"""motor: ignition, grain regression, 0-D chamber, nozzle, thrust; ACS thruster bank
(``components/motor.py``).

Subscribes:
- ``/feed/state`` (hybrid_msgs/FeedState, per step): ``oxidiser_mass_flow_kg_s`` [kg/s].
- ``/fc/igniter_cmd`` (hybrid_msgs/IgniterCommand, sporadic): ``fire``.
- ``/vehicle/environment`` (hybrid_msgs/Environment, per step when a vehicle runs):
  ``ambient_pressure_pa`` [Pa] (sea level otherwise).
- ``/acs/thruster_cmd`` (hybrid_msgs/ThrusterCommand, sporadic): thrusters on/off.
Publishes:
- ``/motor/state`` (hybrid_msgs/MotorState, every step): chamber pressure [Pa], thrust [N],
  O/F [1], fuel and oxidiser flows [kg/s], port diameter [m], grain mass [kg], regime.
- ``/acs/thruster_state`` (hybrid_msgs/ThrusterState, every step): thrust per thruster [N].
- ``/sensors/chamber_pressure`` (sensor_msgs/FluidPressure [Pa], at the transducer rate).
Parameters (section ``motor``; full list with ranges in ``components.motor.MotorParams``):
``mode`` (chamber model or thrust curve), ``propellant`` (CEA pair) or a user c*/gamma
table, ``grain.*`` (ports, port diameter [m], outer diameter [m], length [m], density
[kg/m3], regression a [SI], n [1]), ``nozzle.*`` (throat diameter [m], expansion ratio [1],
bell correction [1]), ``combustion_efficiency`` [1], ``ignition.*`` (delay [s]),
``thrusters.*``, ``chamber_pressure_sensor.*``; ``step_s`` [s] and ``seed`` from ``/**``.
"""

from __future__ import annotations

from hybrid_sitl.nodes.component_node import ComponentNode, spin_lockstep
from hybrid_sitl.nodes.runtime import run


class MotorNode(ComponentNode):
    """The motor behind the lockstep protocol."""

    component_name = "motor"


def main() -> None:
    """Entry point ``motor``."""
    run(MotorNode, spin_lockstep)


if __name__ == "__main__":
    main()
