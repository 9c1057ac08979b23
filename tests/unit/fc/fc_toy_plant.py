"""A closed-loop toy plant for flight-computer tests: analytic 1-D flight, noisy sensors.

Vertical point mass at a fixed launch tilt (nose tilted by ``tilt_rad`` towards east):
- boost: constant specific force ``thrust_accel_m_s2`` along the nose for ``burn_s``, no
  drag, so ``a = A cos(theta) - g`` and the trajectory is exact piecewise-constant
  acceleration;
- coast: ballistic, specific force 0;
- after a recovery command: quadratic drag with terminal speed ``drogue_terminal_m_s`` /
  ``main_terminal_m_s`` (RK2 on the step);
- ground: at rest, specific force (0, 0, g) world.

The motor reacts to the FC: it lights ``ignition_lag_s`` after the valve opens if the
igniter was fired and ``ignites`` is set, and stops at the end of the burn or when the valve
closes. Drag-free boost and coast give the analytic apogee ``apogee_truth()``.

Sensor messages use the exact ROS field layout (sensor_msgs/Imu, FluidPressure); the
barometer uses ``hybrid_sitl.models.atmosphere.us76`` (an implementation independent of the
FC's inverse).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hybrid_sitl.components.base import header
from hybrid_sitl.engine.record import Record
from hybrid_sitl.models.atmosphere import us76
from hybrid_sitl.timebase import s_to_ns
from hybrid_sitl.topics import (
    BARO,
    CHAMBER_PRESSURE,
    FC_EVENTS,
    IGNITER_CMD,
    IMU,
    ODOM,
    RECOVERY_CMD,
    TANK_PRESSURE,
    VALVE_CMD,
)


@dataclass
class ToyConfig:
    """Flight and sensor description of the toy plant."""

    g_m_s2: float = 9.7962                  # local gravity, deliberately not g0
    site_altitude_m: float = 1190.0
    tilt_rad: float = math.radians(3.0)
    thrust_accel_m_s2: float = 50.0
    burn_s: float = 3.5
    ignition_lag_s: float = 0.15
    ignites: bool = True
    on_stand: bool = False                  # static fire: the vehicle never moves
    chamber_nominal_pa: float = 25.0e5
    chamber_spike_pa: float = 0.0           # added during [spike_start_s, +spike_s) of burn
    spike_start_s: float = 1.0
    spike_s: float = 0.2
    tank_pa: float = 50.0e5
    tank_ramp_pa_s: float = 0.0             # tank pressure rise rate (heating)
    coast_drag_per_m: float = 0.0           # k: coast drag specific force k v^2 [1/m]
    drogue_terminal_m_s: float = 35.0
    main_terminal_m_s: float = 9.0
    pitch_rate_rad_s: float = 0.0           # body y rate applied from liftoff + pitch_after_s
    pitch_after_s: float = 1.0
    descent_tumble_rate_rad_s: float = 0.0  # body y rate once a parachute is out
    gyro_range_rad_s: float = 35.0          # gyro saturation
    imu_rate_hz: float = 200.0
    baro_rate_hz: float = 50.0
    pressure_rate_hz: float = 100.0
    accel_noise_m_s2: float = 0.3
    accel_bias_m_s2: tuple[float, float, float] = (0.08, -0.05, 0.06)
    gyro_noise_rad_s: float = 0.003
    gyro_bias_rad_s: tuple[float, float, float] = (0.002, -0.001, 0.0015)
    baro_noise_pa: float = 10.0
    baro_lag_s: float = 0.0                 # first-order lag of the barometer
    pressure_noise_pa: float = 2.0e4
    seed: int = 1

    def apogee_truth(self, t_ignition_s: float) -> tuple[float, float]:
        """Analytic (time, height above pad) of apogee for a nominal burn lit at t_ign."""
        a = self.thrust_accel_m_s2 * math.cos(self.tilt_rad) - self.g_m_s2
        v_b = a * self.burn_s
        h_b = 0.5 * a * self.burn_s ** 2
        g, k = self.g_m_s2, self.coast_drag_per_m * math.cos(self.tilt_rad)
        if k == 0.0:
            return t_ignition_s + self.burn_s + v_b / g, h_b + v_b ** 2 / (2.0 * g)
        # v' = -g - k v^2: v_t = sqrt(g/k), t_up = v_t/g atan(v_b/v_t),
        # h_up = v_t^2/(2g) ln(1 + v_b^2/v_t^2)
        vt = math.sqrt(g / k)
        return (t_ignition_s + self.burn_s + vt / g * math.atan(v_b / vt),
                h_b + vt * vt / (2.0 * g) * math.log1p((v_b / vt) ** 2))


@dataclass
class ToyPlant:
    """Steps with the FC's outputs, returns the sensor messages of (t_prev, t]."""

    cfg: ToyConfig = field(default_factory=ToyConfig)

    def __post_init__(self) -> None:
        c = self.cfg
        self.rng = np.random.default_rng(c.seed)
        self.h = 0.0
        self.v = 0.0
        self.theta = c.tilt_rad
        self.t_prev = 0.0
        self.valve = 0.0
        self.igniter_was_fired = False
        self.t_valve_open: float | None = None
        self.t_ignition: float | None = None
        self.t_burn_end: float | None = None
        self.t_liftoff: float | None = None
        self.stage = 0
        self.p_site = us76(c.site_altitude_m).pressure_pa
        self._baro_pa: float | None = None
        self._noise_block: list[float] = []
        self._k_noise = 0
        self._next = {IMU: 0.0, BARO: 0.0, TANK_PRESSURE: 0.0, CHAMBER_PRESSURE: 0.0}

    # -- FC commands
    def command(self, t: float, fc_out: dict) -> None:
        for m in fc_out.get(IGNITER_CMD, ()):
            self.igniter_was_fired |= bool(m["fire"])
        for m in fc_out.get(VALVE_CMD, ()):
            self.valve = float(m["position"])
            if self.valve > 0.0 and self.t_valve_open is None:
                self.t_valve_open = t
        for m in fc_out.get(RECOVERY_CMD, ()):
            self.stage = max(self.stage, int(m["stage"]))

    # -- motor
    def burning(self, t: float) -> bool:
        c = self.cfg
        if self.t_ignition is None and self.t_valve_open is not None and c.ignites \
                and self.igniter_was_fired and self.valve > 0.0 \
                and t >= self.t_valve_open + c.ignition_lag_s - 1e-9:
            self.t_ignition = t
        if self.t_ignition is None or self.t_burn_end is not None:
            return False
        if self.valve == 0.0 or t >= self.t_ignition + c.burn_s - 1e-9:
            self.t_burn_end = t
            return False
        return True

    def chamber_pa(self, t: float) -> float:
        c = self.cfg
        if self.t_ignition is None:
            return self.p_site
        if self.t_burn_end is None:
            tb = t - self.t_ignition
            spike = c.chamber_spike_pa if c.spike_start_s <= tb < c.spike_start_s + c.spike_s \
                else 0.0
            return c.chamber_nominal_pa + spike
        return self.p_site + (c.chamber_nominal_pa - self.p_site) * math.exp(
            -(t - self.t_burn_end) / 0.1)

    # -- dynamics
    def body_axes(self) -> np.ndarray:
        """R (body FLU -> world ENU) for the current tilt about world/body y."""
        phi = self.theta - math.pi / 2.0
        c, s = math.cos(phi), math.sin(phi)
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])

    def _airborne_force_world(self, v: float) -> np.ndarray:
        """Specific force with the motor off: chute drag, or body-axis drag in coast."""
        c = self.cfg
        f = np.zeros(3)
        if self.stage:
            vt = c.main_terminal_m_s if self.stage >= 2 else c.drogue_terminal_m_s
            f[2] = -math.copysign(c.g_m_s2 * (v / vt) ** 2, v)
        elif c.coast_drag_per_m > 0.0:
            f = -c.coast_drag_per_m * v * abs(v) * self.body_axes()[:, 0]
        return f

    def _specific_force_world(self, burning: bool) -> np.ndarray:
        c = self.cfg
        if burning:
            f = c.thrust_accel_m_s2 * self.body_axes()[:, 0]
        else:
            f = self._airborne_force_world(self.v)
        if c.on_stand or (self.h <= 0.0 and self.v <= 0.0 and f[2] - c.g_m_s2 <= 0.0):
            f = np.array([0.0, 0.0, c.g_m_s2])  # on the ground: the pad carries the weight
        return f

    def step(self, t_ns: int, fc_out: dict) -> tuple[dict, list[Record]]:
        c = self.cfg
        t = t_ns / 1e9
        dt = t - self.t_prev
        burning = self.burning(self.t_prev)
        if burning and self.t_liftoff is None and not c.on_stand:
            self.t_liftoff = self.t_prev
        rate = 0.0
        if self.t_liftoff is not None and self.t_burn_end is None and \
                self.t_prev >= self.t_liftoff + c.pitch_after_s:
            rate = c.pitch_rate_rad_s
        if self.stage:
            rate = c.descent_tumble_rate_rad_s
        f_w = self._specific_force_world(burning)
        a = f_w[2] - c.g_m_s2
        if dt > 0.0:
            if not burning and not c.on_stand and not (self.h <= 0.0 and a <= 0.0):
                # midpoint RK2 with drag
                vm = self.v + 0.5 * dt * a
                am = self._airborne_force_world(vm)[2] - c.g_m_s2
                self.h += dt * vm
                self.v += dt * am
            else:
                self.h += self.v * dt + 0.5 * a * dt * dt
                self.v += a * dt
            if self.h <= 0.0:
                self.h, self.v = 0.0, 0.0
            self.theta += rate * dt
        f_w = self._specific_force_world(self.burning(t))  # truth at the sample time
        self.t_prev = t
        self.command(t, fc_out)
        msgs = self._sensors(t, f_w, rate)
        odom = {"header": header(t_ns, "world"), "child_frame_id": "base_link",
                "pose": {"pose": {"position": {"x": 0.0, "y": 0.0, "z": self.h},
                                  "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}},
                "twist": {"twist": {"linear": {"x": 0.0, "y": 0.0, "z": self.v}}}}
        return msgs, [Record(ODOM, t_ns, odom)]

    # -- sensors
    def _due(self, topic: str, t: float, rate_hz: float) -> bool:
        if t + 1e-9 >= self._next[topic]:
            self._next[topic] += 1.0 / rate_hz
            return True
        return False

    def _noise(self, sigma: float) -> float:
        if self._k_noise >= len(self._noise_block):
            self._noise_block = self.rng.standard_normal(8192).tolist()
            self._k_noise = 0
        self._k_noise += 1
        return sigma * self._noise_block[self._k_noise - 1]

    def _sensors(self, t: float, f_world: np.ndarray, rate: float) -> dict:
        c = self.cfg
        out: dict[str, list] = {IMU: [], BARO: [], TANK_PRESSURE: [], CHAMBER_PRESSURE: []}
        stamp = header(s_to_ns(t), "base_link")
        if self._due(IMU, t, c.imu_rate_hz):
            # f_body = R^T f_world with R = R_y(theta - pi/2)
            phi = self.theta - math.pi / 2.0
            cp, sp = math.cos(phi), math.sin(phi)
            fx, fy, fz = (float(v) for v in f_world)
            f_b = (cp * fx - sp * fz, fy, sp * fx + cp * fz)
            n_a, n_g, ba, bg = c.accel_noise_m_s2, c.gyro_noise_rad_s, c.accel_bias_m_s2, \
                c.gyro_bias_rad_s
            w_b = (0.0, rate, 0.0)
            out[IMU].append({
                "header": dict(stamp),
                "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0},
                "orientation_covariance": [-1.0] + [0.0] * 8,
                "angular_velocity": {k: max(-c.gyro_range_rad_s, min(
                                         c.gyro_range_rad_s, w_b[i] + bg[i] + self._noise(n_g)))
                                     for i, k in enumerate("xyz")},
                "angular_velocity_covariance": [0.0] * 9,
                "linear_acceleration": {k: f_b[i] + ba[i] + self._noise(n_a)
                                        for i, k in enumerate("xyz")},
                "linear_acceleration_covariance": [0.0] * 9,
            })
        if self._due(BARO, t, c.baro_rate_hz):
            p_true = us76(c.site_altitude_m + self.h).pressure_pa
            if self._baro_pa is None or c.baro_lag_s <= 0.0:
                self._baro_pa = p_true
            else:
                gain = 1.0 - math.exp(-1.0 / (c.baro_rate_hz * c.baro_lag_s))
                self._baro_pa += gain * (p_true - self._baro_pa)
            p = self._baro_pa + self._noise(c.baro_noise_pa)
            out[BARO].append({"header": dict(stamp), "fluid_pressure": float(p),
                              "variance": c.baro_noise_pa ** 2})
        if self._due(TANK_PRESSURE, t, c.pressure_rate_hz):
            pt = c.tank_pa + c.tank_ramp_pa_s * t + self._noise(c.pressure_noise_pa)
            pc = self.chamber_pa(t) + self._noise(c.pressure_noise_pa)
            out[TANK_PRESSURE].append({"header": header(s_to_ns(t), "tank"),
                                       "fluid_pressure": float(pt), "variance": 0.0})
            out[CHAMBER_PRESSURE].append({"header": header(s_to_ns(t), "chamber"),
                                          "fluid_pressure": float(pc), "variance": 0.0})
        return out


def fly(fc, cfg: ToyConfig | None = None, t_end_s: float = 200.0, step_s: float = 0.005,
        stop_when=None, services: dict | None = None):
    """Run FC and toy plant in lockstep; returns (plant, records).

    ``services``: {time_s: method_name} calls on the FC between steps.
    ``stop_when(fc, plant)``: ends the run early when true.
    """
    plant = ToyPlant(cfg or ToyConfig())
    records: list[Record] = []
    sensors: dict = {}
    step_ns = s_to_ns(step_s)
    pending = sorted((services or {}).items())
    for k in range(int(round(t_end_s / step_s)) + 1):
        t_ns = k * step_ns
        while pending and pending[0][0] <= t_ns / 1e9 + 1e-12:
            _, name = pending.pop(0)
            getattr(fc, name)(t_ns)
        out = fc.step(t_ns, sensors)
        for topic, msgs in out.items():
            records.extend(Record(topic, t_ns, m) for m in msgs)
        sensors, odom = plant.step(t_ns, out)
        records.extend(odom)
        if stop_when is not None and stop_when(fc, plant):
            break
    return plant, records


def events(records: list[Record]) -> dict[str, float]:
    """First time [s] of each /fc/events name."""
    out: dict[str, float] = {}
    for r in records:
        if r.topic == FC_EVENTS:
            out.setdefault(r.msg["name"], r.t_ns / 1e9)
    return out
