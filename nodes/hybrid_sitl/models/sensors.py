"""Seeded sensor models (IMU, barometer, GPS), each sampling at its own rate.

Every sensor runs on its own schedule (``models.sampling.SampleClock``, the one every
sensor and transducer uses): sample ``k`` is due at ``k * period_ns`` with
``period_ns = round(1e9 / rate_hz)``, independent of the bus step. ``due(t_ns)`` says whether
a sample is due at or before ``t_ns``; ``sample(t_ns, ...truth...)`` returns the next due
reading (stamped with its scheduled time) or None; ``samples(...)`` returns all that are due
(call them from the vehicle's internal substeps to get truth at the sample times). Readings
are values (``ImuReading``, ``BaroReading``, ``GpsReading``); the vehicle component turns
them into sensor_msgs/Imu, FluidPressure and NavSatFix messages. All randomness comes from
the generator passed in, drawn in a fixed order per sample, so a seed gives the same
stream.

Noise models:
- IMU (FLU, ``base_link``): measured = clip(truth + bias + white, +-range), per axis.
  White noise std = noise density * sqrt(rate) (a continuous white PSD sampled at the
  rate); bias = turn-on bias drawn once from N(0, bias_std) plus a random walk with
  increments N(0, (random walk density)^2 / rate). The accelerometer measures specific
  force ``f = R^T (a - g)`` (``specific_force_flu``): at rest on the pad pointing up it reads
  +g along body x. No orientation: ``orientation_covariance[0] = -1`` (REP-145).
- Barometer: static pressure through a first-order lag (time constant ``lag_s``, exact
  discretisation ``p += (1 - exp(-dt/lag)) (p_true - p)``) plus bias plus white noise.
- GPS (NavSatFix, ``gps``): the ENU truth plus white noise (horizontal std in east and
  north, vertical std in up), converted to WGS84 latitude/longitude/ellipsoidal height about
  the launch site by ENU -> ECEF -> geodetic (``hybrid_sitl.models.geodesy``); diagonal
  known covariance in ENU (NavSatFix's east, north, up order).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from hybrid_sitl.models.errors import (
    require,
    require_non_negative,
    require_positive,
    require_range,
)
from hybrid_sitl.models.geodesy import enu_to_geodetic
from hybrid_sitl.models.sampling import SampleClock
from hybrid_sitl.timebase import NS_PER_S

# a 3-vector as the samplers take it: a numpy array or a sequence of floats
_Vector3 = np.ndarray | Sequence[float]

__all__ = [
    "BaroParams",
    "BaroReading",
    "Barometer",
    "Gps",
    "GpsParams",
    "GpsReading",
    "Imu",
    "ImuParams",
    "ImuReading",
    "specific_force_flu",
]


class ImuReading(NamedTuple):
    """One IMU sample: specific force [m/s^2] and body rate [rad/s], FLU, at ``stamp_ns``."""

    stamp_ns: int
    accel_flu_m_s2: tuple[float, float, float]
    gyro_flu_rad_s: tuple[float, float, float]


class BaroReading(NamedTuple):
    """One barometer sample: static pressure [Pa] at ``stamp_ns``."""

    stamp_ns: int
    pressure_pa: float


class GpsReading(NamedTuple):
    """One GPS fix: WGS84 latitude and longitude [deg], ellipsoidal height [m]."""

    stamp_ns: int
    latitude_deg: float
    longitude_deg: float
    altitude_m: float


def specific_force_flu(acceleration_enu_m_s2: np.ndarray, gravity_enu_m_s2: np.ndarray,
                       world_from_body: np.ndarray) -> np.ndarray:
    """Specific force in FLU: R^T (a - g), R the body-to-world rotation matrix (3x3).

    ``gravity_enu_m_s2`` is the gravitational acceleration, e.g. (0, 0, -9.81); at rest
    (a = 0) the result is R^T (0, 0, +9.81): +9.81 along body x for a vertical rocket.
    """
    a = np.asarray(acceleration_enu_m_s2, float) - np.asarray(gravity_enu_m_s2, float)
    return np.asarray(world_from_body, float).T @ a


def _vec(v: np.ndarray) -> dict[str, float]:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


def _floats3(v: Any) -> list[float] | tuple[float, ...]:
    """Three floats from a 3-vector (numpy array or sequence)."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if type(v) in (tuple, list) and all(type(x) is float for x in v):
        return v
    return [float(x) for x in v]


def _clip(x: float, limit: float) -> float:
    """``x`` limited to the measurement range [-limit, limit]."""
    return -limit if x < -limit else (limit if x > limit else x)


def diag9(variances: Any) -> list[float]:
    """A 3x3 covariance, row by row, with ``variances`` on its diagonal."""
    out = [0.0] * 9
    out[0], out[4], out[8] = (float(x) for x in variances)
    return out


@dataclass(frozen=True, slots=True)
class ImuParams:
    """IMU: rate, white-noise densities, turn-on bias std, bias random walk, ranges."""

    rate_hz: float = 400.0
    accel_noise_density_m_s2_rthz: float = 2.0e-3
    gyro_noise_density_rad_s_rthz: float = 1.0e-4
    accel_bias_std_m_s2: float = 0.02
    gyro_bias_std_rad_s: float = 1.0e-3
    accel_bias_random_walk_m_s3_rthz: float = 1.0e-4
    gyro_bias_random_walk_rad_s2_rthz: float = 1.0e-5
    accel_range_m_s2: float = 160.0
    gyro_range_rad_s: float = 35.0
    frame_id: str = "base_link"

    def __post_init__(self) -> None:
        require_range("rate_hz", self.rate_hz, 1.0, 10_000.0)
        for name in ("accel_noise_density_m_s2_rthz", "gyro_noise_density_rad_s_rthz",
                     "accel_bias_std_m_s2", "gyro_bias_std_rad_s",
                     "accel_bias_random_walk_m_s3_rthz", "gyro_bias_random_walk_rad_s2_rthz"):
            require_non_negative(name, getattr(self, name))
        require_positive("accel_range_m_s2", self.accel_range_m_s2)
        require_positive("gyro_range_rad_s", self.gyro_range_rad_s)


class Imu(SampleClock):
    """Accelerometer (specific force) and gyro in FLU with noise, bias, random walk, range."""

    def __init__(self, params: ImuParams, rng: np.random.Generator) -> None:
        super().__init__(params.rate_hz)
        self.params = params
        self._rng = rng
        p = params
        # biases as float lists: the per-sample update is scalar arithmetic (numpy on
        # 3-vectors costs more than the arithmetic)
        self._accel_bias = (p.accel_bias_std_m_s2 * rng.standard_normal(3)).tolist()
        self._gyro_bias = (p.gyro_bias_std_rad_s * rng.standard_normal(3)).tolist()
        sqrt_rate = math.sqrt(p.rate_hz)
        self.accel_noise_std_m_s2 = p.accel_noise_density_m_s2_rthz * sqrt_rate
        self.gyro_noise_std_rad_s = p.gyro_noise_density_rad_s_rthz * sqrt_rate
        self._accel_walk = p.accel_bias_random_walk_m_s3_rthz / sqrt_rate
        self._gyro_walk = p.gyro_bias_random_walk_rad_s2_rthz / sqrt_rate
        self.accel_covariance = diag9((self.accel_noise_std_m_s2 ** 2,) * 3)
        self.gyro_covariance = diag9((self.gyro_noise_std_rad_s ** 2,) * 3)

    @property
    def accel_bias_m_s2(self) -> np.ndarray:
        """Current accelerometer bias, FLU [m/s^2]."""
        return np.array(self._accel_bias)

    @property
    def gyro_bias_rad_s(self) -> np.ndarray:
        """Current gyro bias, FLU [rad/s]."""
        return np.array(self._gyro_bias)

    def sample(self, t_ns: int, *, specific_force_flu_m_s2: _Vector3,
               omega_flu_rad_s: _Vector3) -> ImuReading | None:
        """The next due reading, or None if no sample is due by ``t_ns``."""
        stamp = self.take(t_ns)
        if stamp is None:
            return None
        p = self.params
        n0, n1, n2, n3, n4, n5, n6, n7, n8, n9, n10, n11 = self._rng.standard_normal(
            12).tolist()
        aw, gw = self._accel_walk, self._gyro_walk
        b0, b1, b2 = self._accel_bias
        b0, b1, b2 = b0 + aw * n0, b1 + aw * n1, b2 + aw * n2   # bias random walk
        self._accel_bias = [b0, b1, b2]
        c0, c1, c2 = self._gyro_bias
        c0, c1, c2 = c0 + gw * n3, c1 + gw * n4, c2 + gw * n5
        self._gyro_bias = [c0, c1, c2]
        a_std, g_std = self.accel_noise_std_m_s2, self.gyro_noise_std_rad_s
        a_lim, g_lim = p.accel_range_m_s2, p.gyro_range_rad_s
        fx, fy, fz = _floats3(specific_force_flu_m_s2)
        wx, wy, wz = _floats3(omega_flu_rad_s)
        return ImuReading(stamp, (_clip(fx + b0 + a_std * n6, a_lim),
                                  _clip(fy + b1 + a_std * n7, a_lim),
                                  _clip(fz + b2 + a_std * n8, a_lim)),
                          (_clip(wx + c0 + g_std * n9, g_lim), _clip(wy + c1 + g_std * n10, g_lim),
                           _clip(wz + c2 + g_std * n11, g_lim)))

    def samples(self, t_ns: int, *, specific_force_flu_m_s2: _Vector3,
                omega_flu_rad_s: _Vector3) -> list[ImuReading]:
        """Every sample due by ``t_ns``, all from the same truth."""
        out = []
        while (r := self.sample(t_ns, specific_force_flu_m_s2=specific_force_flu_m_s2,
                                omega_flu_rad_s=omega_flu_rad_s)) is not None:
            out.append(r)
        return out


@dataclass(frozen=True, slots=True)
class BaroParams:
    """Barometer: rate, white-noise std, constant bias, first-order lag and range.

    Readings are clipped to ``[min_pressure_pa, max_pressure_pa]``, the part's range (the
    default is a 10-1200 mbar MEMS altimeter's, e.g. the MS5611: it saturates near 31 km).
    """

    rate_hz: float = 50.0
    noise_std_pa: float = 2.0
    bias_pa: float = 0.0
    lag_s: float = 0.0
    min_pressure_pa: float = 1_000.0
    max_pressure_pa: float = 120_000.0
    frame_id: str = "base_link"

    def __post_init__(self) -> None:
        require_range("rate_hz", self.rate_hz, 0.1, 10_000.0)
        require_non_negative("noise_std_pa", self.noise_std_pa)
        require(math.isfinite(self.bias_pa), "bias_pa", self.bias_pa, "must be finite")
        require_non_negative("lag_s", self.lag_s)
        require_non_negative("min_pressure_pa", self.min_pressure_pa)
        require(math.isfinite(self.max_pressure_pa)
                and self.max_pressure_pa > self.min_pressure_pa, "max_pressure_pa",
                self.max_pressure_pa, f"must be finite and > min_pressure_pa "
                f"({self.min_pressure_pa})")


class Barometer(SampleClock):
    """Static pressure with lag, bias and noise (sensor_msgs/FluidPressure)."""

    def __init__(self, params: BaroParams, rng: np.random.Generator) -> None:
        super().__init__(params.rate_hz)
        self.params = params
        self._rng = rng
        self._filtered_pa: float | None = None
        dt = self.period_ns / NS_PER_S
        self._gain = 1.0 if params.lag_s <= 0.0 else 1.0 - math.exp(-dt / params.lag_s)

    def sample(self, t_ns: int, *, pressure_pa: float) -> BaroReading | None:
        """The next due reading [Pa], or None."""
        stamp = self.take(t_ns)
        if stamp is None:
            return None
        p = self.params
        if self._filtered_pa is None:
            self._filtered_pa = float(pressure_pa)
        else:
            self._filtered_pa += self._gain * (float(pressure_pa) - self._filtered_pa)
        value = self._filtered_pa + p.bias_pa + p.noise_std_pa * float(
            self._rng.standard_normal())
        value = min(max(value, p.min_pressure_pa), p.max_pressure_pa)
        return BaroReading(stamp, value)

    @property
    def variance_pa2(self) -> float:
        """The variance of a reading's noise [Pa^2]."""
        return self.params.noise_std_pa ** 2

    def samples(self, t_ns: int, *, pressure_pa: float) -> list[BaroReading]:
        """Every sample due by ``t_ns``."""
        out = []
        while (r := self.sample(t_ns, pressure_pa=pressure_pa)) is not None:
            out.append(r)
        return out


@dataclass(frozen=True, slots=True)
class GpsParams:
    """GPS receiver: rate, noise, and the launch site (WGS84 geodetic, ellipsoidal height)."""

    latitude_deg: float = 35.0
    longitude_deg: float = -117.8
    ellipsoid_height_m: float = 0.0
    rate_hz: float = 10.0
    horizontal_noise_std_m: float = 2.5
    vertical_noise_std_m: float = 5.0
    frame_id: str = "gps"

    def __post_init__(self) -> None:
        require_range("latitude_deg", self.latitude_deg, -90.0, 90.0)
        require_range("longitude_deg", self.longitude_deg, -180.0, 180.0)
        require_range("ellipsoid_height_m", self.ellipsoid_height_m, -500.0, 10_000.0)
        require_range("rate_hz", self.rate_hz, 0.1, 50.0)
        require_non_negative("horizontal_noise_std_m", self.horizontal_noise_std_m)
        require_non_negative("vertical_noise_std_m", self.vertical_noise_std_m)


class Gps(SampleClock):
    """Position fix (sensor_msgs/NavSatFix) from the ENU truth."""

    def __init__(self, params: GpsParams, rng: np.random.Generator) -> None:
        super().__init__(params.rate_hz)
        self.params = params
        self._rng = rng
        p = params
        self._std = np.array([p.horizontal_noise_std_m, p.horizontal_noise_std_m,
                              p.vertical_noise_std_m])
        self.position_covariance = diag9(self._std ** 2)   # ENU (NavSatFix order)

    def sample(self, t_ns: int, *, position_enu_m: _Vector3) -> GpsReading | None:
        """The next due fix, or None."""
        stamp = self.take(t_ns)
        if stamp is None:
            return None
        p = self.params
        enu = np.asarray(position_enu_m, float) + self._std * self._rng.standard_normal(3)
        lat, lon, alt = enu_to_geodetic(enu, p.latitude_deg, p.longitude_deg,
                                        p.ellipsoid_height_m)
        return GpsReading(stamp, lat, lon, alt)

    def samples(self, t_ns: int, *, position_enu_m: _Vector3) -> list[GpsReading]:
        """Every sample due by ``t_ns``."""
        out = []
        while (r := self.sample(t_ns, position_enu_m=position_enu_m)) is not None:
            out.append(r)
        return out
