"""Vertical-channel estimator of the flight computer: barometric altitude + accelerometer Kalman.

What real avionics have, and nothing else: a static-pressure sensor and an IMU. The filter
is a linear Kalman filter with three states

    x = [altitude_m, vertical_velocity_m_s, accel_bias_m_s2]

- ``altitude_m``: height above the pad (ENU z), the quantity recovery needs;
- ``vertical_velocity_m_s``: up positive; its zero crossing is apogee;
- ``accel_bias_m_s2``: a slowly varying offset of the measured vertical acceleration. It
  collects the accelerometer bias, the projection error of a slightly wrong attitude and the
  gravity-model error (the filter uses g0; true gravity falls 0.1 % per 3 km). Integrated
  twice these would make the altitude drift quadratically; the barometer makes the offset
  observable, so it is estimated instead of tuned away.

The measured vertical acceleration (IMU specific force rotated to ENU, minus g0) is the
*input* of the process model rather than a measurement: it arrives at the IMU rate, is far
less noisy than differentiated baro, and so carries the velocity through the fast phases
(boost, chute opening), while the baro corrects the slow drift:

    h' = v,   v' = u - b,   b' = w_b,     u = (R f)_z - g0

Discretised exactly for an input held constant over dt (zero-order hold):
``F = [[1, dt, -dt^2/2], [0, 1, -dt], [0, 0, 1]]``, ``B = [dt^2/2, dt, 0]``. The process noise
is the exact (Van Loan) integral of white input noise of density ``q_a`` on v' and white
bias drift of density ``q_b`` on b', so the filter behaves the same whatever the IMU rate.
Measurement: ``z = h + n``, ``z`` the pressure altitude above the pad
(:func:`pressure_altitude_m` minus the pad reading), ``n`` of the variance
:func:`baro_altitude_variance_m2` gives: a floor plus the pressure noise through
``dz/dp``, which grows as the air thins, so the barometer fades out with altitude and is
dropped where its noise is no longer small against the pressure.

The pressure-to-altitude relation is the US Standard Atmosphere 1976 inverted layer by layer
(the relation a barometric altimeter uses); see :func:`pressure_altitude_m`.

:class:`KalmanState` is the immutable value :func:`predict` and :func:`update_altitude` take
and return. The flight computer keeps its running estimate in a :class:`VerticalFilter`,
updated in place at the sensor rates (no object per sample), with ``Q`` looked up per
interval in a :class:`ProcessNoiseTable`; the functions are written on top of the filter, so
both give the same bits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hybrid_sitl.models.earth import G0_M_S2, MEAN_EARTH_RADIUS_M, US76_EARTH_RADIUS_M
from hybrid_sitl.models.errors import require, require_non_negative, require_positive

__all__ = [
    "G0_M_S2",
    "KalmanParams",
    "KalmanState",
    "ProcessNoiseTable",
    "VerticalFilter",
    "baro_altitude_variance_m2",
    "baro_ceiling",
    "baro_floor_pa",
    "gravity_at_height_m_s2",
    "initial_state",
    "predict",
    "pressure_altitude_m",
    "pressure_altitude_slope_m_pa",
    "process_noise",
    "update_altitude",
]

# US Standard Atmosphere 1976 (NOAA-S/T 76-1562): layer bases in geopotential metres, lapse
# rates, R* / M0 (g0 and r0: models.earth). Tables 4 and 5; eqs 18 (geopotential), 33a/33b
# (pressure in a layer).
_H_BASE_M = (0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0, 84_852.0)
_LAPSE_K_M = (-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3, 0.0)
_T0_K = 288.15
_P0_PA = 101_325.0
_R_J_KG_K = 8.31432 / 28.9644e-3


def _layer_bases() -> tuple[tuple[float, ...], tuple[float, ...]]:
    temps, press = [_T0_K], [_P0_PA]
    for i in range(len(_H_BASE_M) - 1):
        dh = _H_BASE_M[i + 1] - _H_BASE_M[i]
        a, t_b, p_b = _LAPSE_K_M[i], temps[i], press[i]
        if a == 0.0:
            temps.append(t_b)
            press.append(p_b * math.exp(-G0_M_S2 * dh / (_R_J_KG_K * t_b)))
        else:
            t = t_b + a * dh
            temps.append(t)
            press.append(p_b * (t / t_b) ** (-G0_M_S2 / (a * _R_J_KG_K)))
    return tuple(temps), tuple(press)


_T_BASE_K, _P_BASE_PA = _layer_bases()


def _layer_solution(pressure_pa: float) -> tuple[float, float]:
    """Geopotential altitude [m] and temperature [K] at which US76 has ``pressure_pa``.

    In the layer whose base pressure ``p_b`` is the first not below ``pressure_pa`` (US76
    eq. 33a/33b solved for h):  gradient layer ``T = T_b (p / p_b)^(-a R / g0)``,
    ``h = h_b + (T - T_b) / a``; isothermal layer ``h = h_b - (R T_b / g0) ln(p / p_b)``.
    Above 1013.25 hPa the first layer is continued downwards; below the top layer's base
    pressure the top layer (isothermal) is continued upwards.
    """
    p = float(pressure_pa)
    require(p > 0.0, "pressure_pa", p, "must be > 0")
    i = 0
    while i + 1 < len(_P_BASE_PA) and p < _P_BASE_PA[i + 1]:
        i += 1
    a, t_b, p_b = _LAPSE_K_M[i], _T_BASE_K[i], _P_BASE_PA[i]
    if a == 0.0:
        return _H_BASE_M[i] - _R_J_KG_K * t_b / G0_M_S2 * math.log(p / p_b), t_b
    t = t_b * (p / p_b) ** (-a * _R_J_KG_K / G0_M_S2)
    return _H_BASE_M[i] + (t - t_b) / a, t


def pressure_altitude_m(pressure_pa: float) -> float:
    """Geometric altitude above mean sea level at which US76 has ``pressure_pa``: the layer
    solution (``_layer_solution``) made geometric, ``z = r0 h / (r0 - h)`` (US76 eq. 18
    inverted)."""
    h, _ = _layer_solution(pressure_pa)
    r0 = US76_EARTH_RADIUS_M
    return r0 * h / (r0 - h)


def pressure_altitude_slope_m_pa(pressure_pa: float) -> float:
    """``dz/dp`` of :func:`pressure_altitude_m` [m/Pa] (negative): the hydrostatic
    ``dh/dp = -R T / (g0 p)`` (US76 eq. 33a/33b differentiated, the same in every layer)
    times ``dz/dh = (r0 / (r0 - h))^2`` (eq. 18). It turns a pressure noise into an
    altitude noise: 0.083 m/Pa at sea level, 5.6 m/Pa at 30 km, 15 km/Pa at 86 km."""
    h, t = _layer_solution(pressure_pa)
    dz_dh = (US76_EARTH_RADIUS_M / (US76_EARTH_RADIUS_M - h)) ** 2
    return -_R_J_KG_K * t / (G0_M_S2 * float(pressure_pa)) * dz_dh


def _pressure_variance_pa2(params: KalmanParams, pressure_variance_pa2: float) -> float:
    """A sample's pressure variance: its own, or the parameter's when 0 (unknown)."""
    var_p = float(pressure_variance_pa2)
    if not var_p > 0.0 or not math.isfinite(var_p):
        return params.baro_pressure_noise_pa ** 2
    return var_p


def baro_floor_pa(params: KalmanParams, pressure_variance_pa2: float = 0.0) -> float:
    """The lowest pressure [Pa] a sample may read and still give an altitude: the bottom
    of the part's range or ``baro_min_signal_to_noise`` pressure sigmas, whichever is
    higher (see :func:`baro_altitude_variance_m2`)."""
    var_p = _pressure_variance_pa2(params, pressure_variance_pa2)
    return max(params.baro_min_pressure_pa, params.baro_min_signal_to_noise * math.sqrt(var_p))


def baro_altitude_variance_m2(params: KalmanParams, pressure_pa: float,
                              pressure_variance_pa2: float = 0.0) -> float | None:
    """Variance [m^2] of the altitude the filter reads from one pressure sample, or None
    when the sample carries no usable altitude.

    ``r = baro_noise_m^2 + sigma_p^2 (dz/dp)^2``: the altitude-domain floor (port errors,
    turbulence) plus the sensor's pressure noise mapped through the pressure-altitude
    slope, so the barometer's weight falls with the air density as it does in a real
    altimeter. ``sigma_p^2`` is the message's ``variance`` (sensor_msgs/FluidPressure), or
    ``baro_pressure_noise_pa^2`` when that is 0 (unknown). The linearised model holds only
    while the noise is small against the pressure: at or below :func:`baro_floor_pa` (the
    part's range, ``baro_min_pressure_pa``: a saturated reading; or
    ``baro_min_signal_to_noise * sigma_p``) and for non-finite readings the sample gives no
    altitude; high up the filter then runs on the accelerometer alone (a finite reading
    there still says "above the floor's altitude": :func:`baro_ceiling`)."""
    p = float(pressure_pa)
    if not math.isfinite(p) or p <= baro_floor_pa(params, pressure_variance_pa2):
        return None
    return _altitude_variance_m2(params, p, pressure_variance_pa2)


def _altitude_variance_m2(params: KalmanParams, pressure_pa: float,
                          pressure_variance_pa2: float) -> float:
    """``baro_noise_m^2 + sigma_p^2 (dz/dp)^2`` at ``pressure_pa`` (see above)."""
    slope = pressure_altitude_slope_m_pa(pressure_pa)
    var_p = _pressure_variance_pa2(params, pressure_variance_pa2)
    return params.baro_noise_m ** 2 + var_p * slope * slope


def baro_ceiling(params: KalmanParams, pressure_variance_pa2: float = 0.0
                 ) -> tuple[float, float]:
    """(altitude ASL [m], variance [m^2]) of the barometer's ceiling: the pressure altitude
    of :func:`baro_floor_pa` and the altitude variance a sample just above it has. A
    reading at or below the floor puts the vehicle above that altitude, a one-sided
    bound the flight computer applies (after a long accelerometer-only coast the
    estimate may otherwise fall below it on the way down)."""
    p = baro_floor_pa(params, pressure_variance_pa2)
    return pressure_altitude_m(p), _altitude_variance_m2(params, p, pressure_variance_pa2)


def gravity_at_height_m_s2(pad_gravity_m_s2: float, height_m: float,
                           pad_altitude_asl_m: float = 0.0) -> float:
    """Inverse-square gravity at ``height_m`` above a pad where it is ``pad_gravity_m_s2``:
    ``g = g_pad (r_pad / (r_pad + h))^2`` with ``r_pad`` the Earth's mean radius
    (``models.earth.MEAN_EARTH_RADIUS_M``) plus the pad's altitude. 0.1 % less per 3.2 km;
    at 1000 km, 25 % less: an accelerometer-only coast needs it."""
    r = MEAN_EARTH_RADIUS_M + pad_altitude_asl_m
    k = r / (r + max(height_m, -0.5 * r))
    return pad_gravity_m_s2 * k * k


@dataclass(frozen=True, slots=True)
class KalmanParams:
    """Noise model of the vertical filter.

    ``accel_noise_density_m_s2_rthz``: white noise density of the vertical-acceleration input
    [m/s^2/sqrt(Hz)]; covers sensor noise plus unmodelled vibration and attitude error.
    ``bias_drift_density_m_s3_rthz``: random-walk density of the acceleration offset.
    ``baro_noise_m``: standard deviation of one barometric altitude sample [m], the
    altitude-domain floor (see :func:`baro_altitude_variance_m2`).
    ``baro_pressure_noise_pa``: pressure noise std [Pa] assumed when a sample's ``variance``
    is 0 (unknown).
    ``baro_min_signal_to_noise``: a sample counts only if its pressure is at least this
    many pressure-noise sigmas (the linearised altitude noise is meaningless below).
    ``baro_min_pressure_pa``: the bottom of the barometer's range [Pa]; a reading at or
    below it is a saturated part, not an altitude (default: a 10-1200 mbar part's).
    ``initial_*_sigma``: 1-sigma of the state at :func:`initial_state`.
    """

    accel_noise_density_m_s2_rthz: float = 0.3
    bias_drift_density_m_s3_rthz: float = 0.02
    baro_noise_m: float = 1.5
    baro_pressure_noise_pa: float = 2.0
    baro_min_signal_to_noise: float = 10.0
    baro_min_pressure_pa: float = 1_000.0
    initial_altitude_sigma_m: float = 2.0
    initial_velocity_sigma_m_s: float = 0.1
    initial_bias_sigma_m_s2: float = 0.2

    def __post_init__(self) -> None:
        for name in ("accel_noise_density_m_s2_rthz", "bias_drift_density_m_s3_rthz",
                     "baro_noise_m", "baro_pressure_noise_pa", "baro_min_signal_to_noise",
                     "initial_altitude_sigma_m", "initial_velocity_sigma_m_s",
                     "initial_bias_sigma_m_s2"):
            require_positive(name, getattr(self, name))
        require_non_negative("baro_min_pressure_pa", self.baro_min_pressure_pa)


Cov = tuple[float, float, float, float, float, float]


@dataclass(frozen=True, slots=True)
class KalmanState:
    """Estimate and its covariance (order: altitude, velocity, bias). Never mutated.

    ``cov`` holds the six distinct entries of the symmetric 3x3 covariance,
    ``(P00, P01, P02, P11, P12, P22)``; :attr:`covariance` gives the full matrix.
    """

    altitude_m: float
    vertical_velocity_m_s: float
    accel_bias_m_s2: float
    cov: Cov

    @property
    def covariance(self) -> np.ndarray:
        """The 3x3 covariance matrix."""
        p00, p01, p02, p11, p12, p22 = self.cov
        return np.array([[p00, p01, p02], [p01, p11, p12], [p02, p12, p22]])

    @property
    def altitude_sigma_m(self) -> float:
        """1-sigma of the altitude estimate."""
        return math.sqrt(max(self.cov[0], 0.0))


def initial_state(params: KalmanParams, altitude_m: float = 0.0,
                  vertical_velocity_m_s: float = 0.0, accel_bias_m_s2: float = 0.0,
                  altitude_sigma_m: float | None = None,
                  bias_sigma_m_s2: float | None = None) -> KalmanState:
    """A state with the diagonal covariance of ``params`` (sigmas overridable)."""
    s_h = params.initial_altitude_sigma_m if altitude_sigma_m is None else altitude_sigma_m
    s_b = params.initial_bias_sigma_m_s2 if bias_sigma_m_s2 is None else bias_sigma_m_s2
    cov = (s_h ** 2, 0.0, 0.0, params.initial_velocity_sigma_m_s ** 2, 0.0, s_b ** 2)
    return KalmanState(float(altitude_m), float(vertical_velocity_m_s), float(accel_bias_m_s2),
                       cov)


def process_noise(dt_s: float, params: KalmanParams) -> Cov:
    """Exact discrete process noise (Van Loan) over ``dt_s``, as the six distinct entries."""
    qa = params.accel_noise_density_m_s2_rthz ** 2
    qb = params.bias_drift_density_m_s3_rthz ** 2
    dt = dt_s
    d2, d3 = dt * dt, dt * dt * dt
    d4, d5 = d3 * dt, d3 * d2
    return (qa * d3 / 3.0 + qb * d5 / 20.0, qa * d2 / 2.0 + qb * d4 / 8.0, -qb * d3 / 6.0,
            qa * dt + qb * d3 / 3.0, -qb * d2 / 2.0, qb * dt)


class ProcessNoiseTable(dict[float, Cov]):
    """:func:`process_noise` of one ``params``, memoised by ``dt_s``: ``table[dt_s]``.

    A fixed-rate IMU repeats a handful of intervals (the nominal period, rounded a few
    different ways by the stamp differences), so a filter stepping at the IMU rate looks
    ``Q`` up (a plain dict lookup) instead of recomputing it: the values are those of
    :func:`process_noise`, bit for bit. A missing interval is computed and stored; the table
    is cleared first when it holds ``max_size`` intervals (an irregular rate).
    """

    __slots__ = ("params", "max_size")

    def __init__(self, params: KalmanParams, max_size: int = 256) -> None:
        super().__init__()
        self.params = params
        self.max_size = int(max_size)

    def __missing__(self, dt_s: float) -> Cov:
        if len(self) >= self.max_size:
            self.clear()
        q = self[dt_s] = process_noise(dt_s, self.params)
        return q


@dataclass(slots=True)
class VerticalFilter:
    """A running filter, changed in place: the state of :class:`KalmanState` with the six
    covariance entries as fields. The flight computer updates it at the sensor rates (no
    object per sample); :func:`predict` and :func:`update_altitude` run on it, so both give
    the same bits. :meth:`state` is the value.
    """

    altitude_m: float
    vertical_velocity_m_s: float
    accel_bias_m_s2: float
    p00: float
    p01: float
    p02: float
    p11: float
    p12: float
    p22: float

    @classmethod
    def from_state(cls, state: KalmanState) -> VerticalFilter:
        """A filter starting at ``state``."""
        return cls(state.altitude_m, state.vertical_velocity_m_s, state.accel_bias_m_s2,
                   *state.cov)

    def state(self) -> KalmanState:
        """The current estimate and covariance."""
        return KalmanState(self.altitude_m, self.vertical_velocity_m_s, self.accel_bias_m_s2,
                           (self.p00, self.p01, self.p02, self.p11, self.p12, self.p22))

    @property
    def altitude_sigma_m(self) -> float:
        """1-sigma of the altitude estimate (as :attr:`KalmanState.altitude_sigma_m`)."""
        p00 = self.p00
        return math.sqrt(0.0 if 0.0 > p00 else p00)  # max(p00, 0.0), NaN kept

    def predict(self, accel_up_m_s2: float, dt_s: float, noise: Cov) -> None:
        """Propagate over ``dt_s`` > 0 with the input ``u`` held constant (see :func:`predict`).

        ``x <- F x + B u``, ``P <- F P F^T + Q`` with the ``F``, ``B`` of the module doc;
        ``noise`` is ``Q = process_noise(dt_s, params)``.
        """
        dt = dt_s
        c, e = -0.5 * dt * dt, -dt
        v0 = self.vertical_velocity_m_s
        a = accel_up_m_s2 - self.accel_bias_m_s2
        self.altitude_m = self.altitude_m + v0 * dt + 0.5 * a * dt * dt
        self.vertical_velocity_m_s = v0 + a * dt
        p00, p01, p02 = self.p00, self.p01, self.p02
        p11, p12, p22 = self.p11, self.p12, self.p22
        r00 = p00 + dt * p01 + c * p02
        r01 = p01 + dt * p11 + c * p12
        r02 = p02 + dt * p12 + c * p22
        r11 = p11 + e * p12
        r12 = p12 + e * p22
        q00, q01, q02, q11, q12, q22 = noise
        self.p00 = r00 + dt * r01 + c * r02 + q00
        self.p01 = r01 + e * r02 + q01
        self.p02 = r02 + q02
        self.p11 = r11 + e * r12 + q11
        self.p12 = r12 + q12
        self.p22 = p22 + q22

    def update_altitude(self, altitude_m: float, variance_m2: float) -> None:
        """Kalman update with one altitude sample of variance ``r`` = ``variance_m2``.

        ``K = P H^T / (P00 + r)``, ``x <- x + K (z - h)``, ``P_ij <- P_ij - P_0i P_0j / S``
        (see :func:`update_altitude`).
        """
        p00, p01, p02 = self.p00, self.p01, self.p02
        s = p00 + variance_m2
        innovation = altitude_m - self.altitude_m
        k0, k1, k2 = p00 / s, p01 / s, p02 / s
        self.p00 = p00 - p00 * k0
        self.p01 = p01 - p00 * k1
        self.p02 = p02 - p00 * k2
        self.p11 = self.p11 - p01 * k1
        self.p12 = self.p12 - p01 * k2
        self.p22 = self.p22 - p02 * k2
        self.altitude_m = self.altitude_m + k0 * innovation
        self.vertical_velocity_m_s = self.vertical_velocity_m_s + k1 * innovation
        self.accel_bias_m_s2 = self.accel_bias_m_s2 + k2 * innovation


def predict(state: KalmanState, accel_up_m_s2: float, dt_s: float,
            params: KalmanParams, noise: Cov | None = None) -> KalmanState:
    """Propagate over ``dt_s`` with the measured vertical acceleration held constant.

    ``P <- F P F^T + Q`` written out for ``F = [[1, dt, c], [0, 1, e], [0, 0, 1]]``,
    ``c = -dt^2/2``, ``e = -dt`` (scalar arithmetic: this runs at the IMU rate). ``noise``
    is ``Q = process_noise(dt_s, params)`` when the caller has it already (a
    :class:`ProcessNoiseTable`); None computes it.
    """
    if not dt_s > 0.0:
        require(dt_s >= 0.0, "dt_s", dt_s, "must be >= 0")
        return state
    dt = float(dt_s)
    f = VerticalFilter.from_state(state)
    f.predict(float(accel_up_m_s2), dt, process_noise(dt, params) if noise is None else noise)
    return f.state()


def update_altitude(state: KalmanState, altitude_m: float, params: KalmanParams,
                    noise_m: float | None = None) -> KalmanState:
    """Kalman update with one barometric altitude sample (H = [1, 0, 0]).

    ``K = P H^T / (P00 + r)``, ``x <- x + K (z - h)``, ``P_ij <- P_ij - P_0i P_0j / S``
    (the symmetric form of ``(I - K H) P``).
    """
    r = (params.baro_noise_m if noise_m is None else noise_m) ** 2
    f = VerticalFilter.from_state(state)
    f.update_altitude(float(altitude_m), r)
    return f.state()
