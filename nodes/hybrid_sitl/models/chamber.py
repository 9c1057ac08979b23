"""0-D combustion chamber filling and emptying (HRPC eqs 15-20), coupled to grain and nozzle.

First law on the chamber control volume (HRPC eq. 15, no heat loss, work -Pc dVc/dt) with the
perfect-gas enthalpy H = k/(k-1) Pc Vc (eq. 16) gives HRPC eq. 17:
    dPc/dt = (k-1)/Vc (m_ox + m_f - m_noz) cpT - k Pc/Vc dVc/dt + Pc/(k-1) dk/dt
with cpT = k/(k-1) RT, dVc/dt = A_b r_dot, dk/dt by one-sided differencing over the previous
substep (as HRPC), port radius dR/dt = r_dot (eq. 18) and the stored oxidiser and fuel gas
masses dM_ox/dt = m_ox,in - m_ox,out, dM_f/dt = m_f,in - m_f,out (eqs 19-20), the nozzle flow
split by the stored mass fractions; their ratio is the chamber O/F at which the gas properties
are looked up. RT is taken as (c* Gamma(k))^2 so that the steady state is exactly
Pc = (m_ox + m_f) c* / A_t.

Integration (the chamber time constant is ~ms, stiff against a 1-10 ms bus): every equation
is linear in its own state, dP/dt = a - b P and dM/dt = s - c M, so each substep advances them
with the exact exponential solution for frozen (a, b, s, c), as a two-stage
predictor-corrector (exponential Heun). It is stable for any substep; accuracy converges with
the substep (tests/unit/motor/test_convergence.py). The difference between predictor and
corrector pressures is returned as a local error estimate for substep-size control.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hybrid_sitl.models import grain as grain_model
from hybrid_sitl.models import nozzle as nozzle_model
from hybrid_sitl.models.errors import require, require_non_negative
from hybrid_sitl.models.thermochem import ThermoProps, ThermoTable, vandenkerckhove

__all__ = ["ChamberParams", "ChamberState", "ChamberOutputs", "volume_m3", "pressure_rate_pa_s",
           "chamber_of_ratio", "substep", "ignition_state"]


@dataclass(frozen=True, slots=True)
class ChamberParams:
    """The chamber beyond the grain ports, and the combustion efficiency."""

    free_volume_m3: float = 0.0             # pre- and post-combustion chambers
    combustion_efficiency: float = 1.0      # eta, HRPC eq. 22: c* = eta c*_CEA

    def __post_init__(self) -> None:
        require_non_negative("free_volume_m3", self.free_volume_m3)
        require(0.5 <= self.combustion_efficiency <= 1.0, "combustion_efficiency",
                self.combustion_efficiency, "must be in [0.5, 1]")


@dataclass(frozen=True, slots=True)
class ChamberState:
    """Chamber and grain state (HRPC eqs 17-20)."""

    pressure_pa: float
    port_radius_m: float
    oxidiser_gas_kg: float = 0.0
    fuel_gas_kg: float = 0.0
    gamma: float = 1.2            # last k, for the one-sided dk/dt
    gamma_rate_1_s: float = 0.0


@dataclass(frozen=True, slots=True)
class ChamberOutputs:
    """What one substep produced (at its end).

    ``key`` names the conditions (oxidiser flow, lit, ambient) the end values were computed
    with; the next substep reuses them as its start values when the key is unchanged.
    """

    regression_rate_m_s: float
    fuel_mass_flow_kg_s: float
    nozzle: nozzle_model.NozzleResult
    props: ThermoProps
    of_ratio: float
    key: tuple[float, bool, float] = (math.nan, False, math.nan)
    error_estimate: float = 0.0     # |P_corrector - P_predictor| / P: local error estimate


def volume_m3(grain: grain_model.GrainParams, chamber: ChamberParams, radius_m: float) -> float:
    """Chamber free volume Vc [m^3] = free volume + port volume."""
    return chamber.free_volume_m3 + grain_model.port_volume_m3(grain, radius_m)


def pressure_rate_pa_s(pressure_pa: float, volume: float, volume_rate_m3_s: float, gamma: float,
                       gamma_rate_1_s: float, rt_j_kg: float, mass_in_kg_s: float,
                       mass_out_kg_s: float) -> float:
    """HRPC eq. 17, dPc/dt [Pa/s]."""
    k = gamma
    cpt = k / (k - 1.0) * rt_j_kg
    return ((k - 1.0) / volume * (mass_in_kg_s - mass_out_kg_s) * cpt
            - k * pressure_pa / volume * volume_rate_m3_s
            + pressure_pa / (k - 1.0) * gamma_rate_1_s)


def _expo(x0: float, source: float, rate: float, dt: float) -> float:
    """Exact solution of dx/dt = source - rate x over dt (rate may be ~0 or < 0)."""
    z = rate * dt
    if abs(z) < 1e-9:
        return x0 + (source - rate * x0) * dt
    e = math.exp(-z)
    return x0 * e + source / rate * (1.0 - e)


def chamber_of_ratio(state: ChamberState, fallback: float) -> float:
    """O/F of the stored chamber gas (``fallback`` with no stored fuel)."""
    if state.fuel_gas_kg <= 0.0:
        return fallback
    return state.oxidiser_gas_kg / state.fuel_gas_kg


def _coefficients(state: ChamberState, props: ThermoProps, nozzle: nozzle_model.NozzleResult,
                  grain: grain_model.GrainParams, chamber: ChamberParams, c_star: float,
                  mass_in: float, regression: float) -> tuple[float, float, float]:
    """(a, b, c) with dP/dt = a - b P (eq. 17) and dM/dt = s - c M (eqs 19-20)."""
    k = props.gamma
    rt = (c_star * vandenkerckhove(k)) ** 2
    vol = volume_m3(grain, chamber, state.port_radius_m)
    dvdt = grain_model.burning_area_m2(grain, state.port_radius_m) * regression
    pc = max(state.pressure_pa, 1.0)
    out_per_pa = nozzle.mass_flow_kg_s / pc
    a = k * rt * mass_in / vol
    b = k * rt * out_per_pa / vol + k * dvdt / vol - state.gamma_rate_1_s / (k - 1.0)
    stored = state.oxidiser_gas_kg + state.fuel_gas_kg
    c = nozzle.mass_flow_kg_s / stored if stored > 0.0 else 0.0
    return a, b, c


def substep(state: ChamberState, oxidiser_mass_flow_kg_s: float, lit: bool,
            ambient_pressure_pa: float, dt_s: float, grain: grain_model.GrainParams,
            chamber: ChamberParams, nozzle: nozzle_model.NozzleParams,
            table: ThermoTable, frozen_props: ThermoProps,
            previous: ChamberOutputs | None = None) -> tuple[ChamberState, ChamberOutputs]:
    """Advance chamber and grain by ``dt_s`` with constant oxidiser inflow.

    Unlit, nothing burns: no inflow (oxidiser passing cold is not modelled) and the chamber
    empties towards ambient with ``frozen_props`` (the last burning gas). ``previous`` is the
    last substep's output for ``state``: reused when its conditions match.
    """
    eta = chamber.combustion_efficiency
    m_ox = oxidiser_mass_flow_kg_s if lit else 0.0

    def evaluate(st: ChamberState) -> tuple[float, float, float, ThermoProps,
                                            nozzle_model.NozzleResult]:
        r = grain_model.regression_rate_m_s(grain, st.port_radius_m, m_ox) if lit else 0.0
        m_f = grain_model.fuel_mass_flow_kg_s(grain, st.port_radius_m, r)
        of = chamber_of_ratio(st, m_ox / m_f if m_f > 0.0 else math.inf)
        props = table.props(of, st.pressure_pa) if lit else frozen_props
        noz = nozzle_model.evaluate(nozzle, st.pressure_pa, ambient_pressure_pa, props.gamma,
                                    eta * props.c_star_m_s, props.cf_optimum,
                                    props.exit_pressure_ratio)
        return r, m_f, of, props, noz

    key = (oxidiser_mass_flow_kg_s, lit, ambient_pressure_pa)
    if previous is not None and previous.key == key:
        r0, mf0, p0, n0 = (previous.regression_rate_m_s, previous.fuel_mass_flow_kg_s,
                           previous.props, previous.nozzle)
    else:
        r0, mf0, _of0, p0, n0 = evaluate(state)
    a0, b0, c0 = _coefficients(state, p0, n0, grain, chamber, eta * p0.c_star_m_s,
                               m_ox + mf0, r0)
    r_lim = grain_model.burnout_port_radius_m(grain)
    pred = ChamberState(
        max(_expo(state.pressure_pa, a0, b0, dt_s), ambient_pressure_pa),
        min(state.port_radius_m + r0 * dt_s, r_lim),
        _expo(state.oxidiser_gas_kg, m_ox, c0, dt_s),
        _expo(state.fuel_gas_kg, mf0, c0, dt_s),
        state.gamma, state.gamma_rate_1_s)
    r1, mf1, _of1, p1, n1 = evaluate(pred)
    a1, b1, c1 = _coefficients(pred, p1, n1, grain, chamber, eta * p1.c_star_m_s,
                               m_ox + mf1, r1)
    a, b, c = 0.5 * (a0 + a1), 0.5 * (b0 + b1), 0.5 * (c0 + c1)
    mf = 0.5 * (mf0 + mf1)
    radius = min(state.port_radius_m + 0.5 * (r0 + r1) * dt_s, r_lim)
    new = ChamberState(
        max(_expo(state.pressure_pa, a, b, dt_s), ambient_pressure_pa),
        radius,
        _expo(state.oxidiser_gas_kg, m_ox, c, dt_s),
        _expo(state.fuel_gas_kg, mf, c, dt_s),
        state.gamma, state.gamma_rate_1_s)
    r2, mf2, of2, p2, n2 = evaluate(new)
    gamma_rate = (p2.gamma - state.gamma) / dt_s if lit else 0.0
    new = ChamberState(new.pressure_pa, new.port_radius_m, new.oxidiser_gas_kg,
                       new.fuel_gas_kg, p2.gamma, gamma_rate)
    err = abs(new.pressure_pa - pred.pressure_pa) / max(new.pressure_pa, 1.0)
    return new, ChamberOutputs(r2, mf2, n2, p2, of2, key, err)


def ignition_state(port_radius_m: float, ambient_pressure_pa: float,
                   oxidiser_mass_flow_kg_s: float, grain: grain_model.GrainParams,
                   chamber: ChamberParams, table: ThermoTable) -> ChamberState:
    """Chamber at the moment the grain lights: gas at ambient pressure at the flow O/F."""
    r = grain_model.regression_rate_m_s(grain, port_radius_m, oxidiser_mass_flow_kg_s)
    m_f = grain_model.fuel_mass_flow_kg_s(grain, port_radius_m, r)
    of = oxidiser_mass_flow_kg_s / m_f if m_f > 0.0 else 1.0
    props = table.props(of, ambient_pressure_pa)
    rt = (chamber.combustion_efficiency * props.c_star_m_s * vandenkerckhove(props.gamma)) ** 2
    mass = ambient_pressure_pa * volume_m3(grain, chamber, port_radius_m) / rt
    return ChamberState(ambient_pressure_pa, port_radius_m, mass * of / (1.0 + of),
                        mass / (1.0 + of), props.gamma, 0.0)
