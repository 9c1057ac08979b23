"""N2O properties: the CoolProp table against CoolProp, Perry's correlations against CoolProp."""

from __future__ import annotations

import numpy as np
import pytest

from hybrid_sitl.models import n2o_properties as n2o

CP = pytest.importorskip("CoolProp.CoolProp")


def _coolprop(prop: str, t: np.ndarray, q: float) -> np.ndarray:
    return CP.PropsSI(prop, "T", t, "Q", np.full_like(t, q), "NitrousOxide")


def test_table_matches_coolprop_off_grid() -> None:
    """Interpolated table vs direct CoolProp at 400 off-grid temperatures, 185-309 K.

    Tolerance: 1e-4 relative below 305 K, 2e-3 in the last 4 K below the critical point
    (the saturation curves steepen there; the grid is 0.02 K).
    """
    tab = n2o.saturation_table()
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(185.0, 309.3, 400))
    pairs = [("pressure_pa", "P", 0), ("liquid_density_kg_m3", "D", 0),
             ("vapour_density_kg_m3", "D", 1), ("liquid_enthalpy_j_kg", "H", 0),
             ("vapour_enthalpy_j_kg", "H", 1), ("liquid_entropy_j_kg_k", "S", 0),
             ("vapour_energy_j_kg", "U", 1)]
    for name, prop, q in pairs:
        ours = tab.column(name, t)
        ref = _coolprop(prop, t, q)
        rel = np.abs(ours / ref - 1.0)
        assert rel[t < 305.0].max() < 1e-4, name
        assert rel.max() < 2e-3, name


def test_table_scalar_row_equals_vector_column() -> None:
    """``row``/``values`` (scalar fast paths) agree with ``column`` (np.interp) to 1e-12."""
    tab = n2o.saturation_table()
    for t in (190.123, 250.0, 293.15, 308.77):
        row = tab.row(t)
        vals = tab.values(t, (n2o.P, n2o.RHO_L, n2o.U_V))
        assert row[n2o.P] == pytest.approx(float(tab.column("pressure_pa", t)), rel=1e-12)
        assert vals[1] == pytest.approx(float(tab.column("liquid_density_kg_m3", t)), rel=1e-12)
        assert vals[2] == pytest.approx(float(tab.column("vapour_energy_j_kg", t)), rel=1e-12)


def test_perry_correlations_against_coolprop() -> None:
    """HRPC's Perry closures vs CoolProp (Lemmon & Span), measured worst case -> tolerance.

    vapour pressure 190-305 K: worst 5.1 % (227 K; 1.7 % at 293 K) -> 6 %; liquid density:
    0.6 % -> 1 %; heat of vaporisation 190-300 K: 0.9 % -> 1.5 %; ideal-gas cp 190-305 K:
    0.25 % -> 0.5 %; liquid cp inside Perry's range 185-200 K: 2.7 % -> 4 %.
    """
    t = np.linspace(190.0, 305.0, 47)
    mw = n2o.N2O_MOLAR_MASS_KG_MOL
    pv = np.array([n2o.perry_vapour_pressure_pa(x) for x in t])
    assert np.max(np.abs(pv / _coolprop("P", t, 0) - 1)) < 0.06
    rho = np.array([mw / n2o.perry_liquid_molar_volume_m3_mol(x) for x in t])
    assert np.max(np.abs(rho / _coolprop("D", t, 0) - 1)) < 0.01
    t3 = t[t <= 300.0]
    dh = np.array([n2o.perry_dhvap_j_mol(x) / mw for x in t3])
    assert np.max(np.abs(dh / (_coolprop("H", t3, 1) - _coolprop("H", t3, 0)) - 1)) < 0.015
    cp0 = np.array([n2o.perry_vapour_cp_j_mol_k(x) for x in t])
    ref0 = CP.PropsSI("Cp0molar", "T", t, "P", np.full_like(t, 1e5), "NitrousOxide")
    assert np.max(np.abs(cp0 / ref0 - 1)) < 0.005
    tl = np.linspace(185.0, 200.0, 7)
    cpl = np.array([n2o.perry_liquid_cp_j_mol_k(x) / mw for x in tl])
    assert np.max(np.abs(cpl / _coolprop("C", tl, 0) - 1)) < 0.04


def test_perry_liquid_cp_extrapolated_is_low_near_room_temperature() -> None:
    """Perry's liquid cp (listed for 182-200 K) used at 293 K, as HRPC does, is 35-45 % below
    the real saturated-liquid cp (CoolProp 3.20 kJ/(kg K), Perry 1.90): a known bias in the
    heat capacity the ideal model gives the liquid (documented, not hidden)."""
    ours = n2o.perry_liquid_cp_j_mol_k(293.15) / n2o.N2O_MOLAR_MASS_KG_MOL
    ref = float(CP.PropsSI("C", "T", 293.15, "Q", 0, "NitrousOxide"))
    assert 0.35 < 1 - ours / ref < 0.45


def test_perry_slopes_match_finite_differences() -> None:
    """dP*/dT and dV_l/dT (analytic) vs central differences, 1e-6 relative."""
    for t in (200.0, 260.0, 295.0):
        h = 1e-3
        fd = (n2o.perry_vapour_pressure_pa(t + h) - n2o.perry_vapour_pressure_pa(t - h)) / 2 / h
        assert n2o.perry_dpvap_dt_pa_k(t) == pytest.approx(fd, rel=1e-6)
        fd = (n2o.perry_liquid_molar_volume_m3_mol(t + h)
              - n2o.perry_liquid_molar_volume_m3_mol(t - h)) / 2 / h
        assert n2o.perry_liquid_molar_volume_slope_m3_mol_k(t) == pytest.approx(fd, rel=1e-6)


def test_aluminium_energy_is_integral_of_cp() -> None:
    """u_T(T2) - u_T(T1) = integral of cp (trapezoid, 1e-9), cp(300 K) = 897 J/(kg K) +-1 %."""
    t = np.linspace(250.0, 300.0, 2001)
    cp = np.array([n2o.aluminium_cp_j_kg_k(x) for x in t])
    integral = float(np.sum(0.5 * (cp[1:] + cp[:-1]) * np.diff(t)))
    du = n2o.aluminium_energy_j_kg(300.0) - n2o.aluminium_energy_j_kg(250.0)
    assert du == pytest.approx(integral, rel=1e-9)
    assert n2o.aluminium_cp_j_kg_k(300.0) == pytest.approx(897.0, rel=0.01)


def test_vapour_table_matches_coolprop_in_the_superheated_region() -> None:
    """models/n2o_vapour (bilinear in u and z = p / (rho T), 0.5 K x 1 kg/m^3) against a
    direct CoolProp (rho, T) state at 2000 random superheated states up to 40 K above the
    dew line, 1-300 kg/m^3: u and p within 5e-5 relative (measured 1.2e-5 and 1.7e-5), h =
    u + p / rho within 5e-5, and du/dT the cell's slope of u (a Newton on T converges)."""
    from hybrid_sitl.models import n2o_vapour

    tab = n2o_vapour.vapour_table()
    st = CP.AbstractState("HEOS", "NitrousOxide")
    rng = np.random.default_rng(11)
    sat = n2o.saturation_table()
    checked = 0
    while checked < 2000:
        rho = rng.uniform(1.0, 300.0)
        t_dew = sat.temperature_at_vapour_density(rho)
        if t_dew >= sat.t_max_k:          # above the critical density: no dew line
            continue
        t = rng.uniform(t_dew + 0.01, min(t_dew + 40.0, 329.0))
        st.update(CP.DmassT_INPUTS, rho, t)
        u, du, p, h = n2o_vapour.vapour_state(t, rho)
        assert u == pytest.approx(st.umass(), rel=5e-5)
        assert p == pytest.approx(st.p(), rel=5e-5)
        assert h == pytest.approx(st.hmass(), rel=5e-5)
        u2 = tab.state(t + 1e-6, rho)[0]
        assert (u2 - u) / 1e-6 == pytest.approx(du, rel=1e-4)
        checked += 1


def test_vapour_state_outside_the_table_is_coolprop() -> None:
    """Above 330 K the table ends: vapour_state asks CoolProp itself (1e-12)."""
    from hybrid_sitl.models import n2o_vapour

    assert not n2o_vapour.vapour_table().contains(340.0, 50.0)
    u, du, p, h = n2o_vapour.vapour_state(340.0, 50.0)
    st = CP.AbstractState("HEOS", "NitrousOxide")
    st.update(CP.DmassT_INPUTS, 50.0, 340.0)
    assert (u, du, p, h) == pytest.approx((st.umass(), st.cvmass(), st.p(), st.hmass()),
                                          rel=1e-12)


def test_dew_point_inverse_matches_np_interp() -> None:
    """temperature_at_vapour_density (bisect on the vapour-density column) equals the
    np.interp inverse it replaced, clamped at both ends, to 1e-12 K."""
    tab = n2o.saturation_table()
    for rho in (0.01, 1.0, 4.5, 57.3, 158.0, 300.0, 1e4):
        ref = float(np.interp(rho, tab.columns[n2o.RHO_V], tab.temperature_k))
        assert tab.temperature_at_vapour_density(rho) == pytest.approx(ref, abs=1e-12)
