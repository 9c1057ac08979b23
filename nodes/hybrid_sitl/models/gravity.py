"""Gravity on a flat, non-rotating Earth: constant, or inverse square with the Earth's radius.

- ``constant``: g = g0 (the VT paper's 1-D model and RocketPy's default flat-Earth case).
- ``inverse_square``: g(z) = g0 (R / (R + z))^2 with z the geometric altitude above mean sea
  level (US76 eq. 17; the VT paper's geopotential relation assumes the same law); R is
  ``earth_radius_m``, by default US76's r0 (``models.earth.US76_EARTH_RADIUS_M``).

The vector points along -z of the ENU world frame (down) in both cases. ``potential`` is
the matching specific potential energy, so that kinetic + potential energy is conserved
exactly by the equations of motion without drag (tested).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from hybrid_sitl.models.earth import G0_M_S2, US76_EARTH_RADIUS_M
from hybrid_sitl.models.errors import require, require_range

__all__ = ["G0_M_S2", "GravityParams", "gravity_enu_m_s2", "gravity_m_s2", "potential_j_kg"]



@dataclass(frozen=True, slots=True)
class GravityParams:
    """Which gravity law, its sea-level value and the Earth radius used by inverse square."""

    model: Literal["constant", "inverse_square"] = "constant"
    g0_m_s2: float = G0_M_S2
    earth_radius_m: float = US76_EARTH_RADIUS_M

    def __post_init__(self) -> None:
        require(self.model in ("constant", "inverse_square"), "model", self.model,
                "must be 'constant' or 'inverse_square'")
        require_range("g0_m_s2", self.g0_m_s2, 0.0, 30.0)
        require_range("earth_radius_m", self.earth_radius_m, 1.0e5, 1.0e8)


def gravity_m_s2(params: GravityParams, altitude_asl_m: float) -> float:
    """Magnitude of gravity at a geometric altitude above mean sea level [m/s^2]."""
    if params.model == "constant":
        return params.g0_m_s2
    r = params.earth_radius_m
    return params.g0_m_s2 * (r / (r + altitude_asl_m)) ** 2


def gravity_enu_m_s2(params: GravityParams, altitude_asl_m: float) -> np.ndarray:
    """Gravity acceleration vector in the ENU world frame (pointing down) [m/s^2]."""
    return np.array([0.0, 0.0, -gravity_m_s2(params, altitude_asl_m)])


def potential_j_kg(params: GravityParams, altitude_asl_m: float) -> float:
    """Specific potential energy relative to sea level [J/kg] (d/dz potential = g(z))."""
    if params.model == "constant":
        return params.g0_m_s2 * altitude_asl_m
    r = params.earth_radius_m
    return params.g0_m_s2 * r * (1.0 - r / (r + altitude_asl_m))
