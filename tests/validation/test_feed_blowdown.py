"""Feed-only blowdowns of the PV-1 and SSRP loads (HRPC sections 3.3 and 4; docs/validation.md).

The feed is run without the motor: the chamber pressure is prescribed, either fixed or
"quasi-steady", Pc = K mdot_ox with K = Pc_design / mdot_design (a choked chamber at constant
O/F and c*: Pc = mdot_total eta c* / A_t is proportional to the oxidiser flow). K is fixed by
each motor's stated design point, so no c* is assumed. The lead's coupled runs replace this.

PV-1 (HRPC section 4): 20.8 kg N2O, 0.022 kg He to 65 bar, 0.043 m3, Cd 0.6, feed loss
10 bar. Fill temperature: the load reaches 65 bar where P_sat(T) + p_He(T) = 65 bar
(``fill_temperature_k``): 298.05 K (ideal, Perry) / 299.43 K (real, CoolProp); helium gives
7.8 / 6.9 bar of it (the real vapour is denser, so more N2O sits in the ullage: 1.77 kg
ideal vs 3.95 kg real, liquid 19.03 vs 16.85 kg): 2.2 kg more liquid is ~1.4 s at
~1.5 kg/s, most of the ideal tank's longer liquid phase. Injector area (not given): sized
with ``size_injector_area`` for the test's design point, Pc = 36.8 bar at full tank
pressure (drop 65 - 10 - 36.8 = 18.2 bar), mdot_ox = Pc A_t / (eta c*) * OF / (1 + OF)
= 36.8e5 * 6.975e-4 / (0.9 * 1603.8) * 7/8 = 1.556 kg/s (c* 1603.8 m/s: CEA N2O/paraffin
at 30 bar, O/F 7, REFERENCES.md; eta 0.9 from HRPC); one 8.0 mm orifice (4.99e-5 m2 ideal,
5.03e-5 m2 real). Tank wall: not given; 12 kg of aluminium assumed (a 0.043 m3, 65 bar 6082 tank).

SSRP phase 2 (HRPC section 3.3): Cd 0.8, 15 x 2 mm, feed loss 8 bar, designed for 31 bar.
The N2O load, tank and fill are not given: assumed 20 kg at 293.15 K, no helium, 10 % ullage
by volume (0.0283 m3), no wall mass.

Measured (5 ms steps, SPI; paper value / ours / difference / tolerance):
- PV-1 liquid depletion, test ~10 s (steady ~10 s then the drop), target 9-14 s:
  quasi-steady chamber: ideal 12.80 s (+2.8 s), real 11.28 s (+1.3 s) -> the real-fluid
  tank is 1.5 s closer to the test, as HRPC's ideal-gas tank "over-predicted the liquid
  phase"; tolerance 9-14 s. Fixed 30 bar chamber: ideal 12.15 s, real 10.74 s (reported, not
  asserted). A fixed 36.8 bar chamber stalls the flow (P_T falls to Pc + 10 bar loss before
  the liquid is gone): the chamber pressure must fall with the flow, as it does in the test.
- SSRP liquid depletion, Karabeyoglu 11.2 s / HRPC 13.8 s, target 10-15 s:
  quasi-steady chamber: ideal 13.07 s, real 13.55 s; tolerance 10-15 s. Without helium the
  order reverses: Perry's vapour pressure is 1.7 % above CoolProp's at 293 K, so the ideal
  tank starts with a 3.5 % higher flow (1.66 vs 1.60 kg/s).
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from hybrid_sitl.models import feed_system as fs
from hybrid_sitl.models import tank_ideal, tank_real
from hybrid_sitl.models.injector import InjectorParams, orifice_diameter_m, size_injector_area
from hybrid_sitl.models.tank_common import Phase, TankParams
from hybrid_sitl.models.valve import ValveParams

PV1_DESIGN_FLOW_KG_S = 36.8e5 * math.pi / 4 * 0.0298 ** 2 / (0.9 * 1603.8) * 7.0 / 8.0


def _model(mode: str):
    return tank_ideal if mode == "ideal" else tank_real


def pv1(mode: str) -> tuple[fs.FeedParams, float]:
    """PV-1 feed params (fill T and injector sized per tank model) and K [Pa/(kg/s)]."""
    tank = TankParams(0.043, 20.8, 0.022, 293.15, 12.0)
    tank = replace(tank, temperature_k=_model(mode).fill_temperature_k(tank, 65e5))
    rho = _model(mode).properties(_model(mode).initial_state(tank), tank).liquid_density_kg_m3
    area = size_injector_area(PV1_DESIGN_FLOW_KG_S, 65e5 - 10e5 - 36.8e5, rho, 0.6)
    inj = InjectorParams("spi", 1, orifice_diameter_m(area, 1), 0.6, 10e5)
    return (fs.FeedParams(mode=mode, tank=tank, injector=inj, valve=ValveParams(0.15, 0.15)),
            36.8e5 / PV1_DESIGN_FLOW_KG_S)


def ssrp(mode: str) -> tuple[fs.FeedParams, float]:
    """SSRP feed params (assumed load) and K from the 31 bar design point."""
    tank = TankParams(20.0 / 785.1 / 0.9, 20.0, 0.0, 293.15, 0.0)
    inj = InjectorParams("spi", 15, 0.002, 0.8, 8e5)
    p = fs.FeedParams(mode=mode, tank=tank, injector=inj, valve=ValveParams(0.15, 0.15))
    pr = fs.report(fs.initial_state(p), p, 31e5).tank
    cda = inj.discharge_coefficient * inj.area_m2
    mdot0 = cda * math.sqrt(2 * pr.liquid_density_kg_m3 * (pr.pressure_pa - 8e5 - 31e5))
    return p, 31e5 / mdot0


def _quasi_steady_pc(r: fs.FeedReport, p: fs.FeedParams, k: float) -> float:
    """Pc = K mdot with mdot the SPI flow against that Pc (closed form of the quadratic)."""
    if r.tank.phase is not Phase.LIQUID:
        return max(k * r.n2o_mass_flow_kg_s, 101325.0)
    p1 = r.tank.pressure_pa - p.injector.feed_loss_pa
    a = 2.0 * r.tank.liquid_density_kg_m3 * (p.injector.discharge_coefficient
                                             * p.injector.area_m2) ** 2
    mdot = (-a * k + math.sqrt(a * a * k * k + 4.0 * a * p1)) / 2.0
    return max(k * mdot, 101325.0)


def liquid_depletion_s(p: fs.FeedParams, k: float | None, fixed_pc_pa: float = 0.0,
                       t_end_s: float = 30.0) -> float:
    """Valve commanded open at t = 0; time at which the tank stops delivering liquid."""
    s = fs.initial_state(p)
    r = fs.report(s, p, 101325.0)
    t, dt = 0.0, 0.005
    while t < t_end_s:
        pc = _quasi_steady_pc(r, p, k) if k is not None else fixed_pc_pa
        s, r = fs.step(s, p, dt, pc, 1.0)
        t += dt
        if r.phase is not Phase.LIQUID:
            return t
    return math.inf


@pytest.fixture(scope="module")
def results() -> dict[str, float]:
    out = {}
    for mode in ("ideal", "real"):
        p, k = pv1(mode)
        out[f"pv1_{mode}"] = liquid_depletion_s(p, k)
        out[f"pv1_{mode}_30bar"] = liquid_depletion_s(p, None, 30e5)
        p, k = ssrp(mode)
        out[f"ssrp_{mode}"] = liquid_depletion_s(p, k)
    print("\nliquid depletion [s]:", {key: round(v, 3) for key, v in out.items()})
    return out


def test_pv1_fill_temperatures() -> None:
    """65 bar with 22 g of helium: 298.05 K (ideal) and 299.43 K (real), +-0.05 K."""
    assert pv1("ideal")[0].tank.temperature_k == pytest.approx(298.05, abs=0.05)
    assert pv1("real")[0].tank.temperature_k == pytest.approx(299.43, abs=0.05)


@pytest.mark.parametrize("mode", ["ideal", "real"])
def test_pv1_liquid_depletion_in_target(results: dict[str, float], mode: str) -> None:
    """docs/validation.md: PV-1 liquid depletion between 9 and 14 s (test: about 10 s)."""
    assert 9.0 <= results[f"pv1_{mode}"] <= 14.0


def test_real_tank_is_closer_to_the_pv1_test(results: dict[str, float]) -> None:
    """HRPC: the ideal-gas tank over-predicts the liquid phase. The real-fluid tank ends the
    liquid phase earlier, closer to the test's ~10 s, by at least 0.5 s."""
    assert results["pv1_real"] < results["pv1_ideal"] - 0.5
    assert abs(results["pv1_real"] - 10.0) < abs(results["pv1_ideal"] - 10.0)


@pytest.mark.parametrize("mode", ["ideal", "real"])
def test_ssrp_liquid_depletion_in_target(results: dict[str, float], mode: str) -> None:
    """docs/validation.md: SSRP liquid depletion between 10 and 15 s (11.2 s Karabeyoglu, 13.8 s
    HRPC), with the assumed 20 kg load."""
    assert 10.0 <= results[f"ssrp_{mode}"] <= 15.0
