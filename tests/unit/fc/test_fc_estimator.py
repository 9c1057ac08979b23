"""Vertical Kalman filter and the barometric altitude relation (models/estimator.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid_sitl.models import earth
from hybrid_sitl.models import estimator as est
from hybrid_sitl.models.errors import ParameterError

# US Standard Atmosphere 1976 (NOAA-S/T 76-1562) Table I, pressure at geometric altitude.
US76_TABLE = [
    (0.0, 101_325.0), (1_000.0, 89_876.0), (2_000.0, 79_501.0), (3_000.0, 70_121.0),
    (5_000.0, 54_048.0), (10_000.0, 26_500.0), (15_000.0, 12_111.0), (20_000.0, 5_529.3),
    (30_000.0, 1_197.0), (40_000.0, 287.14),
]


@pytest.mark.parametrize(("z_m", "p_pa"), US76_TABLE)
def test_pressure_altitude_matches_us76_table(z_m: float, p_pa: float) -> None:
    """The table's 5 significant digits allow 0.5e-4 relative pressure: < 3 m of altitude."""
    assert est.pressure_altitude_m(p_pa) == pytest.approx(z_m, abs=3.0)


def test_pressure_altitude_inverts_the_atmosphere_model() -> None:
    """Round trip through the vehicle's independent US76 implementation, 0-45 km: < 1 mm."""
    atmosphere = pytest.importorskip("hybrid_sitl.models.atmosphere")
    for z in np.linspace(-300.0, 45_000.0, 61):
        p = atmosphere.us76(float(z)).pressure_pa
        assert est.pressure_altitude_m(p) == pytest.approx(z, abs=1e-3)


def test_pressure_altitude_rejects_non_positive_pressure() -> None:
    with pytest.raises(ParameterError, match="pressure_pa"):
        est.pressure_altitude_m(0.0)


def test_predict_is_exact_for_constant_acceleration() -> None:
    """h = a t^2 / 2, v = a t after 1000 steps of 5 ms at a = 30 m/s^2 (exact ZOH)."""
    params = est.KalmanParams()
    s = est.initial_state(params)
    for _ in range(1000):
        s = est.predict(s, 30.0, 0.005, params)
    assert s.vertical_velocity_m_s == pytest.approx(30.0 * 5.0, rel=1e-12)
    assert s.altitude_m == pytest.approx(0.5 * 30.0 * 25.0, rel=1e-12)


def test_process_noise_does_not_depend_on_the_rate() -> None:
    """The covariance after 1 s is the same propagated at 400 Hz or 10 Hz (exact Q)."""
    params = est.KalmanParams()
    fast = slow = est.initial_state(params)
    for _ in range(400):
        fast = est.predict(fast, 0.0, 1.0 / 400.0, params)
    for _ in range(10):
        slow = est.predict(slow, 0.0, 0.1, params)
    np.testing.assert_allclose(fast.covariance, slow.covariance, rtol=1e-9, atol=1e-15)


def test_covariance_matches_matrix_form() -> None:
    """Scalar predict/update equal F P F^T + Q and (I - K H) P written with numpy."""
    params = est.KalmanParams()
    s = est.initial_state(params, altitude_sigma_m=3.0)
    s = est.KalmanState(1.0, 2.0, 0.1, (9.0, 0.5, -0.2, 2.0, 0.1, 0.04))
    dt = 0.01
    f = np.array([[1.0, dt, -dt * dt / 2.0], [0.0, 1.0, -dt], [0.0, 0.0, 1.0]])
    q00, q01, q02, q11, q12, q22 = est.process_noise(dt, params)
    q = np.array([[q00, q01, q02], [q01, q11, q12], [q02, q12, q22]])
    pred = est.predict(s, 0.0, dt, params)
    np.testing.assert_allclose(pred.covariance, f @ s.covariance @ f.T + q, rtol=1e-12)
    upd = est.update_altitude(pred, 0.0, params)
    p = pred.covariance
    k = p[:, 0] / (p[0, 0] + params.baro_noise_m ** 2)
    np.testing.assert_allclose(upd.covariance, p - np.outer(k, p[0, :]), rtol=1e-10,
                               atol=1e-14)
    assert upd.altitude_m == pytest.approx(pred.altitude_m * (1.0 - k[0]), rel=1e-12)


def test_filter_estimates_an_acceleration_offset() -> None:
    """A +0.2 m/s^2 accelerometer offset on a body at rest: bias -> 0.2, drift bounded.

    Truth h = 0; input u = 0.2 + noise(0.3) at 200 Hz; baro N(0, 1.5 m) at 50 Hz, 60 s.
    Without the bias state the double integral would drift 0.5*0.2*60^2 = 360 m.
    """
    params = est.KalmanParams()
    rng = np.random.default_rng(3)
    s = est.initial_state(params)
    for k in range(60 * 200):
        s = est.predict(s, 0.2 + rng.normal(0.0, 0.3), 1.0 / 200.0, params)
        if k % 4 == 3:
            s = est.update_altitude(s, rng.normal(0.0, 1.5), params)
    assert s.accel_bias_m_s2 == pytest.approx(0.2, abs=0.05)
    assert abs(s.altitude_m) < 1.5
    assert abs(s.vertical_velocity_m_s) < 0.5


def test_kalman_params_reject_non_positive_noise() -> None:
    for name in ("accel_noise_density_m_s2_rthz", "baro_noise_m", "bias_drift_density_m_s3_rthz"):
        with pytest.raises(ParameterError, match=name):
            est.KalmanParams(**{name: 0.0})
    with pytest.raises(ParameterError, match="dt_s"):
        est.predict(est.initial_state(est.KalmanParams()), 0.0, -1.0, est.KalmanParams())
    assert math.isfinite(est.G0_M_S2)


def test_process_noise_table_gives_process_noise_bit_for_bit() -> None:
    """The memo returns exactly process_noise(dt) (the FC looks Q up per IMU interval)."""
    params = est.KalmanParams()
    table = est.ProcessNoiseTable(params, max_size=3)
    for dt in (0.005, 0.0049999999999954525, 0.005, 0.01, 0.02, 0.1, 0.005, 1e-9):
        assert table[dt] == est.process_noise(dt, params)
        assert len(table) <= 3
    assert table.params is params


def test_predict_with_a_given_noise_and_dt_zero() -> None:
    params = est.KalmanParams()
    s = est.KalmanState(1.0, 2.0, 0.1, (9.0, 0.5, -0.2, 2.0, 0.1, 0.04))
    q = est.ProcessNoiseTable(params)[0.005]
    assert est.predict(s, 3.0, 0.005, params, q) == est.predict(s, 3.0, 0.005, params)
    assert est.predict(s, 3.0, 0.0, params) is s
    with pytest.raises(ParameterError, match="dt_s"):
        est.predict(s, 0.0, math.nan, params)


def test_vertical_filter_in_place_equals_the_functions() -> None:
    """The in-place filter the FC runs gives the functional chain's states bit for bit."""
    params = est.KalmanParams()
    rng = np.random.default_rng(7)
    s = est.initial_state(params, altitude_sigma_m=3.0)
    f = est.VerticalFilter.from_state(s)
    table = est.ProcessNoiseTable(params)
    r = params.baro_noise_m ** 2
    for k in range(400):
        u, dt = float(rng.normal(5.0, 1.0)), 0.005 * (1.0 + 1e-12 * (k % 3))
        s = est.predict(s, u, dt, params)
        f.predict(u, dt, table[dt])
        if k % 4 == 3:
            z = float(rng.normal(0.0, 1.5))
            s = est.update_altitude(s, z, params)
            f.update_altitude(z, r)
        assert f.state() == s
    assert f.altitude_sigma_m == s.altitude_sigma_m
    for p00 in (-1e-18, 0.0, math.nan):
        g = est.VerticalFilter(0.0, 0.0, 0.0, p00, 0.0, 0.0, 1.0, 0.0, 1.0)
        assert repr(g.altitude_sigma_m) == repr(g.state().altitude_sigma_m)


@pytest.mark.parametrize("p_pa", [101_325.0, 54_048.0, 12_111.0, 1_197.0, 50.0, 0.3])
def test_pressure_altitude_slope_is_the_derivative(p_pa: float) -> None:
    """dz/dp against a central difference of pressure_altitude_m (same layer): 1e-6."""
    h = 1e-5 * p_pa
    numeric = (est.pressure_altitude_m(p_pa + h) - est.pressure_altitude_m(p_pa - h)) / (2 * h)
    assert est.pressure_altitude_slope_m_pa(p_pa) == pytest.approx(numeric, rel=1e-6)


def test_pressure_altitude_slope_is_hydrostatic_at_sea_level() -> None:
    """dz/dp = -1 / (rho g0) at sea level (rho = 1.225 kg/m^3): -0.0832 m/Pa."""
    assert est.pressure_altitude_slope_m_pa(101_325.0) == pytest.approx(
        -1.0 / (1.225 * est.G0_M_S2), rel=1e-4)


def test_baro_variance_grows_as_the_air_thins_and_ends() -> None:
    kp = est.KalmanParams(baro_noise_m=1.5, baro_pressure_noise_pa=2.0,
                          baro_min_signal_to_noise=10.0, baro_min_pressure_pa=0.0)
    sea = est.baro_altitude_variance_m2(kp, 101_325.0, 4.0)
    assert sea == pytest.approx(1.5 ** 2 + 4.0 * (1.0 / (1.225 * est.G0_M_S2)) ** 2, rel=1e-4)
    # 30 km (1197 Pa): 2 Pa of noise is ~11 m of altitude
    assert math.sqrt(est.baro_altitude_variance_m2(kp, 1_197.0, 4.0)) == pytest.approx(
        math.hypot(1.5, 2.0 * est.pressure_altitude_slope_m_pa(1_197.0)), rel=1e-12)
    assert 10.0 < math.sqrt(est.baro_altitude_variance_m2(kp, 1_197.0, 4.0)) < 13.0
    # the message's variance wins over the parameter; 0 means unknown: the parameter
    assert est.baro_altitude_variance_m2(kp, 1_197.0, 0.0) == est.baro_altitude_variance_m2(
        kp, 1_197.0, 4.0)
    assert est.baro_altitude_variance_m2(kp, 1_197.0, 100.0) > est.baro_altitude_variance_m2(
        kp, 1_197.0, 4.0)
    # at or below 10 sigma of noise (20 Pa), and for readings that are no pressure: none
    assert est.baro_floor_pa(kp, 4.0) == 20.0
    assert est.baro_altitude_variance_m2(kp, 20.01, 4.0) is not None
    for p in (20.0, 0.0, -3.0, math.nan, math.inf):
        assert est.baro_altitude_variance_m2(kp, p, 4.0) is None


def test_gravity_falls_with_the_inverse_square() -> None:
    r = earth.MEAN_EARTH_RADIUS_M
    assert est.gravity_at_height_m_s2(9.8, 0.0, 1400.0) == 9.8
    assert est.gravity_at_height_m_s2(9.8, r, 0.0) == pytest.approx(9.8 / 4.0, rel=1e-15)
    # 0.1 % per ~3.2 km
    assert est.gravity_at_height_m_s2(9.8, 3186.0) == pytest.approx(9.8 * 0.999, rel=1e-6)


def test_baro_at_the_bottom_of_its_range_is_saturated() -> None:
    """A 10-1200 mbar part reads 1000 Pa from ~31 km up: no altitude from it."""
    kp = est.KalmanParams()
    assert kp.baro_min_pressure_pa == 1_000.0
    assert est.baro_altitude_variance_m2(kp, 1_000.0, 4.0) is None
    assert est.baro_altitude_variance_m2(kp, 1_000.5, 4.0) is not None


def test_baro_ceiling_is_the_floor_pressure_altitude() -> None:
    """Default part: the ceiling is US76's 1000 Pa altitude (31.1 km) with the variance a
    sample there has; a noisy part's ceiling is 10 sigma of its noise."""
    kp = est.KalmanParams()
    ceiling_m, var_m2 = est.baro_ceiling(kp, 4.0)
    assert ceiling_m == est.pressure_altitude_m(1_000.0)
    assert 31_000.0 < ceiling_m < 31_300.0
    assert var_m2 == pytest.approx(1.5 ** 2 + 4.0 * est.pressure_altitude_slope_m_pa(
        1_000.0) ** 2, rel=1e-12)
    noisy_m, _ = est.baro_ceiling(kp, 200.0 ** 2)   # 200 Pa noise: floor 2000 Pa
    assert noisy_m == est.pressure_altitude_m(2_000.0)
