"""Recovery parachutes: drag area that appears after a deployment lag and inflates over time.

A parachute is characterised by its drag area ``Cd*S`` (m^2). After ``deploy(t)`` the canopy
does nothing for ``deploy_lag_s`` (ejection, line stretch), then its drag area ramps linearly
from 0 to ``cd_s_m2`` over ``inflation_time_s`` (a common first-order opening model; RocketPy
uses a lag only). The drag force on the vehicle is ``-1/2 rho (Cd S) |v_air| v_air`` with
``v_air`` the vehicle velocity relative to the air.

Steady descent: ``m g = 1/2 rho CdS v^2`` so ``v_t = sqrt(2 m g / (rho CdS))``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hybrid_sitl.models.errors import require, require_non_negative, require_positive

__all__ = ["Parachute", "ParachuteParams", "drag_area_m2", "drag_force_n", "terminal_speed"]


@dataclass(frozen=True, slots=True)
class ParachuteParams:
    """One canopy: drag area (Cd times reference area), deployment lag and inflation time."""

    cd_s_m2: float
    deploy_lag_s: float = 0.0
    inflation_time_s: float = 0.0

    def __post_init__(self) -> None:
        require(math.isfinite(self.cd_s_m2), "cd_s_m2", self.cd_s_m2, "must be finite")
        require_positive("cd_s_m2", self.cd_s_m2)
        require_non_negative("deploy_lag_s", self.deploy_lag_s)
        require_non_negative("inflation_time_s", self.inflation_time_s)


class Parachute:
    """A canopy's deployment state. ``deploy`` latches the first deployment time."""

    def __init__(self, params: ParachuteParams) -> None:
        self.params = params
        self.deploy_time_s: float | None = None

    def reset(self) -> None:
        """Back to packed."""
        self.deploy_time_s = None

    def deploy(self, t_s: float) -> None:
        """Command deployment at ``t_s``; later commands are ignored."""
        if self.deploy_time_s is None:
            self.deploy_time_s = float(t_s)

    @property
    def deployed(self) -> bool:
        """True once deployment was commanded (the canopy may still be lagging/inflating)."""
        return self.deploy_time_s is not None

    def drag_area_m2(self, t_s: float) -> float:
        """Cd*S at ``t_s``: 0 before deploy + lag, linear ramp over the inflation time."""
        if self.deploy_time_s is None:
            return 0.0
        return drag_area_m2(self.params, self.deploy_time_s, t_s)

    def inflated(self, t_s: float) -> bool:
        """True once the canopy has reached its full drag area."""
        return self.deploy_time_s is not None and self.drag_area_m2(t_s) >= self.params.cd_s_m2


def drag_area_m2(params: ParachuteParams, deploy_time_s: float, t_s: float) -> float:
    """Cd*S at ``t_s`` of a canopy deployed at ``deploy_time_s``: 0 before deploy + lag,
    then a linear ramp over the inflation time."""
    since = t_s - deploy_time_s - params.deploy_lag_s
    if since < 0.0:
        return 0.0
    if params.inflation_time_s <= 0.0 or since >= params.inflation_time_s:
        return params.cd_s_m2
    return params.cd_s_m2 * since / params.inflation_time_s


def drag_force_n(cd_s_m2: float, density_kg_m3: float, velocity_air_m_s: np.ndarray
                 ) -> np.ndarray:
    """Drag ``-1/2 rho CdS |v| v`` in the frame of ``velocity_air_m_s`` (vehicle minus wind)."""
    v = np.asarray(velocity_air_m_s, dtype=float)
    return -0.5 * density_kg_m3 * cd_s_m2 * float(np.linalg.norm(v)) * v


def terminal_speed(mass_kg: float, g_m_s2: float, density_kg_m3: float, cd_s_m2: float
                   ) -> float:
    """Steady descent speed sqrt(2 m g / (rho CdS)) in m/s."""
    require_positive("mass_kg", mass_kg)
    require_positive("density_kg_m3", density_kg_m3)
    require_positive("cd_s_m2", cd_s_m2)
    return math.sqrt(2.0 * mass_kg * g_m_s2 / (density_kg_m3 * cd_s_m2))
