"""Barrowman's method: normal-force slope and centre of pressure from the rocket's geometry.

J. S. Barrowman, "The Practical Calculation of the Aerodynamic Characteristics of Slender
Finned Vehicles" (1967) and NAR TIR-33. Each component gives a normal-force slope
``CN_alpha`` (per rad, referenced to the body cross-section ``pi d^2 / 4``) acting at its
centre of pressure ``X`` (from the nose tip, positive aft); the vehicle's CP is the
``CN_alpha``-weighted mean. Body tubes carry no normal force at small angle of attack.

- Nose: ``CN_alpha = 2`` and ``X_N = L_N - V_N / A_base`` (slender-body theory: the CP of a
  body of revolution is where its volume would end as a cylinder); this gives 2/3 L_N for
  a cone and 1/3 L_N for an ellipsoid (Barrowman's table); the others are integrated
  from their profiles: tangent ogive 0.462 L_N at caliber 3, 0.465 at caliber 5 (tending to
  Barrowman's 0.466), parabolic series K = 1 0.467 L_N, von Karman 0.500 L_N.
- Conical transition / boat tail from d_f to d_a over L_T starting at X_P:
  ``CN_alpha = 2 ((d_a/d)^2 - (d_f/d)^2)`` (negative for a boat tail),
  ``X_T = X_P + L_T/3 (1 + (1 - d_f/d_a) / (1 - (d_f/d_a)^2))``.
- Trapezoidal fins (N fins, root C_R, tip C_T, semi-span S, leading-edge sweep X_R, body
  radius R at the fins, root leading edge at X_B):
  ``CN_alpha = K_fb 4 N (S/d)^2 / (1 + sqrt(1 + (2 beta L_F / (C_R + C_T))^2))`` with
  ``L_F = sqrt(S^2 + (X_R + C_T/2 - C_R/2)^2)`` the mid-chord line length and fin-body
  interference ``K_fb = 1 + R / (S + R)``;
  ``X_F = X_B + X_R (C_R + 2 C_T) / (3 (C_R + C_T)) + (C_R + C_T - C_R C_T / (C_R + C_T)) / 6``.
  Barrowman's formula is Diederich's planform lift slope at beta = 1; here
  ``beta = sqrt(1 - M^2)`` (Prandtl-Glauert) for M <= 0.8, held at 0.6 through the transonic
  range and ``beta = sqrt(M^2 - 1)`` once that exceeds 0.6 (M >= 1.166), which makes beta
  continuous. RocketPy 1.13 uses the same three branches but switches at M = 1.1 (a jump);
  the two agree exactly outside 1.1 < M < 1.166. Barrowman is a subsonic method: for
  transonic/supersonic accuracy give user tables (``AeroParams.cn_source = "table"``).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from hybrid_sitl.models.aero import AeroParams

__all__ = [
    "barrowman",
    "barrowman_components",
    "compressibility_beta",
    "nose_cp_fraction",
    "nose_radius_m",
]

MACH_LIMIT = 0.8
_N_QUAD = 2001


def nose_radius_m(shape: str, x_m: np.ndarray, length_m: float, base_radius_m: float
                  ) -> np.ndarray:
    """Radius of the nose profile at distance ``x_m`` from the tip."""
    xi = np.clip(np.asarray(x_m, dtype=float) / length_m, 0.0, 1.0)
    r = base_radius_m
    if shape == "conical":
        return r * xi
    if shape == "ogive":   # tangent ogive
        rho = (r * r + length_m * length_m) / (2.0 * r)
        return np.sqrt(np.maximum(rho * rho - (length_m * (1.0 - xi)) ** 2, 0.0)) + r - rho
    if shape == "elliptical":
        return r * np.sqrt(np.maximum(1.0 - (1.0 - xi) ** 2, 0.0))
    if shape == "parabolic":   # parabolic series, K = 1
        return r * (2.0 * xi - xi * xi)
    if shape == "von_karman":  # Haack series, C = 0
        theta = np.arccos(1.0 - 2.0 * xi)
        return r / math.sqrt(math.pi) * np.sqrt(np.maximum(theta - np.sin(2.0 * theta) / 2.0,
                                                           0.0))
    raise ValueError(f"unknown nose shape {shape!r}")


def nose_cp_fraction(shape: str, fineness: float = 3.0) -> float:
    """X_N / L_N = 1 - V_N / (A_base L_N) for a nose of the given length/diameter ratio."""
    length = 1.0
    radius = 0.5 / fineness
    x = np.linspace(0.0, length, _N_QUAD)
    area = np.pi * nose_radius_m(shape, x, length, radius) ** 2
    volume = float(np.sum(0.5 * (area[1:] + area[:-1]) * np.diff(x)))
    return 1.0 - volume / (math.pi * radius ** 2 * length)


def compressibility_beta(mach: float) -> float:
    """|1 - M^2|^(1/2) with the transonic plateau described in the module docstring."""
    m = abs(float(mach))
    if m <= MACH_LIMIT:
        return math.sqrt(1.0 - m * m)
    plateau = math.sqrt(1.0 - MACH_LIMIT ** 2)
    return max(plateau, math.sqrt(max(m * m - 1.0, 0.0)))


def barrowman_components(params: AeroParams, mach: float) -> list[tuple[str, float, float]]:
    """(name, CN_alpha per rad, CP from nose m) of the nose, boat tail and fin set."""
    p = params
    d = p.body_diameter_m
    out = [("nose", 2.0, p.nose_length_m * nose_cp_fraction(p.nose_shape,
                                                            p.nose_length_m / d))]
    if p.boattail_length_m > 0.0:
        df, da = d, p.boattail_aft_diameter_m
        x_p = p.body_length_m - p.boattail_length_m
        cn = 2.0 * ((da / d) ** 2 - (df / d) ** 2)
        ratio = df / da
        x_t = x_p + p.boattail_length_m / 3.0 * (1.0 + (1.0 - ratio) / (1.0 - ratio ** 2))
        out.append(("boattail", cn, x_t))
    if p.fin_count > 0:
        beta = compressibility_beta(mach)
        cr, ct, s, xr = p.fin_root_chord_m, p.fin_tip_chord_m, p.fin_span_m, p.fin_sweep_m
        radius = 0.5 * d
        l_f = math.hypot(s, xr + 0.5 * ct - 0.5 * cr)
        k_fb = 1.0 + radius / (s + radius)
        cn = k_fb * 4.0 * p.fin_count * (s / d) ** 2 / (
            1.0 + math.sqrt(1.0 + (2.0 * beta * l_f / (cr + ct)) ** 2))
        x_f = (p.fin_leading_edge_from_nose_m + xr * (cr + 2.0 * ct) / (3.0 * (cr + ct))
               + (cr + ct - cr * ct / (cr + ct)) / 6.0)
        out.append(("fins", cn, x_f))
    return out


def barrowman(params: AeroParams, mach: float = 0.0) -> tuple[float, float]:
    """Total CN_alpha (per rad, reference pi d^2/4) and CP from the nose tip (m)."""
    comps = barrowman_components(params, mach)
    cn = sum(c for _, c, _ in comps)
    cp = sum(c * x for _, c, x in comps) / cn
    return cn, cp
