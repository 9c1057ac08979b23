"""Injector: SPI, HEM and Dyer against hand calculations; no backflow; gas orifice; sizing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid_sitl.models import injector as inj
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.n2o_properties import saturation_table

CP = pytest.importorskip("CoolProp.CoolProp")
SSRP = inj.InjectorParams("spi", 15, 0.002, 0.8, 8e5)


def _hem_coolprop(t1: float, p2: float) -> float:
    """Independent HEM flux: CoolProp (P, s) flash of the saturated liquid at T1."""
    s1 = CP.PropsSI("S", "T", t1, "Q", 0, "NitrousOxide")
    h1 = CP.PropsSI("H", "T", t1, "Q", 0, "NitrousOxide")
    h2 = CP.PropsSI("H", "P", p2, "S", s1, "NitrousOxide")
    d2 = CP.PropsSI("D", "P", p2, "S", s1, "NitrousOxide")
    return d2 * math.sqrt(2.0 * (h1 - h2))


def test_spi_hand_calculation() -> None:
    """SSRP injector: 15 x 2 mm, Cd 0.8 -> CdA = 3.7699e-5 m2; P_T 50 bar, loss 8 bar,
    Pc 31 bar, rho 785 kg/m3: mdot = CdA sqrt(2 * 785 * 11e5) = 1.5667 kg/s (1e-12)."""
    cda = 0.8 * 15 * math.pi * 0.001 ** 2
    expected = cda * math.sqrt(2 * 785.0 * 11e5)
    got = inj.liquid_mass_flow(SSRP, 50e5, 293.15, 785.0, 50e5, 31e5)
    assert got == pytest.approx(expected, rel=1e-12)
    assert got == pytest.approx(1.5667, rel=1e-4)


@pytest.mark.parametrize("t1,p2", [(290.0, 30e5), (280.0, 20e5), (293.15, 40e5)])
def test_hem_against_coolprop_flash(t1: float, p2: float) -> None:
    """HEM flux at P_1 = P_sat(T1) against a direct CoolProp isentropic flash, maximised over
    P_2 >= the downstream pressure by brute force on 400 points; 0.5 % (table + grid)."""
    psat = CP.PropsSI("P", "T", t1, "Q", 0, "NitrousOxide")
    grid = np.linspace(p2, psat * 0.9999, 400)
    ref = max(_hem_coolprop(t1, x) for x in grid)
    ours = inj.hem_mass_flux(t1, psat, p2)
    assert ours == pytest.approx(ref, rel=5e-3)


def test_hem_without_flashing_is_spi() -> None:
    """Downstream above the vapour pressure: the liquid never flashes, HEM = SPI (1e-12)."""
    sat = saturation_table().at(280.0)
    g = inj.hem_mass_flux(280.0, sat.pressure_pa + 20e5, sat.pressure_pa + 5e5)
    rho1 = sat.liquid_density_kg_m3
    assert g == pytest.approx(math.sqrt(2 * rho1 * 15e5), rel=1e-12)


def test_dyer_blend_hand_calculation() -> None:
    """Dyer: k = sqrt((P1-P2)/(Pv-P2)), G = k/(1+k) G_SPI + 1/(1+k) G_HEM (with our HEM
    value, 1e-12) and the blend lies between HEM and SPI."""
    t1, rho = 290.0, 800.0
    pv = saturation_table().at(t1).pressure_pa
    p1, p2 = pv + 10e5, 30e5
    k = math.sqrt((p1 - p2) / (pv - p2))
    g_spi = math.sqrt(2 * rho * (p1 - p2))
    g_hem = inj.hem_mass_flux(t1, p1, p2)
    g = inj.dyer_mass_flux(t1, rho, p1, p2, pv)
    assert g == pytest.approx(k / (1 + k) * g_spi + 1 / (1 + k) * g_hem, rel=1e-12)
    assert g_hem < g < g_spi


def test_dyer_is_spi_when_vapour_pressure_below_chamber() -> None:
    """Pv <= P2: k -> infinity, the blend is pure SPI."""
    assert inj.dyer_mass_flux(250.0, 900.0, 40e5, 25e5, 20e5) == pytest.approx(
        math.sqrt(2 * 900.0 * 15e5), rel=1e-12)


@pytest.mark.parametrize("model", ["spi", "hem", "dyer"])
def test_no_backflow(model: str) -> None:
    """Chamber at or above the tank pressure minus the feed loss: exactly zero flow."""
    p = inj.InjectorParams(model, 15, 0.002, 0.8, 8e5)
    assert inj.liquid_mass_flow(p, 50e5, 293.15, 785.0, 50e5, 42e5) == 0.0
    assert inj.liquid_mass_flow(p, 50e5, 293.15, 785.0, 50e5, 60e5) == 0.0
    assert inj.gas_mass_flow(p, 50e5, 100.0, 1.3, 45e5) == 0.0
    assert inj.liquid_mass_flow(p, 50e5, 293.15, 785.0, 50e5, 41e5) > 0.0


def test_gas_orifice_choked_and_subsonic() -> None:
    """Choked: G = sqrt(g P rho (2/(g+1))^((g+1)/(g-1))) (1e-12); subsonic at P2/P1 = 0.9:
    the isentropic formula written out by hand."""
    g, p1, rho = 1.3, 40e5, 80.0
    choked = math.sqrt(g * p1 * rho * (2 / (g + 1)) ** ((g + 1) / (g - 1)))
    assert inj.gas_mass_flux(p1, rho, g, 1e5) == pytest.approx(choked, rel=1e-12)
    r = 0.9
    sub = math.sqrt(2 * g / (g - 1) * p1 * rho * (r ** (2 / g) - r ** ((g + 1) / g)))
    assert inj.gas_mass_flux(p1, rho, g, r * p1) == pytest.approx(sub, rel=1e-12)


def test_sizing_helper_inverts_spi() -> None:
    """size_injector_area then the SPI flow at the same drop gives the design flow back."""
    area = inj.size_injector_area(1.56, 18.2e5, 760.0, 0.6)
    d = inj.orifice_diameter_m(area, 12)
    p = inj.InjectorParams("spi", 12, d, 0.6, 10e5)
    assert p.area_m2 == pytest.approx(area, rel=1e-12)
    mdot = inj.liquid_mass_flow(p, 65e5, 298.0, 760.0, 57e5, 65e5 - 10e5 - 18.2e5)
    assert mdot == pytest.approx(1.56, rel=1e-12)


@pytest.mark.parametrize("bad,param", [(dict(orifice_count=0), "orifice_count"),
                                       (dict(orifice_diameter_m=0.0), "orifice_diameter_m"),
                                       (dict(discharge_coefficient=1.2),
                                        "discharge_coefficient"),
                                       (dict(feed_loss_pa=-1.0), "feed_loss_pa")])
def test_bad_injector_parameters(bad: dict, param: str) -> None:
    """Non-positive dimensions and out-of-range Cd: ParameterError naming the parameter."""
    with pytest.raises(ParameterError) as exc:
        inj.InjectorParams(**bad)
    assert exc.value.param == param


@pytest.mark.parametrize("law,model", [(inj.FlowLaw.LIQUID, "spi"), (inj.FlowLaw.LIQUID, "hem"),
                                       (inj.FlowLaw.LIQUID, "dyer"), (inj.FlowLaw.GAS, "spi")])
def test_upstream_flow_and_its_slope(law, model) -> None:
    """upstream_mass_flow (the one injector code of the feed and the motor): the flow equals
    liquid_mass_flow / gas_mass_flow for the same upstream (1e-12), scales with the valve
    opening, and its dmdot/dPc agrees with a central difference within 1e-3 of the flow's
    own scale m / (P_1 - Pc) (HEM is choked here: its slope is zero up to the 48-point
    search of the critical pressure)."""
    t = 290.0
    sat = saturation_table().at(t)
    p_t = sat.pressure_pa + 5e5
    up = inj.Upstream(law, model, SSRP.discharge_coefficient * SSRP.area_m2, p_t,
                      p_t - SSRP.feed_loss_pa, t, sat.liquid_density_kg_m3, sat.pressure_pa,
                      120.0, 1.25)
    p = inj.InjectorParams(model, 15, 0.002, 0.8, 8e5)
    for pc in (15e5, 30e5):
        m, slope = inj.upstream_mass_flow(up, pc, 1.0)
        ref = (inj.liquid_mass_flow(p, p_t, t, sat.liquid_density_kg_m3, sat.pressure_pa, pc)
               if law is inj.FlowLaw.LIQUID else inj.gas_mass_flow(p, p_t, 120.0, 1.25, pc))
        assert m == pytest.approx(ref, rel=1e-12) and m > 0.0
        assert inj.upstream_mass_flow(up, pc, 0.4)[0] == pytest.approx(0.4 * m, rel=1e-12)
        d = 1e3
        fd = (inj.upstream_mass_flow(up, pc + d, 1.0)[0]
              - inj.upstream_mass_flow(up, pc - d, 1.0)[0]) / (2 * d)
        scale = m / (up.upstream_pressure_pa - pc)
        assert abs(slope - fd) <= 1e-3 * scale
        assert slope <= 1e-3 * scale


def test_upstream_laws_without_flow() -> None:
    """NONE and a closed valve pass nothing; no backflow when Pc >= P_1; PRESCRIBED is the
    prescribed flow times the opening, independent of Pc (slope 0)."""
    up = inj.Upstream(inj.FlowLaw.LIQUID, "spi", 3e-5, 50e5, 42e5, 290.0, 780.0, 50e5)
    assert inj.upstream_mass_flow(up, 45e5, 1.0) == (0.0, 0.0)
    assert inj.upstream_mass_flow(up, 20e5, 0.0) == (0.0, 0.0)
    assert inj.upstream_mass_flow(inj.NO_FLOW, 1e5, 1.0) == (0.0, 0.0)
    pres = inj.Upstream(inj.FlowLaw.PRESCRIBED, prescribed_mass_flow_kg_s=3.0)
    assert inj.upstream_mass_flow(pres, 60e5, 0.5) == (1.5, 0.0)
