"""IMU, barometer and GPS: noise statistics, bias, lag, rates, determinism; the readings as
messages (``components.vehicle_messages``): their shape."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid_sitl.components.vehicle_messages import baro_msgs, gps_msgs, imu_msgs
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.geodesy import geodetic_to_enu
from hybrid_sitl.models.sensors import (
    Barometer,
    BaroParams,
    Gps,
    GpsParams,
    Imu,
    ImuParams,
    specific_force_flu,
)

# Body-to-world rotation of a rocket standing vertically on the pad: body x = world up.
VERTICAL = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
QUIET_IMU = {"accel_bias_std_m_s2": 0.0, "gyro_bias_std_rad_s": 0.0,
             "accel_bias_random_walk_m_s3_rthz": 0.0, "gyro_bias_random_walk_rad_s2_rthz": 0.0}


def _vec(d: dict) -> np.ndarray:
    return np.array([d["x"], d["y"], d["z"]])


def _run_imu(imu: Imu, n: int, f=(9.80665, 0.0, 0.0), w=(0.0, 0.0, 0.0)):
    out = []
    for k in range(n):
        t = k * imu.period_ns
        reading = imu.sample(t, specific_force_flu_m_s2=np.array(f),
                             omega_flu_rad_s=np.array(w))
        out += imu_msgs([reading], imu)
    acc = np.array([_vec(m["linear_acceleration"]) for m in out])
    gyr = np.array([_vec(m["angular_velocity"]) for m in out])
    return out, acc, gyr


def test_specific_force_on_the_pad() -> None:
    """At rest, vertical: +g along body x (REP-103 FLU, the IMU's up axis)."""
    np.testing.assert_allclose(
        specific_force_flu(np.zeros(3), np.array([0, 0, -9.80665]), VERTICAL),
        [9.80665, 0.0, 0.0], atol=1e-12)
    # Free fall reads zero.
    np.testing.assert_allclose(
        specific_force_flu(np.array([0, 0, -9.8]), np.array([0, 0, -9.8]), VERTICAL), 0.0)


def test_imu_white_noise_statistics() -> None:
    """Density 2e-3 m/s^2/rtHz and 1e-4 rad/s/rtHz at 400 Hz: std 0.04 m/s^2 and 2e-3 rad/s;
    20 000 samples: std within 3 %, mean within 4 sigma / sqrt(N) of the truth."""
    imu = Imu(ImuParams(rate_hz=400.0, **QUIET_IMU), np.random.default_rng(5))
    msgs, acc, gyr = _run_imu(imu, 20_000, w=(0.1, -0.2, 0.3))
    np.testing.assert_allclose(acc.std(axis=0), 0.04, rtol=0.03)
    np.testing.assert_allclose(gyr.std(axis=0), 2e-3, rtol=0.03)
    np.testing.assert_allclose(acc.mean(axis=0), [9.80665, 0, 0], atol=4 * 0.04 / math.sqrt(2e4))
    np.testing.assert_allclose(gyr.mean(axis=0), [0.1, -0.2, 0.3], atol=4 * 2e-3 / 141.4)
    m = msgs[0]
    assert m["orientation_covariance"][0] == -1.0
    assert m["linear_acceleration_covariance"][0] == pytest.approx(0.04 ** 2)
    assert m["angular_velocity_covariance"][8] == pytest.approx(2e-3 ** 2)
    assert m["header"] == {"stamp": 0, "frame_id": "base_link"}


def test_imu_turn_on_bias_and_random_walk() -> None:
    """Turn-on bias: constant over a run, std across 400 seeds 0.05 m/s^2 within 15 %.
    Random walk 0.01 m/s^3/rtHz over 1 s: bias variance 1e-4 (m/s^2)^2 within 25 %."""
    biases, walked = [], []
    for seed in range(400):
        imu = Imu(ImuParams(rate_hz=100.0, accel_noise_density_m_s2_rthz=0.0,
                            gyro_noise_density_rad_s_rthz=0.0, accel_bias_std_m_s2=0.05,
                            accel_bias_random_walk_m_s3_rthz=0.0),
                  np.random.default_rng(seed))
        _, acc, _ = _run_imu(imu, 3)
        assert np.ptp(acc, axis=0) == pytest.approx(0.0, abs=1e-12)
        biases.append(acc[0] - [9.80665, 0, 0])
    for seed in range(100):
        imu = Imu(ImuParams(rate_hz=100.0, accel_noise_density_m_s2_rthz=0.0,
                            accel_bias_std_m_s2=0.0, accel_bias_random_walk_m_s3_rthz=0.01),
                  np.random.default_rng(seed))
        _, acc, _ = _run_imu(imu, 100)
        walked.append(acc[-1] - [9.80665, 0, 0])
    assert np.std(biases) == pytest.approx(0.05, rel=0.15)
    assert np.var(walked) == pytest.approx(1e-4, rel=0.25)


def test_imu_range_saturates() -> None:
    imu = Imu(ImuParams(accel_range_m_s2=160.0, gyro_range_rad_s=35.0, **QUIET_IMU),
              np.random.default_rng(0))
    _, acc, gyr = _run_imu(imu, 5, f=(500.0, -400.0, 0.0), w=(50.0, 0.0, -60.0))
    assert acc[:, 0].max() == 160.0 and acc[:, 1].min() == -160.0
    assert gyr[:, 0].max() == 35.0 and gyr[:, 2].min() == -35.0


@pytest.mark.parametrize(("rate_hz", "step_s", "duration_s"), [
    (400.0, 0.005, 1.0), (1000.0, 0.004, 0.5), (50.0, 0.0073, 2.0), (10.0, 0.005, 3.0),
])
def test_rates_independent_of_bus(rate_hz: float, step_s: float, duration_s: float) -> None:
    """Driven at any bus step, every sensor emits floor(T * rate) + 1 samples stamped at
    multiples of its own period."""
    rng = np.random.default_rng(0)
    sensors = [
        (Imu(ImuParams(rate_hz=rate_hz), rng),
         {"specific_force_flu_m_s2": np.zeros(3), "omega_flu_rad_s": np.zeros(3)}),
        (Barometer(BaroParams(rate_hz=rate_hz), rng), {"pressure_pa": 101325.0}),
        (Gps(GpsParams(rate_hz=min(rate_hz, 50.0)), rng), {"position_enu_m": np.zeros(3)}),
    ]
    steps = round(duration_s / step_s)
    for sensor, truth in sensors:
        stamps = []
        for k in range(steps + 1):
            t_ns = round(k * step_s * 1e9)
            stamps += [r.stamp_ns for r in sensor.samples(t_ns, **truth)]
        period = sensor.period_ns
        end_ns = round(steps * step_s * 1e9)
        assert len(stamps) == end_ns // period + 1
        assert stamps == [i * period for i in range(len(stamps))]


def test_determinism_by_seed() -> None:
    def run(seed: int):
        rng = np.random.default_rng(seed)
        imu = Imu(ImuParams(), rng)
        baro = Barometer(BaroParams(), rng)
        gps = Gps(GpsParams(), rng)
        out = []
        for k in range(50):
            t = k * 5_000_000
            out += imu.samples(t, specific_force_flu_m_s2=np.ones(3), omega_flu_rad_s=np.ones(3))
            out += baro.samples(t, pressure_pa=9e4)
            out += gps.samples(t, position_enu_m=np.array([1.0, 2.0, 300.0]))
        return out
    assert run(11) == run(11)
    assert run(11) != run(12)


def test_barometer_lag_and_noise() -> None:
    """Lag 0.1 s, 100 Hz, no noise: a 1000 Pa step reads 1000 (1 - e^-1) = 632.12 Pa after
    0.1 s (exact discretisation). Noise 3 Pa: std within 3 % over 20 000 samples, mean
    within 4 sigma / sqrt(N); variance field 9."""
    baro = Barometer(BaroParams(rate_hz=100.0, noise_std_pa=0.0, lag_s=0.1,
                                min_pressure_pa=0.0), np.random.default_rng(0))
    baro.sample(0, pressure_pa=0.0)
    readings = [baro.sample(k * 10_000_000, pressure_pa=1000.0).pressure_pa
                for k in range(1, 11)]
    assert readings[-1] == pytest.approx(1000.0 * (1 - math.exp(-1.0)), rel=1e-12)
    noisy = Barometer(BaroParams(rate_hz=100.0, noise_std_pa=3.0, bias_pa=5.0),
                      np.random.default_rng(1))
    msgs = baro_msgs([noisy.sample(k * 10_000_000, pressure_pa=90_000.0)
                      for k in range(20_000)], noisy)
    vals = np.array([m["fluid_pressure"] for m in msgs])
    assert vals.std() == pytest.approx(3.0, rel=0.03)
    assert vals.mean() == pytest.approx(90_005.0, abs=4 * 3.0 / math.sqrt(2e4))
    assert msgs[0]["variance"] == 9.0


def test_barometer_clips_to_its_range() -> None:
    """The default part reads 10-1200 mbar: 31 km up it reads 1000 Pa, not 700."""
    baro = Barometer(BaroParams(rate_hz=100.0, noise_std_pa=0.0), np.random.default_rng(0))
    assert baro.sample(0, pressure_pa=700.0).pressure_pa == 1_000.0
    assert baro.sample(10_000_000, pressure_pa=130_000.0).pressure_pa == 120_000.0
    assert baro.sample(20_000_000, pressure_pa=90_000.0).pressure_pa == 90_000.0
    with pytest.raises(ParameterError, match="max_pressure_pa"):
        BaroParams(min_pressure_pa=2_000.0, max_pressure_pa=1_000.0)


def test_gps_fix_and_noise() -> None:
    """Noise-free fix 300 m up over the site: site lat/lon, ellipsoidal height + 300.
    Noise 2.5 m horizontal, 5 m vertical: std of the fixes mapped back to ENU within 5 %
    over 5000 fixes; NavSatFix status FIX, service GPS, diagonal known covariance."""
    site = {"latitude_deg": 35.35, "longitude_deg": -117.81, "ellipsoid_height_m": 670.0}
    exact = Gps(GpsParams(horizontal_noise_std_m=0.0, vertical_noise_std_m=0.0, **site),
                np.random.default_rng(0))
    [fix] = gps_msgs([exact.sample(0, position_enu_m=np.array([0.0, 0.0, 300.0]))], exact)
    assert fix["latitude"] == pytest.approx(35.35, abs=1e-12)
    assert fix["longitude"] == pytest.approx(-117.81, abs=1e-12)
    assert fix["altitude"] == pytest.approx(970.0, abs=1e-6)
    assert fix["status"] == {"status": 0, "service": 1}
    assert fix["position_covariance_type"] == 2
    gps = Gps(GpsParams(horizontal_noise_std_m=2.5, vertical_noise_std_m=5.0, **site),
              np.random.default_rng(3))
    truth = np.array([200.0, -1500.0, 2500.0])
    fixes = gps_msgs([gps.sample(k * gps.period_ns, position_enu_m=truth)
                      for k in range(5000)], gps)
    enu = np.array([geodetic_to_enu(f["latitude"], f["longitude"], f["altitude"], 35.35,
                                    -117.81, 670.0) for f in fixes])
    np.testing.assert_allclose(enu.std(axis=0), [2.5, 2.5, 5.0], rtol=0.05)
    np.testing.assert_allclose(enu.mean(axis=0), truth, atol=4 * 5.0 / math.sqrt(5000))
    assert fixes[0]["position_covariance"][::4] == pytest.approx([6.25, 6.25, 25.0])


@pytest.mark.parametrize(("cls", "kwargs", "param"), [
    (ImuParams, {"rate_hz": 0.0}, "rate_hz"),
    (ImuParams, {"accel_noise_density_m_s2_rthz": -1.0}, "accel_noise_density_m_s2_rthz"),
    (ImuParams, {"gyro_range_rad_s": 0.0}, "gyro_range_rad_s"),
    (BaroParams, {"noise_std_pa": -0.1}, "noise_std_pa"),
    (BaroParams, {"lag_s": -1.0}, "lag_s"),
    (GpsParams, {"latitude_deg": 91.0}, "latitude_deg"),
    (GpsParams, {"rate_hz": 100.0}, "rate_hz"),
    (GpsParams, {"vertical_noise_std_m": -2.0}, "vertical_noise_std_m"),
])
def test_bad_sensor_params(cls: type, kwargs: dict, param: str) -> None:
    with pytest.raises(ParameterError) as err:
        cls(**kwargs)
    assert err.value.param == param
