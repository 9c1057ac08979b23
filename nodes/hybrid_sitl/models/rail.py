"""Launch rail: a straight guide of given length, elevation and azimuth.

Until the CG has travelled ``length_m`` along the rail the vehicle moves along the rail's
direction only: the rail's reaction cancels every force component across it and every
moment, so the attitude stays the rail's and the body rates stay zero. Along the rail the
acceleration is the force component along it over the mass; resting on the pad (at the
bottom of the rail and not moving up) the vehicle cannot accelerate downwards: the pad
carries it. The rail length is therefore the CG's travel to rail exit (an "effective" rail
length; with rail buttons, subtract the distance from the aft button to the nozzle as
RocketPy does).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hybrid_sitl.models.errors import require_non_negative, require_range
from hybrid_sitl.models.ground import crossing_fraction
from hybrid_sitl.models.rigid_body import (
    RigidBodyRate,
    RigidBodyState,
    quat_from_elevation_azimuth,
)

__all__ = ["RailParams", "constrained_rate", "constrained_rates", "distance_along_m",
           "rail_direction_enu", "rail_exit_crossing"]

_ZERO3 = np.zeros(3)
_ZERO4 = np.zeros(4)


@dataclass(frozen=True, slots=True)
class RailParams:
    """Rail length (CG travel to exit), elevation above the horizon, compass azimuth."""

    length_m: float = 5.0
    elevation_deg: float = 90.0
    azimuth_deg: float = 0.0

    def __post_init__(self) -> None:
        require_non_negative("length_m", self.length_m)
        require_range("length_m", self.length_m, 0.0, 100.0)
        require_range("elevation_deg", self.elevation_deg, 1.0, 90.0)
        require_range("azimuth_deg", self.azimuth_deg, -360.0, 360.0)

    @property
    def attitude_wxyz(self) -> np.ndarray:
        """The vehicle's attitude on the rail (nose along the rail, body y horizontal)."""
        return quat_from_elevation_azimuth(math.radians(self.elevation_deg),
                                           math.radians(self.azimuth_deg))


def rail_direction_enu(params: RailParams) -> np.ndarray:
    """Unit vector along the rail, pointing up the rail, in ENU."""
    el = math.radians(params.elevation_deg)
    az = math.radians(params.azimuth_deg)
    return np.array([math.cos(el) * math.sin(az), math.cos(el) * math.cos(az), math.sin(el)])


def distance_along_m(state: RigidBodyState, direction_enu: np.ndarray) -> float:
    """CG travel along the rail from its start point (the world origin)."""
    return float(state.position_enu_m @ direction_enu)


def constrained_rate(state: RigidBodyState, force_enu_n: np.ndarray, mass_kg: float,
                     direction_enu: np.ndarray) -> RigidBodyRate:
    """Rates of a vehicle on the rail: motion along ``direction_enu`` only, no rotation."""
    fx, fy, fz = np.asarray(force_enu_n, float).tolist()
    y = np.array(constrained_rates(state.packed.tolist(), fx, fy, fz, mass_kg,
                                   tuple(np.asarray(direction_enu, float).tolist())), float)
    return RigidBodyRate(velocity_enu_m_s=y[0:3], acceleration_enu_m_s2=y[3:6],
                         attitude_rate_wxyz_per_s=_ZERO4,
                         angular_acceleration_flu_rad_s2=_ZERO3)


def constrained_rates(y: list[float] | tuple[float, ...], fx: float, fy: float, fz: float,
                      mass_kg: float, direction_enu: tuple[float, float, float]
                      ) -> tuple[float, ...]:
    """``constrained_rate`` on a packed 6-DOF state (13 floats, see
    ``rigid_body.rates_6dof``) for the force components (ENU): the 13 rates, in floats."""
    dx, dy, dz = direction_enu
    s = y[0] * dx + y[1] * dy + y[2] * dz
    v = y[3] * dx + y[4] * dy + y[5] * dz
    a = (fx * dx + fy * dy + fz * dz) / mass_kg
    if s <= 0.0 and v <= 0.0 and a < 0.0:
        a = 0.0   # resting on the pad
        v = 0.0
    return (v * dx, v * dy, v * dz, a * dx, a * dy, a * dz,
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def rail_exit_crossing(before: RigidBodyState, after: RigidBodyState,
                       direction_enu: np.ndarray, length_m: float, dt_s: float
                       ) -> float | None:
    """Fraction in [0, 1] of a step of ``dt_s`` at which the CG passed the rail's end, or
    None. Cubic Hermite interpolation of the travel with the speeds along the rail at both
    ends (``models.ground.crossing_fraction``): exact for constant acceleration.
    """
    s0 = distance_along_m(before, direction_enu)
    s1 = distance_along_m(after, direction_enu)
    if s1 < length_m or s1 <= s0:
        return None
    if s0 >= length_m:
        return 0.0
    u0 = float(before.velocity_enu_m_s @ direction_enu)
    u1 = float(after.velocity_enu_m_s @ direction_enu)
    return crossing_fraction(-s0, -s1, -u0, -u1, dt_s, -length_m)
