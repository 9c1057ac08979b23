"""Wind: a mean profile over height plus seeded, time-correlated gusts, in world ENU.

Mean wind: parallel lists ``altitude_m`` (height above the launch site, the world z),
``speed_m_s`` and ``direction_deg``. The direction is meteorological: the compass bearing
the wind blows FROM (0 = from north, 90 = from east), so a 90 deg wind moves the air toward
-x (west): ``v = -speed (sin dir, cos dir, 0)``. The east and north components are
interpolated linearly in height (so a veering wind turns smoothly); outside the table the
end values hold.

Gusts: each ENU axis is an independent first-order Gauss-Markov (Ornstein-Uhlenbeck)
process with standard deviation ``gust_intensity_m_s`` (vertical scaled by
``gust_vertical_ratio``) and correlation time ``gust_length_scale_m /
gust_advection_speed_m_s`` (Taylor's frozen-turbulence hypothesis: the Dryden length scale
crossed at the advection speed; the Dryden spectrum's first-order form). The process is
sampled exactly (``x_{k+1} = phi x_k + sigma sqrt(1 - phi^2) n_k``, ``phi = exp(-dt/tau)``)
on a fixed time grid of ``gust_time_step_s`` generated in order, chunk by chunk, from the
generator, and linearly interpolated: the gust at time t depends only on the seed and t,
never on how often or in which order ``velocity_enu`` is called.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hybrid_sitl.models.errors import require, require_non_negative, require_positive

__all__ = ["WindModel", "WindParams"]

_CHUNK = 4096


@dataclass(frozen=True, slots=True)
class WindParams:
    """Mean wind profile (parallel lists) and gust statistics. Defaults: calm."""

    altitude_m: tuple[float, ...] = (0.0,)
    speed_m_s: tuple[float, ...] = (0.0,)
    direction_deg: tuple[float, ...] = (0.0,)
    gust_intensity_m_s: float = 0.0
    gust_length_scale_m: float = 100.0
    gust_advection_speed_m_s: float = 10.0
    gust_vertical_ratio: float = 0.5
    gust_time_step_s: float = 0.05

    def __post_init__(self) -> None:
        n = len(self.altitude_m)
        require(n > 0, "altitude_m", self.altitude_m, "must have at least one entry")
        require(len(self.speed_m_s) == n, "speed_m_s", self.speed_m_s,
                f"must have as many entries as altitude_m ({n})")
        require(len(self.direction_deg) == n, "direction_deg", self.direction_deg,
                f"must have as many entries as altitude_m ({n})")
        require(all(b > a for a, b in zip(self.altitude_m, self.altitude_m[1:], strict=False)),
                "altitude_m", self.altitude_m, "must be strictly increasing")
        require(all(math.isfinite(s) and s >= 0.0 for s in self.speed_m_s), "speed_m_s",
                self.speed_m_s, "every entry must be >= 0")
        require(all(0.0 <= d <= 360.0 for d in self.direction_deg), "direction_deg",
                self.direction_deg, "every entry must be in [0, 360] deg")
        require_non_negative("gust_intensity_m_s", self.gust_intensity_m_s)
        require_positive("gust_length_scale_m", self.gust_length_scale_m)
        require_positive("gust_advection_speed_m_s", self.gust_advection_speed_m_s)
        require_non_negative("gust_vertical_ratio", self.gust_vertical_ratio)
        require_positive("gust_time_step_s", self.gust_time_step_s)

    @property
    def gust_correlation_time_s(self) -> float:
        """tau = L / U."""
        return self.gust_length_scale_m / self.gust_advection_speed_m_s


class WindModel:
    """Wind velocity (air velocity over the ground) in ENU at a time and height."""

    def __init__(self, params: WindParams, rng: np.random.Generator) -> None:
        self.params = params
        self._rng = rng
        rad = np.radians(np.asarray(params.direction_deg, dtype=float))
        speed = np.asarray(params.speed_m_s, dtype=float)
        self._alt = np.asarray(params.altitude_m, dtype=float)
        self._east = -speed * np.sin(rad)
        self._north = -speed * np.cos(rad)
        p = params
        self._sigma = p.gust_intensity_m_s * np.array([1.0, 1.0, p.gust_vertical_ratio])
        self._phi = math.exp(-p.gust_time_step_s / p.gust_correlation_time_s)
        self._grid = np.zeros((0, 3))
        if p.gust_intensity_m_s > 0.0:
            self._grid = (self._sigma * self._rng.standard_normal(3))[None, :]

    def mean_enu(self, altitude_m: float) -> np.ndarray:
        """Mean wind (no gust) at a height above the launch site."""
        return np.array([np.interp(altitude_m, self._alt, self._east),
                         np.interp(altitude_m, self._alt, self._north), 0.0])

    def gust_enu(self, t_s: float) -> np.ndarray:
        """The gust component at time ``t_s`` (>= 0)."""
        if self.params.gust_intensity_m_s <= 0.0:
            return np.zeros(3)
        x = max(float(t_s), 0.0) / self.params.gust_time_step_s
        k = int(x)
        while k + 1 >= len(self._grid):
            self._extend()
        f = x - k
        return (1.0 - f) * self._grid[k] + f * self._grid[k + 1]

    def velocity_enu(self, t_s: float, altitude_m: float) -> np.ndarray:
        """Mean wind at ``altitude_m`` (above the site) plus the gust at ``t_s``, m/s."""
        return self.mean_enu(altitude_m) + self.gust_enu(t_s)

    def _extend(self) -> None:
        noise = self._rng.standard_normal((_CHUNK, 3)) * (
            self._sigma * math.sqrt(1.0 - self._phi ** 2))
        out = np.empty((_CHUNK, 3))
        prev = self._grid[-1]
        for i in range(_CHUNK):
            prev = self._phi * prev + noise[i]
            out[i] = prev
        self._grid = np.vstack([self._grid, out])
