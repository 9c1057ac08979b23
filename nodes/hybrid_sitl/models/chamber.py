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

The oxidiser inflow is an :class:`Inflow`: a function of the chamber pressure, m_ox(Pc) with
its slope dm_ox/dPc (the injector, ``models/injector.InjectorInflow``, integrated here
against the chamber's own pressure so that the stiff injector-chamber loop closes inside the
substeps, not across a bus step), or a constant (:class:`ConstantInflow`). Unlit, the
oxidiser passes through cold: it is drawn (``ChamberOutputs.oxidiser_drawn_kg``) but adds
nothing to the chamber.

Integration (the chamber time constant is ~ms, stiff against a 1-20 ms bus): every equation
is linear in its own state, dP/dt = a - b P and dM/dt = s - c M. The inflow and the nozzle
flow are linearised about each stage's pressure, m(P) = m_i + s_i (P - P_i), which moves
A (s_noz - s_ox) into b (A = k RT / Vc; s_noz = m/P when choked, the subsonic flow's much
steeper slope near the ambient otherwise). Each substep advances the equations with the
exact exponential solution for frozen (a, b, s, c), as a two-stage predictor-corrector
(exponential Heun). It is stable for any substep; accuracy converges with the substep
(tests/unit/motor/test_convergence.py). The difference between predictor and corrector
pressures is returned as a local error estimate for substep-size control. The oxidiser
drawn over a substep is the corrector's mean inflow times the substep, the same mass the
chamber's oxidiser-gas equation receives.

An unlit chamber that has emptied to the ambient pressure stays there (:func:`at_ambient`):
it is open to the ambient through the throat with an emptying time of milliseconds, so it
follows a changing ambient without being integrated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from hybrid_sitl.models import grain as grain_model
from hybrid_sitl.models import nozzle as nozzle_model
from hybrid_sitl.models.errors import require, require_non_negative
from hybrid_sitl.models.thermochem import ThermoProps, ThermoTable, vandenkerckhove

__all__ = ["ChamberParams", "ChamberState", "ChamberOutputs", "ConstantInflow", "Inflow",
           "at_ambient", "volume_m3", "pressure_rate_pa_s", "chamber_of_ratio", "substep",
           "ignition_state"]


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


class Inflow(Protocol):
    """Oxidiser flow into the chamber as a function of the chamber pressure."""

    @property
    def key(self) -> object:
        """Equal keys: the same function (lets a substep reuse the last one's end values)."""
        ...

    def at(self, chamber_pressure_pa: float) -> tuple[float, float]:
        """(m_ox [kg/s], dm_ox/dPc [kg/(s Pa)]) at ``chamber_pressure_pa``."""
        ...


@dataclass(frozen=True, slots=True)
class ConstantInflow:
    """A prescribed oxidiser flow, independent of the chamber pressure."""

    mass_flow_kg_s: float

    @property
    def key(self) -> object:
        return self.mass_flow_kg_s

    def at(self, chamber_pressure_pa: float) -> tuple[float, float]:
        return self.mass_flow_kg_s, 0.0


@dataclass(frozen=True, slots=True)
class ChamberOutputs:
    """What one substep produced (at its end).

    ``key`` names the conditions (inflow, lit, ambient) the end values were computed with;
    the next substep reuses them as its start values when the key is unchanged.
    ``oxidiser_mass_flow_kg_s`` is the inflow at the end state (with its slope),
    ``oxidiser_drawn_kg`` the oxidiser drawn over the substep (lit or not).
    """

    regression_rate_m_s: float
    fuel_mass_flow_kg_s: float
    nozzle: nozzle_model.NozzleResult
    props: ThermoProps
    of_ratio: float
    key: tuple[object, bool, float] = (math.nan, False, math.nan)
    error_estimate: float = 0.0     # |P_corrector - P_predictor| / P: local error estimate
    oxidiser_mass_flow_kg_s: float = 0.0
    oxidiser_slope_kg_s_pa: float = 0.0
    oxidiser_drawn_kg: float = 0.0
    nozzle_slope_kg_s_pa: float = 0.0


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
                  nozzle_slope: float, grain: grain_model.GrainParams, chamber: ChamberParams,
                  c_star: float, mass_in: float, slope: float,
                  regression: float) -> tuple[float, float, float]:
    """(a, b, c) with dP/dt = a - b P (eq. 17, the inflow ``mass_in`` and the nozzle flow
    linearised with their slopes about the state's pressure) and dM/dt = s - c M (eqs
    19-20)."""
    k = props.gamma
    rt = (c_star * vandenkerckhove(k)) ** 2
    vol = volume_m3(grain, chamber, state.port_radius_m)
    dvdt = grain_model.burning_area_m2(grain, state.port_radius_m) * regression
    pc = state.pressure_pa
    krt_v = k * rt / vol
    a = krt_v * (mass_in - slope * pc - (nozzle.mass_flow_kg_s - nozzle_slope * pc))
    b = krt_v * (nozzle_slope - slope) + k * dvdt / vol - state.gamma_rate_1_s / (k - 1.0)
    stored = state.oxidiser_gas_kg + state.fuel_gas_kg
    c = nozzle.mass_flow_kg_s / stored if stored > 0.0 else 0.0
    return a, b, c


_Stage = tuple[float, float, float, float, float, ThermoProps, nozzle_model.NozzleResult,
               float]


def _nozzle_slope(nozzle: nozzle_model.NozzleParams, noz: nozzle_model.NozzleResult,
                  pressure_pa: float, ambient_pressure_pa: float, props: ThermoProps,
                  c_star: float) -> float:
    """dm_noz/dPc: m/Pc when choked (the flow is Pc A_t / c*); a one-sided difference when
    subsonic, where the flow goes as sqrt(Pc - Pa) and its slope far exceeds m/Pc near the
    ambient (linearised through the origin instead, the emptying chamber is stiff)."""
    if noz.regime == nozzle_model.REGIME_SUBSONIC:
        dp = 1e-3 * (pressure_pa - ambient_pressure_pa)
        up = nozzle_model.evaluate(nozzle, pressure_pa + dp, ambient_pressure_pa, props.gamma,
                                   c_star, props.cf_optimum, props.exit_pressure_ratio)
        return (up.mass_flow_kg_s - noz.mass_flow_kg_s) / dp
    return noz.mass_flow_kg_s / max(pressure_pa, 1.0)


def substep(state: ChamberState, inflow: Inflow, lit: bool,
            ambient_pressure_pa: float, dt_s: float, grain: grain_model.GrainParams,
            chamber: ChamberParams, nozzle: nozzle_model.NozzleParams,
            table: ThermoTable, frozen_props: ThermoProps,
            previous: ChamberOutputs | None = None) -> tuple[ChamberState, ChamberOutputs]:
    """Advance chamber and grain by ``dt_s`` with the oxidiser ``inflow`` m_ox(Pc).

    Unlit, nothing burns: the oxidiser passes cold (drawn, not added) and the chamber
    empties towards ambient with ``frozen_props`` (the last burning gas). ``previous`` is the
    last substep's output for ``state``: reused when its conditions match.
    """
    eta = chamber.combustion_efficiency

    def evaluate(st: ChamberState) -> _Stage:
        m_ox, slope = inflow.at(st.pressure_pa)
        r = grain_model.regression_rate_m_s(grain, st.port_radius_m, m_ox) if lit else 0.0
        m_f = grain_model.fuel_mass_flow_kg_s(grain, st.port_radius_m, r)
        of = chamber_of_ratio(st, m_ox / m_f if m_f > 0.0 else math.inf)
        props = table.props(of, st.pressure_pa) if lit else frozen_props
        c_star = eta * props.c_star_m_s
        noz = nozzle_model.evaluate(nozzle, st.pressure_pa, ambient_pressure_pa, props.gamma,
                                    c_star, props.cf_optimum, props.exit_pressure_ratio)
        return m_ox, slope, r, m_f, of, props, noz, _nozzle_slope(
            nozzle, noz, st.pressure_pa, ambient_pressure_pa, props, c_star)

    key = (inflow.key, lit, ambient_pressure_pa)
    if previous is not None and previous.key == key:
        ox0, s0, r0, mf0, p0, n0, ns0 = (
            previous.oxidiser_mass_flow_kg_s, previous.oxidiser_slope_kg_s_pa,
            previous.regression_rate_m_s, previous.fuel_mass_flow_kg_s, previous.props,
            previous.nozzle, previous.nozzle_slope_kg_s_pa)
    else:
        ox0, s0, r0, mf0, _of0, p0, n0, ns0 = evaluate(state)
    in0, sl0 = (ox0, s0) if lit else (0.0, 0.0)
    a0, b0, c0 = _coefficients(state, p0, n0, ns0, grain, chamber, eta * p0.c_star_m_s,
                               in0 + mf0, sl0, r0)
    r_lim = grain_model.burnout_port_radius_m(grain)
    pred = ChamberState(
        max(_expo(state.pressure_pa, a0, b0, dt_s), ambient_pressure_pa),
        min(state.port_radius_m + r0 * dt_s, r_lim),
        _expo(state.oxidiser_gas_kg, in0, c0, dt_s),
        _expo(state.fuel_gas_kg, mf0, c0, dt_s),
        state.gamma, state.gamma_rate_1_s)
    ox1, s1, r1, mf1, _of1, p1, n1, ns1 = evaluate(pred)
    in1, sl1 = (ox1, s1) if lit else (0.0, 0.0)
    a1, b1, c1 = _coefficients(pred, p1, n1, ns1, grain, chamber, eta * p1.c_star_m_s,
                               in1 + mf1, sl1, r1)
    a, b, c = 0.5 * (a0 + a1), 0.5 * (b0 + b1), 0.5 * (c0 + c1)
    mf = 0.5 * (mf0 + mf1)
    ox_mean = 0.5 * (ox0 + ox1)
    radius = min(state.port_radius_m + 0.5 * (r0 + r1) * dt_s, r_lim)
    new = ChamberState(
        max(_expo(state.pressure_pa, a, b, dt_s), ambient_pressure_pa),
        radius,
        _expo(state.oxidiser_gas_kg, ox_mean if lit else 0.0, c, dt_s),
        _expo(state.fuel_gas_kg, mf, c, dt_s),
        state.gamma, state.gamma_rate_1_s)
    ox2, s2, r2, mf2, of2, p2, n2, ns2 = evaluate(new)
    gamma_rate = (p2.gamma - state.gamma) / dt_s if lit else 0.0
    new = ChamberState(new.pressure_pa, new.port_radius_m, new.oxidiser_gas_kg,
                       new.fuel_gas_kg, p2.gamma, gamma_rate)
    err = abs(new.pressure_pa - pred.pressure_pa) / max(new.pressure_pa, 1.0)
    return new, ChamberOutputs(r2, mf2, n2, p2, of2, key, err, ox2, s2, ox_mean * dt_s, ns2)


def at_ambient(state: ChamberState, ambient_pressure_pa: float,
               frozen_props: ThermoProps) -> tuple[ChamberState, ChamberOutputs]:
    """An unlit chamber emptied to the ambient pressure, following it: the state at the new
    ambient and what :func:`substep` reports for it (no nozzle flow, exit at ambient)."""
    st = state if state.pressure_pa == ambient_pressure_pa else ChamberState(
        ambient_pressure_pa, state.port_radius_m, state.oxidiser_gas_kg, state.fuel_gas_kg,
        state.gamma, 0.0)
    noz = nozzle_model.NozzleResult(nozzle_model.REGIME_NO_FLOW, 0.0, 0.0, 0.0,
                                    ambient_pressure_pa, 0.0)
    return st, ChamberOutputs(0.0, 0.0, noz, frozen_props, chamber_of_ratio(st, math.inf))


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
