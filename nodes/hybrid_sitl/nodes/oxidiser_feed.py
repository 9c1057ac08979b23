"""oxidiser_feed: N2O tank, main valve and injector (``components/oxidiser_feed.py``).

Subscribes:
- ``/motor/state`` (hybrid_msgs/MotorState, per step): with ``feed_coupled``,
  ``oxidiser_drawn_kg`` / ``helium_drawn_kg`` [kg], what the motor drew through the
  injector (the feed removes exactly that); otherwise ``chamber_pressure_pa`` [Pa], the
  back-pressure of the feed's own injector (sea level until a motor reports).
- ``/fc/valve_cmd`` (hybrid_msgs/ValveCommand, sporadic): ``position`` [1] set-point.
Publishes:
- ``/feed/state`` (hybrid_msgs/FeedState, every step): tank pressure [Pa] and temperature
  [K], N2O liquid/vapour and helium masses [kg], oxidiser mass flow [kg/s], phase, valve,
  and the outlet the motor integrates (flow law, injector model and Cd A [m^2], ullage
  density [kg/m^3] and gamma [1], N2O share [1], prescribed flow [kg/s], valve stroke
  times [s]).
- ``/sensors/tank_pressure`` (sensor_msgs/FluidPressure [Pa], at the transducer rate).
Parameters (section ``oxidiser_feed``; full list with ranges in
``components.oxidiser_feed.OxidiserFeedParams``): ``mode`` ("ideal" | "real"), ``method``
(self-pressurising "tank" or a prescribed flow), ``tank.volume_m3`` [m3],
``tank.n2o_mass_kg`` [kg], ``tank.helium_mass_kg`` [kg], ``tank.temperature_k`` [K],
``tank.wall_mass_kg`` [kg], ``fill_pressure_pa`` [Pa], ``injector.*`` (model, orifice count,
diameter [m], Cd [1], feed loss [Pa]), ``valve.opening_time_s`` / ``closing_time_s`` [s],
``flow.*``, ``tank_pressure_sensor.*``, ``max_substep_s`` [s]; ``step_s`` [s] and ``seed``
from ``/**``.
"""

from __future__ import annotations

from hybrid_sitl.nodes.component_node import ComponentNode, spin_lockstep
from hybrid_sitl.nodes.runtime import run


class OxidiserFeedNode(ComponentNode):
    """The oxidiser feed behind the lockstep protocol."""

    component_name = "oxidiser_feed"


def main() -> None:
    """Entry point ``oxidiser_feed``."""
    run(OxidiserFeedNode, spin_lockstep)


if __name__ == "__main__":
    main()
