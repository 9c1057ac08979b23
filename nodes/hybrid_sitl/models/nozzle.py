"""Converging-diverging nozzle: flow regime, mass flow, exit pressure and thrust.

Regimes (HRPC section 3.2: the instantaneous pressure ratio pa/pc is compared with the nozzle's
critical points). With the isentropic area-Mach relation (VT paper; USU eq. 4.10)
    eps = A_e/A_t = (1/M) [2/(k+1) (1 + (k-1)/2 M^2)]^((k+1)/(2(k-1)))
the subsonic root M_sub and supersonic root M_sup give
- first critical  r1 = p/p0(M_sub): throat just sonic, subsonic everywhere else;
- third critical  r3 = p/p0(M_sup): shock-free supersonic exit (design point);
- second critical r2 = r3 (1 + 2k/(k+1)(M_sup^2 - 1)): a normal shock standing at the exit.
pa/pc >= r1: SUBSONIC (unchoked, exit pressure = ambient, mass flow below the choked value);
r2 <= pa/pc < r1: SHOCK_IN_NOZZLE (choked, subsonic exit at ambient pressure after the shock);
pa/pc < r2: SUPERSONIC (over- or under-expanded exit; outside oblique shocks/expansions). Flow
separation (Summerfield) is not modelled.

Thrust in the supersonic regime, HRPC eq. 23 (and the VT paper's CF with ambient pressure):
    CF = lambda CF_mom + (pe - pa)/pc eps,   F = CF pc A_t
CF_mom is CEA's CF at optimum expansion (ve,CEA/c*_CEA; eq. 21 corrects ve by lambda) when the
table has it, else the ideal sqrt(2k^2/(k-1) (2/(k+1))^((k+1)/(k-1)) (1 - (pe/pc)^((k-1)/k))).
In the shock and subsonic regimes F = lambda m_dot u_e with u_e from T0 and pa (pe = pa).
Combustion efficiency (HRPC eq. 22, c*_HRPC = eta c*_CEA) enters through ``c_star_m_s``:
the caller passes the corrected c*. Eq. 24 (Isp) follows as F / (m_dot g0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

from hybrid_sitl.models.errors import require, require_positive
from hybrid_sitl.models.thermochem import vandenkerckhove

__all__ = ["NozzleParams", "NozzleResult", "REGIME_NO_FLOW", "REGIME_SUBSONIC",
           "REGIME_SHOCK_IN_NOZZLE", "REGIME_SUPERSONIC", "area_ratio", "pressure_ratio",
           "mach_from_pressure_ratio", "mach_from_area_ratio", "critical_pressure_ratios",
           "critical_table",
           "ideal_momentum_cf", "evaluate"]

REGIME_NO_FLOW = 0
REGIME_SUBSONIC = 1
REGIME_SHOCK_IN_NOZZLE = 2
REGIME_SUPERSONIC = 3
CfModel = Literal["cea", "ideal"]


@dataclass(frozen=True, slots=True)
class NozzleParams:
    """Nozzle geometry and the HRPC performance corrections."""

    throat_diameter_m: float
    expansion_ratio: float
    divergence_factor: float = 1.0      # lambda, HRPC eqs 21/23 (0.985 bell; (1+cos a)/2 cone)
    cf_model: CfModel = "cea"           # 'cea': CEA's CF_opt from the table when present

    def __post_init__(self) -> None:
        require_positive("throat_diameter_m", self.throat_diameter_m)
        require(1.0 < self.expansion_ratio <= 400.0, "expansion_ratio", self.expansion_ratio,
                "must be in (1, 400]")
        require(0.5 <= self.divergence_factor <= 1.0, "divergence_factor",
                self.divergence_factor, "must be in [0.5, 1]")

    @property
    def throat_area_m2(self) -> float:
        return 0.25 * math.pi * self.throat_diameter_m ** 2


@dataclass(frozen=True, slots=True)
class NozzleResult:
    """One evaluation of the nozzle."""

    regime: int
    mass_flow_kg_s: float
    thrust_n: float
    thrust_coefficient: float
    exit_pressure_pa: float
    exit_mach: float


def area_ratio(mach: float, gamma: float) -> float:
    """A/A* at Mach ``mach`` (isentropic; USU eq. 4.10)."""
    g = gamma
    return (1.0 / mach) * (2.0 / (g + 1.0) * (1.0 + 0.5 * (g - 1.0) * mach * mach)) ** (
        0.5 * (g + 1.0) / (g - 1.0))


def pressure_ratio(mach: float, gamma: float) -> float:
    """p/p0 at Mach ``mach`` (isentropic; VT paper P1/P2, USU eq. 4.9)."""
    return (1.0 + 0.5 * (gamma - 1.0) * mach * mach) ** (-gamma / (gamma - 1.0))


def mach_from_pressure_ratio(p_over_p0: float, gamma: float) -> float:
    """Mach number where p/p0 = ``p_over_p0`` (isentropic)."""
    return math.sqrt(max(2.0 / (gamma - 1.0) * (p_over_p0 ** (-(gamma - 1.0) / gamma) - 1.0),
                         0.0))


_LAST_ROOT: dict[tuple[float, bool], float] = {}   # warm starts: gamma changes little


@lru_cache(maxsize=4096)
def mach_from_area_ratio(eps: float, gamma: float, supersonic: bool) -> float:
    """Root of the area-Mach relation (subsonic or supersonic branch).

    Newton on ln(A/A*) - ln(eps), d ln(A/A*)/dM = 2 (M^2 - 1) / (M (2 + (k - 1) M^2)), kept
    inside the branch's bracket (1, 200) or (0, 1) by bisection, from the last root found
    for this area ratio (or the branch's asymptote); converged to 1e-15.
    """
    require(eps >= 1.0, "expansion_ratio", eps, "must be >= 1")
    if eps == 1.0:
        return 1.0
    k = gamma
    target = math.log(eps)
    lo, hi = (1.0, 200.0) if supersonic else (0.0, 1.0)
    m = _LAST_ROOT.get((eps, supersonic), 0.0)
    if not lo < m < hi:
        # The large-M asymptote A/A* ~ c q M^(2/(k-1)), or the small-M one c / M.
        c = (2.0 / (k + 1.0)) ** (0.5 * (k + 1.0) / (k - 1.0))
        q = (0.5 * (k - 1.0)) ** (0.5 * (k + 1.0) / (k - 1.0))
        m = min(max((eps / (c * q)) ** (0.5 * (k - 1.0)), 1.0 + 1e-6), hi - 1e-6) \
            if supersonic else min(max(c / eps, 1e-12), 1.0 - 1e-6)
    for _ in range(60):
        f = math.log(area_ratio(m, k)) - target
        # ln(A/A*) decreases on the subsonic branch, increases on the supersonic one
        if (f > 0.0) == supersonic:
            hi = m
        else:
            lo = m
        slope = 2.0 * (m * m - 1.0) / (m * (2.0 + (k - 1.0) * m * m))
        step = f / slope if slope != 0.0 else 0.0
        new = m - step
        if not lo < new < hi:
            new = 0.5 * (lo + hi)
        if abs(new - m) <= 1e-15 * max(m, 1e-300):
            m = new
            break
        m = new
    _LAST_ROOT[(eps, supersonic)] = m
    return m


@lru_cache(maxsize=4096)
def critical_pressure_ratios(eps: float, gamma: float) -> tuple[float, float, float]:
    """(r1, r2, r3) = pa/pc at the first, second and third critical points."""
    r1, r2, r3, _ = _critical(eps, gamma)
    return r1, r2, r3


def _critical(eps: float, gamma: float) -> tuple[float, float, float, float]:
    """(r1, r2, r3, supersonic exit Mach) solved at (eps, gamma)."""
    m_sub = mach_from_area_ratio.__wrapped__(eps, gamma, False)
    m_sup = mach_from_area_ratio.__wrapped__(eps, gamma, True)
    r1 = pressure_ratio(m_sub, gamma)
    r3 = pressure_ratio(m_sup, gamma)
    r2 = r3 * (1.0 + 2.0 * gamma / (gamma + 1.0) * (m_sup * m_sup - 1.0))
    return r1, r2, r3, m_sup


GAMMA_GRID = (1.05, 1.70, 2.5e-4)   # the interpolated range of k and its step


class _CriticalTable:
    """:func:`_critical` of one area ratio on a fine k grid, linearly interpolated: the
    chamber's k changes every evaluation, so a cache on k would always miss. Interpolation
    error below 1e-8 relative (tests/unit/motor/test_nozzle.py); outside the grid the
    relations are solved."""

    def __init__(self, eps: float) -> None:
        lo, hi, dk = GAMMA_GRID
        n = round((hi - lo) / dk) + 1
        self.rows = [_critical(eps, lo + i * dk) for i in range(n)]
        self.eps = eps

    def at(self, gamma: float) -> tuple[float, float, float, float]:
        lo, _, dk = GAMMA_GRID
        x = (gamma - lo) / dk
        i = int(x)
        if x < 0.0 or i >= len(self.rows) - 1:
            return _critical(self.eps, gamma)
        f = x - i
        a, b = self.rows[i], self.rows[i + 1]
        return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]),
                a[3] + f * (b[3] - a[3]))


@lru_cache(maxsize=16)
def critical_table(eps: float) -> _CriticalTable:
    """The interpolated critical ratios of area ratio ``eps`` (built on first use, ~15 ms)."""
    return _CriticalTable(eps)


def ideal_momentum_cf(gamma: float, pe_over_pc: float) -> float:
    """Momentum part of the ideal thrust coefficient (VT paper CF; USU eq. 4.11 bracket)."""
    g = gamma
    return math.sqrt(2.0 * g * g / (g - 1.0) * (2.0 / (g + 1.0)) ** ((g + 1.0) / (g - 1.0))
                     * (1.0 - pe_over_pc ** ((g - 1.0) / g)))


def evaluate(params: NozzleParams, chamber_pressure_pa: float, ambient_pressure_pa: float,
             gamma: float, c_star_m_s: float, cf_optimum: float = math.nan,
             exit_pressure_ratio: float = math.nan) -> NozzleResult:
    """Regime, mass flow, thrust and exit state at (pc, pa) with gas (k, c*).

    ``c_star_m_s`` is the delivered c* (eta c*_CEA). ``cf_optimum`` and
    ``exit_pressure_ratio`` are CEA's at this area ratio (NaN: ideal relations).
    """
    pc, pa, k = chamber_pressure_pa, ambient_pressure_pa, gamma
    at = params.throat_area_m2
    eps = params.expansion_ratio
    lam = params.divergence_factor
    if pc <= pa or pc <= 0.0:
        return NozzleResult(REGIME_NO_FLOW, 0.0, 0.0, 0.0, pa, 0.0)
    choked_flow = pc * at / c_star_m_s
    rt0 = (c_star_m_s * vandenkerckhove(k)) ** 2          # R T0 consistent with c*
    r1, r2, r3, m_sup = critical_table(eps).at(k)
    ratio = pa / pc
    if ratio >= r1:                                        # subsonic throughout
        m_e = mach_from_pressure_ratio(ratio, k)
        flow = choked_flow * eps / area_ratio(max(m_e, 1e-9), k)
        u_e = math.sqrt(2.0 * k / (k - 1.0) * rt0 * (1.0 - ratio ** ((k - 1.0) / k)))
        thrust = lam * flow * u_e
        return NozzleResult(REGIME_SUBSONIC, flow, thrust, thrust / (pc * at), pa, m_e)
    if ratio >= r2:                                        # normal shock inside the nozzle
        c2 = (pc * at * vandenkerckhove(k) / (pa * eps * at * math.sqrt(k))) ** 2
        x = (-1.0 + math.sqrt(1.0 + 2.0 * (k - 1.0) * c2)) / (k - 1.0)
        m_e = math.sqrt(x)
        t_ratio = 1.0 / (1.0 + 0.5 * (k - 1.0) * x)
        u_e = m_e * math.sqrt(k * rt0 * t_ratio)
        thrust = lam * choked_flow * u_e
        return NozzleResult(REGIME_SHOCK_IN_NOZZLE, choked_flow, thrust, thrust / (pc * at),
                            pa, m_e)
    use_cea = params.cf_model == "cea" and math.isfinite(cf_optimum) \
        and math.isfinite(exit_pressure_ratio)
    pe_ratio = exit_pressure_ratio if use_cea else r3
    cf_mom = cf_optimum if use_cea else ideal_momentum_cf(k, pe_ratio)
    cf = lam * cf_mom + (pe_ratio - ratio) * eps          # HRPC eq. 23
    return NozzleResult(REGIME_SUPERSONIC, choked_flow, cf * pc * at, cf, pe_ratio * pc, m_sup)
