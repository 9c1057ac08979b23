"""Ground contact: the flight ends when the CG comes back down to the pad's level.

The ground is the plane z = 0 of the ENU world (the pad's height; flat Earth). Contact is
detected between two integrator states and located by cubic Hermite interpolation of the
height with the vertical velocities at both ends (exact for constant acceleration), so the
landing time, speed and position do not depend on the step size to first order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Touchdown", "crossing_fraction", "touchdown"]


@dataclass(frozen=True, slots=True)
class Touchdown:
    """Where and how fast the vehicle met the ground."""

    time_s: float
    position_enu_m: np.ndarray
    velocity_enu_m_s: np.ndarray

    @property
    def speed_m_s(self) -> float:
        """Impact speed (magnitude of the ground-relative velocity)."""
        return float(np.linalg.norm(self.velocity_enu_m_s))

    @property
    def distance_m(self) -> float:
        """Horizontal distance from the pad."""
        return math.hypot(float(self.position_enu_m[0]), float(self.position_enu_m[1]))


def _hermite(y0: float, y1: float, d0: float, d1: float, h: float, f: float) -> float:
    f2, f3 = f * f, f * f * f
    return ((2 * f3 - 3 * f2 + 1) * y0 + (f3 - 2 * f2 + f) * h * d0
            + (-2 * f3 + 3 * f2) * y1 + (f3 - f2) * h * d1)


def crossing_fraction(y0: float, y1: float, d0: float, d1: float, h: float,
                      target: float = 0.0) -> float:
    """Fraction of a step where y crosses ``target`` downward (y0 > target >= y1).

    Bisection on the cubic Hermite interpolant of y with end slopes ``d0``, ``d1``.
    """
    lo, hi = 0.0, 1.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if _hermite(y0, y1, d0, d1, h, mid) > target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def touchdown(t0_s: float, dt_s: float, position0_enu_m: np.ndarray,
              velocity0_enu_m_s: np.ndarray, position1_enu_m: np.ndarray,
              velocity1_enu_m_s: np.ndarray) -> Touchdown | None:
    """The touchdown inside the step [t0, t0 + dt] if the CG went from z > 0 to z <= 0."""
    z0, z1 = float(position0_enu_m[2]), float(position1_enu_m[2])
    if not (z0 > 0.0 >= z1):
        return None
    f = crossing_fraction(z0, z1, float(velocity0_enu_m_s[2]), float(velocity1_enu_m_s[2]),
                          dt_s)
    pos = position0_enu_m + f * (position1_enu_m - position0_enu_m)
    pos = np.array([pos[0], pos[1], 0.0])
    vel = velocity0_enu_m_s + f * (velocity1_enu_m_s - velocity0_enu_m_s)
    return Touchdown(t0_s + f * dt_s, pos, vel)
