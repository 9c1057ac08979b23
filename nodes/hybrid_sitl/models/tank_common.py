"""What both tank models share: the load parameters, the phase enum and the reported properties.

The ``TankParams`` load is the same for the ideal-gas model (``tank_ideal``, HRPC eqs 1-11)
and the real-fluid model (``tank_real``): tank volume, N2O and helium masses, the fill
temperature and the tank wall (mass and material heat capacity, HRPC eq. 9's m_T c_P,T).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

from hybrid_sitl.models.errors import require, require_non_negative, require_positive
from hybrid_sitl.models.n2o_properties import N2O_CRITICAL_T_K, N2O_TRIPLE_T_K

__all__ = ["Phase", "TankOutflow", "TankParams", "TankProperties"]


class Phase(IntEnum):
    """Tank content phase, the same numbers as hybrid_msgs/FeedState ``phase``."""

    LIQUID = 1    # liquid N2O at the outlet
    VAPOUR = 2    # liquid gone: N2O vapour (and helium) blowdown
    EMPTY = 3     # liquid gone and the tank can no longer push flow into the chamber


@dataclass(frozen=True, slots=True)
class TankParams:
    """An N2O tank as loaded (HRPC section 2.2 / Table 2)."""

    volume_m3: float = 0.043
    n2o_mass_kg: float = 20.8
    helium_mass_kg: float = 0.0
    temperature_k: float = 293.15
    wall_mass_kg: float = 0.0          # tank wall in thermal equilibrium (HRPC assumption 3)

    def __post_init__(self) -> None:
        require_positive("volume_m3", self.volume_m3)
        require_positive("n2o_mass_kg", self.n2o_mass_kg)
        require_non_negative("helium_mass_kg", self.helium_mass_kg)
        require_non_negative("wall_mass_kg", self.wall_mass_kg)
        require(N2O_TRIPLE_T_K < self.temperature_k < N2O_CRITICAL_T_K - 0.2, "temperature_k",
                self.temperature_k,
                f"must be between the N2O triple point {N2O_TRIPLE_T_K} K and 0.2 K below its "
                f"critical point {N2O_CRITICAL_T_K} K (a self-pressurising tank needs a "
                "two-phase fill)")


@dataclass(frozen=True, slots=True)
class TankOutflow:
    """What leaves the tank this instant: N2O and helium mass flows out of the outlet.

    :meth:`of_mixture` splits a total flow by the outlet's composition (the feed's own
    injector); a coupled motor gives the two flows it drew.
    """

    n2o_kg_s: float
    helium_kg_s: float = 0.0

    @staticmethod
    def of_mixture(mass_flow_kg_s: float, props: TankProperties) -> TankOutflow:
        """A total flow leaving with the outlet composition of ``props``."""
        w = props.outlet_n2o_mass_fraction
        return TankOutflow(mass_flow_kg_s * w, mass_flow_kg_s * (1.0 - w))

    @property
    def mass_flow_kg_s(self) -> float:
        """Total (N2O + helium) [kg/s]."""
        return self.n2o_kg_s + self.helium_kg_s


@dataclass(frozen=True, slots=True)
class TankProperties:
    """Everything the feed, motor and vehicle need from a tank state."""

    pressure_pa: float
    temperature_k: float
    phase: Phase
    liquid_mass_kg: float           # N2O liquid
    vapour_mass_kg: float           # N2O vapour
    helium_mass_kg: float
    liquid_density_kg_m3: float     # N2O liquid (what an orifice sees in the liquid phase)
    gas_density_kg_m3: float        # ullage gas, N2O vapour + helium
    gas_gamma: float                # ullage gas ratio of specific heats (vapour-phase orifice)
    vapour_pressure_pa: float       # N2O saturation pressure at the tank temperature
    helium_partial_pressure_pa: float
    liquid_volume_m3: float
    n2o_expelled_kg: float
    helium_expelled_kg: float
    outlet_n2o_mass_fraction: float = 1.0   # N2O share of what the outlet passes
    n2o_outflow_enthalpy_j_kg: float = 0.0  # h of the N2O leaving (real-fluid tank)
