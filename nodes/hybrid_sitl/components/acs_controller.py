"""acs_controller: the phase-plane bang-bang attitude control law of the USU thesis (ch. 3),
the code under test of the attitude-control scenarios.

Subscribes
- ``/vehicle/odom`` (nav_msgs/Odometry, per step) with ``attitude_source: truth`` (as in
  the thesis): ``pose.pose.orientation`` body FLU -> world ENU, ``twist.twist.angular``
  body rates FLU [rad/s].
- ``/fc/state`` (hybrid_msgs/FlightState v2, one per step) with ``attitude_source:
  estimate`` (as on real avionics): ``attitude_w/x/y/z`` and ``body_rate_x/y/z_rad_s``
  [rad/s], the flight computer's gyro-integrated attitude and bias-corrected rates.
- ``/acs/target`` (geometry_msgs/QuaternionStamped, sporadic, from anyone): a new target
  attitude (body FLU -> world ENU); until one arrives, the ``target`` parameters.
Publishes
- ``/acs/thruster_cmd`` (hybrid_msgs/ThrusterCommand): ``on`` [bool x thruster_count] at
  step 0 and whenever a thruster changes.
- ``/acs/state`` (hybrid_msgs/AcsState): one message per control tick, stamped at the tick:
  angle and rate errors [rad, rad/s], the switching lines at the error [rad/s], the envelope
  [rad/s, rad], the minimum activation time [s], the torque sign per axis, which thrusters
  fire, the target [rad].
Parameters (``AcsControllerParams``, in ``components.acs_controller_params``)
- ``pitch``, ``yaw``, ``roll`` (roll off unless ``roll.enabled``): ``positive_thruster``,
  ``negative_thruster`` (indices), ``torque_nm`` [N m] of one thruster about the axis,
  ``inertia_kg_m2`` [kg m^2]; ``thruster_count`` [1] (must equal the motor's ``acs.count``
  and the vehicle's thruster layout: checked when the scenario loads).
- ``time_constant_s`` [s] (tau: switching-line slope -1/tau, eq. 3.9), ``angle_limit_deg``
  [deg] (envelope half-width), ``min_activation_time_s`` [s] (t_min, also the envelope
  height N t_min / I_a, eq. 3.11), ``control_rate_hz`` [Hz] (the thesis: 1000; 200 for
  its case 1), ``error_model`` (``euler``: eq. 3.5, ``small_angle``: eq. 3.6),
  ``attitude_source`` (``truth`` | ``estimate``), ``target`` (``elevation_deg``,
  ``azimuth_deg``, ``bank_deg``); ``step_s`` [s] from ``/**``.

The law itself is ``models.phase_plane`` (pure): per enabled axis, fire against the rate
above the upper or below the lower switching line, coast inside the hysteresis band, never
stop a burn before ``min_activation_time_s``.

Control rate and the bus: the law runs at its own ticks, k / ``control_rate_hz``; at bus
step t_k it runs every tick in (t_{k-1}, t_k] with the latest attitude it has (the one
stamped t_{k-1}: a participant sees last step's messages), and the command of the last
tick goes out stamped t_k, so the motor applies it from t_k. A control period longer than
the bus step holds the command between ticks. A control period shorter than the bus step
gains nothing: the controller only sees the attitude at the bus rate and can only switch a
thruster at a bus step, so its effective rate is the bus rate (the extra ticks repeat the
same decision, a burn's end rounded up to the bus step). Run a thesis' 1 kHz controller on a
1 ms bus (the USU scenarios do).
"""

from __future__ import annotations

from typing import Any, ClassVar

from hybrid_sitl import topics
from hybrid_sitl.components.acs_controller_params import AcsControllerParams
from hybrid_sitl.components.base import Component, Inputs, Msg, Outputs
from hybrid_sitl.models import phase_plane as pp
from hybrid_sitl.models.frames import euler_angles

__all__ = ["AcsController", "AcsControllerParams"]

SOURCE_NONE, SOURCE_TRUTH, SOURCE_ESTIMATE = 0, 1, 2
#: (stamp [ns], quaternion w, x, y, z, body rates x, y, z FLU [rad/s])
Measurement = tuple[int, float, float, float, float, float, float, float]


def _from_odom(msg: Msg) -> Measurement:
    q = msg["pose"]["pose"]["orientation"]
    w = msg["twist"]["twist"]["angular"]
    return (int(msg["header"]["stamp"]), float(q["w"]), float(q["x"]), float(q["y"]),
            float(q["z"]), float(w["x"]), float(w["y"]), float(w["z"]))


def _from_fc(msg: Msg) -> Measurement:
    return (int(msg["header"]["stamp"]), float(msg["attitude_w"]), float(msg["attitude_x"]),
            float(msg["attitude_y"]), float(msg["attitude_z"]),
            float(msg["body_rate_x_rad_s"]), float(msg["body_rate_y_rad_s"]),
            float(msg["body_rate_z_rad_s"]))


class AcsController(Component):
    """The attitude controller (module docstring)."""

    name: ClassVar[str] = "acs_controller"
    subscribes: ClassVar[tuple[str, ...]] = (topics.ODOM, topics.FC_STATE, topics.ACS_TARGET)
    publishes: ClassVar[tuple[str, ...]] = (topics.THRUSTER_CMD, topics.ACS_STATE)
    Params: ClassVar[type] = AcsControllerParams
    canonical_outputs: ClassVar[bool] = True
    params: AcsControllerParams

    def reset(self) -> None:
        p = self.params
        self._period_ns = p.control_period_ns
        self._next_tick_ns = 0
        self._source_topic = topics.ODOM if p.attitude_source == "truth" else topics.FC_STATE
        self._read = _from_odom if p.attitude_source == "truth" else _from_fc
        self._source_id = SOURCE_TRUTH if p.attitude_source == "truth" else SOURCE_ESTIMATE
        self._errors = pp.errors_euler if p.error_model == "euler" else pp.errors_small_angle
        self.set_target(*p.target.radians())
        axes = p.axes()
        self._laws = tuple(p.law(a) for a in axes)
        self._enabled = [bool(a.enabled) for a in axes]
        self._thrusters = tuple((a.positive_thruster, a.negative_thruster) for a in axes)
        self._envelope_rate = [law.rate_limit_rad_s for law in self._laws]
        self._envelope_angle = [law.angle_limit_rad for law in self._laws]
        self._t_min_s = float(p.min_activation_time_s)
        self.axis_states = [pp.COAST, pp.COAST, pp.COAST]
        self._meas: Measurement | None = None
        self._on = [False] * p.thruster_count
        self._sent: list[bool] | None = None

    def set_target(self, bank_rad: float, elevation_rad: float, azimuth_rad: float) -> None:
        """Hold this attitude from now on (Euler angles of ``models.frames``) [rad]."""
        self.target = (bank_rad, elevation_rad, azimuth_rad)

    # ---------------------------------------------------------------- step
    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        src = inputs.get(self._source_topic)
        if src:
            self._meas = self._read(src[-1])
        tgt = inputs.get(topics.ACS_TARGET)
        if tgt:
            q = tgt[-1]["quaternion"]
            self.set_target(*euler_angles(float(q["w"]), float(q["x"]), float(q["y"]),
                                             float(q["z"])))
        states: list[Msg] = []
        while self._next_tick_ns <= t_ns:
            states.append(self._tick(self._next_tick_ns))
            self._next_tick_ns += self._period_ns
        out: Outputs = {topics.ACS_STATE: states}
        if self._sent != self._on:
            self._sent = list(self._on)
            out[topics.THRUSTER_CMD] = [{"header": {"stamp": int(t_ns), "frame_id": ""},
                                         "on": list(self._on)}]
        return out

    def _tick(self, tick_ns: int) -> Msg:
        """One run of the law at ``tick_ns`` with the latest measurement."""
        meas = self._meas
        if meas is None:
            return self._state_msg(tick_ns, SOURCE_NONE, 0, [0.0] * 3, [0.0] * 3)
        stamp, qw, qx, qy, qz, wx, wy, wz = meas
        bank, elevation, azimuth = euler_angles(qw, qx, qy, qz)
        b0, e0, a0 = self.target
        angles = list(self._errors(bank, elevation, azimuth, b0, e0, a0))
        rates = [wx, wy, wz]
        on = [False] * len(self._on)
        states = self.axis_states
        for i in range(3):
            if not self._enabled[i]:
                continue
            st = pp.decide(angles[i], rates[i], tick_ns, states[i], self._laws[i])
            states[i] = st
            if st.torque:
                on[self._thrusters[i][0 if st.torque > 0 else 1]] = True
        self._on = on
        return self._state_msg(tick_ns, self._source_id, stamp, angles, rates)

    def _state_msg(self, tick_ns: int, source: int, stamp: int, angles: list[float],
                   rates: list[float]) -> Msg:
        """hybrid_msgs/AcsState, canonical as built."""
        upper, lower = [], []
        for angle, law in zip(angles, self._laws, strict=True):
            hi, lo = pp.switching_lines(angle, law)
            upper.append(hi)
            lower.append(lo)
        b0, e0, a0 = self.target
        msg: dict[str, Any] = {
            "header": {"stamp": int(tick_ns), "frame_id": "base_link"},
            "attitude_source": source, "measurement_stamp_ns": int(stamp),
            "angle_error_rad": angles, "rate_error_rad_s": rates,
            "upper_switching_rad_s": upper, "lower_switching_rad_s": lower,
            "envelope_rate_rad_s": list(self._envelope_rate),
            "envelope_angle_rad": list(self._envelope_angle),
            "min_activation_time_s": self._t_min_s,
            "torque_direction": [s.torque for s in self.axis_states],
            "axis_enabled": list(self._enabled), "thruster_on": list(self._on),
            "target_bank_rad": b0, "target_elevation_rad": e0, "target_azimuth_rad": a0}
        return msg
