"""The flight computer's phase logic: countdown, ignition sequence, detectors, aborts.

Part of ``components.flight_computer``. One :class:`FlightSequence` per run moves the
*track* phase along the nominal sequence of ``components.flight_phases`` and reacts to the
services (``components.flight_services`` interlocks):

- countdown (``countdown.*``): arm at ``arm_time_s``, launch at ``launch_time_s`` unless
  ``manual``; a refused step is a COUNTDOWN_HOLD event;
- ignition sequence (``ignition.*``, Stanford Table 1): igniter at launch for
  ``igniter_on_s``, valve at ``valve_delay_s`` (the pad calibration ends then), ignition
  when the chamber pressure has stayed above ``chamber_pressure_threshold_pa`` for
  ``confirm_s``, an abort when it has not within ``timeout_s`` of the valve opening;
- lift-off: axial specific force above ``launch_accel_m_s2`` for ``launch_hold_s`` or
  estimated altitude above ``launch_altitude_m``;
- burnout (``mission.*``): chamber pressure below ``burnout_pressure_fraction`` of its
  peak, or in flight axial specific force below ``burnout_accel_m_s2``, for
  ``burnout_hold_s``, at least ``min_burn_s`` after ignition (with N2O and the default
  fraction: the end of the liquid phase, not of thrust; ``components.flight_events``);
- apogee: estimated vertical velocity <= 0 for ``recovery.apogee_hold_s``; drogue at
  apogee plus ``drogue_delay_s``; main at ``main_altitude_m`` while descending, at least
  ``main_min_delay_s`` after the drogue; landed: at rest (|specific force| within
  ``landed_accel_tolerance_m_s2`` of g and the barometric altitude's slope below
  ``landed_speed_m_s``, for ``landed_hold_s``);
- aborts (``aborts.*``): tank or chamber over-pressure from ARMED through COAST, tilt in
  powered flight, no ignition, /fc/abort: valve closed, igniter off, ABORT event. On the
  ground that is the end; in flight the published phase is ABORT while the track runs on
  (drogue at apogee, main at its altitude, landing).
- static fire (``mission.kind``): the same countdown and ignition sequence, never leaving
  the ground phases; the valve closes ``static_fire_burn_s`` after it opened if that is
  > 0, otherwise at burnout; then the phase returns to PAD, disarmed.

Everything it commands and announces goes through ``components.flight_commands.Commands``;
what it knows of the flight comes from ``components.flight_estimation.FlightEstimator``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from hybrid_sitl.components import flight_events as ev
from hybrid_sitl.components import flight_phases as fp
from hybrid_sitl.components import flight_services as services
from hybrid_sitl.components import recovery_stages
from hybrid_sitl.components.base import Msg
from hybrid_sitl.components.flight_commands import Commands
from hybrid_sitl.components.flight_computer_params import Params
from hybrid_sitl.components.flight_estimation import FlightEstimator
from hybrid_sitl.components.flight_phases import Debounce, Phase
from hybrid_sitl.timebase import ns_to_s

__all__ = ["FlightSequence"]

# The phases the step compares with, bound once: looking a member up on an Enum class costs
# ~0.1 us (its metaclass), several times a step otherwise.
_IGNITION, _POWERED, _COAST = Phase.IGNITION, Phase.POWERED, Phase.COAST
_APOGEE, _DROGUE = Phase.APOGEE, Phase.DROGUE


class FlightSequence:
    """The track phase, the sequence times and the detectors (see the module doc)."""

    def __init__(self, params: Params, estimator: FlightEstimator, commands: Commands) -> None:
        p = params
        self._countdown_params = p.countdown
        self._ignition_params = p.ignition
        self._abort_params = p.aborts
        self._recovery_params = p.recovery
        self._mission_params = p.mission
        self._manual = p.countdown.manual
        self._static_fire = p.mission.kind == "static_fire"
        self._estimator = estimator
        self._commands = commands
        self.track = Phase.PAD
        self.aborted = False
        self.abort_reason = ""
        self.armed = False
        self.static_fire_done = False
        self.drogue_deployed = False
        self.main_deployed = False
        self._auto_arm_done = False
        self._auto_launch_done = False
        # sequence times [s] (None: not yet)
        self.t_sequence_start_s: float | None = None
        self.t_valve_open_s: float | None = None
        self.t_ignition_s: float | None = None
        self.t_liftoff_s: float | None = None
        self.t_apogee_s: float | None = None
        self.t_drogue_s: float | None = None
        # last pressure readings [Pa] (NaN: none yet) and the chamber's peak since ignition
        self.chamber_pa = math.nan
        self.tank_pa = math.nan
        self._chamber_peak_pa = 0.0
        # detectors
        recovery, ignition = p.recovery, p.ignition
        aborts, mission = p.aborts, p.mission
        self._ignition_db = Debounce(ignition.confirm_s)
        self._launch_db = Debounce(ignition.launch_hold_s)
        self._chamber_over_db = Debounce(aborts.overpressure_hold_s)
        self._tank_over_db = Debounce(aborts.overpressure_hold_s)
        self._tilt_db = Debounce(aborts.tilt_hold_s)
        self._burnout_pressure_db = Debounce(mission.burnout_hold_s)
        self._burnout_accel_db = Debounce(mission.burnout_hold_s)
        self._apogee_db = Debounce(recovery.apogee_hold_s)
        self._landed_db = Debounce(recovery.landed_hold_s)

    @property
    def phase(self) -> Phase:
        """The published phase: ABORT after an abort, otherwise the track phase."""
        return Phase.ABORT if self.aborted else self.track

    def finished(self) -> bool:
        """Landed, static fire complete, or aborted on the ground with the valve closed."""
        if self.track == Phase.LANDED or self.static_fire_done:
            return True
        return (self.aborted and self.t_liftoff_s is None
                and self._commands.valve_position == 0.0)

    # ---------------------------------------------------------------- services
    def arm(self, t_ns: int, by: str = "/fc/arm") -> tuple[bool, str]:
        """/fc/arm (and the countdown's arm step, ``by`` "the countdown")."""
        ok, msg = services.check_arm(self.track, self.aborted)
        if ok and self.static_fire_done:
            ok, msg = False, "refused: static fire complete; reset the run to fire again"
        if ok:
            self.track = Phase.ARMED
            self.armed = True
            self._commands.emit(ev.ARMED, f"armed on the pad by {by}")
        return ok, msg

    def disarm(self, t_ns: int) -> tuple[bool, str]:
        """/fc/disarm."""
        ok, msg = services.check_disarm(self.track, self.aborted)
        if ok:
            self.track = Phase.PAD
            self.armed = False
            self._commands.emit(ev.DISARMED, "disarmed by /fc/disarm")
        return ok, msg

    def launch(self, t_ns: int, by: str = "/fc/launch") -> tuple[bool, str]:
        """/fc/launch (and the countdown's launch step, ``by`` "the countdown"): start the
        ignition sequence."""
        ok, msg = services.check_launch(self.track, self.aborted)
        if ok:
            self.track = Phase.IGNITION
            self.t_sequence_start_s = ns_to_s(t_ns)
            ignition, commands = self._ignition_params, self._commands
            commands.igniter_fire = True
            commands.emit(ev.LAUNCH_COMMANDED, ev.launch_commanded(by, ignition))
            commands.emit(ev.IGNITER_FIRED, ev.igniter_fired(ignition))
        return ok, msg

    def abort(self, t_ns: int) -> tuple[bool, str]:
        """/fc/abort."""
        ok, msg = services.check_abort(self.track, self.aborted)
        if ok:
            self._abort("commanded by /fc/abort")
        return ok, msg

    # ---------------------------------------------------------------- step
    def on_pressures(self, tank: Sequence[Msg], chamber: Sequence[Msg], t: float) -> None:
        """Tank and chamber pressure samples: over-pressure aborts, ignition detection."""
        limits = self._abort_params
        checking = (not self.aborted and self.track in fp.ABORTABLE)
        for msg in tank:
            self.tank_pa = float(msg["fluid_pressure"])
            ts = ns_to_s(int(msg["header"]["stamp"]))
            over = self.tank_pa > limits.tank_pressure_limit_pa
            if checking and self._tank_over_db.update(over, ts):
                self._abort(f"tank over-pressure: {self.tank_pa:.0f} Pa > "
                            f"{limits.tank_pressure_limit_pa:.0f} Pa")
                checking = False
        for msg in chamber:
            self.chamber_pa = float(msg["fluid_pressure"])
            ts = ns_to_s(int(msg["header"]["stamp"]))
            if self.t_ignition_s is not None:
                self._chamber_peak_pa = max(self._chamber_peak_pa, self.chamber_pa)
            over = self.chamber_pa > limits.chamber_pressure_limit_pa
            if checking and self._chamber_over_db.update(over, ts):
                self._abort(f"chamber over-pressure: {self.chamber_pa:.0f} Pa > "
                            f"{limits.chamber_pressure_limit_pa:.0f} Pa")
                checking = False
            ignition = self._ignition_params
            lit = self.chamber_pa > ignition.chamber_pressure_threshold_pa
            if (self.t_valve_open_s is not None and self.t_ignition_s is None
                    and not self.aborted and self._ignition_db.update(lit, ts)):
                self.t_ignition_s = t
                self._chamber_peak_pa = self.chamber_pa
                self._commands.emit(ev.IGNITION, ev.ignition(ignition, self.chamber_pa))

    def step(self, t_ns: int, t: float) -> None:
        """The step's countdown, ignition sequence and flight detectors."""
        if not self._manual and not (self._auto_arm_done and self._auto_launch_done):
            self._countdown(t_ns, t)
        if self._commands.igniter_fire or self.track == _IGNITION:
            self._ignition_sequence(t)   # nothing to sequence otherwise
        if not self._static_fire:
            self._flight(t)

    # ---------------------------------------------------------------- internals
    def _abort(self, reason: str) -> None:
        self.aborted = True
        self.abort_reason = reason
        commands = self._commands
        commands.emit(ev.ABORT, reason)
        commands.set_valve(0.0, "abort")
        commands.igniter_fire = False
        if self.track == Phase.POWERED:
            self.track = Phase.COAST
        if self.t_liftoff_s is None:
            self.armed = False

    def _countdown(self, t_ns: int, t: float) -> None:
        c = self._countdown_params
        # A step already taken by a service call (armed early, launched early) is skipped.
        if not self._auto_arm_done and t >= c.arm_time_s - 1e-12:
            self._auto_arm_done = True
            if self.track == Phase.PAD or self.aborted:
                ok, msg = self.arm(t_ns, by="the countdown")
                if not ok:
                    self._commands.emit(ev.COUNTDOWN_HOLD, f"countdown arm {msg}")
        if not self._auto_launch_done and t >= c.launch_time_s - 1e-12:
            self._auto_launch_done = True
            if self.track in (Phase.PAD, Phase.ARMED) or self.aborted:
                ok, msg = self.launch(t_ns, by="the countdown")
                if not ok:
                    self._commands.emit(ev.COUNTDOWN_HOLD, f"countdown launch {msg}")

    def _ignition_sequence(self, t: float) -> None:
        """Igniter off after its time, valve open after its delay, no-ignition abort, and
        on a test stand the end of the burn."""
        ignition, commands = self._ignition_params, self._commands
        t0 = self.t_sequence_start_s
        if commands.igniter_fire and t0 is not None and t >= t0 + ignition.igniter_on_s - 1e-12:
            commands.igniter_fire = False
        if self.track != _IGNITION or self.aborted or t0 is None:
            return
        t_open = self.t_valve_open_s
        if t_open is None:
            if t >= t0 + ignition.valve_delay_s - 1e-12:
                self._estimator.finish_calibration()
                self.t_valve_open_s = t
                commands.set_valve(ignition.valve_open_position,
                                   f"{ignition.valve_delay_s:g} s after the igniter")
            return
        if (self.t_ignition_s is None and self.t_liftoff_s is None
                and t >= t_open + ignition.timeout_s - 1e-12):
            self._abort(f"no ignition: chamber pressure {self.chamber_pa:.0f} Pa did not pass "
                        f"{ignition.chamber_pressure_threshold_pa:.0f} Pa within "
                        f"{ignition.timeout_s:g} s of valve opening")
            return
        if self._static_fire:
            self._static_fire_end(t, t_open)

    def _static_fire_end(self, t: float, t_valve_open_s: float) -> None:
        mission = self._mission_params
        burn_end = (mission.static_fire_burn_s > 0.0
                    and t >= t_valve_open_s + mission.static_fire_burn_s - 1e-12)
        if burn_end or self._burnout(t, use_accel=False):
            commands = self._commands
            if burn_end:
                why = "configured burn end"
                commands.emit(ev.BURNOUT, ev.burn_end(mission))
            else:
                why = "chamber pressure fell"
                commands.emit(ev.BURNOUT, ev.low_chamber_pressure(
                    mission, self.chamber_pa, self._chamber_peak_pa))
            commands.set_valve(0.0, why)
            commands.igniter_fire = False
            self.track = Phase.PAD
            self.armed = False
            self.static_fire_done = True
            commands.emit(ev.STATIC_FIRE_COMPLETE, f"valve closed ({why}); disarmed")

    def _burnout(self, t: float, use_accel: bool) -> str:
        """"pressure" or "accel" once a burnout criterion has held (see the module doc),
        else ""; both detectors see every step."""
        mission = self._mission_params
        t0 = self.t_ignition_s if self.t_ignition_s is not None else self.t_liftoff_s
        if t0 is None:
            return ""
        if t - t0 < mission.min_burn_s:
            return ""
        low_pc = (math.isfinite(self.chamber_pa) and self._chamber_peak_pa > 0.0
                  and self.chamber_pa < mission.burnout_pressure_fraction * self._chamber_peak_pa)
        by_pc = self._burnout_pressure_db.update(low_pc, t)
        by_acc = use_accel and self._burnout_accel_db.update(
            self._estimator.axial_m_s2 < mission.burnout_accel_m_s2, t)
        return "pressure" if by_pc else "accel" if by_acc else ""

    def _flight(self, t: float) -> None:
        """The detectors of the current track phase in flight."""
        track, estimate = self.track, self._estimator
        kf = estimate.filter
        if track == _IGNITION:
            if self.t_valve_open_s is None:
                return
            ignition = self._ignition_params
            accel = self._launch_db.update(estimate.axial_m_s2 > ignition.launch_accel_m_s2, t)
            if accel or kf.altitude_m > ignition.launch_altitude_m:
                self.t_liftoff_s = t
                self.track = Phase.POWERED
                self._apogee_db.reset()
                self._commands.emit(ev.LAUNCH_DETECTED, ev.lift_off(
                    ignition, accel, kf.altitude_m, estimate.axial_m_s2))
            return
        if track == _POWERED:
            limits = self._abort_params
            tilt = estimate.tilt_rad()
            if not self.aborted and self._tilt_db.update(tilt > limits.tilt_limit_rad, t):
                self._abort(f"tilt {math.degrees(tilt):.1f} deg > "
                            f"{math.degrees(limits.tilt_limit_rad):.1f} deg in powered flight")
                return
            burnout = self._burnout(t, use_accel=True)
            if burnout:
                self.track = Phase.COAST
                self._commands.emit(ev.BURNOUT, self._burnout_detail(burnout))
            elif self._apogee_db.update(kf.vertical_velocity_m_s <= 0.0, t):
                self._commands.emit(ev.BURNOUT, ev.burnout_at_apogee(kf.altitude_m))
                self._enter_apogee(t)
            return
        if track == _COAST:
            if self._apogee_db.update(kf.vertical_velocity_m_s <= 0.0, t):
                self._enter_apogee(t)
            return
        recovery = self._recovery_params
        if track == _APOGEE:
            assert self.t_apogee_s is not None   # set on entering APOGEE
            if t >= self.t_apogee_s + recovery.drogue_delay_s - 1e-12:
                self._deploy(recovery_stages.DROGUE, t)
                self.track = Phase.DROGUE
            return
        if track == _DROGUE:
            assert self.t_drogue_s is not None   # set on the drogue's deployment
            if (kf.altitude_m <= recovery.main_altitude_m and kf.vertical_velocity_m_s < 0.0
                    and t >= self.t_drogue_s + recovery.main_min_delay_s - 1e-12):
                self._deploy(recovery_stages.MAIN, t)
                self.track = Phase.MAIN
        if self.track in fp.UNDER_CANOPY:
            self._landing(t)

    def _burnout_detail(self, criterion: str) -> str:
        mission, estimate = self._mission_params, self._estimator
        altitude_m = estimate.filter.altitude_m
        if criterion == "pressure":
            return ev.low_chamber_pressure(mission, self.chamber_pa, self._chamber_peak_pa,
                                           altitude_m=altitude_m)
        return ev.low_acceleration(mission, estimate.axial_m_s2, altitude_m)

    def _landing(self, t: float) -> None:
        recovery, estimate = self._recovery_params, self._estimator
        at_rest = self._landed_db.update(
            abs(estimate.specific_force_m_s2 - estimate.gravity_m_s2)
            < recovery.landed_accel_tolerance_m_s2, t)
        slope = estimate.baro_slope.slope()
        if at_rest and slope is not None and abs(slope) < recovery.landed_speed_m_s:
            self.track = Phase.LANDED
            self.armed = False
            commands = self._commands
            commands.set_valve(0.0, "landed")
            commands.igniter_fire = False
            commands.emit(ev.LANDED, ev.landed(recovery, estimate.filter.altitude_m, slope))

    def _enter_apogee(self, t: float) -> None:
        self.track = Phase.APOGEE
        self.t_apogee_s = t
        self._commands.emit(ev.APOGEE, ev.apogee(self._recovery_params,
                                                 self._estimator.apogee_estimate_m))
        if self._recovery_params.drogue_delay_s == 0.0:
            self._deploy(recovery_stages.DROGUE, t)
            self.track = Phase.DROGUE

    def _deploy(self, stage: int, t: float) -> None:
        self._commands.deploy(stage)
        recovery, kf = self._recovery_params, self._estimator.filter
        altitude_m, velocity_m_s = kf.altitude_m, kf.vertical_velocity_m_s
        if stage == recovery_stages.DROGUE:
            self.drogue_deployed = True
            self.t_drogue_s = t
            self._commands.emit(ev.DROGUE_DEPLOYED, ev.drogue(recovery, altitude_m, velocity_m_s))
        else:
            self.main_deployed = True
            self._commands.emit(ev.MAIN_DEPLOYED, ev.main(recovery, altitude_m, velocity_m_s))
