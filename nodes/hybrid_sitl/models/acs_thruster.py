"""Hybrid ACS thruster burn profile (USU ACS thesis, chapter 4, eqs 4.1-4.15).

On command the chamber pressure rises instantly to its steady value P0ss (the thesis assumes
an instantaneous start-up, section 4.4). On shutdown it decays as the over-damped second-order
step response scaled to ambient, USU eq. 4.5 (from eqs 4.1-4.4):
    P0(t) = Pa + (P0ss - Pa) e^(-zeta wn t) [zeta/sqrt(zeta^2-1) sinh(sqrt(zeta^2-1) wn t)
                                             + cosh(sqrt(zeta^2-1) wn t)]
(the garbled sign in our copy is fixed by P0(0) = P0ss, dP0/dt(0) = 0). Critically damped
zeta = 1 uses its limit e^(-wn t)(1 + wn t). The flame temperature follows the isentrope,
eq. 4.8, T0 = T0ss (P0/P0ss)^((k-1)/k).

Choked when P0/Pa >= ((k+1)/2)^(k/(k-1)) (eq. 4.6): m_dot = A* P0 sqrt(k/(R T0)
(2/(k+1))^((k+1)/(k-1))) (eq. 4.7; our copy prints A_exit, but with A* it reproduces the
thesis's 11.11 g/s of Table 4.2), exit Mach from eq. 4.10 (supersonic root), exit pressure
eq. 4.9, CF eq. 4.11 with the conical-nozzle factor lambda = (1 + cos a)/2 (eq. 4.12), thrust
F = CF P0 A* (eq. 4.13), floored at 0 (eq. 4.11 has no flow separation, so a strongly
over-expanded nozzle would give negative thrust late in the decay). Unchoked: m_dot from
eq. 4.14 (the flow expanded isentropically to ambient pressure) and F = lambda m_dot u_e with
u_e = sqrt(2k/(k-1) R T0 (1 - (Pa/P0)^((k-1)/k))), i.e. the exit at ambient pressure, the
state eq. 4.14 assumes. Deviation: the thesis's thrust for this case (its second eq. 4.14,
with the subsonic root of eq. 4.10 and eq. 4.15) puts the exit pressure near P0 and jumps
by several newtons at unchoking; the consistent form is used instead.

Per-burn variability (section 4.4): at each burn start P0ss, zeta and wn are drawn uniformly
within mean +/- uncertainty (zero uncertainty: deterministic). ``thrust_scale`` scales the
thrust output with all other motor parameters fixed (the thesis's cases 2-4 reduce thrust
to 50, 25 and 5 %).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hybrid_sitl.models.errors import require, require_non_negative, require_positive
from hybrid_sitl.models.nozzle import mach_from_area_ratio, pressure_ratio

__all__ = ["ThrusterParams", "ThrusterState", "ThrusterOutput", "decay_factor", "command",
           "chamber_pressure_pa", "output"]

G0_M_S2 = 9.80665


@dataclass(frozen=True, slots=True)
class ThrusterParams:
    """One ACS thruster; defaults are USU Tables 4.1 (mean) and 4.2."""

    steady_chamber_pressure_pa: float = 1300.47e3
    steady_chamber_pressure_uncertainty_pa: float = 0.0   # thesis: 29.09e3
    chamber_temperature_k: float = 3224.10
    gas_constant_j_kg_k: float = 333.40
    gamma: float = 1.13
    throat_diameter_m: float = 0.0042
    expansion_ratio: float = 9.44
    exit_half_angle_deg: float = 8.50
    damping_ratio: float = 1.7025
    damping_ratio_uncertainty: float = 0.0                # thesis: 0.1382
    natural_frequency_rad_s: float = 31.12
    natural_frequency_uncertainty_rad_s: float = 0.0      # thesis: 0.858
    thrust_scale: float = 1.0

    def __post_init__(self) -> None:
        require_positive("steady_chamber_pressure_pa", self.steady_chamber_pressure_pa)
        require_non_negative("steady_chamber_pressure_uncertainty_pa",
                             self.steady_chamber_pressure_uncertainty_pa)
        require(self.steady_chamber_pressure_uncertainty_pa < self.steady_chamber_pressure_pa,
                "steady_chamber_pressure_uncertainty_pa",
                self.steady_chamber_pressure_uncertainty_pa, "must be < the mean")
        require_positive("chamber_temperature_k", self.chamber_temperature_k)
        require_positive("gas_constant_j_kg_k", self.gas_constant_j_kg_k)
        require(1.0 < self.gamma < 2.0, "gamma", self.gamma, "must be in (1, 2)")
        require_positive("throat_diameter_m", self.throat_diameter_m)
        require(self.expansion_ratio > 1.0, "expansion_ratio", self.expansion_ratio,
                "must be > 1")
        require(0.0 <= self.exit_half_angle_deg < 45.0, "exit_half_angle_deg",
                self.exit_half_angle_deg, "must be in [0, 45)")
        require(self.damping_ratio >= 1.0, "damping_ratio", self.damping_ratio,
                "must be >= 1 (over-damped or critical, USU eq. 4.1)")
        require(self.damping_ratio - self.damping_ratio_uncertainty >= 1.0,
                "damping_ratio_uncertainty", self.damping_ratio_uncertainty,
                "must keep damping_ratio - uncertainty >= 1")
        require_positive("natural_frequency_rad_s", self.natural_frequency_rad_s)
        require(0.0 <= self.natural_frequency_uncertainty_rad_s < self.natural_frequency_rad_s,
                "natural_frequency_uncertainty_rad_s", self.natural_frequency_uncertainty_rad_s,
                "must be in [0, natural_frequency_rad_s)")
        require(0.0 <= self.thrust_scale <= 10.0, "thrust_scale", self.thrust_scale,
                "must be in [0, 10]")

    @property
    def throat_area_m2(self) -> float:
        return 0.25 * math.pi * self.throat_diameter_m ** 2


@dataclass(frozen=True, slots=True)
class ThrusterState:
    """One thruster: firing or decaying from ``pressure_at_cutoff_pa`` since ``off_time_s``."""

    on: bool = False
    steady_pressure_pa: float = 0.0
    damping_ratio: float = 1.7025
    natural_frequency_rad_s: float = 31.12
    off_time_s: float = -math.inf
    pressure_at_cutoff_pa: float = 0.0


@dataclass(frozen=True, slots=True)
class ThrusterOutput:
    """Thruster output at one instant."""

    chamber_pressure_pa: float
    thrust_n: float
    mass_flow_kg_s: float
    choked: bool


def decay_factor(t_s: float, zeta: float, wn: float) -> float:
    """Over-damped unit step-down response, USU eq. 4.4 (1 at t = 0, -> 0)."""
    if t_s <= 0.0:
        return 1.0
    if zeta - 1.0 < 1e-9:
        return math.exp(-wn * t_s) * (1.0 + wn * t_s)
    s = math.sqrt(zeta * zeta - 1.0)
    # e^(-zeta wn t) [zeta/s sinh(s wn t) + cosh(s wn t)], as two decaying exponentials.
    a = math.exp((-zeta + s) * wn * t_s)
    b = math.exp((-zeta - s) * wn * t_s)
    return 0.5 * (zeta / s) * (a - b) + 0.5 * (a + b)


def command(state: ThrusterState, on: bool, t_s: float, ambient_pressure_pa: float,
            params: ThrusterParams, rng: np.random.Generator | None = None) -> ThrusterState:
    """Apply an on/off command at ``t_s``; a new burn draws its per-burn parameters."""
    if on == state.on:
        return state
    if on:
        def draw(mean: float, half: float) -> float:
            if half <= 0.0 or rng is None:
                return mean
            return float(mean + half * (2.0 * rng.random() - 1.0))
        return ThrusterState(
            True,
            draw(params.steady_chamber_pressure_pa, params.steady_chamber_pressure_uncertainty_pa),
            draw(params.damping_ratio, params.damping_ratio_uncertainty),
            draw(params.natural_frequency_rad_s, params.natural_frequency_uncertainty_rad_s))
    p_now = state.steady_pressure_pa
    return ThrusterState(False, state.steady_pressure_pa, state.damping_ratio,
                         state.natural_frequency_rad_s, t_s, p_now)


def chamber_pressure_pa(state: ThrusterState, t_s: float, ambient_pressure_pa: float) -> float:
    """P0(t), USU eq. 4.5 while decaying; P0ss while on; ambient when never fired."""
    if state.on:
        return state.steady_pressure_pa
    if not math.isfinite(state.off_time_s):
        return ambient_pressure_pa
    p_ss = state.pressure_at_cutoff_pa
    if p_ss <= ambient_pressure_pa:
        return ambient_pressure_pa
    f = decay_factor(t_s - state.off_time_s, state.damping_ratio, state.natural_frequency_rad_s)
    return ambient_pressure_pa + (p_ss - ambient_pressure_pa) * f


def output(p0_pa: float, ambient_pressure_pa: float, steady_pressure_pa: float,
           params: ThrusterParams) -> ThrusterOutput:
    """Thrust and mass flow at chamber pressure ``p0_pa`` (USU eqs 4.6-4.15)."""
    pa = ambient_pressure_pa
    if p0_pa <= pa * (1.0 + 1e-9) or p0_pa <= 0.0:
        return ThrusterOutput(max(p0_pa, pa), 0.0, 0.0, False)
    k, rg = params.gamma, params.gas_constant_j_kg_k
    a_t = params.throat_area_m2
    eps = params.expansion_ratio
    lam = 0.5 * (1.0 + math.cos(math.radians(params.exit_half_angle_deg)))     # eq. 4.12
    p_ref = steady_pressure_pa if steady_pressure_pa > 0.0 else p0_pa
    t0 = params.chamber_temperature_k * (p0_pa / p_ref) ** ((k - 1.0) / k)       # eq. 4.8
    choked = p0_pa / pa >= ((k + 1.0) / 2.0) ** (k / (k - 1.0)) if pa > 0 else True
    if choked:
        mdot = a_t * math.sqrt(k / rg * (2.0 / (k + 1.0)) ** ((k + 1.0) / (k - 1.0))) \
            * p0_pa / math.sqrt(t0)                                              # eq. 4.7
        m_e = mach_from_area_ratio(eps, k, True)                                 # eq. 4.10
        pe = p0_pa * pressure_ratio(m_e, k)                                      # eq. 4.9
        cf = lam * math.sqrt(2.0 * k * k / (k - 1.0) * (2.0 / (k + 1.0)) ** (
            (k + 1.0) / (k - 1.0)) * (1.0 - (pe / p0_pa) ** ((k - 1.0) / k))) \
            + eps * (pe - pa) / p0_pa                                            # eq. 4.11
        thrust = max(cf * p0_pa * a_t, 0.0)                                      # eq. 4.13
    else:
        r = pa / p0_pa
        mdot = a_t * p0_pa * math.sqrt(2.0 * k / ((k - 1.0) * rg * t0)
                                       * (r ** (2.0 / k) - r ** ((k + 1.0) / k)))  # eq. 4.14
        u_e = math.sqrt(2.0 * k / (k - 1.0) * rg * t0 * (1.0 - r ** ((k - 1.0) / k)))
        thrust = lam * mdot * u_e                      # expanded to ambient: pe = pa
    return ThrusterOutput(p0_pa, params.thrust_scale * thrust, params.thrust_scale * mdot,
                          choked)
