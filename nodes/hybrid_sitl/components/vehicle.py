"""The ``vehicle`` node: rigid-body flight of the rocket, its environment and its sensors.

Subscribes
- ``/feed/state`` (hybrid_msgs/FeedState, per step): oxidiser and helium on board for the
  mass properties (``liquid_mass_kg``, ``liquid_density_kg_m3``, ``vapour_mass_kg``,
  ``helium_mass_kg``; missing: nothing in the tank).
- ``/motor/state`` (hybrid_msgs/MotorState, per step): ``thrust_n`` along body x at the
  nozzle, ``grain_mass_kg``, ``port_diameter_m``; missing: no thrust.
- ``/acs/thruster_state`` (hybrid_msgs/ThrusterState, per step): ``thrust_n[]`` of each ACS
  thruster, placed and pointed by the ``thrusters`` parameters.
- ``/fc/recovery_cmd`` (hybrid_msgs/RecoveryCommand, sporadic): ``stage`` 1 drogue, 2 main;
  idempotent (a stage deploys once, at the command's stamp).

Publishes (stamped at the step time unless said otherwise)
- ``/vehicle/odom`` (nav_msgs/Odometry, per step): CG position in ``world`` (ENU, origin =
  the CG's position on the pad), attitude body->world, twist in ``base_link`` (FLU).
- ``/vehicle/mass`` (hybrid_msgs/MassProperties, per step; built from the last feed and
  motor states, so at step 0, before any arrive, it is the dry vehicle),
  ``/vehicle/environment`` (hybrid_msgs/Environment, per step).
- ``/sensors/imu``, ``/sensors/baro``, ``/sensors/gps``: at their own rates, stamped at their
  sample times, sampled inside the integration substeps (truth within one substep).
- ``/sim/events`` (hybrid_msgs/FlightEvent): ``RAIL_EXIT``, ``BURNOUT``, ``APOGEE``,
  ``DROGUE_DEPLOYED``, ``MAIN_DEPLOYED``, ``TOUCHDOWN``; ``detail`` is machine-readable
  ``key=value`` pairs separated by spaces: ``t_s`` (exact time, interpolated inside the
  substep), ``altitude_m`` (CG above the pad), ``speed_m_s``, and for TOUCHDOWN
  ``east_m``, ``north_m``, ``distance_m``.

Parameters (``VehicleParams``): ``mode`` ("6dof" | "1dof" | "3dof_attitude"), ``step_s``
(bus period), ``substep_s`` (RK4 step inside the bus step, inputs held constant),
``mass`` (MassParams), ``aero`` (AeroParams; absent: vacuum), ``rail``, ``gravity``,
``atmosphere``, ``wind``, ``drogue`` / ``main`` (ParachuteParams; absent: none),
``thrusters`` (parallel lists), ``imu`` / ``baro`` / ``gps`` (absent: not simulated),
``initial_omega_flu_rad_s``, ``burnout_thrust_fraction``.

Modes: 6-DOF (quaternion; rail-constrained until the CG has travelled the rail length);
1-DOF vertical (VT paper section 1.4: thrust, drag and parachutes along the vertical, wind
ignored, rail elevation ignored); 3-DOF attitude only (USU thesis: rotation under the ACS
and any aero moment, translation frozen at the pad).
Ground contact (CG back at the pad's height after lift-off) ends the flight: the state
freezes and ``landed`` is set. Above the atmosphere model's top (1000 km) the air is vacuum.

Integration: RK4 (``models.integrator``) in substeps of at most ``substep_s`` over each bus
step, holding that step's inputs (thrust, ACS forces, mass properties, wind gust sampled
per stage) constant. 5 ms substeps agree with 1 ms ones to 0.02 m (1.3e-5) on a 1.4 km
apogee (bench/vs_rocketpy.py). The loads in the substeps are evaluated in floats by ``_FastAero``
and ``_FastAir`` (the models of ``aero.py`` and ``atmosphere.py`` tabulated per Mach / per
layer once and tested equal to them): numpy on 3-vectors costs more than the arithmetic.
"""

from __future__ import annotations

import bisect
import math
import warnings
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal

import numpy as np

from hybrid_sitl import topics
from hybrid_sitl.components.base import Component, Inputs, Outputs, component_rng, header
from hybrid_sitl.models import ground, rail
from hybrid_sitl.models import rigid_body as rb
from hybrid_sitl.models.aero import AeroParams, cn_alpha_cp
from hybrid_sitl.models.atmosphere import (
    MAX_ALTITUDE_M,
    AtmosphereParams,
    AtmosphereState,
    atmosphere,
    layered_atmosphere,
    table_for,
)
from hybrid_sitl.models.barrowman import barrowman_components
from hybrid_sitl.models.errors import ModelWarning, ParameterError, require, require_range
from hybrid_sitl.models.gravity import GravityParams, gravity_m_s2
from hybrid_sitl.models.integrator import rk4_step
from hybrid_sitl.models.mass_properties import MassParams, MassState, mass_properties
from hybrid_sitl.models.parachute import Parachute, ParachuteParams
from hybrid_sitl.models.sensors import Barometer, BaroParams, Gps, GpsParams, Imu, ImuParams
from hybrid_sitl.models.wind import WindModel, WindParams
from hybrid_sitl.timebase import NS_PER_S, ns_to_s

__all__ = ["ThrusterLayout", "Vehicle", "VehicleParams"]

DROGUE = 1
MAIN = 2
_ZERO3 = np.zeros(3)


@dataclass(frozen=True, slots=True)
class ThrusterLayout:
    """ACS thrusters: position (x from the nose, y, z in FLU) and thrust direction (FLU),
    one entry per thruster in each list, in the order of ThrusterState's ``thrust_n``."""

    position_from_nose_m: tuple[float, ...] = ()
    position_y_m: tuple[float, ...] = ()
    position_z_m: tuple[float, ...] = ()
    direction_x: tuple[float, ...] = ()
    direction_y: tuple[float, ...] = ()
    direction_z: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        n = len(self.position_from_nose_m)
        for name in ("position_y_m", "position_z_m", "direction_x", "direction_y",
                     "direction_z"):
            require(len(getattr(self, name)) == n, name, getattr(self, name),
                    f"must have one entry per thruster ({n})")
        for i in range(n):
            d = math.sqrt(self.direction_x[i] ** 2 + self.direction_y[i] ** 2
                          + self.direction_z[i] ** 2)
            require(d > 0.0, f"direction_x[{i}]", (self.direction_x[i], self.direction_y[i],
                                                   self.direction_z[i]),
                    "thrust direction must be a non-zero vector")

    @property
    def count(self) -> int:
        """Number of thrusters."""
        return len(self.position_from_nose_m)

    def directions_flu(self) -> np.ndarray:
        """Unit thrust directions, shape (n, 3)."""
        d = np.array([self.direction_x, self.direction_y, self.direction_z], float).T
        return d / np.linalg.norm(d, axis=1, keepdims=True) if self.count else d.reshape(0, 3)


@dataclass(frozen=True, slots=True)
class VehicleParams:
    """Everything the vehicle node needs (see the module docstring)."""

    mass: MassParams
    aero: AeroParams | None = None
    mode: Literal["6dof", "1dof", "3dof_attitude"] = "6dof"
    step_s: float = 0.005
    substep_s: float = 0.005
    rail: rail.RailParams = field(default_factory=rail.RailParams)
    gravity: GravityParams = field(default_factory=GravityParams)
    atmosphere: AtmosphereParams = field(default_factory=AtmosphereParams)
    wind: WindParams = field(default_factory=WindParams)
    drogue: ParachuteParams | None = None
    main: ParachuteParams | None = None
    thrusters: ThrusterLayout = field(default_factory=ThrusterLayout)
    imu: ImuParams | None = None
    baro: BaroParams | None = None
    gps: GpsParams | None = None
    initial_omega_flu_rad_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    burnout_thrust_fraction: float = 0.01

    def __post_init__(self) -> None:
        require(self.mode in ("6dof", "1dof", "3dof_attitude"), "mode", self.mode,
                "must be '6dof', '1dof' or '3dof_attitude'")
        require_range("step_s", self.step_s, 1e-5, 1.0)
        require_range("substep_s", self.substep_s, 1e-6, 1.0)
        require_range("burnout_thrust_fraction", self.burnout_thrust_fraction, 0.0, 0.5)
        if self.aero is not None:
            require(abs(self.aero.body_length_m - self.mass.body_length_m)
                    <= 1e-6 * self.mass.body_length_m, "aero.body_length_m",
                    self.aero.body_length_m,
                    f"must equal mass.body_length_m = {self.mass.body_length_m:g}")


@dataclass(slots=True)
class _Held:
    """Inputs held constant over one bus step."""

    thrust_n: float = 0.0
    acs_f: tuple[float, float, float] = (0.0, 0.0, 0.0)   # ACS force, FLU [N]
    acs_m: tuple[float, float, float] = (0.0, 0.0, 0.0)   # ACS moment about the CG, FLU [N m]
    mass: MassState | None = None
    body: rb.BodyMass | None = None
    oxidiser_kg: float = 0.0
    fuel_kg: float = 0.0


class _FastAero:
    """``aero.aero_loads`` evaluated in floats from per-Mach tables built once.

    Inside the integrator the aero loads are needed four times per substep; numpy on
    3-vectors costs more than the arithmetic there. This evaluator tabulates the sums over
    the lifting components of CN_alpha, CN_alpha X and CN_alpha X^2 (X the component's CP)
    from ``barrowman_components`` on a 0.005 Mach grid up to Mach 5 (or the tables' top),
    which also holds every breakpoint of the user tables (with ``cn_source = "table"``
    CN and CP are interpolated themselves, as aero.py does); above the grid it calls
    ``barrowman_components`` directly. It then applies the force, moment and damping
    formulas of ``hybrid_sitl.models.aero`` (its module docstring).
    ``tests/unit/vehicle/test_vehicle_component.py`` checks it against ``aero_loads``
    (forces, moments, coefficients) to 1e-5 relative (the grid interpolates the fins'
    compressibility factor; exact for the user CN tables and for the drag).
    """

    def __init__(self, params: AeroParams) -> None:
        self.p = params
        # A fine grid up to Mach 5 (Barrowman's compressibility factor varies sub- and
        # supersonically) plus every breakpoint of the user tables (linear between them);
        # above the grid the components are evaluated directly.
        self.top = max(5.0, max(params.mach), max(params.table_mach))
        grid = set(np.round(np.arange(0.0, self.top + 1e-9, 0.005), 6).tolist())
        grid.update(params.mach)
        grid.update(params.table_mach)
        grid.add(self.top)
        self.grid = sorted(grid)
        rows = []
        self.table_mode = params.cn_source == "table"
        for m in self.grid:
            if self.table_mode:   # CN and CP each linear in Mach: interpolate them, not products
                rows.append(cn_alpha_cp(params, m))
                continue
            comps = barrowman_components(params, m)
            rows.append((sum(c for _, c, _ in comps), sum(c * x for _, c, x in comps),
                         sum(c * x * x for _, c, x in comps)))
        self.rows = rows
        self.cd_mach = list(params.mach)
        self.cd_on = [params.drag_multiplier * c for c in params.cd_power_on]
        self.cd_off = [params.drag_multiplier * c for c in params.cd_power_off]
        self.s_ref = params.reference_area_m2
        self.d = params.body_diameter_m

    @staticmethod
    def _interp(xs: list[float], ys: list[Any], x: float) -> Any:
        if x <= xs[0]:
            return ys[0]
        if x >= xs[-1]:
            return ys[-1]
        i = bisect.bisect_right(xs, x) - 1
        f = (x - xs[i]) / (xs[i + 1] - xs[i])
        a, b = ys[i], ys[i + 1]
        if type(a) is tuple:
            if len(a) == 3:   # the Barrowman sums: written out (a generator costs more)
                return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]),
                        a[2] + f * (b[2] - a[2]))
            return tuple(u + f * (w - u) for u, w in zip(a, b, strict=True))
        return a + f * (b - a)

    def _sums(self, mach: float) -> tuple[float, float, float]:
        """sum CN_alpha, sum CN_alpha X, sum CN_alpha X^2 over the components at ``mach``."""
        if mach > self.top and not self.table_mode:
            comps = barrowman_components(self.p, mach)
            return (sum(c for _, c, _ in comps), sum(c * x for _, c, x in comps),
                    sum(c * x * x for _, c, x in comps))
        if self.table_mode:
            cn, cp = self._interp(self.grid, self.rows, mach)
            return cn, cn * cp, cn * cp * cp
        return self._interp(self.grid, self.rows, mach)

    def coefficients(self, vx: float, vy: float, vz: float, sound: float, cg: float,
                     motor_on: bool) -> tuple[float, float, float, float, float]:
        """(mach, alpha_total_rad, cd, cp_from_nose_m, static_margin_cal) as aero_loads."""
        speed = math.sqrt(vx * vx + vy * vy + vz * vz)
        mach = speed / sound
        cd = self._interp(self.cd_mach, self.cd_on if motor_on else self.cd_off, mach)
        c0, c1, _ = self._sums(mach)
        cp = c1 / c0 if c0 != 0.0 else cg
        alpha = math.atan2(math.hypot(vy, vz), vx) if speed >= 1e-6 else 0.0
        return mach, alpha, cd, cp, (cp - cg) / self.d

    def loads(self, vx: float, vy: float, vz: float, wx: float, wy: float, wz: float,
              rho: float, sound: float, cg: float, motor_on: bool
              ) -> tuple[float, float, float, float, float, float]:
        """(Fx, Fy, Fz, Mx, My, Mz) in FLU, moment about the CG."""
        speed = math.sqrt(vx * vx + vy * vy + vz * vz)
        if speed < 1e-6:
            return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        mach = speed / sound
        cd = self._interp(self.cd_mach, self.cd_on if motor_on else self.cd_off, mach)
        c0, c1, c2 = self._sums(mach)
        q = 0.5 * rho * speed * speed
        qs = q * self.s_ref
        fx = -qs * cd * vx / speed
        fy = fz = 0.0
        v_trans = math.hypot(vy, vz)
        if v_trans > 0.0:
            normal = qs * c0 * math.sin(math.atan2(v_trans, vx))
            fy = -normal * vy / v_trans
            fz = -normal * vz / v_trans
        cp = c1 / c0 if c0 != 0.0 else cg
        arm = cg - cp
        p = self.p
        d = self.d
        damping = 0.5 * rho * speed * self.s_ref * (c2 - 2.0 * cg * c1 + cg * cg * c0)
        damping -= qs * d * p.pitch_damping_cmq * d / (2.0 * speed)
        mx = qs * d * p.roll_damping_clp * d / (2.0 * speed) * wx
        return fx, fy, fz, mx, -arm * fz - damping * wy, arm * fy - damping * wz


class _FastAir:
    """``atmosphere.atmosphere`` in floats for the integrator's hot path.

    The layer bases (temperature, pressure) come from the reference model itself, evaluated
    once at each base; inside a layer the same laws apply (models/atmosphere.py docstring:
    gradient ``p = p_b (T / T_b)^(-g0 / (a R))``, isothermal ``p = p_b exp(-g0 dh / (R T_b))``
    in geopotential altitude). Above the model's top: vacuum. Tested equal to the
    reference to 1e-12 relative (tests/unit/vehicle/test_vehicle_component.py).
    """

    def __init__(self, params: AtmosphereParams) -> None:
        tab = table_for(params)
        self.r_earth = tab.earth_radius_m
        self.gas = tab.gas_constant_j_kg_k
        self.g_over_r = tab.g0_m_s2 / tab.gas_constant_j_kg_k
        self.gamma_r = tab.gamma * tab.gas_constant_j_kg_k
        self.bases = list(tab.base_geopotential_m)
        self.lapse = list(tab.lapse_k_per_m)
        self.site = params.launch_altitude_m
        self.offset = params.temperature_offset_k
        self.t_base, self.p_base = [], []
        for h in self.bases:
            z = self.r_earth * h / (self.r_earth - h)
            st = layered_atmosphere(tab, min(z, MAX_ALTITUDE_M), self.offset)
            self.t_base.append(st.temperature_k)
            self.p_base.append(st.pressure_pa)
        self.top = atmosphere(params, MAX_ALTITUDE_M - params.launch_altitude_m)

    def at(self, height_m: float) -> tuple[float, float, float]:
        """(density, speed of sound, pressure) at a height above the launch site."""
        z = self.site + height_m
        if z > MAX_ALTITUDE_M:
            return 0.0, self.top.speed_of_sound_m_s, 0.0
        h = self.r_earth * z / (self.r_earth + z)
        i = max(bisect.bisect_right(self.bases, h) - 1, 0)
        dh = h - self.bases[i]
        lapse = self.lapse[i]
        tb = self.t_base[i]
        if lapse == 0.0:
            t, p = tb, self.p_base[i] * math.exp(-self.g_over_r * dh / tb)
        else:
            t = tb + lapse * dh
            p = self.p_base[i] * (t / tb) ** (-self.g_over_r / lapse)
        return p / (self.gas * t), math.sqrt(self.gamma_r * t), p


def _fields(msg: dict[str, Any] | None, *names: str, default: float = 0.0) -> float:
    """The first of ``names`` present in ``msg`` (field names agreed with feed/motor)."""
    if msg:
        for n in names:
            if n in msg:
                return float(msg[n])
    return default


def _vec(v: np.ndarray) -> dict[str, float]:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


class Vehicle(Component):
    """Rigid-body vehicle: see the module docstring for I/O and parameters."""

    name: ClassVar[str] = "vehicle"
    subscribes: ClassVar[tuple[str, ...]] = (topics.FEED_STATE, topics.MOTOR_STATE,
                                             topics.THRUSTER_STATE, topics.RECOVERY_CMD)
    publishes: ClassVar[tuple[str, ...]] = (topics.ODOM, topics.MASS, topics.ENVIRONMENT,
                                            topics.IMU, topics.BARO, topics.GPS,
                                            topics.SIM_EVENTS)
    Params: ClassVar[type] = VehicleParams
    params: VehicleParams

    # --- lifecycle -----------------------------------------------------------------------

    def reset(self) -> None:
        p = self.params
        self._rail_dir = rail.rail_direction_enu(p.rail)
        self._q0 = p.rail.attitude_wxyz
        if p.mode == "1dof":
            self._q0 = rb.quat_from_elevation_azimuth(0.5 * math.pi, 0.0)
        omega0 = np.array(p.initial_omega_flu_rad_s, float)
        if p.mode == "6dof":
            self.state: Any = rb.RigidBodyState(np.zeros(3), np.zeros(3), self._q0, np.zeros(3))
        elif p.mode == "1dof":
            self.state = rb.VerticalState(0.0, 0.0)
        else:
            self.state = rb.AttitudeState(self._q0, omega0)
        self._rng = component_rng(self.seed, self.name)
        self._wind = WindModel(p.wind, self._rng)
        self._imu = Imu(p.imu, self._rng) if p.imu else None
        self._baro = Barometer(p.baro, self._rng) if p.baro else None
        self._gps = Gps(p.gps, self._rng) if p.gps else None
        self._chutes = {DROGUE: Parachute(p.drogue) if p.drogue else None,
                        MAIN: Parachute(p.main) if p.main else None}
        lay = p.thrusters
        self._thr_dir = lay.directions_flu()
        self._thr_pos = np.array([lay.position_from_nose_m, lay.position_y_m,
                                  lay.position_z_m], float).T.reshape(lay.count, 3)
        self.held = _Held()
        self._aero = _FastAero(p.aero) if p.aero is not None else None
        self._fast_air = _FastAir(p.atmosphere)
        if self._aero is not None and p.mode == "6dof":
            self._warn_if_unstable()
        self._calm = p.wind.gust_intensity_m_s == 0.0 and not any(p.wind.speed_m_s)
        self._mass_key: tuple[float, ...] | None = None
        self._feed_seen: dict[str, Any] | None = None
        self._motor_seen: dict[str, Any] | None = None
        self._update_mass(None, None)
        self.t_s = 0.0
        self._t_ns = 0
        self._k = 0
        self.on_rail = p.mode != "3dof_attitude"
        self.launched = False
        self.landed = False
        self.touchdown: ground.Touchdown | None = None
        self._past_apogee = False
        self._peak_thrust_n = 0.0
        self._burned_out = False
        self._events: list[tuple[str, str]] = []
        self._sensor_msgs: dict[str, list[dict[str, Any]]] = {
            topics.IMU: [], topics.BARO: [], topics.GPS: []}
        self._accel_enu = np.zeros(3)
        self._truth_memo: tuple[Any, ...] | None = None
        self._any_deployed = False

    def _warn_if_unstable(self) -> None:
        """Unstable vehicles may fly (warn); the static margin uses the dry CG at Mach 0."""
        _, _, _, cp, margin = self._aero.coefficients(1.0, 0.0, 0.0, 340.0,
                                                      self.params.mass.dry_cg_from_nose_m,
                                                      False)
        if margin < 0.0:
            warnings.warn(f"vehicle: static margin {margin:.2f} cal < 0 (CP {cp:.3f} m ahead "
                          f"of the dry CG {self.params.mass.dry_cg_from_nose_m:.3f} m): "
                          "the vehicle is aerodynamically unstable", ModelWarning,
                          stacklevel=2)

    # --- inputs --------------------------------------------------------------------------

    def _update_mass(self, feed: dict[str, Any] | None, motor: dict[str, Any] | None) -> None:
        liquid = _fields(feed, "liquid_mass_kg", "liquid_n2o_kg", "liquid_oxidiser_mass_kg")
        vapour = _fields(feed, "vapour_mass_kg", "vapour_n2o_kg", "vapour_oxidiser_mass_kg")
        helium = _fields(feed, "helium_mass_kg", "helium_kg")
        rho_l = _fields(feed, "liquid_density_kg_m3", default=800.0)
        grain = _fields(motor, "propellant_mass_kg", "grain_mass_kg")
        port = _fields(motor, "port_diameter_m", default=0.0)
        key = (liquid, vapour, helium, rho_l, grain, port)
        if key == self._mass_key:
            return
        self._mass_key = key
        ms = mass_properties(self.params.mass, liquid_n2o_kg=liquid,
                             liquid_density_kg_m3=rho_l if rho_l > 0 else 800.0,
                             vapour_n2o_kg=vapour, helium_kg=helium, grain_mass_kg=grain,
                             grain_port_diameter_m=port)
        h = self.held
        h.mass = ms
        inertia = 0.5 * (ms.inertia_flu_kg_m2 + ms.inertia_flu_kg_m2.T)
        try:
            h.body = rb.BodyMass(ms.mass_kg, inertia)
        except ParameterError:
            # a point mass on the axis (no propellant, zero dry inertia): keep it finite
            h.body = rb.BodyMass(ms.mass_kg, inertia + 1e-9 * np.eye(3))
        h.oxidiser_kg = max(liquid, 0.0) + max(vapour, 0.0)
        h.fuel_kg = max(grain, 0.0)
        inertia = ms.inertia_flu_kg_m2
        # /vehicle/mass without its header: changes only here, published every step
        self._mass_fields = {
            "mass_kg": ms.mass_kg, "propellant_mass_kg": ms.propellant_mass_kg,
            "oxidiser_mass_kg": h.oxidiser_kg, "fuel_mass_kg": h.fuel_kg,
            "cg_from_nose_m": ms.cg_from_nose_m,
            "ixx_kg_m2": float(inertia[0, 0]), "iyy_kg_m2": float(inertia[1, 1]),
            "izz_kg_m2": float(inertia[2, 2]), "ixy_kg_m2": float(inertia[0, 1]),
            "ixz_kg_m2": float(inertia[0, 2]), "iyz_kg_m2": float(inertia[1, 2]),
            "liquid_column_length_m": ms.liquid_column_length_m,
        }

    def _apply_inputs(self, inputs: Inputs) -> None:
        feed = _last(inputs, topics.FEED_STATE)
        motor = _last(inputs, topics.MOTOR_STATE)
        if feed is not None or motor is not None:
            self._update_mass(feed if feed is not None else self._feed_seen,
                              motor if motor is not None else self._motor_seen)
        self._feed_seen = feed if feed is not None else self._feed_seen
        self._motor_seen = motor if motor is not None else self._motor_seen
        h = self.held
        if motor is not None:
            h.thrust_n = max(float(motor.get("thrust_n", 0.0)), 0.0)
            self._check_burnout(motor)
        thr = _last(inputs, topics.THRUSTER_STATE)
        if thr is not None and self.params.thrusters.count:
            f = np.asarray(thr.get("thrust_n", ()), float)
            n = self.params.thrusters.count
            f = np.concatenate([f[:n], np.zeros(max(n - len(f), 0))])
            forces = self._thr_dir * f[:, None]
            cg = h.mass.cg_from_nose_m if h.mass else 0.0
            r = np.column_stack([cg - self._thr_pos[:, 0], self._thr_pos[:, 1:]])
            h.acs_f = tuple(forces.sum(axis=0).tolist())
            h.acs_m = tuple(np.cross(r, forces).sum(axis=0).tolist())
        for cmd in inputs.get(topics.RECOVERY_CMD, ()):
            self._deploy(int(cmd.get("stage", 0)), ns_to_s(int(cmd["header"]["stamp"])))

    def _check_burnout(self, motor: dict[str, Any]) -> None:
        thrust = max(float(motor.get("thrust_n", 0.0)), 0.0)
        self._peak_thrust_n = max(self._peak_thrust_n, thrust)
        if (not self._burned_out and self._peak_thrust_n > 0.0
                and thrust <= self.params.burnout_thrust_fraction * self._peak_thrust_n):
            self._burned_out = True
            t = ns_to_s(int(motor["header"]["stamp"])) if "header" in motor else self.t_s
            self._event("BURNOUT", t, self._height(), self._speed())

    def _deploy(self, stage: int, t_s: float) -> None:
        chute = self._chutes.get(stage)
        if chute is None or chute.deployed or self.landed:
            return
        chute.deploy(t_s)
        self._any_deployed = True
        name = "DROGUE_DEPLOYED" if stage == DROGUE else "MAIN_DEPLOYED"
        self._event(name, t_s, self._height(), self._speed())

    # --- kinematics views ----------------------------------------------------------------

    def _height(self, s: Any = None) -> float:
        s = self.state if s is None else s
        if isinstance(s, rb.RigidBodyState):
            return float(s.position_enu_m[2])
        if isinstance(s, rb.VerticalState):
            return s.height_m
        return 0.0

    def _velocity_enu(self, s: Any = None) -> np.ndarray:
        s = self.state if s is None else s
        if isinstance(s, rb.RigidBodyState):
            return s.velocity_enu_m_s
        if isinstance(s, rb.VerticalState):
            return np.array([0.0, 0.0, s.velocity_up_m_s])
        return np.zeros(3)

    def _speed(self, s: Any = None) -> float:
        return float(np.linalg.norm(self._velocity_enu(s)))

    def _position_enu(self, s: Any = None) -> np.ndarray:
        s = self.state if s is None else s
        if isinstance(s, rb.RigidBodyState):
            return s.position_enu_m
        return np.array([0.0, 0.0, self._height(s)])

    def _attitude(self, s: Any = None) -> np.ndarray:
        s = self.state if s is None else s
        return self._q0 if isinstance(s, rb.VerticalState) else s.attitude_wxyz

    def _omega(self, s: Any = None) -> np.ndarray:
        s = self.state if s is None else s
        return _ZERO3 if isinstance(s, rb.VerticalState) else s.omega_flu_rad_s

    def _event(self, name: str, t_s: float, altitude_m: float, speed_m_s: float,
               **extra: float) -> None:
        detail = f"t_s={t_s:.9f} altitude_m={altitude_m:.6f} speed_m_s={speed_m_s:.6f}"
        for k, v in extra.items():
            detail += f" {k}={v:.6f}"
        self._events.append((name, detail))

    # --- loads ---------------------------------------------------------------------------

    def _air(self, z: float) -> AtmosphereState:
        """The atmosphere model, and vacuum above its top (1000 km): the VT booster's
        ballistic arc climbs past it."""
        p = self.params.atmosphere
        if p.launch_altitude_m + z <= MAX_ALTITUDE_M:
            return atmosphere(p, z)
        top = atmosphere(p, MAX_ALTITUDE_M - p.launch_altitude_m)
        return AtmosphereState(0.0, 0.0, top.temperature_k, top.speed_of_sound_m_s)

    def _chute_area_m2(self, t_s: float) -> float:
        return sum(c.drag_area_m2(t_s) for c in self._chutes.values()
                   if c is not None and c.deployed)

    def _wind_enu(self, t_s: float, z: float) -> np.ndarray:
        if self._calm or self.params.mode != "6dof":
            return _ZERO3
        return self._wind.velocity_enu(t_s, max(z, 0.0))

    def _force_moment(self, t_s: float, s: Any) -> tuple[tuple[float, float, float],
                                                        tuple[float, float, float]]:
        """Total force (ENU) and moment about the CG (FLU), in floats (the hot path)."""
        p = self.params
        h = self.held
        m = h.body.mass_kg
        six_dof = type(s) is rb.RigidBodyState
        if six_dof:
            vx, vy, vz = s.velocity_enu_m_s.tolist()
            z = s.position_enu_m.tolist()[2]
        else:
            z = self._height(s)
            vx, vy, vz = self._velocity_enu(s).tolist()
        rho, sound, _ = self._fast_air.at(z)
        g = gravity_m_s2(p.gravity, p.atmosphere.launch_altitude_m + z)
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = _rot(self._attitude(s))
        if not (self._calm or p.mode != "6dof"):
            wx_, wy_, wz_ = self._wind.velocity_enu(t_s, max(z, 0.0)).tolist()
            vx, vy, vz = vx - wx_, vy - wy_, vz - wz_
        fx, fy, fz = (h.thrust_n + h.acs_f[0], h.acs_f[1], h.acs_f[2])
        mx, my, mz = h.acs_m
        if self._aero is not None:
            bx = r00 * vx + r10 * vy + r20 * vz
            by = r01 * vx + r11 * vy + r21 * vz
            bz = r02 * vx + r12 * vy + r22 * vz
            ox, oy, oz = s.omega_flu_rad_s.tolist() if six_dof else self._omega(s).tolist()
            ax, ay, az, amx, amy, amz = self._aero.loads(
                bx, by, bz, ox, oy, oz, rho, sound, h.mass.cg_from_nose_m, self._motor_on())
            fx, fy, fz = fx + ax, fy + ay, fz + az
            if p.mode != "1dof":
                mx, my, mz = mx + amx, my + amy, mz + amz
        ex = r00 * fx + r01 * fy + r02 * fz
        ey = r10 * fx + r11 * fy + r12 * fz
        ez = r20 * fx + r21 * fy + r22 * fz - m * g
        cds = self._chute_area_m2(t_s) if self._any_deployed else 0.0
        if cds > 0.0:
            k = 0.5 * rho * cds * math.sqrt(vx * vx + vy * vy + vz * vz)
            ex, ey, ez = ex - k * vx, ey - k * vy, ez - k * vz
        return (ex, ey, ez), (mx, my, mz)

    def _motor_on(self) -> bool:
        """Power-on drag while the motor burns: thrust, and not yet below the burnout
        fraction of its peak (a weak vapour tail flies the coast on power-off drag)."""
        return self.held.thrust_n > 0.0 and not self._burned_out

    def _observe(self, t_s: float, s: Any) -> dict[str, Any]:
        """Air, wind and aero quantities at a state (for the published messages)."""
        p = self.params
        z = self._height(s)
        air = self._air(z)
        g = gravity_m_s2(p.gravity, p.atmosphere.launch_altitude_m + z)
        r = rb.quat_to_matrix(self._attitude(s))
        wind = self._wind_enu(t_s, z)
        v_air = self._velocity_enu(s) - wind
        coeffs = None
        if self._aero is not None:
            bx, by, bz = (r.T @ v_air).tolist()
            coeffs = self._aero.coefficients(bx, by, bz, air.speed_of_sound_m_s,
                                             self.held.mass.cg_from_nose_m,
                                             self._motor_on())
        return {"air": air, "g": g, "wind": wind, "v_air": v_air, "aero": coeffs,
                "chute_area": self._chute_area_m2(t_s), "rotation": r}

    def _rate(self, t_s: float, s: Any) -> Any:
        force, moment = self._force_moment(t_s, s)
        body = self.held.body
        if isinstance(s, rb.VerticalState):
            f_up = float(force[2])
            if s.height_m <= 0.0 and s.velocity_up_m_s <= 0.0 and f_up < 0.0 and (
                    not self.launched or self.on_rail):
                return rb.VerticalRate(0.0, 0.0)
            return rb.vertical_derivative(t_s, s, f_up, body.mass_kg)
        if isinstance(s, rb.AttitudeState):
            return rb.attitude_derivative(t_s, s, moment, body)
        if self.on_rail:
            return rail.constrained_rate(s, np.array(force), body.mass_kg, self._rail_dir)
        return rb.derivative(t_s, s, force, moment, body)

    # --- stepping ------------------------------------------------------------------------

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        self._events = []
        self._truth_memo = None   # the held inputs change below
        for msgs in self._sensor_msgs.values():
            msgs.clear()
        self._apply_inputs(inputs)
        t_s = ns_to_s(t_ns)
        if self._k == 0:
            self._sample_sensors(t_ns, self.state)
        elif not self.landed and t_s > self.t_s:
            self._integrate(self.t_s, t_s)
        elif self.landed:
            self._sample_sensors(t_ns, self.state)
        self.t_s = t_s
        self._t_ns = t_ns
        self._k += 1
        return self._outputs(t_ns)

    def _integrate(self, t0_s: float, t1_s: float) -> None:
        p = self.params
        n = max(1, math.ceil((t1_s - t0_s) / p.substep_s - 1e-9))
        dt = (t1_s - t0_s) / n
        t0_ns = round(t0_s * NS_PER_S)
        span_ns = round((t1_s - t0_s) * NS_PER_S)
        s = self.state
        for i in range(n):
            t = t0_s + i * dt
            nxt = rk4_step(self._rate, t, s, dt)
            if self._transitions(t, dt, s, nxt):
                s = self.state
                self._sample_sensors(t0_ns + span_ns * (i + 1) // n, s)
                break
            s = nxt
            self.state = s
            self._sample_sensors(t0_ns + span_ns * (i + 1) // n, s)

    def _transitions(self, t: float, dt: float, s0: Any, s1: Any) -> bool:
        """Rail exit, lift-off, apogee and touchdown between two substep states.

        Returns True if the flight ended inside the substep (state already frozen)."""
        if isinstance(s0, rb.AttitudeState):
            return False
        z0, z1 = self._height(s0), self._height(s1)
        v0, v1 = self._velocity_enu(s0), self._velocity_enu(s1)
        if not self.launched and z1 > 0.0:
            self.launched = True
        if self.on_rail and self.launched:
            length = self.params.rail.length_m
            if isinstance(s1, rb.RigidBodyState):
                frac = rail.rail_exit_crossing(s0, s1, self._rail_dir, length, dt)
            elif z0 <= length <= z1 and z1 > z0:
                frac = ground.crossing_fraction(-z0, -z1, -float(v0[2]), -float(v1[2]), dt,
                                                -length)
            else:
                frac = None
            if frac is not None:
                self.on_rail = False
                speed = float(np.linalg.norm(v0 + frac * (v1 - v0)))   # linear in t: exact
                self._event("RAIL_EXIT", t + frac * dt, z0 + frac * (z1 - z0), speed)
        if self.launched and not self._past_apogee and v0[2] > 0.0 >= v1[2]:
            self._past_apogee = True
            f = v0[2] / (v0[2] - v1[2])
            z_top = _hermite_peak(z0, z1, v0[2], v1[2], dt)
            self._event("APOGEE", t + f * dt, z_top,
                        float(np.linalg.norm(v0 + f * (v1 - v0))))
        if self.launched:
            td = ground.touchdown(t, dt, self._position_enu(s0), v0, self._position_enu(s1), v1)
            if td is not None:
                self._land(td, s1)
                return True
        return False

    def _land(self, td: ground.Touchdown, s1: Any) -> None:
        self.landed = True
        self.on_rail = False
        self.touchdown = td
        if isinstance(s1, rb.RigidBodyState):
            self.state = rb.RigidBodyState(td.position_enu_m, np.zeros(3), s1.attitude_wxyz,
                                           np.zeros(3))
        else:
            self.state = rb.VerticalState(0.0, 0.0)
        self._event("TOUCHDOWN", td.time_s, 0.0, td.speed_m_s,
                    east_m=float(td.position_enu_m[0]), north_m=float(td.position_enu_m[1]),
                    distance_m=td.distance_m)

    # --- outputs -------------------------------------------------------------------------

    def _sample_sensors(self, t_ns: int, s: Any) -> None:
        if not (self._imu or self._baro or self._gps):
            return
        due = [x for x in (self._imu, self._baro, self._gps) if x is not None and x.due(t_ns)]
        if not due:
            return
        t_s = ns_to_s(t_ns)
        accel, info = self._truth(t_s, s)
        if self._imu is not None:
            f = rb.rotate_to_body(self._attitude(s), accel + np.array([0, 0, info["g"]]))
            self._sensor_msgs[topics.IMU] += self._imu.samples(
                t_ns, specific_force_flu_m_s2=f, omega_flu_rad_s=self._omega(s))
        if self._baro is not None:
            self._sensor_msgs[topics.BARO] += self._baro.samples(
                t_ns, pressure_pa=info["air"].pressure_pa)
        if self._gps is not None:
            self._sensor_msgs[topics.GPS] += self._gps.samples(
                t_ns, position_enu_m=self._position_enu(s))

    def _truth(self, t_s: float, s: Any) -> tuple[np.ndarray, dict[str, Any]]:
        """Acceleration (ENU) and ``_observe`` at a state, computed once per (time, state)
        within a step: the sensors sampled at the step's end and the outputs share them."""
        memo = self._truth_memo
        if memo is not None and memo[0] == t_s and memo[1] is s:
            return memo[2], memo[3]
        accel = np.zeros(3) if self.landed else self._velocity_rate(t_s, s)
        info = self._observe(t_s, s)
        self._truth_memo = (t_s, s, accel, info)
        return accel, info

    def _velocity_rate(self, t_s: float, s: Any) -> np.ndarray:
        rate = self._rate(t_s, s)
        if isinstance(rate, rb.RigidBodyRate):
            return rate.acceleration_enu_m_s2
        if isinstance(rate, rb.VerticalRate):
            return np.array([0.0, 0.0, rate.acceleration_up_m_s2])
        return np.zeros(3)

    def _outputs(self, t_ns: int) -> Outputs:
        s = self.state
        t_s = ns_to_s(t_ns)
        accel, info = self._truth(t_s, s)
        q = self._attitude(s)
        r = info["rotation"]
        v = self._velocity_enu(s)
        pos = self._position_enu(s)
        h = self.held
        ms = h.mass
        air = info["air"]
        aero = info["aero"]
        airspeed = float(np.linalg.norm(info["v_air"]))
        odom = {
            "header": header(t_ns, "world"),
            "child_frame_id": "base_link",
            "pose": {"pose": {"position": _vec(pos),
                              "orientation": {"x": float(q[1]), "y": float(q[2]),
                                              "z": float(q[3]), "w": float(q[0])}},
                     "covariance": [0.0] * 36},
            "twist": {"twist": {"linear": _vec(r.T @ v), "angular": _vec(self._omega(s))},
                      "covariance": [0.0] * 36},
        }
        mass_msg = {"header": header(t_ns, "base_link"), **self._mass_fields}
        mach = airspeed / air.speed_of_sound_m_s
        env = {
            "header": header(t_ns, "world"),
            "altitude_agl_m": float(pos[2]),
            "altitude_asl_m": self.params.atmosphere.launch_altitude_m + float(pos[2]),
            "ambient_pressure_pa": air.pressure_pa,
            "density_kg_m3": air.density_kg_m3,
            "temperature_k": air.temperature_k,
            "speed_of_sound_m_s": air.speed_of_sound_m_s,
            "gravity_m_s2": info["g"],
            "wind_east_m_s": float(info["wind"][0]),
            "wind_north_m_s": float(info["wind"][1]),
            "wind_up_m_s": float(info["wind"][2]),
            "airspeed_m_s": airspeed,
            "mach": mach,
            "dynamic_pressure_pa": 0.5 * air.density_kg_m3 * airspeed * airspeed,
            "angle_of_attack_rad": aero[1] if aero else 0.0,
            "drag_coefficient": aero[2] if aero else 0.0,
            "cp_from_nose_m": aero[3] if aero else math.nan,
            "cg_from_nose_m": ms.cg_from_nose_m,
            "static_margin_cal": aero[4] if aero else math.nan,
            "thrust_n": h.thrust_n,
            "acceleration_east_m_s2": float(accel[0]),
            "acceleration_north_m_s2": float(accel[1]),
            "acceleration_up_m_s2": float(accel[2]),
            "distance_along_rail_m": self._rail_travel(),
            "on_rail": self.on_rail,
            "landed": self.landed,
            "drogue_deployed": bool(self._chutes[DROGUE] and self._chutes[DROGUE].deployed),
            "main_deployed": bool(self._chutes[MAIN] and self._chutes[MAIN].deployed),
            "parachute_drag_area_m2": info["chute_area"],
        }
        out: Outputs = {topics.ODOM: [odom], topics.MASS: [mass_msg],
                        topics.ENVIRONMENT: [env]}
        for name, msgs in self._sensor_msgs.items():
            out[name] = list(msgs)
        out[topics.SIM_EVENTS] = [{"header": header(t_ns), "name": n, "detail": d}
                                  for n, d in self._events]
        return out

    def _rail_travel(self) -> float:
        s = self.state
        if isinstance(s, rb.RigidBodyState):
            return min(rail.distance_along_m(s, self._rail_dir), self.params.rail.length_m)
        return min(self._height(), self.params.rail.length_m)

    def finished(self) -> bool:
        return self.landed


def _rot(q: np.ndarray) -> tuple[float, ...]:
    """Row-major entries of R(q) as floats."""
    w, x, y, z = q.tolist()
    return (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
            2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
            2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y))


def _last(inputs: Inputs, topic: str) -> dict[str, Any] | None:
    msgs = inputs.get(topic, ())
    return msgs[-1] if msgs else None


def _hermite_peak(z0: float, z1: float, v0: float, v1: float, dt: float) -> float:
    """Height at the zero of the linearly interpolated vertical velocity (exact for
    constant acceleration)."""
    f = v0 / (v0 - v1)
    return z0 + v0 * f * dt + 0.5 * (v1 - v0) / dt * (f * dt) ** 2
