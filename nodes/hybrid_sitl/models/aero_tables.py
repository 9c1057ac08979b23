"""``aero.aero_loads`` evaluated in floats from per-Mach tables: the integrator's hot path.

Inside the vehicle's integrator the aero loads are needed five times per bus step; numpy on
3-vectors costs more than the arithmetic there. :class:`TabulatedAero` tabulates the sums
over the lifting components of ``CN_alpha``, ``CN_alpha X`` and ``CN_alpha X^2`` (``X`` the
component's centre of pressure) from ``barrowman_components`` on a 0.005 Mach grid up to
Mach 5 (or the tables' top), which also holds every breakpoint of the user tables (with
``cn_source = "table"`` CN and CP are interpolated themselves, as aero.py does). A grid
cell's rows are computed the first time a flight enters it (a flight visits a few hundred
of the thousand cells). Above the grid it calls ``barrowman_components`` directly. It then
applies the force, moment and damping formulas of ``hybrid_sitl.models.aero`` (its module
docstring), written for ``V = |v_air|`` without trigonometry: ``cos(alpha) = v_x / V``,
``sin(alpha) v_yz / |v_yz| = v_yz / V``.

``tests/unit/vehicle/test_vehicle_component.py`` checks it against ``aero_loads`` (forces,
moments, coefficients) to 1e-5 relative (the grid interpolates the fins' compressibility
factor; exact for the user CN tables and for the drag).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable

import numpy as np

from hybrid_sitl.models.aero import AeroParams, cn_alpha_cp
from hybrid_sitl.models.barrowman import barrowman_components

__all__ = ["BoundAero", "TabulatedAero", "alpha_total_rad"]

GRID_STEP_MACH = 0.005
_ZERO6 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

#: ``loads(vx, vy, vz, wx, wy, wz, rho, sound)`` -> (Fx, Fy, Fz, Mx, My, Mz), FLU, about
#: the CG: air velocity [m/s] and body rates [rad/s] in FLU, density [kg/m^3], speed of
#: sound [m/s].
BoundAero = Callable[[float, float, float, float, float, float, float, float],
                     tuple[float, float, float, float, float, float]]


def _interp(xs: list[float], ys: list[float], x: float) -> float:
    """Linear interpolation in a table, end values held."""
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    i = bisect.bisect_right(xs, x) - 1
    a = ys[i]
    return a + (x - xs[i]) / (xs[i + 1] - xs[i]) * (ys[i + 1] - a)


def alpha_total_rad(vx: float, vy: float, vz: float, speed: float) -> float:
    """Total angle of attack of the air velocity (FLU) of magnitude ``speed`` (0 at rest)."""
    return math.atan2(math.hypot(vy, vz), vx) if speed >= 1e-6 else 0.0


class TabulatedAero:
    """The aero loads and coefficients of one vehicle (see the module docstring)."""

    def __init__(self, params: AeroParams) -> None:
        self.p = params
        self.top = max(5.0, max(params.mach), max(params.table_mach))
        grid = set(np.round(np.arange(0.0, self.top + 1e-9, GRID_STEP_MACH), 6).tolist())
        grid.update(params.mach)
        grid.update(params.table_mach)
        grid.add(self.top)
        self.grid = sorted(grid)
        self.table_mode = params.cn_source == "table"
        self._rows: list[tuple[float, float, float] | None] = [None] * len(self.grid)
        self.cd_mach = list(params.mach)
        self.cd_on = [params.drag_multiplier * c for c in params.cd_power_on]
        self.cd_off = [params.drag_multiplier * c for c in params.cd_power_off]
        self.s_ref = params.reference_area_m2
        self.d = params.body_diameter_m
        d = self.d
        # d^2 C / 2: with q S / V these give the damping terms q S d C (d / (2 V))
        self.pitch_term = d * d * params.pitch_damping_cmq / 2.0
        self.roll_term = d * d * params.roll_damping_clp / 2.0

    def exact_sums(self, mach: float) -> tuple[float, float, float]:
        """The three sums at one Mach number, from the models (not the grid)."""
        if self.table_mode:
            cn, cp = cn_alpha_cp(self.p, mach)
            return cn, cn * cp, cn * cp * cp
        comps = barrowman_components(self.p, mach)
        return (sum(c for _, c, _ in comps), sum(c * x for _, c, x in comps),
                sum(c * x * x for _, c, x in comps))

    def row(self, i: int) -> tuple[float, float, float]:
        row = self._rows[i]
        if row is None:
            m = self.grid[i]
            if self.table_mode:   # CN and CP each linear in Mach: interpolate them, not sums
                row = (*cn_alpha_cp(self.p, m), 0.0)
            else:
                row = self.exact_sums(m)
            self._rows[i] = row
        return row

    def sums(self, mach: float) -> tuple[float, float, float]:
        """sum CN_alpha, sum CN_alpha X, sum CN_alpha X^2 over the components at ``mach``."""
        grid = self.grid
        if mach >= grid[-1]:
            return self.exact_sums(mach)
        i = max(bisect.bisect_right(grid, mach) - 1, 0)
        a, b = self.row(i), self.row(i + 1)
        f = (mach - grid[i]) / (grid[i + 1] - grid[i])
        if self.table_mode:
            cn = a[0] + f * (b[0] - a[0])
            cp = a[1] + f * (b[1] - a[1])
            return cn, cn * cp, cn * cp * cp
        return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]),
                a[2] + f * (b[2] - a[2]))

    def coefficients(self, vx: float, vy: float, vz: float, sound: float, cg: float,
                     motor_on: bool) -> tuple[float, float, float, float, float]:
        """(mach, alpha_total_rad, cd, cp_from_nose_m, static_margin_cal) as aero_loads."""
        speed = math.sqrt(vx * vx + vy * vy + vz * vz)
        mach = speed / sound
        cd = _interp(self.cd_mach, self.cd_on if motor_on else self.cd_off, mach)
        c0, c1, _ = self.sums(mach)
        cp = c1 / c0 if c0 != 0.0 else cg
        return mach, alpha_total_rad(vx, vy, vz, speed), cd, cp, (cp - cg) / self.d

    def loads(self, vx: float, vy: float, vz: float, wx: float, wy: float, wz: float,
              rho: float, sound: float, cg: float, motor_on: bool
              ) -> tuple[float, float, float, float, float, float]:
        """(Fx, Fy, Fz, Mx, My, Mz) in FLU, moment about the CG."""
        return self.bind(cg, motor_on)(vx, vy, vz, wx, wy, wz, rho, sound)

    def bind(self, cg: float, motor_on: bool) -> BoundAero:
        """``loads`` for one CG and motor state (what a bus step holds constant)."""
        cd_x = self.cd_mach
        cd_y = self.cd_on if motor_on else self.cd_off
        cd_lo, cd_hi, cd_first, cd_last = cd_x[0], cd_x[-1], cd_y[0], cd_y[-1]
        s_ref, pitch, roll = self.s_ref, self.pitch_term, self.roll_term
        sums = self.sums
        sqrt = math.sqrt
        bisect_right = bisect.bisect_right

        def loads(vx: float, vy: float, vz: float, wx: float, wy: float, wz: float,
                  rho: float, sound: float) -> tuple[float, float, float, float, float, float]:
            speed = sqrt(vx * vx + vy * vy + vz * vz)
            if speed < 1e-6:
                return _ZERO6
            mach = speed / sound
            if mach <= cd_lo:
                cd = cd_first
            elif mach >= cd_hi:
                cd = cd_last
            else:
                i = bisect_right(cd_x, mach) - 1
                cd = cd_y[i] + (mach - cd_x[i]) / (cd_x[i + 1] - cd_x[i]) * (
                    cd_y[i + 1] - cd_y[i])
            c0, c1, c2 = sums(mach)
            qs_v = 0.5 * rho * speed * s_ref          # q S / V
            normal = qs_v * c0                        # q S CN_alpha sin(alpha) / |v_yz|
            fy, fz = -normal * vy, -normal * vz
            arm = cg - (c1 / c0 if c0 != 0.0 else cg)
            damping = qs_v * (c2 - 2.0 * cg * c1 + cg * cg * c0) - qs_v * pitch
            return (-qs_v * cd * vx, fy, fz, qs_v * roll * wx,
                    -arm * fz - damping * wy, arm * fy - damping * wz)

        return loads
