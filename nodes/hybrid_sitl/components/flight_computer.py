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
- ``/fc/events`` FlightEvent: ``name`` (``components.flight_events``: what each detects),
  ``detail`` (what was detected in words, then ``key=value`` figures); ``/fc/state``
  FlightState every step (version 2: with the body rates, gyro minus bias, for the
  attitude controller).

Services (``components.flight_services``; the nodes serve them as std_srvs/Trigger from
``services``): ``/fc/arm``, ``/fc/disarm``, ``/fc/launch``, ``/fc/abort``, each a method
``(t_ns) -> (success, message)``; the effect is published at the next step. Interlocks: arm
only on the pad, disarm only when armed, launch only when armed, abort from ARMED through
COAST; a refusal says why.

Parameters (``Params``, with its parts in ``components.flight_computer_params``; all SI):
``countdown`` (``manual``, ``arm_time_s``, ``launch_time_s``), ``ignition``
(``IgnitionSequenceParams``, Stanford Table 1: igniter at 0, valve at ``valve_delay_s`` =
0.3 s; ``timeout_s`` after the valve opens for the chamber pressure to pass
``chamber_pressure_threshold_pa``; lift-off detection), ``aborts`` (over-pressure limits,
tilt limit during powered flight), ``recovery`` (drogue at apogee, main at
``main_altitude_m`` = 457.2 m = 1500 ft, landing detection), ``estimator`` (the Kalman
filter noise model, ``models.estimator.KalmanParams``), ``mission`` (``kind``: "flight" or
"static_fire"; burnout detection; static-fire burn end).

Pieces (one module each; this class wires them and builds ``/fc/state``):
- ``components.flight_estimation.FlightEstimator``: pad calibration, attitude, vertical
  Kalman filter, apogee estimate (``models.estimator``, ``models.attitude_estimator``);
- ``components.flight_sequence.FlightSequence``: the phase logic (countdown, ignition
  sequence, lift-off, burnout, apogee, recovery, landing, aborts, static fire);
- ``components.flight_commands.Commands``: valve, igniter and recovery commands and the
  events, published on change;
- ``components.flight_events``: the event names, what each detects, their details;
- ``components.flight_services``: the service names and interlocks;
- ``components.flight_phases``: phases, debounced detectors.

A step: the motion samples go to the estimator (stamp order), the pressure samples to the
phase logic (over-pressure aborts, ignition), then the phase logic runs its countdown,
sequence and detectors, and the commands, events and state are published.

Cost: ``step`` runs at the bus rate in every batch run, so the estimator state is updated
in place (``models.attitude_estimator.Attitude``, ``models.estimator.VerticalFilter``, ``Q``
memoised per IMU interval) and the messages are built canonical (``canonical_outputs``: the
batch engine passes them on without a copy). ``q`` and ``kf`` give the estimate as the
immutable values.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

from hybrid_sitl.components import flight_services
from hybrid_sitl.components.base import Component, Inputs, Msg, Outputs
from hybrid_sitl.components.flight_commands import Commands
from hybrid_sitl.components.flight_computer_params import Params
from hybrid_sitl.components.flight_estimation import FlightEstimator
from hybrid_sitl.components.flight_phases import UNDER_CANOPY, Phase
from hybrid_sitl.components.flight_sequence import FlightSequence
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


class FlightComputer(Component):
    """The simulated flight computer. See the module docstring for the I/O contract."""

    name = "flight_computer"
    subscribes = (IMU, BARO, GPS, TANK_PRESSURE, CHAMBER_PRESSURE)
    publishes = (VALVE_CMD, IGNITER_CMD, RECOVERY_CMD, FC_EVENTS, FC_STATE)
    Params = Params
    canonical_outputs: ClassVar[bool] = True
    services: ClassVar[dict[str, str]] = flight_services.SERVICES

    # ---------------------------------------------------------------- lifecycle
    def reset(self) -> None:
        """Back to the pad, disarmed, valve closed, calibration restarted."""
        p = self.params
        self.estimator = FlightEstimator(p.estimator, p.recovery.landed_hold_s)
        self.commands = Commands()
        self.sequence = FlightSequence(p, self.estimator, self.commands)

    @property
    def q(self) -> att.Quaternion:
        """The attitude estimate, body FLU -> world ENU."""
        return self.estimator.attitude.quaternion()

    @property
    def kf(self) -> est.KalmanState:
        """The vertical-channel estimate and its covariance."""
        return self.estimator.filter.state()

    @property
    def phase(self) -> Phase:
        """The published phase: ABORT after an abort, otherwise the nominal track."""
        return self.sequence.phase

    @property
    def armed(self) -> bool:
        """True from ARMED until disarm, landing or the end of a static fire."""
        return self.sequence.armed

    @property
    def abort_reason(self) -> str:
        """Why the flight computer aborted ("" unless it did)."""
        return self.sequence.abort_reason

    @property
    def valve_position(self) -> float:
        """The commanded main valve position [1]."""
        return self.commands.valve_position

    @property
    def igniter_fire(self) -> bool:
        """True while the igniter is commanded on."""
        return self.commands.igniter_fire

    @property
    def drogue_deployed(self) -> bool:
        """True once the drogue was commanded."""
        return self.sequence.drogue_deployed

    @property
    def main_deployed(self) -> bool:
        """True once the main was commanded."""
        return self.sequence.main_deployed

    @property
    def apogee_estimate_m(self) -> float:
        """The highest estimated altitude since lift-off [m above the pad]."""
        return self.estimator.apogee_estimate_m

    def finished(self) -> bool:
        """Landed, static fire complete, or aborted on the ground with the valve closed."""
        return self.sequence.finished()

    # ---------------------------------------------------------------- services
    def arm(self, t_ns: int) -> tuple[bool, str]:
        """/fc/arm (``components.flight_services``)."""
        return self.sequence.arm(t_ns)

    def disarm(self, t_ns: int) -> tuple[bool, str]:
        """/fc/disarm."""
        return self.sequence.disarm(t_ns)

    def launch(self, t_ns: int) -> tuple[bool, str]:
        """/fc/launch: start the ignition sequence (igniter now, valve after the delay)."""
        return self.sequence.launch(t_ns)

    def abort(self, t_ns: int) -> tuple[bool, str]:
        """/fc/abort."""
        return self.sequence.abort(t_ns)

    # ---------------------------------------------------------------- step
    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        """Estimate from last step's sensor messages, run the phase logic, publish."""
        t = ns_to_s(t_ns)
        sequence = self.sequence
        imu, baro = inputs.get(IMU), inputs.get(BARO)
        if imu or baro:
            self.estimator.take_motion(imu or (), baro or (),
                                       descending=sequence.t_apogee_s is not None,
                                       under_canopy=sequence.track in UNDER_CANOPY,
                                       in_flight=sequence.t_liftoff_s is not None)
        tank, chamber = inputs.get(TANK_PRESSURE), inputs.get(CHAMBER_PRESSURE)
        if tank or chamber:
            sequence.on_pressures(tank or (), chamber or (), t)
        sequence.step(t_ns, t)
        out: Outputs = self.commands.messages(t_ns)
        out[FC_STATE] = [self._state_msg(int(t_ns), t)]
        return out

    # ---------------------------------------------------------------- /fc/state
    def _state_msg(self, stamp_ns: int, t: float) -> Msg:
        """hybrid_msgs/FlightState: a copy of :data:`_FLIGHT_STATE` with every field set.

        The one place the state message is built: a field added to FlightState.msg gets
        its line here and its name in :data:`_FLIGHT_STATE`.
        """
        estimate, sequence, commands = self.estimator, self.sequence, self.commands
        kf, q = estimate.filter, estimate.attitude
        track = sequence.track
        bias = kf.accel_bias_m_s2
        chamber_pa, tank_pa = sequence.chamber_pa, sequence.tank_pa
        t_liftoff_s = sequence.t_liftoff_s
        m = _FLIGHT_STATE.copy()
        m["header"] = {"stamp": stamp_ns, "frame_id": ""}  # base.header, inlined
        m["phase"] = int(Phase.ABORT if sequence.aborted else track)  # .phase, inlined
        m["track_phase"] = int(track)
        m["armed"] = bool(sequence.armed)
        m["abort_reason"] = sequence.abort_reason
        m["flight_time_s"] = 0.0 if t_liftoff_s is None else t - t_liftoff_s
        m["altitude_m"] = kf.altitude_m
        m["altitude_sigma_m"] = kf.altitude_sigma_m
        m["vertical_velocity_m_s"] = kf.vertical_velocity_m_s
        m["vertical_acceleration_m_s2"] = estimate.accel_up_m_s2 - bias
        m["accel_bias_m_s2"] = bias
        m["apogee_altitude_m"] = estimate.apogee_estimate_m
        m["attitude_w"] = q.w
        m["attitude_x"] = q.x
        m["attitude_y"] = q.y
        m["attitude_z"] = q.z
        m["tilt_rad"] = att.tilt_rad(q)
        m["body_rate_x_rad_s"], m["body_rate_y_rad_s"], m["body_rate_z_rad_s"] = \
            self.estimator.body_rate_flu_rad_s
        m["chamber_pressure_pa"] = chamber_pa if math.isfinite(chamber_pa) else 0.0
        m["tank_pressure_pa"] = tank_pa if math.isfinite(tank_pa) else 0.0
        m["valve_position"] = float(commands.valve_position)
        m["igniter_fire"] = bool(commands.igniter_fire)
        m["drogue_deployed"] = sequence.drogue_deployed
        m["main_deployed"] = sequence.main_deployed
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
