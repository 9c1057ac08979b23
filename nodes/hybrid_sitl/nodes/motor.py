"""motor: ignition, grain regression, 0-D chamber, nozzle, thrust; ACS thruster bank
(``components/motor.py``).

Subscribes:
- ``/feed/state`` (hybrid_msgs/FeedState, per step): the feed's outlet held over the step
  (flow law, injector model and Cd A [m^2], tank and upstream pressure [Pa], temperature
  [K], liquid and ullage density [kg/m^3], vapour pressure [Pa], ullage gamma [1], N2O share
  [1], prescribed flow [kg/s], valve position and command [1], stroke times [s]); the motor
  integrates the injector against its own chamber pressure.
- ``/fc/valve_cmd`` (hybrid_msgs/ValveCommand, sporadic): ``position`` [1], the command the
  feed applies over the same step.
- ``/fc/igniter_cmd`` (hybrid_msgs/IgniterCommand, sporadic): ``fire``.
- ``/vehicle/environment`` (hybrid_msgs/Environment, per step when a vehicle runs):
  ``ambient_pressure_pa`` [Pa] (sea level otherwise).
- ``/acs/thruster_cmd`` (hybrid_msgs/ThrusterCommand, sporadic): thrusters on/off.
Publishes:
- ``/motor/state`` (hybrid_msgs/MotorState, every step): chamber pressure [Pa], thrust [N],
  O/F [1], fuel and oxidiser flows [kg/s], port diameter [m], grain mass [kg], regime, and
  the N2O and helium drawn [kg] that the feed removes (``feed_coupled``).
- ``/acs/thruster_state`` (hybrid_msgs/ThrusterState, every step): thrust per thruster [N].
- ``/sensors/chamber_pressure`` (sensor_msgs/FluidPressure [Pa], at the transducer rate).
Parameters (section ``motor``; full list with ranges in ``components.motor_params.MotorParams``):
``mode`` (chamber model or thrust curve), ``propellant`` (CEA pair) or a user c*/gamma
table, ``grain.*`` (ports, port diameter [m], outer diameter [m], length [m], density
[kg/m3], regression a [SI], n [1], initial fuel mass [kg]), ``nozzle.*`` (throat diameter
[m], expansion ratio [1], bell correction [1]), ``combustion_efficiency`` [1],
``ignition.*`` (delay [s]),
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
