"""Tank models: initial equilibrium, fill temperature, conservation laws, bad loads."""

from __future__ import annotations

import pytest

from hybrid_sitl.models import tank_ideal as ti
from hybrid_sitl.models import tank_real as tr
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.integrator import rk4_step
from hybrid_sitl.models.n2o_properties import (
    HELIUM_MOLAR_MASS_KG_MOL,
    RU_J_MOL_K,
    perry_liquid_molar_volume_m3_mol,
    perry_vapour_pressure_pa,
    saturation_table,
)
from hybrid_sitl.models.tank_common import Phase, TankOutflow, TankParams

PV1 = TankParams(volume_m3=0.043, n2o_mass_kg=20.8, helium_mass_kg=0.022, temperature_k=293.15,
                 wall_mass_kg=12.0)


def test_ideal_initial_split_satisfies_eqs_6_7_11() -> None:
    """P* V_g = n_v Ru T (eq. 6), V_T = V_g + n_l V_l (eq. 7), P_T = P* + n_He Ru T / V_g."""
    s = ti.initial_state(PV1)
    t = PV1.temperature_k
    v_g = PV1.volume_m3 - s.liquid_mol * perry_liquid_molar_volume_m3_mol(t)
    assert perry_vapour_pressure_pa(t) * v_g == pytest.approx(s.vapour_mol * RU_J_MOL_K * t,
                                                              rel=1e-12)
    pr = ti.properties(s, PV1)
    n_he = 0.022 / HELIUM_MOLAR_MASS_KG_MOL
    assert pr.pressure_pa == pytest.approx(perry_vapour_pressure_pa(t)
                                           + n_he * RU_J_MOL_K * t / v_g, rel=1e-12)
    assert pr.liquid_mass_kg + pr.vapour_mass_kg == pytest.approx(20.8, rel=1e-12)


@pytest.mark.parametrize("model", [ti, tr])
def test_fill_temperature_reaches_the_requested_pressure(model: object) -> None:
    """The PV-1 load (20.8 kg N2O, 22 g He, 43 L) at its fill temperature is at 65 bar
    (1e-6) and the temperature lies between 296 and 301 K (N2O alone at 65 bar would need
    304.5 K: the helium supplies 6-8 bar)."""
    t = model.fill_temperature_k(PV1, 65e5)
    s = model.initial_state(TankParams(0.043, 20.8, 0.022, t, 12.0))
    pr = model.properties(s, TankParams(0.043, 20.8, 0.022, t, 12.0))
    assert pr.pressure_pa == pytest.approx(65e5, rel=1e-6)
    assert 296.0 < t < 301.0
    assert 6e5 < pr.helium_partial_pressure_pa < 9e5


def test_ideal_derivative_keeps_the_volume_constraint_and_mass() -> None:
    """Along an RK4 blowdown at 2 kg/s the eq. 6-7 constraint P*(V_T - n_l V_l) = n_v Ru T
    holds to 1e-6 relative after 5 s, and n_l + n_v + n_out is conserved to 1e-12."""
    s = ti.initial_state(PV1)
    n0 = s.liquid_mol + s.vapour_mol

    def f(t: float, x: ti.IdealTankState) -> ti.IdealTankRate:
        return ti.derivative(t, x, TankOutflow(2.0), PV1)

    for i in range(1000):
        s = rk4_step(f, i * 0.005, s, 0.005)
    t = s.temperature_k
    lhs = perry_vapour_pressure_pa(t) * (PV1.volume_m3
                                         - s.liquid_mol * perry_liquid_molar_volume_m3_mol(t))
    assert lhs == pytest.approx(s.vapour_mol * RU_J_MOL_K * t, rel=1e-6)
    assert s.liquid_mol + s.vapour_mol + s.n2o_out_mol == pytest.approx(n0, rel=1e-12)
    assert t < PV1.temperature_k - 1.0   # evaporative cooling


def test_real_temperature_solve_round_trip() -> None:
    """initial_state builds U from T; properties solves T back from (m, U) to 1e-6 K, and the
    split fills the tank: m_l / rho_l + m_v / rho_v = V_T to 1e-9."""
    for t in (250.0, 285.0, 300.0):
        p = TankParams(0.043, 20.8, 0.022, t, 12.0)
        s = tr.initial_state(p)
        pr = tr.properties(tr.with_hint(s, t + 3.0), p)
        assert pr.temperature_k == pytest.approx(t, abs=1e-6)
        sat = saturation_table().at(t)
        vol = pr.liquid_mass_kg / sat.liquid_density_kg_m3 + pr.vapour_mass_kg \
            / sat.vapour_density_kg_m3
        assert vol == pytest.approx(0.043, rel=1e-9)
        assert pr.pressure_pa == pytest.approx(sat.pressure_pa + pr.helium_partial_pressure_pa,
                                               rel=1e-12)


def test_real_energy_balance_liquid_outflow() -> None:
    """dU/dt = -mdot (u_l + P_T / rho_l) (eq. 9 with the liquid leaving) and dm/dt = -mdot."""
    s = tr.initial_state(PV1)
    pr = tr.properties(s, PV1)
    r = tr.derivative(0.0, s, TankOutflow(1.5), PV1)
    sat = saturation_table().at(pr.temperature_k)
    h = sat.liquid_energy_j_kg + pr.pressure_pa / sat.liquid_density_kg_m3
    assert r.energy_w == pytest.approx(-1.5 * h, rel=1e-12)
    assert r.n2o_kg_s == -1.5 and r.n2o_out_kg_s == 1.5 and r.helium_kg_s == 0.0


@pytest.mark.parametrize("model", [ti, tr])
def test_overfilled_tank_is_rejected(model: object) -> None:
    """40 kg of liquid N2O (about 0.052 m3 at 293 K) cannot fit in 43 L."""
    with pytest.raises(ParameterError, match="overfilled") as exc:
        model.initial_state(TankParams(0.043, 40.0, 0.022, 293.15))
    assert exc.value.param == "n2o_mass_kg"


@pytest.mark.parametrize("bad", [dict(temperature_k=310.0), dict(temperature_k=320.0),
                                 dict(volume_m3=0.0), dict(volume_m3=-1.0),
                                 dict(n2o_mass_kg=0.0), dict(helium_mass_kg=-0.1),
                                 dict(wall_mass_kg=-1.0), dict(temperature_k=150.0)])
def test_bad_tank_parameters(bad: dict) -> None:
    """Above the critical point (309.52 K), non-positive dimensions: ParameterError naming
    the parameter and the allowed range."""
    with pytest.raises(ParameterError) as exc:
        TankParams(**bad)
    assert exc.value.param == next(iter(bad))
    assert "must" in exc.value.allowed


def test_fill_pressure_out_of_reach() -> None:
    """A fill pressure above what the load can reach below T_c is a ParameterError."""
    with pytest.raises(ParameterError) as exc:
        tr.fill_temperature_k(PV1, 200e5)
    assert exc.value.param == "fill_pressure_pa"


def test_phase_of_a_vapour_only_load() -> None:
    """0.5 kg in 43 L at 280 K is below the saturated vapour density (about 110 kg/m3): no
    liquid, both models report VAPOUR with the whole load as vapour."""
    p = TankParams(0.043, 0.5, 0.0, 280.0)
    for model in (ti, tr):
        pr = model.properties(model.initial_state(p), p)
        assert pr.phase is Phase.VAPOUR
        assert pr.vapour_mass_kg == pytest.approx(0.5, rel=1e-9)
        assert pr.liquid_mass_kg == 0.0


@pytest.mark.parametrize("m_kg,e_j_kg", [(20.0, 250e3), (10.0, 300e3), (3.0, 330e3),
                                         (2.0, 390e3), (1.0, 410e3)])
def test_real_state_solve_matches_a_coolprop_flash(m_kg: float, e_j_kg: float) -> None:
    """Without helium or wall the real tank is N2O at (rho = m/V, u = U/m): its temperature,
    pressure and quality must equal CoolProp's own (rho, u) flash, two-phase and superheated
    (T within 0.01 K, P within 0.1 %, liquid mass within 0.5 % of the load)."""
    cp = pytest.importorskip("CoolProp.CoolProp")
    p = TankParams(0.043, m_kg, 0.0, 290.0, 0.0)
    s = tr.RealTankState(m_kg, 0.0, m_kg * e_j_kg, temperature_hint_k=280.0)
    pr = tr.properties(s, p)
    rho = m_kg / 0.043
    t_ref = cp.PropsSI("T", "Dmass", rho, "Umass", e_j_kg, "NitrousOxide")
    p_ref = cp.PropsSI("P", "Dmass", rho, "Umass", e_j_kg, "NitrousOxide")
    q_ref = cp.PropsSI("Q", "Dmass", rho, "Umass", e_j_kg, "NitrousOxide")
    assert pr.temperature_k == pytest.approx(t_ref, abs=0.01)
    assert pr.pressure_pa == pytest.approx(p_ref, rel=1e-3)
    liquid_ref = (1.0 - q_ref) * m_kg if 0.0 <= q_ref <= 1.0 else 0.0
    assert pr.liquid_mass_kg == pytest.approx(liquid_ref, abs=0.005 * m_kg)
