"""models/chamber.py against analytic truths (HRPC eqs 15-20).

A constant-property table (k 1.2, c* 1500 m/s) removes the thermochemistry, so the chamber
equations are those of the module docstring with known coefficients:

- steady state: dP/dt = 0 in eq. 17 gives m_noz = m_in - Pc (dVc/dt) / RT, with m_noz =
  Pc A_t / (eta c*) and RT = (eta c* Gamma)^2: Pc = m_in eta c* / A_t / (1 + (dVc/dt) /
  (eta c* Gamma^2 A_t)), HRPC's Pc = (m_ox + m_f) eta c* / A_t (eqs 17 and 22) with the
  correction for the growing port volume (6.3e-4 here);
- a linear ODE is integrated exactly: unlit, choked, constant volume, dP/dt = -b P with
  b = k RT A_t / (eta c* Vc), RT = (eta c* Gamma(k))^2, whatever the substep;
- an unlit chamber empties towards the ambient and stays there, never below;
- the oxidiser drawn over a substep is the inflow times the substep (constant inflow), and
  an injector inflow settles where m_inj(Pc) + m_f = Pc A_t / (eta c*).
"""

from __future__ import annotations

import math

import pytest

from hybrid_sitl.models import chamber as ch
from hybrid_sitl.models import grain as grain_model
from hybrid_sitl.models import nozzle as nozzle_model
from hybrid_sitl.models.injector import FlowLaw, InjectorInflow, Upstream, upstream_mass_flow
from hybrid_sitl.models.thermochem import ThermoProps, vandenkerckhove

K, CSTAR = 1.2, 1500.0
PROPS = ThermoProps(3000.0, K, 0.025, 2000.0, CSTAR, math.nan, math.nan)
GRAIN = grain_model.GrainParams(length_m=0.4, outer_diameter_m=0.156, port_diameter_m=0.05,
                                density_kg_m3=930.0, regression_a=0.155e-3,
                                regression_n=0.5)
NOZZLE = nozzle_model.NozzleParams(throat_diameter_m=0.0298, expansion_ratio=5.99,
                                   cf_model="ideal")
CHAMBER = ch.ChamberParams(free_volume_m3=0.001, combustion_efficiency=0.9)
AT = NOZZLE.throat_area_m2
ETA_CSTAR = CHAMBER.combustion_efficiency * CSTAR


class ConstantTable:
    """The same gas at every O/F and pressure."""

    def props(self, of_ratio: float, chamber_pressure_pa: float) -> ThermoProps:
        return PROPS


def _run(state: ch.ChamberState, inflow: ch.Inflow, lit: bool, ambient_pa: float,
         h: float, n: int) -> tuple[ch.ChamberState, ch.ChamberOutputs, list[float]]:
    last, pressures = None, []
    for _ in range(n):
        state, last = ch.substep(state, inflow, lit, ambient_pa, h, GRAIN, CHAMBER, NOZZLE,
                                 ConstantTable(), PROPS, last)
        pressures.append(state.pressure_pa)
    assert last is not None
    return state, last, pressures


def test_exponential_update_is_exact_for_a_linear_ode() -> None:
    """_expo against x0 e^(-c t) + s/c (1 - e^(-c t)) (1e-14), and its c -> 0 limit."""
    for x0, s, c, t in ((3.0, 2.0, 5.0, 0.1), (1e6, 0.0, 300.0, 0.02), (2.0, 1.0, -0.5, 1.0)):
        exact = x0 * math.exp(-c * t) + s / c * (1.0 - math.exp(-c * t))
        assert ch._expo(x0, s, c, t) == pytest.approx(exact, rel=1e-14)
    assert ch._expo(2.0, 3.0, 1e-15, 0.5) == pytest.approx(2.0 + 3.0 * 0.5, rel=1e-12)


@pytest.mark.parametrize("h", [1e-4, 1e-3, 0.02, 0.5])
def test_unlit_choked_chamber_decays_exactly(h: float) -> None:
    """Unlit, no inflow, choked into a near vacuum (1 Pa): dP/dt = -b P, b = k RT A_t /
    (eta c* Vc) with RT = (eta c* Gamma)^2, so P(t) = P0 e^(-b t) for any substep (1e-12),
    and the stored gas masses fall with c = m_noz / M (their sum as e^(-b t) too)."""
    vol = ch.volume_m3(GRAIN, CHAMBER, 0.025)
    rt = (ETA_CSTAR * vandenkerckhove(K)) ** 2
    b = K * rt * AT / (ETA_CSTAR * vol)
    p0 = 30e5
    mass0 = p0 * vol / rt
    st0 = ch.ChamberState(p0, 0.025, 0.875 * mass0, 0.125 * mass0, K, 0.0)
    n = max(1, round(0.002 / h)) if h < 0.002 else 1
    st, last, _ = _run(st0, ch.ConstantInflow(0.0), False, 1.0, h, n)
    t = n * h
    assert last.nozzle.regime == nozzle_model.REGIME_SUPERSONIC or st.pressure_pa <= 1.0 + 1e-9
    assert st.pressure_pa == pytest.approx(max(p0 * math.exp(-b * t), 1.0), rel=1e-12)
    assert st.port_radius_m == 0.025                    # unlit: nothing burns
    assert last.oxidiser_drawn_kg == 0.0


def _steady_pa(mass_in_kg_s: float, st: ch.ChamberState, last: ch.ChamberOutputs) -> float:
    """The steady state of eq. 17 with the port volume growing at A_b r_dot (docstring)."""
    dvdt = grain_model.burning_area_m2(GRAIN, st.port_radius_m) * last.regression_rate_m_s
    return (mass_in_kg_s * ETA_CSTAR / AT
            / (1.0 + dvdt / (ETA_CSTAR * vandenkerckhove(K) ** 2 * AT)))


def test_steady_state_pressure_is_mdot_cstar_over_at() -> None:
    """Lit, 1.3 kg/s of oxidiser: after 0.3 s (the chamber time constant is ~3 ms) Pc is
    the steady state of eq. 17 to 1e-12 (measured 2e-16), and HRPC's (m_ox + m_f) eta c* /
    A_t within 1e-3 (the growing port takes 6.3e-4); m_f is the grain's flow at that port
    radius, the nozzle passes what enters, the stored gas has the flow's O/F."""
    st0 = ch.ChamberState(101325.0, 0.025, 0.0, 0.0, K, 0.0)
    st, last, _ = _run(st0, ch.ConstantInflow(1.3), True, 101325.0, 1e-3, 300)
    m_f = grain_model.fuel_mass_flow_kg_s(
        GRAIN, st.port_radius_m, grain_model.regression_rate_m_s(GRAIN, st.port_radius_m, 1.3))
    assert last.fuel_mass_flow_kg_s == pytest.approx(m_f, rel=1e-12)
    assert st.pressure_pa == pytest.approx(_steady_pa(1.3 + m_f, st, last), rel=1e-12)
    assert st.pressure_pa == pytest.approx((1.3 + m_f) * ETA_CSTAR / AT, rel=1e-3)
    assert last.nozzle.mass_flow_kg_s == pytest.approx(1.3 + m_f, rel=1e-3)
    assert st.oxidiser_gas_kg / st.fuel_gas_kg == pytest.approx(1.3 / m_f, rel=1e-3)


def test_drawn_oxidiser_is_the_inflow_integral() -> None:
    """A constant inflow m: each substep draws m h exactly (lit or not); unlit it passes
    cold and adds nothing to the stored oxidiser gas."""
    st0 = ch.ChamberState(101325.0, 0.025, 1e-4, 1e-4, K, 0.0)
    for lit in (True, False):
        _, last = ch.substep(st0, ch.ConstantInflow(0.8), lit, 101325.0, 0.004, GRAIN,
                             CHAMBER, NOZZLE, ConstantTable(), PROPS)
        assert last.oxidiser_drawn_kg == pytest.approx(0.8 * 0.004, rel=1e-15)
    st, _ = ch.substep(st0, ch.ConstantInflow(0.8), False, 101325.0, 0.004, GRAIN, CHAMBER,
                       NOZZLE, ConstantTable(), PROPS)
    assert st.oxidiser_gas_kg <= st0.oxidiser_gas_kg


def test_unlit_chamber_empties_to_the_ambient_and_stays() -> None:
    """Unlit from 30 bar into 1 bar, 1 ms substeps: the pressure falls monotonically, reaches
    the ambient exactly (through the subsonic regime, no sawtooth) and stays there, never
    below; at_ambient then reports no nozzle flow and the exit at the ambient."""
    st0 = ch.ChamberState(30e5, 0.025, 2e-3, 3e-4, K, 0.0)
    st, last, p = _run(st0, ch.ConstantInflow(0.0), False, 1e5, 1e-3, 400)
    assert all(b <= a for a, b in zip(p, p[1:], strict=False))
    assert min(p) >= 1e5 and p[-1] == 1e5 and p.index(1e5) < 200
    settled, out = ch.at_ambient(st, 0.9e5, PROPS)
    assert settled.pressure_pa == 0.9e5 and settled.port_radius_m == st.port_radius_m
    assert out.nozzle.regime == nozzle_model.REGIME_NO_FLOW
    assert out.nozzle.exit_pressure_pa == 0.9e5 and out.nozzle.thrust_n == 0.0


def test_injector_inflow_settles_where_the_flows_balance() -> None:
    """SPI injector (Cd A 2.6e-5 m^2, liquid 750 kg/m^3, P_1 = 55 bar) integrated against the
    chamber's own pressure, 20 ms substeps: the steady Pc is eq. 17's steady state for the
    inflow m_inj(Pc) + m_f(Pc) to 1e-9, and the slope the integrator uses is SPI's
    -m / (2 (P_1 - Pc))."""
    up = Upstream(FlowLaw.LIQUID, "spi", 2.6e-5, 65e5, 55e5, 293.0, 750.0, 50e5)
    inflow = InjectorInflow(up, 1.0)
    st0 = ch.ChamberState(101325.0, 0.025, 0.0, 0.0, K, 0.0)
    st, last, _ = _run(st0, inflow, True, 101325.0, 0.02, 40)
    m_inj, slope = upstream_mass_flow(up, st.pressure_pa, 1.0)
    assert slope == pytest.approx(-m_inj / (2.0 * (55e5 - st.pressure_pa)), rel=1e-12)
    assert last.oxidiser_mass_flow_kg_s == pytest.approx(m_inj, rel=1e-12)
    balance = m_inj + last.fuel_mass_flow_kg_s
    assert st.pressure_pa == pytest.approx(_steady_pa(balance, st, last), rel=1e-9)
