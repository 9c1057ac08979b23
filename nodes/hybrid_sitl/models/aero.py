"""Aerodynamic loads on the vehicle in the FLU body frame: drag, normal force and damping.

Inputs are the vehicle's velocity relative to the air in FLU (``v_air = R^T (v - wind)``;
a rocket flying forward has ``v_air.x > 0``), the body rates, air density and speed of
sound, and the current CG. With ``V = |v_air|``, ``q = 1/2 rho V^2``, ``S = pi d^2 / 4``:

- Angle of attack: ``alpha = atan2(sqrt(v_y^2 + v_z^2), v_x)`` (total, 0..pi).
- Axial force: ``F_x = -q S beta_d C_D(M) cos(alpha)``, ``C_D`` interpolated linearly in
  the power-on table while the motor produces thrust and in the power-off table otherwise
  (end values held outside the table), ``beta_d`` the drag multiplier of the Stanford paper
  (eq. 14, ``D = 1/2 beta C_D S rho V^2``; beta ~ 2 fitted to their flight). ``cos(alpha)``
  makes the axial drag oppose the axial motion (a tail-first descent is pushed forward).
- Normal force: ``F_yz = -q S C_N_alpha(M) sin(alpha) * v_yz / |v_yz|`` (opposes the
  transverse air velocity), acting at the centre of pressure; ``C_N_alpha`` and ``X_cp``
  from Barrowman's method (``hybrid_sitl.models.barrowman``) or from user tables over Mach.
- Moment about the CG: ``r_cp x F_n`` with ``r_cp = (x_cg - x_cp, 0, 0)`` in FLU (distances
  from the nose, positive aft), plus damping:
  pitch/yaw ``M_yz = -1/2 rho V S sum_i C_N_alpha_i (x_i - x_cg)^2 omega_yz`` (the
  aerodynamic damping moment of each lifting component moving with the rotation, Barrowman
  / Apogee "Peak of Flight" 193-197) ``+ q S d C_mq (d / (2V)) omega_yz`` and roll
  ``M_x = q S d C_lp (d / (2V)) omega_x`` (user coefficients, <= 0, default 0).
- Static margin: ``(x_cp - x_cg) / d`` calibers (positive = stable).

"Monotonic" for a C_D(Mach) table means: the Mach column is strictly increasing (each
entry larger than the one before). The C_D values themselves may rise and fall (transonic
drag rise). Violations raise ParameterError.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from hybrid_sitl.models.barrowman import barrowman_components
from hybrid_sitl.models.errors import require, require_non_negative, require_positive

__all__ = [
    "AeroLoads",
    "AeroParams",
    "aero_loads",
    "cn_alpha_cp",
    "drag_coefficient",
    "static_margin_cal",
]

NoseShape = Literal["conical", "ogive", "elliptical", "parabolic", "von_karman"]
_MIN_SPEED_M_S = 1e-6


def _check_table(name: str, mach: tuple[float, ...], values: tuple[float, ...],
                 values_name: str, lo: float | None = 0.0) -> None:
    require(len(mach) >= 1, name, mach, "must have at least one entry")
    require(all(m >= 0.0 and math.isfinite(m) for m in mach), name, mach,
            "every Mach number must be finite and >= 0")
    require(all(b > a for a, b in itertools.pairwise(mach)), name, mach,
            "Mach column must be strictly increasing (monotonic)")
    require(len(values) == len(mach), values_name, values,
            f"must have one entry per Mach number ({len(mach)})")
    require(all(math.isfinite(v) for v in values), values_name, values, "must be finite")
    if lo is not None:
        require(all(v >= lo for v in values), values_name, values,
                f"every entry must be >= {lo:g}")


@dataclass(frozen=True, slots=True)
class AeroParams:
    """Geometry for Barrowman's method, drag tables and damping coefficients.

    Positions are from the nose tip, positive aft. ``body_length_m`` is the whole vehicle
    (nose tip to aft end, boat tail included); the reference area is ``pi d^2 / 4`` with
    ``d = body_diameter_m``. ``fin_sweep_m`` is the axial distance from the root leading edge
    to the tip leading edge; ``fin_span_m`` is the semi-span from the body surface.
    ``boattail_length_m = 0`` means no boat tail. ``cn_source = "table"`` replaces Barrowman
    with ``table_mach`` / ``table_cn_alpha_per_rad`` / ``table_cp_from_nose_m`` (the
    damping then uses the total CN_alpha at the CP).
    """

    body_diameter_m: float
    body_length_m: float
    nose_length_m: float
    nose_shape: NoseShape = "ogive"
    fin_count: int = 4
    fin_root_chord_m: float = 0.1
    fin_tip_chord_m: float = 0.05
    fin_span_m: float = 0.1
    fin_sweep_m: float = 0.05
    fin_leading_edge_from_nose_m: float = 0.0
    boattail_length_m: float = 0.0
    boattail_aft_diameter_m: float = 0.0
    mach: tuple[float, ...] = (0.0,)
    cd_power_off: tuple[float, ...] = (0.5,)
    cd_power_on: tuple[float, ...] = (0.45,)
    drag_multiplier: float = 1.0
    cn_source: Literal["barrowman", "table"] = "barrowman"
    table_mach: tuple[float, ...] = (0.0,)
    table_cn_alpha_per_rad: tuple[float, ...] = (0.0,)
    table_cp_from_nose_m: tuple[float, ...] = (0.0,)
    pitch_damping_cmq: float = 0.0
    roll_damping_clp: float = 0.0

    def __post_init__(self) -> None:
        require_positive("body_diameter_m", self.body_diameter_m)
        require_positive("body_length_m", self.body_length_m)
        require(0.0 < self.nose_length_m < self.body_length_m, "nose_length_m",
                self.nose_length_m, f"must be in (0, body_length_m = {self.body_length_m:g})")
        require(self.nose_shape in ("conical", "ogive", "elliptical", "parabolic",
                                    "von_karman"), "nose_shape", self.nose_shape,
                "must be conical, ogive, elliptical, parabolic or von_karman")
        require(self.fin_count == 0 or 3 <= self.fin_count <= 8, "fin_count", self.fin_count,
                "must be 0 or in [3, 8]")
        if self.fin_count:
            require_positive("fin_root_chord_m", self.fin_root_chord_m)
            require_non_negative("fin_tip_chord_m", self.fin_tip_chord_m)
            require_positive("fin_span_m", self.fin_span_m)
            require(math.isfinite(self.fin_sweep_m), "fin_sweep_m", self.fin_sweep_m,
                    "must be finite")
            end = self.body_length_m - self.fin_root_chord_m
            require(self.nose_length_m <= self.fin_leading_edge_from_nose_m <= end,
                    "fin_leading_edge_from_nose_m", self.fin_leading_edge_from_nose_m,
                    f"fin root must lie on the body: in [{self.nose_length_m:g}, {end:g}] m")
        require_non_negative("boattail_length_m", self.boattail_length_m)
        if self.boattail_length_m > 0.0:
            require(self.boattail_length_m <= self.body_length_m - self.nose_length_m,
                    "boattail_length_m", self.boattail_length_m,
                    "must fit between the nose and the aft end")
            require(0.0 < self.boattail_aft_diameter_m < self.body_diameter_m,
                    "boattail_aft_diameter_m", self.boattail_aft_diameter_m,
                    f"must be in (0, body_diameter_m = {self.body_diameter_m:g})")
        _check_table("mach", self.mach, self.cd_power_off, "cd_power_off")
        _check_table("mach", self.mach, self.cd_power_on, "cd_power_on")
        require_positive("drag_multiplier", self.drag_multiplier)
        require(self.cn_source in ("barrowman", "table"), "cn_source", self.cn_source,
                "must be 'barrowman' or 'table'")
        if self.cn_source == "table":
            _check_table("table_mach", self.table_mach, self.table_cn_alpha_per_rad,
                         "table_cn_alpha_per_rad", lo=None)
            _check_table("table_mach", self.table_mach, self.table_cp_from_nose_m,
                         "table_cp_from_nose_m", lo=0.0)
            require(all(cp <= self.body_length_m for cp in self.table_cp_from_nose_m),
                    "table_cp_from_nose_m", self.table_cp_from_nose_m,
                    f"every entry must be in [0, body_length_m = {self.body_length_m:g}]")
        require(self.pitch_damping_cmq <= 0.0, "pitch_damping_cmq", self.pitch_damping_cmq,
                "must be <= 0 (damping)")
        require(self.roll_damping_clp <= 0.0, "roll_damping_clp", self.roll_damping_clp,
                "must be <= 0 (damping)")

    @property
    def reference_area_m2(self) -> float:
        """Body cross-section pi d^2 / 4."""
        return math.pi * self.body_diameter_m ** 2 / 4.0


@dataclass(frozen=True, slots=True)
class AeroLoads:
    """Aerodynamic force (FLU, N) and moment about the CG (FLU, N m), and what went in."""

    force_flu_n: np.ndarray
    moment_flu_nm: np.ndarray
    mach: float
    alpha_total_rad: float
    cd: float
    cn_alpha_per_rad: float
    cp_from_nose_m: float
    static_margin_cal: float
    dynamic_pressure_pa: float


def drag_coefficient(params: AeroParams, mach: float, motor_on: bool) -> float:
    """beta_d * C_D(M) from the power-on or power-off table (Stanford eq. 14)."""
    table = params.cd_power_on if motor_on else params.cd_power_off
    return params.drag_multiplier * float(np.interp(mach, params.mach, table))


def _components(params: AeroParams, mach: float) -> list[tuple[str, float, float]]:
    if params.cn_source == "table":
        cn = float(np.interp(mach, params.table_mach, params.table_cn_alpha_per_rad))
        cp = float(np.interp(mach, params.table_mach, params.table_cp_from_nose_m))
        return [("table", cn, cp)]
    return barrowman_components(params, mach)


def cn_alpha_cp(params: AeroParams, mach: float) -> tuple[float, float]:
    """Total CN_alpha (per rad) and CP from the nose (m), from Barrowman or the tables."""
    comps = _components(params, mach)
    cn = sum(c for _, c, _ in comps)
    cp = sum(c * x for _, c, x in comps) / cn if cn != 0.0 else math.nan
    return cn, cp


def static_margin_cal(params: AeroParams, mach: float, cg_from_nose_m: float) -> float:
    """(x_cp - x_cg) / d in calibers at ``mach`` (positive: CP aft of the CG, stable)."""
    _, cp = cn_alpha_cp(params, mach)
    return (cp - cg_from_nose_m) / params.body_diameter_m


def aero_loads(params: AeroParams, *, velocity_air_flu_m_s: np.ndarray,
               omega_flu_rad_s: np.ndarray, density_kg_m3: float, speed_of_sound_m_s: float,
               cg_from_nose_m: float, motor_on: bool) -> AeroLoads:
    """Aerodynamic force and moment about the CG in FLU (module docstring for the model)."""
    v = np.asarray(velocity_air_flu_m_s, dtype=float)
    w = np.asarray(omega_flu_rad_s, dtype=float)
    speed = float(np.linalg.norm(v))
    mach = speed / speed_of_sound_m_s
    comps = _components(params, mach)
    cn_alpha = sum(c for _, c, _ in comps)
    cp = sum(c * x for _, c, x in comps) / cn_alpha if cn_alpha != 0.0 else cg_from_nose_m
    d = params.body_diameter_m
    margin = (cp - cg_from_nose_m) / d
    cd = drag_coefficient(params, mach, motor_on)
    if speed < _MIN_SPEED_M_S:
        zero = np.zeros(3)
        return AeroLoads(zero, zero.copy(), mach, 0.0, cd, cn_alpha, cp, margin, 0.0)
    s_ref = params.reference_area_m2
    q = 0.5 * density_kg_m3 * speed * speed
    v_trans = math.hypot(v[1], v[2])
    alpha = math.atan2(v_trans, v[0])
    force = np.array([-q * s_ref * cd * v[0] / speed, 0.0, 0.0])
    if v_trans > 0.0:
        normal = q * s_ref * cn_alpha * math.sin(alpha)
        force[1] = -normal * v[1] / v_trans
        force[2] = -normal * v[2] / v_trans
    r_cp = np.array([cg_from_nose_m - cp, 0.0, 0.0])
    moment = np.cross(r_cp, np.array([0.0, force[1], force[2]]))
    damping = 0.5 * density_kg_m3 * speed * s_ref * sum(
        c * (x - cg_from_nose_m) ** 2 for _, c, x in comps)
    damping -= q * s_ref * d * params.pitch_damping_cmq * d / (2.0 * speed)
    moment[1] -= damping * w[1]
    moment[2] -= damping * w[2]
    moment[0] += q * s_ref * d * params.roll_damping_clp * d / (2.0 * speed) * w[0]
    return AeroLoads(force, moment, mach, alpha, cd, cn_alpha, cp, margin, q)
