"""Grain geometry, regression law (HRPC eqs 13-14, 18) and bad input."""

from __future__ import annotations

import math

import pytest

from hybrid_sitl.models import grain as g
from hybrid_sitl.models.errors import ParameterError

PHOENIX = {"length_m": 0.4, "outer_diameter_m": 0.156, "port_diameter_m": 0.05,
           "density_kg_m3": 930.0, "regression_a": 0.155e-3, "regression_n": 0.5}


def test_single_port_regression_matches_power_law():
    p = g.GrainParams(**PHOENIX)
    r = g.regression_rate_m_s(p, 0.025, 2.0)
    g_ox = 2.0 / (math.pi * 0.025 ** 2)
    assert r == pytest.approx(0.155e-3 * g_ox ** 0.5, rel=1e-12)
    # n = 0.5 and one port: m_f = 2 pi R L rho a (m_ox / pi R^2)^0.5 is independent of R.
    mf1 = g.fuel_mass_flow_kg_s(p, 0.025, r)
    mf2 = g.fuel_mass_flow_kg_s(p, 0.05, g.regression_rate_m_s(p, 0.05, 2.0))
    assert mf1 == pytest.approx(mf2, rel=1e-12)
    assert mf1 == pytest.approx(2 * math.pi * 0.4 * 930 * 0.155e-3 * math.sqrt(2 / math.pi),
                                rel=1e-12)


def test_axial_exponent_is_space_averaged():
    p = g.GrainParams(**{**PHOENIX, "regression_m": -0.2})
    r = g.regression_rate_m_s(p, 0.025, 2.0)
    g_ox = 2.0 / (math.pi * 0.025 ** 2)
    assert r == pytest.approx(0.155e-3 * g_ox ** 0.5 * 0.4 ** -0.2 / 0.8, rel=1e-12)


def test_total_flux_solves_the_implicit_law():
    p = g.GrainParams(**{**PHOENIX, "flux": "total"})
    r = g.regression_rate_m_s(p, 0.025, 2.0)
    mf = g.fuel_mass_flow_kg_s(p, 0.025, r)
    g_t = (2.0 + 0.5 * mf) / g.port_area_m2(p, 0.025)
    assert r == pytest.approx(0.155e-3 * g_t ** 0.5, rel=1e-10)
    assert r > g.regression_rate_m_s(g.GrainParams(**PHOENIX), 0.025, 2.0)


def test_fuel_mass_is_density_times_volume():
    p = g.GrainParams(**PHOENIX)
    m0 = g.fuel_mass_kg(p, 0.025)
    m1 = g.fuel_mass_kg(p, 0.04)
    dv = math.pi * 0.4 * (0.04 ** 2 - 0.025 ** 2)
    assert m0 - m1 == pytest.approx(930.0 * dv, rel=1e-12)
    assert m0 == pytest.approx(930 * 0.4 * math.pi * (0.078 ** 2 - 0.025 ** 2), rel=1e-12)


def test_vt_seven_port_grain_web():
    """VT paper: 7 ports, R0 = 0.36356 m, web db0 = 0.27144 m; as 1 + 6 on a 2.54 m circle
    with OD 3.81 m all three walls (outer, neighbour, centre) equal db0."""
    p = g.GrainParams(length_m=30.237, outer_diameter_m=3.81, port_diameter_m=2 * 0.363557686863,
                      density_kg_m3=913.4, regression_a=3.045e-5, regression_n=0.6808,
                      port_count=7, port_ring_diameter_m=2.54, central_port=True)
    assert g.initial_web_m(p) == pytest.approx(0.271442313137, rel=1e-6)
    assert g.port_area_m2(p, 0.5) == pytest.approx(7 * math.pi * 0.25, rel=1e-12)
    assert g.burning_area_m2(p, 0.5) == pytest.approx(7 * 2 * math.pi * 0.5 * 30.237, rel=1e-12)
    assert g.regression_rate_m_s(p, g.burnout_port_radius_m(p), 3096.0) == 0.0


@pytest.mark.parametrize("change, param", [
    ({"port_diameter_m": 0.2}, "port_diameter_m"),                   # larger than the grain
    ({"port_diameter_m": -0.01}, "port_diameter_m"),
    ({"length_m": 0.0}, "length_m"),
    ({"outer_diameter_m": -1.0}, "outer_diameter_m"),
    ({"density_kg_m3": 0.0}, "density_kg_m3"),
    ({"port_count": 11}, "port_count"),
    ({"port_count": 4}, "port_ring_diameter_m"),                     # ring needed
    ({"port_count": 4, "port_ring_diameter_m": 0.13, "port_diameter_m": 0.03},
     "port_diameter_m"),                                              # pokes out of the OD
    ({"port_count": 6, "port_ring_diameter_m": 0.08, "port_diameter_m": 0.045},
     "port_diameter_m"),                                              # neighbours overlap
])
def test_bad_geometry_raises(change, param):
    with pytest.raises(ParameterError) as err:
        g.GrainParams(**{**PHOENIX, **change})
    assert err.value.param == param


def test_four_ports_that_fit_are_accepted():
    p = g.GrainParams(**{**PHOENIX, "port_count": 4, "port_ring_diameter_m": 0.08,
                         "port_diameter_m": 0.03})
    # limits: outer 0.078 - 0.04 = 0.038; neighbours 0.04 sin(pi/4) = 0.02828 -> web 0.01328
    assert g.initial_web_m(p) == pytest.approx(0.04 * math.sin(math.pi / 4) - 0.015, rel=1e-12)


def test_initial_fuel_mass_is_the_vt_papers_mf0():
    """initial_fuel_mass_kg: the VT grain (7 ports, L 30.24 m, R0 0.3636 m, db0 0.2714 m,
    913.4 kg/m^3) with the paper's mf0 = rho N L pi ((db0 + R0)^2 - db0^2) = 200161.6 kg
    (Appendix A) starts at mf0 and loses exactly the fuel burned, rho N pi L (R^2 - R0^2),
    so at burn-through 200161.6 - 164633.4 kg is left; the geometric grain's 234.6 t is the
    default. A mass below the burnable web is refused, naming the parameter."""
    rho, n, length, r0, db0 = 913.436110336788, 7, 30.2371738789983, 0.363557686863076, \
        0.271442313136924
    mf0 = rho * n * length * math.pi * ((db0 + r0) ** 2 - db0 ** 2)
    kw = dict(length_m=length, outer_diameter_m=3.81, port_diameter_m=2 * r0,
              density_kg_m3=rho, regression_a=3.045015375e-05, regression_n=0.680825577,
              port_count=7, port_ring_diameter_m=2.54, central_port=True)
    paper = g.GrainParams(**kw, initial_fuel_mass_kg=mf0)
    geometric = g.GrainParams(**kw)
    assert mf0 == pytest.approx(200161.6, abs=0.1)
    assert g.fuel_mass_kg(paper, r0) == pytest.approx(mf0, rel=1e-15)
    web = rho * n * length * math.pi * ((r0 + db0) ** 2 - r0 ** 2)
    r_end = g.burnout_port_radius_m(paper)
    assert r_end == pytest.approx(r0 + db0, rel=1e-12)
    assert g.fuel_mass_kg(paper, r_end) == pytest.approx(mf0 - web, rel=1e-12)
    assert g.fuel_mass_kg(geometric, r0) == pytest.approx(234.6e3, rel=1e-3)
    dm_paper = g.fuel_mass_kg(paper, 0.4) - g.fuel_mass_kg(paper, 0.5)
    dm_geom = g.fuel_mass_kg(geometric, 0.4) - g.fuel_mass_kg(geometric, 0.5)
    assert dm_paper == pytest.approx(dm_geom, rel=1e-12)
    with pytest.raises(ParameterError) as exc:
        g.GrainParams(**kw, initial_fuel_mass_kg=0.9 * web)
    assert exc.value.param == "initial_fuel_mass_kg"
