"""The flight computer's estimation: pad calibration, attitude and the vertical channel.

Part of ``components.flight_computer``. One :class:`FlightEstimator` per run takes the
``/sensors/imu`` (sensor_msgs/Imu: specific force and body rate, FLU) and
``/sensors/baro`` (sensor_msgs/FluidPressure [Pa], with its ``variance`` [Pa^2]) samples in
stamp order and keeps:

- the pad calibration (:class:`PadCalibration`): mean specific force -> levelled attitude
  and the accelerometer offset, mean gyro -> gyro bias, mean pressure altitude -> the pad
  zero; it runs until the valve opens (:meth:`FlightEstimator.finish_calibration`), then
  the gyros are integrated and the zero is frozen;
- the attitude (``models.attitude_estimator.Attitude``, body FLU -> world ENU);
- the vertical Kalman filter (``models.estimator.VerticalFilter``), its input the specific
  force rotated to world up minus gravity up to apogee, ``|f| - g`` from then on (see
  ``EstimatorParams``), with the barometer's weight falling as the air thins and its
  ceiling applied above its range (``models.estimator.baro_ceiling``);
- the highest estimated altitude since lift-off (the apogee estimate) and the least-squares
  slope of the raw barometric altitude under canopy (landing detection).

What the phase logic knows and the estimator needs (descending, under canopy, in flight)
is passed to :meth:`FlightEstimator.take_motion` each step. The state is updated in place
(no object per sample); ``Q`` is memoised per IMU interval (``ProcessNoiseTable``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

from hybrid_sitl.components.base import Msg
from hybrid_sitl.components.flight_computer_params import EstimatorParams
from hybrid_sitl.components.flight_phases import WindowSlope
from hybrid_sitl.models import attitude_estimator as att
from hybrid_sitl.models import estimator as est
from hybrid_sitl.timebase import ns_to_s

__all__ = ["FlightEstimator", "PadCalibration"]


def _stamp(msg: Msg) -> int:
    """The header stamp of a message [ns]."""
    return int(msg["header"]["stamp"])


def _stamps_ordered(msgs: Sequence[Msg]) -> bool:
    """True if the stamps never decrease (so a stable sort by stamp would keep the order)."""
    for k in range(1, len(msgs)):
        if _stamp(msgs[k]) < _stamp(msgs[k - 1]):
            return False
    return True


@dataclass(slots=True)
class PadCalibration:
    """Running sums of the pad calibration samples (mutable; one per run).

    IMU: sample count, specific force and body rate (FLU) sums; baro: sample count and
    pressure-altitude sum [m].
    """

    n_imu: int = 0
    fx: float = 0.0
    fy: float = 0.0
    fz: float = 0.0
    wx: float = 0.0
    wy: float = 0.0
    wz: float = 0.0
    n_baro: int = 0
    alt_m: float = 0.0

    def add_imu(self, fx: float, fy: float, fz: float, wx: float, wy: float,
                wz: float) -> None:
        """Add one IMU sample."""
        self.n_imu += 1
        self.fx += fx
        self.fy += fy
        self.fz += fz
        self.wx += wx
        self.wy += wy
        self.wz += wz

    def mean_f(self) -> tuple[float, float, float]:
        """Mean specific force (FLU) [m/s^2]; needs one IMU sample."""
        n = self.n_imu
        return self.fx / n, self.fy / n, self.fz / n

    def mean_w(self) -> tuple[float, float, float]:
        """Mean body rate (FLU) [rad/s]: the gyro bias; needs one IMU sample."""
        n = self.n_imu
        return self.wx / n, self.wy / n, self.wz / n


class FlightEstimator:
    """Attitude, altitude and vertical velocity from the IMU and the barometer.

    Read by the phase logic and the state message: ``filter`` (altitude, vertical velocity,
    accelerometer offset and covariance), ``attitude``, ``accel_up_m_s2`` (the filter's
    last input, before the offset), ``axial_m_s2`` (the last specific force along the
    nose), ``specific_force_m_s2`` (its last magnitude), ``gravity_m_s2`` (the pad's),
    ``apogee_estimate_m`` and ``baro_slope`` (the barometric altitude's slope over the last
    ``baro_slope_window_s`` under canopy).
    """

    def __init__(self, params: EstimatorParams, baro_slope_window_s: float) -> None:
        self.gravity_m_s2 = params.gravity_m_s2
        self._gravity_constant = params.gravity_model == "constant"
        self._kalman = params.kalman
        kalman_descent = dataclasses.replace(
            params.kalman,
            accel_noise_density_m_s2_rthz=params.descent_accel_noise_density_m_s2_rthz)
        # Q looked up per interval, for the ascent and the descent noise models
        self._noise = est.ProcessNoiseTable(params.kalman)
        self._noise_descent = est.ProcessNoiseTable(kalman_descent)
        # pad calibration (none for a stage whose estimator ran before: EstimatorParams)
        self.calibrating = params.pad_calibration
        self.pad = PadCalibration()
        self.pad_altitude_asl_m: float | None = None   # the pad's pressure altitude
        self._gyro_bias = (0.0, 0.0, 0.0)
        self.attitude = att.Attitude(*params.initial_attitude_wxyz)
        self.body_rate_flu_rad_s = (0.0, 0.0, 0.0)   # last gyro sample minus its bias
        self.filter = est.VerticalFilter.from_state(est.initial_state(params.kalman))
        self._t_filter_s: float | None = None
        self._t_imu_s: float | None = None
        self._omega_prev = (0.0, 0.0, 0.0)
        self.accel_up_m_s2 = 0.0
        self.axial_m_s2 = 0.0
        self.specific_force_m_s2 = params.gravity_m_s2
        self.apogee_estimate_m = 0.0
        self.baro_slope = WindowSlope(baro_slope_window_s)

    def take_motion(self, imu: Sequence[Msg], baro: Sequence[Msg], descending: bool,
                    under_canopy: bool, in_flight: bool) -> None:
        """The step's IMU and baro samples in stamp order, IMU first on equal stamps.

        That is a stable sort of both lists by (stamp, IMU before baro); each list normally
        arrives in stamp order already, so it is a merge (usually of one or two samples).
        ``descending``: apogee has been detected; ``under_canopy``: a parachute is out (the
        baro slope is kept); ``in_flight``: lift-off has been detected (the apogee estimate
        is the highest altitude since).
        """
        if len(imu) > 1 and not _stamps_ordered(imu):
            imu = sorted(imu, key=_stamp)
        if len(baro) > 1 and not _stamps_ordered(baro):
            baro = sorted(baro, key=_stamp)
        if not baro:
            for msg in imu:
                self.on_imu(msg, descending)
        else:
            i = j = 0
            n_imu, n_baro = len(imu), len(baro)
            while i < n_imu and j < n_baro:
                if _stamp(imu[i]) <= _stamp(baro[j]):
                    self.on_imu(imu[i], descending)
                    i += 1
                else:
                    self.on_baro(baro[j], descending, under_canopy)
                    j += 1
            for k in range(i, n_imu):
                self.on_imu(imu[k], descending)
            for k in range(j, n_baro):
                self.on_baro(baro[k], descending, under_canopy)
        if in_flight:
            alt = self.filter.altitude_m
            if alt > self.apogee_estimate_m:
                self.apogee_estimate_m = alt

    def _predict_to(self, ts: float, descending: bool) -> None:
        """Propagate the filter to ``ts`` with the last input (only forward in time)."""
        t_filter = self._t_filter_s
        if t_filter is None:
            self._t_filter_s = ts
        elif ts > t_filter:
            dt = ts - t_filter
            noise = self._noise_descent[dt] if descending else self._noise[dt]
            self.filter.predict(self.accel_up_m_s2, dt, noise)
            self._t_filter_s = ts

    def on_imu(self, msg: Msg, descending: bool) -> None:
        """One sensor_msgs/Imu sample: pad levelling (calibration) or gyro integration,
        the filter prediction to its stamp, then the next filter input (see EstimatorParams).
        """
        ts = ns_to_s(int(msg["header"]["stamp"]))
        f, w = msg["linear_acceleration"], msg["angular_velocity"]
        fx, fy, fz = float(f["x"]), float(f["y"]), float(f["z"])
        wx, wy, wz = float(w["x"]), float(w["y"]), float(w["z"])
        if self.calibrating:
            pad = self.pad
            pad.add_imu(fx, fy, fz, wx, wy, wz)
            mx, my, mz = pad.mean_f()
            self.attitude.level(mx, my, mz)
        elif self._t_imu_s is not None and ts > self._t_imu_s:
            # the rate held over the interval: mean of its end samples, minus the bias
            px, py, pz = self._omega_prev
            bx, by, bz = self._gyro_bias
            self.attitude.integrate(0.5 * (px + wx) - bx, 0.5 * (py + wy) - by,
                                    0.5 * (pz + wz) - bz, ts - self._t_imu_s)
        self._t_imu_s = ts
        self._omega_prev = (wx, wy, wz)
        bx, by, bz = self._gyro_bias
        self.body_rate_flu_rad_s = (wx - bx, wy - by, wz - bz)
        self._predict_to(ts, descending)
        self.axial_m_s2 = fx
        self.specific_force_m_s2 = math.sqrt(fx * fx + fy * fy + fz * fz)
        g = self.gravity_m_s2 if self._gravity_constant else est.gravity_at_height_m_s2(
            self.gravity_m_s2, self.filter.altitude_m, self.pad_altitude_asl_m or 0.0)
        if not descending:
            self.accel_up_m_s2 = att.up_component(self.attitude, fx, fy, fz) - g
        else:
            self.accel_up_m_s2 = self.specific_force_m_s2 - g

    def on_baro(self, msg: Msg, descending: bool, under_canopy: bool) -> None:
        """One sensor_msgs/FluidPressure sample: pad zero (calibration), filter update."""
        pressure_pa = float(msg["fluid_pressure"])
        var_pa2 = float(msg.get("variance", 0.0))
        variance_m2 = est.baro_altitude_variance_m2(self._kalman, pressure_pa, var_pa2)
        if variance_m2 is None:   # no usable altitude (too little air for this sensor) ...
            pad_asl_m = self.pad_altitude_asl_m
            if math.isfinite(pressure_pa) and pad_asl_m is not None and not self.calibrating:
                self._apply_baro_ceiling(ns_to_s(int(msg["header"]["stamp"])), pad_asl_m,
                                         var_pa2, descending)
            return
        ts = ns_to_s(int(msg["header"]["stamp"]))
        alt = est.pressure_altitude_m(pressure_pa)
        if self.calibrating:
            pad = self.pad
            pad.n_baro += 1
            pad.alt_m += alt
            self.pad_altitude_asl_m = pad.alt_m / pad.n_baro
        if self.pad_altitude_asl_m is None:
            return
        self._predict_to(ts, descending)
        self.filter.update_altitude(alt - self.pad_altitude_asl_m, variance_m2)
        if under_canopy:
            self.baro_slope.add(ts, alt - self.pad_altitude_asl_m)

    def _apply_baro_ceiling(self, ts: float, pad_altitude_asl_m: float,
                            pressure_variance_pa2: float, descending: bool) -> None:
        """... but a vehicle whose barometer reads below its floor is above the floor's
        altitude (``models.estimator.baro_ceiling``): an estimate below it is pulled up to
        it (a one-sided update), so a long accelerometer-only coast cannot bring the
        estimate down to the main-deployment height while the vehicle is still above the
        barometer's range."""
        ceiling_asl_m, variance_m2 = est.baro_ceiling(self._kalman, pressure_variance_pa2)
        ceiling_m = ceiling_asl_m - pad_altitude_asl_m
        self._predict_to(ts, descending)
        if self.filter.altitude_m < ceiling_m:
            self.filter.update_altitude(ceiling_m, variance_m2)

    def finish_calibration(self) -> None:
        """Freeze the pad zero, gyro bias and levelled attitude; restart the filter."""
        if not self.calibrating:
            return
        self.calibrating = False
        kp = self._kalman
        pad = self.pad
        bias = 0.0
        if pad.n_imu:
            fx, fy, fz = pad.mean_f()
            self._gyro_bias = pad.mean_w()
            self.attitude.level(fx, fy, fz)
            bias = math.sqrt(fx * fx + fy * fy + fz * fz) - self.gravity_m_s2
        alt_sigma = kp.baro_noise_m / math.sqrt(max(pad.n_baro, 1))
        self.filter = est.VerticalFilter.from_state(
            est.initial_state(kp, 0.0, 0.0, bias, altitude_sigma_m=alt_sigma))

    def tilt_rad(self) -> float:
        """Angle between the nose and world up of the attitude estimate [rad]."""
        return att.tilt_rad(self.attitude)
