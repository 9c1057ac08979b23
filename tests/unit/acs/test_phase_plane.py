"""The phase-plane law and the body-axis errors against USU thesis chapter 3 (eqs 3.5-3.11)
and section 6.4's description of where the cases start."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid_sitl.models import phase_plane as pp
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.frames import euler_angles, quaternion_from_euler
from hybrid_sitl.models.rigid_body import quat_from_axis_angle, quat_multiply

DEG = math.pi / 180.0
# Table 2.1 pitch inertia, 27.25 cm arm, 1 s MTAT, tau 2.5 s, +/-3 deg (section 6.0).
IYY, ARM, T_MIN, TAU, THETA_TE = 14.787, 0.2725, 1.0, 2.5, 3.0 * DEG


def law(thrust_n: float) -> pp.AxisLaw:
    return pp.AxisLaw(TAU, THETA_TE, pp.envelope_rate_rad_s(thrust_n * ARM, IYY, T_MIN),
                      round(T_MIN * 1e9))


def test_envelope_height_eq_3_11() -> None:
    """omega_TE = N t_min / I_a: 1.51 N x 0.2725 m x 1 s / 14.787 kg m^2 = 1.594 deg/s."""
    assert pp.envelope_rate_rad_s(1.51 * ARM, IYY, 1.0) / DEG == pytest.approx(1.5944, abs=1e-4)


def test_switching_lines_pass_through_the_envelope_corners() -> None:
    """Eq. 3.10: slope -1/tau, the upper line through (theta_TE, omega_TE), the lower one
    through (-theta_TE, -omega_TE); the band is symmetric."""
    lw = law(7.53)
    up, lo = pp.switching_lines(THETA_TE, lw)
    assert up == pytest.approx(lw.rate_limit_rad_s, rel=1e-12)
    up, lo = pp.switching_lines(-THETA_TE, lw)
    assert lo == pytest.approx(-lw.rate_limit_rad_s, rel=1e-12)
    a, b = pp.switching_lines(0.1, lw), pp.switching_lines(0.2, lw)
    assert (b[0] - a[0]) / 0.1 == pytest.approx(-1.0 / TAU, rel=1e-9)
    assert a[0] - a[1] == pytest.approx(2.0 * (lw.rate_limit_rad_s + THETA_TE / TAU))


@pytest.mark.parametrize("thrust_n, outside", [(30.12, False), (15.06, False), (7.53, False),
                                               (1.51, True), (0.75, True)])
def test_where_the_cases_start(thrust_n: float, outside: bool) -> None:
    """Section 6.4: cases 1-3 start inside the band (coast first), case 4 outside (burns at
    once): zero angle error, rate error 5 deg/s (the pitch rate of eq. 6.1)."""
    st = pp.decide(0.0, 5.0 * DEG, 0, pp.COAST, law(thrust_n))
    assert (st.torque == -1) is outside
    assert st.torque in (0, -1)


def test_burn_lasts_at_least_the_minimum_activation_time() -> None:
    lw = law(1.51)
    st = pp.decide(0.0, -5.0 * DEG, 0, pp.COAST, lw)
    assert st == pp.AxisState(1, 0)
    # inside the band after 0.3 s: still on (MTAT not reached) ...
    assert pp.decide(0.0, 0.0, 300_000_000, st, lw) is st
    # ... at 1 s it stops, at the first tick that has burnt t_min
    assert pp.decide(0.0, 0.0, 999_999_999, st, lw) is st
    assert pp.decide(0.0, 0.0, 1_000_000_000, st, lw) == pp.COAST
    # still outside after t_min: it keeps burning, with its start time
    assert pp.decide(0.0, -5.0 * DEG, 1_500_000_000, st, lw) is st
    # above the upper line: the other direction
    t2 = 2_000_000_000
    assert pp.decide(0.0, 5.0 * DEG, t2, pp.COAST, lw) == pp.AxisState(-1, t2)


def test_law_rejects_non_positive_slope_and_envelope() -> None:
    for kw, name in ((dict(time_constant_s=0.0), "time_constant_s"),
                     (dict(angle_limit_rad=-0.1), "angle_limit_rad"),
                     (dict(rate_limit_rad_s=0.0), "rate_limit_rad_s")):
        args = dict(time_constant_s=TAU, angle_limit_rad=THETA_TE, rate_limit_rad_s=0.01,
                    min_on_ns=10**9) | kw
        with pytest.raises(ParameterError, match=name):
            pp.AxisLaw(**args)
    with pytest.raises(ParameterError, match="torque_nm"):
        pp.envelope_rate_rad_s(0.0, IYY, 1.0)


def test_euler_angles_round_trip_and_frames() -> None:
    rng = np.random.default_rng(3)
    for _ in range(50):
        b, e, a = rng.uniform(-3, 3), rng.uniform(-1.5, 1.5), rng.uniform(-3, 3)
        got = euler_angles(*quaternion_from_euler(b, e, a))
        assert np.allclose(got, (b, e, a), atol=1e-12)
    # nose east, level: the identity quaternion (ENU world, FLU body)
    assert np.allclose(quaternion_from_euler(0.0, 0.0, 90 * DEG), (1, 0, 0, 0), atol=1e-15)
    # arrays give the floats' values
    q = np.array([quaternion_from_euler(0.1 * i, 0.05 * i, 0.2 * i) for i in range(5)]).T
    arr = euler_angles(*q)
    for i in range(5):
        assert np.allclose([x[i] for x in arr], euler_angles(*map(float, q[:, i])))


@pytest.mark.parametrize("axis, index", [((0, 1, 0), 1), ((0, 0, 1), 2)])
def test_eq_3_5_is_the_rotation_about_the_body_axis(axis: tuple, index: int) -> None:
    """From a level target, a body turned by a about FLU y (z) has an eq. 3.5 error of a
    on that axis and none on the other: the FLU sign convention of the module."""
    target = np.array(quaternion_from_euler(0.0, 0.0, 40 * DEG))
    for a in (-0.5, -0.05, 0.02, 0.4):
        q = quat_multiply(target, quat_from_axis_angle(np.array(axis, float), a))
        err = pp.errors_euler(*euler_angles(*q), 0.0, 0.0, 40 * DEG)
        assert err[index] == pytest.approx(a, abs=1e-12)
        assert abs(err[3 - index]) < 1e-12 and abs(err[0]) < 1e-12


def test_eq_3_6_agrees_for_small_angles_and_diverges_for_large() -> None:
    """Fig. 3.3: both forms agree in the small-angle regime (to second order in the angles:
    eq. 3.6's roll row keeps dpsi sin(theta)) and part as the angle grows."""
    def both(d: float) -> tuple[np.ndarray, np.ndarray]:
        e = (0.3 * d, d, -0.7 * d)         # bank, elevation, azimuth perturbation
        return (np.array(pp.errors_euler(*e, 0.0, 0.0, 0.0)),
                np.array(pp.errors_small_angle(*e, 0.0, 0.0, 0.0)))
    d = 1 * DEG
    a, b = both(d)
    assert np.abs(a - b).max() < d * d
    assert np.abs(a - b)[1:].max() < 1e-7
    a, b = both(30 * DEG)
    assert np.abs(a - b).max() > 1.0 * DEG
