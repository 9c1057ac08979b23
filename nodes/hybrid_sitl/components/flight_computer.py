"""flight_computer: the simulated avionics (estimator, phases, ignition, aborts, recovery).

Reads only what real avionics read: the ``/sensors/*`` topics and its four services. Never
truth (``/vehicle/odom`` is not subscribed).

Subscribes (all SPORADIC, any rate, several or no messages per step, ordered by stamp):
- ``/sensors/imu`` sensor_msgs/Imu: ``linear_acceleration`` specific force FLU [m/s^2]
  (+9.81 on x at rest on a vertical pad), ``angular_velocity`` FLU [rad/s].
- ``/sensors/baro`` sensor_msgs/FluidPressure: static pressure [Pa], turned into altitude
  with US76 (``models.estimator.pressure_altitude_m``) and zeroed on the pad; its
  ``variance`` [Pa^2] (0: unknown) sets the sample's weight
  (``models.estimator.baro_altitude_variance_m2``).
- ``/sensors/gps`` sensor_msgs/NavSatFix: accepted, not used by the estimator (yet).
- ``/sensors/tank_pressure``, ``/sensors/chamber_pressure`` FluidPressure [Pa].

Publishes:
- ``/fc/valve_cmd`` ValveCommand ``position`` [1], ``/fc/igniter_cmd`` IgniterCommand
  ``fire``: at step 0 (closed, off) and whenever they change.
- ``/fc/recovery_cmd`` RecoveryCommand ``stage`` (DROGUE=1, MAIN=2): once per deployment
  (nothing at step 0: the message has no "no stage" value).
- ``/fc/events`` FlightEvent (names in ``components.flight_phases``), ``/fc/state``
  FlightState every step (version 2: with the body rates, gyro minus bias, for the
  attitude controller).

Services (the ROS node wraps these methods as std_srvs/Trigger): ``arm``, ``disarm``,
``launch``, ``abort``, each ``(t_ns) -> (success, message)``; the effect is published at the
next step. Interlocks: arm only on the pad, disarm only when armed, launch only when armed,
abort from ARMED through COAST; a refusal says why.

Parameters (``Params``, with its parts in ``components.flight_computer_params``; all SI):
``countdown`` (``manual``, ``arm_time_s``, ``launch_time_s``), ``ignition`` (Stanford
Table 1 sequence: igniter at 0, valve at
``valve_delay_s`` = 0.3 s; ``timeout_s`` after the valve opens for the chamber pressure to
pass ``chamber_pressure_threshold_pa``; launch detection), ``aborts`` (over-pressure limits,
tilt limit during powered flight), ``recovery`` (drogue at apogee, main at
``main_altitude_m`` = 457.2 m = 1500 ft, landing detection), ``estimator`` (the Kalman
filter noise model, ``models.estimator.KalmanParams``), ``mission`` (``kind``: "flight" or
"static_fire"; burnout detection; static-fire burn end).

Design notes:
- The pad calibration (mean specific force -> levelled attitude and the accelerometer
  offset, mean gyro -> gyro bias, mean pressure altitude -> pad zero) runs until the valve
  opens; from then on the gyros are integrated and the zero is frozen.
- Abort: valve closed, igniter off, ``ABORT`` event with the reason. An abort on the ground
  ends there. In flight the phase stays ABORT while the recovery track continues: drogue at
  apogee (lowest dynamic pressure, the safe moment), main at its altitude, landing.
- Static fire: the same countdown and ignition sequence; the FC never leaves the ground
  phases. The valve closes at ``mission.static_fire_burn_s`` after valve opening if that is
  > 0, otherwise when the chamber pressure falls below ``mission.burnout_pressure_fraction``
  of its peak (liquid depletion); then ``BURNOUT``, ``VALVE_CLOSED``,
  ``STATIC_FIRE_COMPLETE`` and the phase returns to PAD, disarmed.
- Cost: ``step`` runs at the bus rate in every batch run, so the estimator state is updated
  in place (``models.attitude_estimator.Attitude``, ``models.estimator.VerticalFilter``,
  ``Q`` memoised per IMU interval) and the messages are built canonical
  (``canonical_outputs``: the batch engine passes them on without a copy). ``q`` and
  ``kf`` give the estimate as the immutable values.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from hybrid_sitl.components import flight_phases as fp
from hybrid_sitl.components.base import Component, Inputs, Msg, Outputs, header
from hybrid_sitl.components.flight_computer_params import Params
from hybrid_sitl.components.flight_phases import Debounce, Phase, WindowSlope
from hybrid_sitl.models import attitude_estimator as att
from hybrid_sitl.models import estimator as est
from hybrid_sitl.timebase import ns_to_s
from hybrid_sitl.topics import (
    BARO,
    CHAMBER_PRESSURE,
    FC_EVENTS,
    FC_STATE,
    GPS,
    IGNITER_CMD,
    IMU,
    RECOVERY_CMD,
    TANK_PRESSURE,
    VALVE_CMD,
)

DROGUE_STAGE = 1
MAIN_STAGE = 2
# The phases the step compares with, bound once: looking a member up on an Enum class costs
# ~0.1 us (its metaclass), several times a step otherwise.
_IGNITION, _POWERED, _COAST = Phase.IGNITION, Phase.POWERED, Phase.COAST
_APOGEE, _DROGUE = Phase.APOGEE, Phase.DROGUE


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
class _PadSums:
    """Running sums of the pad calibration samples (mutable; reset with the component).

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


class FlightComputer(Component):
    """The simulated flight computer. See the module docstring for the I/O contract."""

    name = "flight_computer"
    subscribes = (IMU, BARO, GPS, TANK_PRESSURE, CHAMBER_PRESSURE)
    publishes = (VALVE_CMD, IGNITER_CMD, RECOVERY_CMD, FC_EVENTS, FC_STATE)
    Params = Params
    canonical_outputs: ClassVar[bool] = True
    services: ClassVar[dict[str, str]] = {f"/fc/{n}": n for n in ("arm", "disarm", "launch",
                                                                 "abort")}

    # ---------------------------------------------------------------- lifecycle
    def reset(self) -> None:
        """Back to the pad, disarmed, valve closed, calibration restarted."""
        p = self.params
        # parameter groups the step reads, bound once
        self._ig, self._ab, self._rc, self._mi = p.ignition, p.aborts, p.recovery, p.mission
        self._manual = p.countdown.manual
        self._static_fire = p.mission.kind == "static_fire"
        self._g = p.estimator.gravity_m_s2
        self._g_constant = p.estimator.gravity_model == "constant"
        self.track = Phase.PAD
        self.aborted = False
        self.abort_reason = ""
        self.armed = False
        self.static_fire_done = False
        self._events: list[tuple[str, str]] = []
        self._t_now_s = 0.0
        self._first_step = True
        self._auto_arm_done = False
        self._auto_launch_done = False
        # command state and what was last published
        self.valve_position = 0.0
        self.igniter_fire = False
        self._sent_valve: float | None = None
        self._sent_igniter: bool | None = None
        self._recovery_out: list[int] = []
        self.drogue_deployed = False
        self.main_deployed = False
        # sequence times [s] (None: not yet)
        self.t_sequence_s: float | None = None
        self.t_valve_open_s: float | None = None
        self.t_ignition_s: float | None = None
        self.t_liftoff_s: float | None = None
        self.t_apogee_s: float | None = None
        self.t_drogue_s: float | None = None
        # pad calibration (none for a stage whose estimator ran before: EstimatorParams)
        self._calibrating = p.estimator.pad_calibration
        self._pad = _PadSums()
        self._pad_alt_m: float | None = None
        self._gyro_bias = (0.0, 0.0, 0.0)
        # estimator state, updated in place; Q looked up per interval (ascent and descent
        # noise models)
        self._att = att.Attitude(*p.estimator.initial_attitude_wxyz)
        self._rate = (0.0, 0.0, 0.0)
        self._filter = est.VerticalFilter.from_state(est.initial_state(p.estimator.kalman))
        self._kalman = p.estimator.kalman
        self._kalman_descent = dataclasses.replace(
            p.estimator.kalman,
            accel_noise_density_m_s2_rthz=p.estimator.descent_accel_noise_density_m_s2_rthz)
        self._noise = est.ProcessNoiseTable(self._kalman)
        self._noise_descent = est.ProcessNoiseTable(self._kalman_descent)
        self._t_filter_s: float | None = None
        self._t_imu_s: float | None = None
        self._omega_prev = (0.0, 0.0, 0.0)
        self._accel_up = 0.0
        self._axial_m_s2 = 0.0
        self._f_norm_m_s2 = p.estimator.gravity_m_s2
        self.apogee_estimate_m = 0.0
        self.chamber_pa = math.nan
        self.tank_pa = math.nan
        self._chamber_peak_pa = 0.0
        # detectors
        r, ig, ab, mi = p.recovery, p.ignition, p.aborts, p.mission
        self._ign_db = Debounce(ig.confirm_s)
        self._launch_db = Debounce(ig.launch_hold_s)
        self._pc_over_db = Debounce(ab.overpressure_hold_s)
        self._pt_over_db = Debounce(ab.overpressure_hold_s)
        self._tilt_db = Debounce(ab.tilt_hold_s)
        self._burn_pc_db = Debounce(mi.burnout_hold_s)
        self._burn_acc_db = Debounce(mi.burnout_hold_s)
        self._apogee_db = Debounce(r.apogee_hold_s)
        self._landed_db = Debounce(r.landed_hold_s)
        self._baro_slope = WindowSlope(r.landed_hold_s)

    @property
    def q(self) -> att.Quaternion:
        """The attitude estimate, body FLU -> world ENU."""
        return self._att.quaternion()

    @property
    def kf(self) -> est.KalmanState:
        """The vertical-channel estimate and its covariance."""
        return self._filter.state()

    @property
    def phase(self) -> Phase:
        """The published phase: ABORT after an abort, otherwise the nominal track."""
        return Phase.ABORT if self.aborted else self.track

    @property
    def static_fire(self) -> bool:
        """True on a test stand (no vehicle)."""
        return self.params.mission.kind == "static_fire"

    def finished(self) -> bool:
        """Landed, static fire complete, or aborted on the ground with the valve closed."""
        if self.track == Phase.LANDED or self.static_fire_done:
            return True
        return self.aborted and self.t_liftoff_s is None and self.valve_position == 0.0

    # ---------------------------------------------------------------- services
    def arm(self, t_ns: int) -> tuple[bool, str]:
        """/fc/arm."""
        ok, msg = fp.check_arm(self.track, self.aborted)
        if ok and self.static_fire_done:
            ok, msg = False, "refused: static fire complete; reset the run to fire again"
        if ok:
            self.track = Phase.ARMED
            self.armed = True
            self._emit(fp.ARMED, "armed on the pad")
        return ok, msg

    def disarm(self, t_ns: int) -> tuple[bool, str]:
        """/fc/disarm."""
        ok, msg = fp.check_disarm(self.track, self.aborted)
        if ok:
            self.track = Phase.PAD
            self.armed = False
            self._emit(fp.DISARMED, "disarmed by command")
        return ok, msg

    def launch(self, t_ns: int) -> tuple[bool, str]:
        """/fc/launch: start the ignition sequence (igniter now, valve after the delay)."""
        ok, msg = fp.check_launch(self.track, self.aborted)
        if ok:
            self.track = Phase.IGNITION
            self.t_sequence_s = ns_to_s(t_ns)
            self.igniter_fire = True
            self._emit(fp.LAUNCH_COMMANDED, "ignition sequence started")
            self._emit(fp.IGNITER_FIRED, "igniter energised")
        return ok, msg

    def abort(self, t_ns: int) -> tuple[bool, str]:
        """/fc/abort."""
        ok, msg = fp.check_abort(self.track, self.aborted)
        if ok:
            self._abort("commanded by /fc/abort")
        return ok, msg

    # ---------------------------------------------------------------- step
    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        """Process last step's sensor messages, run the phase logic, publish."""
        t = ns_to_s(t_ns)
        self._t_now_s = t
        imu, baro = inputs.get(IMU), inputs.get(BARO)
        if imu or baro:
            self._process_motion(imu or (), baro or ())
            if self.t_liftoff_s is not None:   # the highest estimate since lift-off
                alt = self._filter.altitude_m
                if alt > self.apogee_estimate_m:
                    self.apogee_estimate_m = alt
        tank, chamber = inputs.get(TANK_PRESSURE), inputs.get(CHAMBER_PRESSURE)
        if tank or chamber:
            self._process_pressures(tank or (), chamber or ())
        if not self._manual and not (self._auto_arm_done and self._auto_launch_done):
            self._countdown(t_ns, t)
        if self.igniter_fire or self.track == _IGNITION:  # nothing to sequence otherwise
            self._sequence(t)
        self._flight_logic(t)
        return self._outputs(t_ns, t)

    # ---------------------------------------------------------------- internals
    def _emit(self, name: str, detail: str = "") -> None:
        self._events.append((name, detail))

    def _set_valve(self, position: float) -> None:
        if position != self.valve_position:
            self.valve_position = position
            self._emit(fp.VALVE_OPENED if position > 0.0 else fp.VALVE_CLOSED,
                       f"valve set to {position:g}")

    def _abort(self, reason: str) -> None:
        self.aborted = True
        self.abort_reason = reason
        self._emit(fp.ABORT, reason)
        self._set_valve(0.0)
        self.igniter_fire = False
        if self.track == Phase.POWERED:
            self.track = Phase.COAST
        if self.t_liftoff_s is None:
            self.armed = False

    def _countdown(self, t_ns: int, t: float) -> None:
        c = self.params.countdown
        # A step already taken by a service call (armed early, launched early) is skipped.
        if not self._auto_arm_done and t >= c.arm_time_s - 1e-12:
            self._auto_arm_done = True
            if self.track == Phase.PAD or self.aborted:
                ok, msg = self.arm(t_ns)
                if not ok:
                    self._emit(fp.COUNTDOWN_HOLD, f"countdown arm {msg}")
        if not self._auto_launch_done and t >= c.launch_time_s - 1e-12:
            self._auto_launch_done = True
            if self.track in (Phase.PAD, Phase.ARMED) or self.aborted:
                ok, msg = self.launch(t_ns)
                if not ok:
                    self._emit(fp.COUNTDOWN_HOLD, f"countdown launch {msg}")

    # ---- sensors
    def _process_motion(self, imu: Sequence[Msg], baro: Sequence[Msg]) -> None:
        """The IMU and baro samples in stamp order, IMU first on equal stamps.

        That is a stable sort of both lists by (stamp, IMU before baro); each list normally
        arrives in stamp order already, so it is a merge (usually of one or two samples).
        """
        if len(imu) > 1 and not _stamps_ordered(imu):
            imu = sorted(imu, key=_stamp)
        if len(baro) > 1 and not _stamps_ordered(baro):
            baro = sorted(baro, key=_stamp)
        if not baro:
            for msg in imu:
                self._on_imu(msg)
            return
        i = j = 0
        n_imu, n_baro = len(imu), len(baro)
        while i < n_imu and j < n_baro:
            if _stamp(imu[i]) <= _stamp(baro[j]):
                self._on_imu(imu[i])
                i += 1
            else:
                self._on_baro(baro[j])
                j += 1
        for k in range(i, n_imu):
            self._on_imu(imu[k])
        for k in range(j, n_baro):
            self._on_baro(baro[k])

    def _predict_to(self, ts: float) -> None:
        """Propagate the filter to ``ts`` with the last input (only forward in time)."""
        t_filter = self._t_filter_s
        if t_filter is None:
            self._t_filter_s = ts
        elif ts > t_filter:
            dt = ts - t_filter
            noise = self._noise[dt] if self.t_apogee_s is None else self._noise_descent[dt]
            self._filter.predict(self._accel_up, dt, noise)
            self._t_filter_s = ts

    def _on_imu(self, msg: Msg) -> None:
        """One sensor_msgs/Imu sample: pad levelling (calibration) or gyro integration,
        the filter prediction to its stamp, then the next filter input (see EstimatorParams).
        """
        ts = ns_to_s(int(msg["header"]["stamp"]))
        f, w = msg["linear_acceleration"], msg["angular_velocity"]
        fx, fy, fz = float(f["x"]), float(f["y"]), float(f["z"])
        wx, wy, wz = float(w["x"]), float(w["y"]), float(w["z"])
        if self._calibrating:
            pad = self._pad
            pad.add_imu(fx, fy, fz, wx, wy, wz)
            mx, my, mz = pad.mean_f()
            self._att.level(mx, my, mz)
        elif self._t_imu_s is not None and ts > self._t_imu_s:
            # the rate held over the interval: mean of its end samples, minus the bias
            px, py, pz = self._omega_prev
            bx, by, bz = self._gyro_bias
            self._att.integrate(0.5 * (px + wx) - bx, 0.5 * (py + wy) - by,
                                0.5 * (pz + wz) - bz, ts - self._t_imu_s)
        self._t_imu_s = ts
        self._omega_prev = (wx, wy, wz)
        bx, by, bz = self._gyro_bias
        self._rate = (wx - bx, wy - by, wz - bz)
        self._predict_to(ts)
        self._axial_m_s2 = fx
        self._f_norm_m_s2 = math.sqrt(fx * fx + fy * fy + fz * fz)
        g = self._g if self._g_constant else est.gravity_at_height_m_s2(
            self._g, self._filter.altitude_m, self._pad_alt_m or 0.0)
        if self.t_apogee_s is None:
            self._accel_up = att.up_component(self._att, fx, fy, fz) - g
        else:
            self._accel_up = self._f_norm_m_s2 - g

    def _on_baro(self, msg: Msg) -> None:
        """One sensor_msgs/FluidPressure sample: pad zero (calibration), filter update."""
        pressure_pa = float(msg["fluid_pressure"])
        var_pa2 = float(msg.get("variance", 0.0))
        variance_m2 = est.baro_altitude_variance_m2(self._kalman, pressure_pa, var_pa2)
        if variance_m2 is None:   # no usable altitude (too little air for this sensor) ...
            if math.isfinite(pressure_pa) and self._pad_alt_m is not None \
                    and not self._calibrating:
                self._apply_baro_ceiling(ns_to_s(int(msg["header"]["stamp"])), var_pa2)
            return
        ts = ns_to_s(int(msg["header"]["stamp"]))
        alt = est.pressure_altitude_m(pressure_pa)
        if self._calibrating:
            pad = self._pad
            pad.n_baro += 1
            pad.alt_m += alt
            self._pad_alt_m = pad.alt_m / pad.n_baro
        if self._pad_alt_m is None:
            return
        self._predict_to(ts)
        self._filter.update_altitude(alt - self._pad_alt_m, variance_m2)
        if self.track in fp.UNDER_CANOPY:
            self._baro_slope.add(ts, alt - self._pad_alt_m)

    def _apply_baro_ceiling(self, ts: float, pressure_variance_pa2: float) -> None:
        """... but a vehicle whose barometer reads below its floor is above the floor's
        altitude (``models.estimator.baro_ceiling``): an estimate below it is pulled up to
        it (a one-sided update), so a long accelerometer-only coast cannot bring the
        estimate down to the main-deployment height while the vehicle is still above the
        barometer's range."""
        ceiling_asl_m, variance_m2 = est.baro_ceiling(self._kalman, pressure_variance_pa2)
        ceiling_m = ceiling_asl_m - self._pad_alt_m
        self._predict_to(ts)
        if self._filter.altitude_m < ceiling_m:
            self._filter.update_altitude(ceiling_m, variance_m2)

    def _finish_calibration(self) -> None:
        """Freeze the pad zero, gyro bias and levelled attitude; restart the filter."""
        if not self._calibrating:
            return
        self._calibrating = False
        kp = self._kalman
        pad = self._pad
        bias = 0.0
        if pad.n_imu:
            fx, fy, fz = pad.mean_f()
            self._gyro_bias = pad.mean_w()
            self._att.level(fx, fy, fz)
            bias = math.sqrt(fx * fx + fy * fy + fz * fz) - self._g
        alt_sigma = kp.baro_noise_m / math.sqrt(max(pad.n_baro, 1))
        self._filter = est.VerticalFilter.from_state(
            est.initial_state(kp, 0.0, 0.0, bias, altitude_sigma_m=alt_sigma))

    def _process_pressures(self, tank: Sequence[Msg], chamber: Sequence[Msg]) -> None:
        """Tank and chamber pressure samples: over-pressure aborts, ignition detection."""
        ab = self._ab
        checking = (not self.aborted and self.track in fp.ABORTABLE)
        for msg in tank:
            self.tank_pa = float(msg["fluid_pressure"])
            ts = ns_to_s(int(msg["header"]["stamp"]))
            if checking and self._pt_over_db.update(self.tank_pa > ab.tank_pressure_limit_pa, ts):
                self._abort(f"tank over-pressure: {self.tank_pa:.0f} Pa > "
                            f"{ab.tank_pressure_limit_pa:.0f} Pa")
                checking = False
        for msg in chamber:
            self.chamber_pa = float(msg["fluid_pressure"])
            ts = ns_to_s(int(msg["header"]["stamp"]))
            if self.t_ignition_s is not None:
                self._chamber_peak_pa = max(self._chamber_peak_pa, self.chamber_pa)
            over = self.chamber_pa > ab.chamber_pressure_limit_pa
            if checking and self._pc_over_db.update(over, ts):
                self._abort(f"chamber over-pressure: {self.chamber_pa:.0f} Pa > "
                            f"{ab.chamber_pressure_limit_pa:.0f} Pa")
                checking = False
            ig = self._ig
            lit = self.chamber_pa > ig.chamber_pressure_threshold_pa
            if (self.t_valve_open_s is not None and self.t_ignition_s is None
                    and not self.aborted and self._ign_db.update(lit, ts)):
                self.t_ignition_s = self._t_now_s
                self._chamber_peak_pa = self.chamber_pa
                self._emit(fp.IGNITION, f"chamber pressure {self.chamber_pa:.0f} Pa")

    # ---- ignition sequence and static fire
    def _sequence(self, t: float) -> None:
        ig, mi = self._ig, self._mi
        if (self.igniter_fire and self.t_sequence_s is not None
                and t >= self.t_sequence_s + ig.igniter_on_s - 1e-12):
            self.igniter_fire = False
        if self.track != _IGNITION or self.aborted or self.t_sequence_s is None:
            return
        if self.t_valve_open_s is None:
            if t >= self.t_sequence_s + ig.valve_delay_s - 1e-12:
                self._finish_calibration()
                self.t_valve_open_s = t
                self._set_valve(ig.valve_open_position)
            return
        if (self.t_ignition_s is None and self.t_liftoff_s is None
                and t >= self.t_valve_open_s + ig.timeout_s - 1e-12):
            self._abort(f"no ignition: chamber pressure {self.chamber_pa:.0f} Pa did not pass "
                        f"{ig.chamber_pressure_threshold_pa:.0f} Pa within {ig.timeout_s:g} s "
                        "of valve opening")
            return
        if not self._static_fire:
            return
        burn_end = (mi.static_fire_burn_s > 0.0
                    and t >= self.t_valve_open_s + mi.static_fire_burn_s - 1e-12)
        if burn_end or self._burnout(t, use_accel=False):
            why = "configured burn end" if burn_end else "chamber pressure fell"
            self._emit(fp.BURNOUT, why)
            self._set_valve(0.0)
            self.igniter_fire = False
            self.track = Phase.PAD
            self.armed = False
            self.static_fire_done = True
            self._emit(fp.STATIC_FIRE_COMPLETE, f"valve closed ({why}); disarmed")

    def _burnout(self, t: float, use_accel: bool) -> bool:
        mi = self._mi
        if self.t_ignition_s is None and self.t_liftoff_s is None:
            return False
        t0 = self.t_ignition_s if self.t_ignition_s is not None else self.t_liftoff_s
        if t - t0 < mi.min_burn_s:
            return False
        low_pc = (math.isfinite(self.chamber_pa) and self._chamber_peak_pa > 0.0
                  and self.chamber_pa < mi.burnout_pressure_fraction * self._chamber_peak_pa)
        by_pc = self._burn_pc_db.update(low_pc, t)
        by_acc = use_accel and self._burn_acc_db.update(
            self._axial_m_s2 < mi.burnout_accel_m_s2, t)
        return by_pc or by_acc

    # ---- flight
    def _flight_logic(self, t: float) -> None:
        """The detectors of the current track phase (a flight; nothing on a test stand)."""
        if self._static_fire:
            return
        track, kf, r = self.track, self._filter, self._rc
        if track == _IGNITION:
            if self.t_valve_open_s is None:
                return
            ig = self._ig
            accel = self._launch_db.update(self._axial_m_s2 > ig.launch_accel_m_s2, t)
            if accel or kf.altitude_m > ig.launch_altitude_m:
                self.t_liftoff_s = t
                self.track = Phase.POWERED
                self._apogee_db.reset()
                why = "axial acceleration" if accel else "altitude"
                self._emit(fp.LAUNCH_DETECTED, f"by {why}")
            return
        if track == _POWERED:
            ab = self._ab
            tilt = att.tilt_rad(self._att)
            if not self.aborted and self._tilt_db.update(tilt > ab.tilt_limit_rad, t):
                self._abort(f"tilt {math.degrees(tilt):.1f} deg > "
                            f"{math.degrees(ab.tilt_limit_rad):.1f} deg in powered flight")
                return
            if self._burnout(t, use_accel=True):
                self.track = Phase.COAST
                self._emit(fp.BURNOUT, f"at estimated altitude {kf.altitude_m:.1f} m")
            elif self._apogee_db.update(kf.vertical_velocity_m_s <= 0.0, t):
                self._emit(fp.BURNOUT, "inferred at apogee")
                self._enter_apogee(t)
            return
        if track == _COAST:
            if self._apogee_db.update(kf.vertical_velocity_m_s <= 0.0, t):
                self._enter_apogee(t)
            return
        if track == _APOGEE:
            if t >= self.t_apogee_s + r.drogue_delay_s - 1e-12:
                self._deploy(DROGUE_STAGE)
                self.track = Phase.DROGUE
            return
        if track == _DROGUE:
            if (kf.altitude_m <= r.main_altitude_m and kf.vertical_velocity_m_s < 0.0
                    and t >= self.t_drogue_s + r.main_min_delay_s - 1e-12):
                self._deploy(MAIN_STAGE)
                self.track = Phase.MAIN
        if self.track in fp.UNDER_CANOPY:
            at_rest = self._landed_db.update(
                abs(self._f_norm_m_s2 - self._g) < r.landed_accel_tolerance_m_s2, t)
            slope = self._baro_slope.slope()
            if at_rest and slope is not None and abs(slope) < r.landed_speed_m_s:
                self.track = Phase.LANDED
                self.armed = False
                self._set_valve(0.0)
                self.igniter_fire = False
                self._emit(fp.LANDED, f"at estimated altitude {kf.altitude_m:.1f} m")

    def _enter_apogee(self, t: float) -> None:
        self.track = Phase.APOGEE
        self.t_apogee_s = t
        self._emit(fp.APOGEE, f"estimated apogee {self.apogee_estimate_m:.1f} m above the pad")
        if self._rc.drogue_delay_s == 0.0:
            self._deploy(DROGUE_STAGE)
            self.track = Phase.DROGUE

    def _deploy(self, stage: int) -> None:
        self._recovery_out.append(stage)
        where = f"at estimated altitude {self._filter.altitude_m:.1f} m"
        if stage == DROGUE_STAGE:
            self.drogue_deployed = True
            self.t_drogue_s = self._t_now_s
            self._emit(fp.DROGUE_DEPLOYED, where)
        else:
            self.main_deployed = True
            self._emit(fp.MAIN_DEPLOYED, where)

    # ---- outputs
    def _outputs(self, t_ns: int, t: float) -> Outputs:
        """This step's messages, canonical as built (see ``canonical_outputs``): every
        field, Python scalars, a header dict of its own per message."""
        valve: list[Msg] = []
        igniter: list[Msg] = []
        recovery: list[Msg] = []
        events: list[Msg] = []
        if self._first_step or self._sent_valve != self.valve_position:
            valve.append({"header": header(t_ns), "position": float(self.valve_position)})
            self._sent_valve = self.valve_position
        if self._first_step or self._sent_igniter != self.igniter_fire:
            igniter.append({"header": header(t_ns), "fire": bool(self.igniter_fire)})
            self._sent_igniter = self.igniter_fire
        self._first_step = False
        if self._recovery_out:
            recovery = [{"header": header(t_ns), "stage": s} for s in self._recovery_out]
            self._recovery_out = []
        if self._events:
            events = [{"header": header(t_ns), "name": n, "detail": d} for n, d in self._events]
            self._events = []
        return {VALVE_CMD: valve, IGNITER_CMD: igniter, RECOVERY_CMD: recovery,
                FC_EVENTS: events, FC_STATE: [self._state_msg(int(t_ns), t)]}

    def _state_msg(self, stamp_ns: int, t: float) -> Msg:
        """hybrid_msgs/FlightState: a copy of :data:`_FLIGHT_STATE` with every field set."""
        kf, q = self._filter, self._att
        track = self.track
        bias = kf.accel_bias_m_s2
        chamber_pa, tank_pa = self.chamber_pa, self.tank_pa
        m = _FLIGHT_STATE.copy()
        m["header"] = {"stamp": stamp_ns, "frame_id": ""}  # base.header, inlined
        m["phase"] = int(Phase.ABORT if self.aborted else track)  # self.phase, inlined
        m["track_phase"] = int(track)
        m["armed"] = bool(self.armed)
        m["abort_reason"] = self.abort_reason
        m["flight_time_s"] = 0.0 if self.t_liftoff_s is None else t - self.t_liftoff_s
        m["altitude_m"] = kf.altitude_m
        m["altitude_sigma_m"] = kf.altitude_sigma_m
        m["vertical_velocity_m_s"] = kf.vertical_velocity_m_s
        m["vertical_acceleration_m_s2"] = self._accel_up - bias
        m["accel_bias_m_s2"] = bias
        m["apogee_altitude_m"] = self.apogee_estimate_m
        m["attitude_w"] = q.w
        m["attitude_x"] = q.x
        m["attitude_y"] = q.y
        m["attitude_z"] = q.z
        m["tilt_rad"] = att.tilt_rad(q)
        m["body_rate_x_rad_s"], m["body_rate_y_rad_s"], m["body_rate_z_rad_s"] = self._rate
        m["chamber_pressure_pa"] = chamber_pa if math.isfinite(chamber_pa) else 0.0
        m["tank_pressure_pa"] = tank_pa if math.isfinite(tank_pa) else 0.0
        m["valve_position"] = float(self.valve_position)
        m["igniter_fire"] = bool(self.igniter_fire)
        m["drogue_deployed"] = self.drogue_deployed
        m["main_deployed"] = self.main_deployed
        return m


#: hybrid_msgs/FlightState with every field, in .msg order. Each /fc/state message is a copy
#: with all values set: copying a dict costs a fraction of building one of 23 entries.
_FLIGHT_STATE: dict[str, Any] = dict.fromkeys((
    "header", "phase", "track_phase", "armed", "abort_reason", "flight_time_s", "altitude_m",
    "altitude_sigma_m", "vertical_velocity_m_s", "vertical_acceleration_m_s2",
    "accel_bias_m_s2", "apogee_altitude_m", "attitude_w", "attitude_x", "attitude_y",
    "attitude_z", "tilt_rad", "body_rate_x_rad_s", "body_rate_y_rad_s", "body_rate_z_rad_s",
    "chamber_pressure_pa", "tank_pressure_pa", "valve_position",
    "igniter_fire", "drogue_deployed", "main_deployed"))
