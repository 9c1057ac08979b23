"""Isentropic nozzle relations against textbook values; regimes; HRPC eq. 23."""

from __future__ import annotations

import math

import pytest

from hybrid_sitl.models import nozzle as nz


@pytest.mark.parametrize("mach, ratio", [(2.0, 1.6875), (3.0, 4.2346), (0.5, 1.3398)])
def test_area_mach_textbook_k14(mach, ratio):
    """Anderson, Modern Compressible Flow, Table A.1 (k = 1.4), 4 significant figures."""
    assert nz.area_ratio(mach, 1.4) == pytest.approx(ratio, abs=1e-4)
    assert nz.mach_from_area_ratio(ratio, 1.4, mach > 1) == pytest.approx(mach, abs=2e-4)


def test_pressure_ratio_textbook_k14():
    assert nz.pressure_ratio(2.0, 1.4) == pytest.approx(0.12780, abs=1e-5)
    assert nz.mach_from_pressure_ratio(0.12780, 1.4) == pytest.approx(2.0, abs=1e-4)


def test_critical_ratios_k14_eps_1p6875():
    """eps = 1.6875 at k = 1.4: M_sup 2, p/p0 0.1278, normal shock p2/p1 = 4.5 at M 2."""
    r1, r2, r3 = nz.critical_pressure_ratios(1.6875, 1.4)
    assert r3 == pytest.approx(0.12780, abs=1e-5)
    assert r2 == pytest.approx(0.12780 * 4.5, abs=1e-4)
    m_sub = nz.mach_from_area_ratio(1.6875, 1.4, False)
    assert r1 == pytest.approx(nz.pressure_ratio(m_sub, 1.4), rel=1e-12)
    assert 0.9 < r1 < 1.0 and r3 < r2 < r1


def test_ideal_cf_matches_independent_form():
    """CF_mom = Gamma M_e sqrt(k / (1 + (k-1)/2 M_e^2)) from m_dot u_e / (pc A_t)."""
    k, m_e = 1.2, 3.0
    pe = nz.pressure_ratio(m_e, k)
    gam = math.sqrt(k) * (2 / (k + 1)) ** ((k + 1) / (2 * (k - 1)))
    expected = gam * m_e * math.sqrt(k / (1 + 0.5 * (k - 1) * m_e ** 2))
    assert nz.ideal_momentum_cf(k, pe) == pytest.approx(expected, rel=1e-12)
    # Sutton Fig. 3-6 reading: k = 1.2 infinite expansion CF -> 2.246 (closed form).
    lim = math.sqrt(2 * k * k / (k - 1) * (2 / (k + 1)) ** ((k + 1) / (k - 1)))
    assert nz.ideal_momentum_cf(k, 0.0) == pytest.approx(lim, rel=1e-12)
    assert lim == pytest.approx(2.2456, abs=1e-3)


def _params(eps=6.0, lam=1.0):
    return nz.NozzleParams(throat_diameter_m=0.03, expansion_ratio=eps, divergence_factor=lam,
                           cf_model="ideal")


def test_regimes_follow_the_critical_points_and_are_continuous():
    p = _params()
    k, cstar, pc = 1.2, 1500.0, 30e5
    r1, r2, r3 = nz.critical_pressure_ratios(6.0, 1.2)
    assert nz.evaluate(p, pc, 0.5 * r3 * pc, k, cstar).regime == nz.REGIME_SUPERSONIC
    assert nz.evaluate(p, pc, 0.5 * (r1 + r2) * pc, k, cstar).regime == \
        nz.REGIME_SHOCK_IN_NOZZLE
    assert nz.evaluate(p, pc, 0.5 * (r1 + 1) * pc, k, cstar).regime == nz.REGIME_SUBSONIC
    assert nz.evaluate(p, pc, pc, k, cstar).regime == nz.REGIME_NO_FLOW
    # Thrust continuous across the second and first critical points (normal-shock momentum
    # balance; shock at the throat), to 1e-6.
    for r in (r2, r1):
        below = nz.evaluate(p, pc, r * pc * (1 - 1e-9), k, cstar)
        above = nz.evaluate(p, pc, r * pc * (1 + 1e-9), k, cstar)
        assert below.regime != above.regime
        assert above.thrust_n == pytest.approx(below.thrust_n, rel=1e-6)
        assert above.mass_flow_kg_s == pytest.approx(below.mass_flow_kg_s, rel=1e-6)


def test_subsonic_flow_is_below_choked():
    p = _params()
    res = nz.evaluate(p, 1.002e5, 1.0e5, 1.2, 1500.0)      # r1 = 0.9944 at eps 6
    assert res.regime == nz.REGIME_SUBSONIC
    assert 0 < res.mass_flow_kg_s < 0.9 * 1.002e5 * p.throat_area_m2 / 1500.0
    assert res.exit_pressure_pa == 1.0e5


def test_hrpc_eq23_pressure_term_and_divergence():
    """CF = lambda CF_mom + (pe - pa)/pc eps with CEA's CF and pe/pc."""
    p = nz.NozzleParams(throat_diameter_m=0.0298, expansion_ratio=5.99, divergence_factor=0.985)
    pc, pa = 36.8e5, 1.0132e5
    res = nz.evaluate(p, pc, pa, 1.15, 1450.0, cf_optimum=1.53, exit_pressure_ratio=0.0245)
    cf = 0.985 * 1.53 + (0.0245 - pa / pc) * 5.99
    assert res.thrust_coefficient == pytest.approx(cf, rel=1e-12)
    assert res.thrust_n == pytest.approx(cf * pc * p.throat_area_m2, rel=1e-12)
    assert res.mass_flow_kg_s == pytest.approx(pc * p.throat_area_m2 / 1450.0, rel=1e-12)
    assert res.exit_pressure_pa == pytest.approx(0.0245 * pc, rel=1e-12)


def test_vt_cf_with_ambient_pressure():
    """VT paper CF(k, P2/P1, P3) with eps = A2/At = 12.7187/1.6475 at sea level and vacuum."""
    eps = 12.7187487741184 / 1.64750631789099
    p = nz.NozzleParams(throat_diameter_m=math.sqrt(4 * 1.64750631789099 / math.pi),
                        expansion_ratio=eps, cf_model="ideal")
    k, pc = 1.152, 50e5
    m2 = nz.mach_from_area_ratio(eps, k, True)
    p2 = pc * nz.pressure_ratio(m2, k)
    for p3 in (101325.0, 0.0):
        cf = math.sqrt(2 * k * k / (k - 1) * (2 / (k + 1)) ** ((k + 1) / (k - 1))
                       * (1 - (p2 / pc) ** ((k - 1) / k))) + (p2 - p3) / pc * eps
        assert nz.evaluate(p, pc, p3, k, 1800.0).thrust_coefficient == pytest.approx(cf,
                                                                                     rel=1e-9)


def test_area_mach_newton_matches_a_bracketed_solve():
    """The Newton solution of the area-Mach relation (warm-started from the last root)
    against scipy's brentq on ln(A/A*) - ln(eps) over eps 1.01-300, k 1.1-1.67, both
    branches: within 1e-12 relative."""
    brentq = pytest.importorskip("scipy.optimize").brentq
    import random
    rng = random.Random(5)
    for _ in range(400):
        eps, k, sup = rng.uniform(1.01, 300.0), rng.uniform(1.1, 1.67), rng.random() < 0.5
        got = nz.mach_from_area_ratio.__wrapped__(eps, k, sup)

        def f(m, k=k, eps=eps):
            return math.log(nz.area_ratio(m, k)) - math.log(eps)
        ref = brentq(f, 1 + 1e-12, 200.0, xtol=1e-14, rtol=1e-15) if sup \
            else brentq(f, 1e-12, 1 - 1e-12, xtol=1e-16, rtol=1e-15)
        assert got == pytest.approx(ref, rel=1e-12)


def test_interpolated_critical_ratios_match_the_solved_ones():
    """critical_table(eps).at(k) (linear on a 2.5e-4 grid in k) against the relations
    solved at k, eps 5.99, 2000 values of k in 1.06-1.69: r1, r2, r3 and the exit Mach
    within 1e-7 relative; outside the grid (k 1.8) the relations are solved exactly."""
    import random
    rng = random.Random(2)
    tab = nz.critical_table(5.99)
    for _ in range(2000):
        k = rng.uniform(1.06, 1.69)
        got, ref = tab.at(k), nz._critical(5.99, k)
        assert got == pytest.approx(ref, rel=1e-7)
    assert tab.at(1.8) == pytest.approx(nz._critical(5.99, 1.8), rel=1e-13)
    assert nz.critical_pressure_ratios(5.99, 1.2) == pytest.approx(nz._critical(5.99, 1.2)[:3],
                                                                   rel=1e-13)
