"""ACS thruster burn profile against the USU thesis (Tables 4.1, 4.2; eqs 4.1-4.15)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid_sitl.models import acs_thruster as acs
from hybrid_sitl.models.errors import ParameterError

P = acs.ThrusterParams()
PA_TEST = 15.54e3      # Table 4.2 ambient of the vacuum test cell


def test_steady_state_matches_table_4_2():
    """Table 4.2: exit mass flow 11.11 g/s, Isp 274.78 s, thrust 30.12 N (section 6.1).
    Ours: 11.03 g/s (-0.7 %), Isp 276.1 s (+0.5 %), 29.86 N (-0.9 %); tolerance 2 %."""
    out = acs.output(P.steady_chamber_pressure_pa, PA_TEST, P.steady_chamber_pressure_pa, P)
    assert out.choked
    assert out.mass_flow_kg_s == pytest.approx(11.11e-3, rel=0.02)
    assert out.thrust_n / (out.mass_flow_kg_s * acs.G0_M_S2) == pytest.approx(274.78, rel=0.02)
    assert out.thrust_n == pytest.approx(30.12, rel=0.02)


def test_decay_is_the_overdamped_step_response():
    zeta, wn = 1.7025, 31.12
    assert acs.decay_factor(0.0, zeta, wn) == 1.0
    t = np.linspace(0.0, 0.5, 501)
    f = np.array([acs.decay_factor(x, zeta, wn) for x in t])
    assert np.all(np.diff(f) <= 1e-15) and f[-1] < 0.02
    # Slope zero at t = 0 (second-order step response): f(h) = 1 - O(h^2).
    h = 1e-5
    assert 0 < (1 - acs.decay_factor(h, zeta, wn)) / h < wn ** 2 * h
    # Closed form with the two real poles -zeta wn +/- wn sqrt(zeta^2 - 1).
    s = math.sqrt(zeta ** 2 - 1)
    p1, p2 = -zeta * wn + s * wn, -zeta * wn - s * wn
    x = 0.07
    expect = (p2 * math.exp(p1 * x) - p1 * math.exp(p2 * x)) / (p2 - p1)
    assert acs.decay_factor(x, zeta, wn) == pytest.approx(expect, rel=1e-12)


def test_modified_attenuation_13_ms():
    """Section 6.1.1: zeta 1.25, wn 500 rad/s 'produced a 13-ms time constant'; our eq. 4.5
    falls to 5 % of the step in 13.1 ms (read as the settling time; tolerance 1 ms)."""
    t = np.linspace(0, 0.03, 30001)
    f = np.array([acs.decay_factor(x, 1.25, 500.0) for x in t])
    assert t[np.argmax(f < 0.05)] == pytest.approx(0.013, abs=1e-3)


def test_shutdown_chokes_then_unchokes_and_ends_at_ambient():
    st = acs.command(acs.ThrusterState(), True, 0.0, 101325.0, P)
    assert acs.chamber_pressure_pa(st, 0.5, 101325.0) == P.steady_chamber_pressure_pa
    st = acs.command(st, False, 1.0, 101325.0, P)
    choked, thrusts = [], []
    for t in np.linspace(1.0, 2.0, 1001):
        p0 = acs.chamber_pressure_pa(st, t, 101325.0)
        o = acs.output(p0, 101325.0, st.steady_pressure_pa, P)
        choked.append(o.choked)
        thrusts.append(o.thrust_n)
    thrusts = np.array(thrusts)
    assert choked[0] and not choked[-1]
    assert thrusts[0] == pytest.approx(acs.output(P.steady_chamber_pressure_pa, 101325.0,
                                                  P.steady_chamber_pressure_pa, P).thrust_n)
    assert np.all(thrusts >= 0.0) and np.all(thrusts <= thrusts[0] + 1e-9)
    assert np.all(np.diff(thrusts[np.array(choked)]) <= 1e-9)      # falls while choked
    assert thrusts[-1] < 0.05


def test_per_burn_variability_stays_in_bounds():
    p = acs.ThrusterParams(steady_chamber_pressure_uncertainty_pa=29.09e3,
                           damping_ratio_uncertainty=0.1382,
                           natural_frequency_uncertainty_rad_s=0.858)
    rng = np.random.default_rng(1)
    draws = [acs.command(acs.ThrusterState(), True, 0.0, 0.0, p, rng) for _ in range(200)]
    pss = np.array([d.steady_pressure_pa for d in draws])
    assert pss.min() >= 1300.47e3 - 29.09e3 and pss.max() <= 1300.47e3 + 29.09e3
    assert pss.std() > 10e3
    z = np.array([d.damping_ratio for d in draws])
    assert z.min() >= 1.5643 - 1e-12 and z.max() <= 1.8407 + 1e-12


def test_thrust_scale_and_bad_input():
    half = acs.ThrusterParams(thrust_scale=0.5)
    full = acs.output(1300.47e3, 0.0, 1300.47e3, P).thrust_n
    assert acs.output(1300.47e3, 0.0, 1300.47e3, half).thrust_n == pytest.approx(0.5 * full)
    with pytest.raises(ParameterError):
        acs.ThrusterParams(damping_ratio=0.9)
    with pytest.raises(ParameterError):
        acs.ThrusterParams(throat_diameter_m=0.0)
