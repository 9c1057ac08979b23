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

Parameters (``VehicleParams``, in ``components.vehicle_params``): ``mode`` ("6dof" |
"1dof" | "3dof_attitude"), ``step_s`` (bus period), ``substep_s`` (RK4 step inside the bus
step, inputs held constant), ``mass`` (MassParams), ``aero`` (AeroParams; absent: vacuum),
``rail``, ``gravity``, ``atmosphere``, ``wind``, ``drogue`` / ``main`` (ParachuteParams;
absent: none), ``thrusters`` (parallel lists), ``imu`` / ``baro`` / ``gps`` (absent: not
simulated), ``initial_omega_flu_rad_s``, ``burnout_thrust_fraction``.

Modes: 6-DOF (quaternion; rail-constrained until the CG has travelled the rail length);
1-DOF vertical (VT paper section 1.4: thrust, drag and parachutes along the vertical, wind
ignored, rail elevation ignored); 3-DOF attitude only (USU thesis: rotation under the ACS
and any aero moment, translation frozen at the pad).
Ground contact (CG back at the pad's height after lift-off) ends the flight: the state
freezes and ``landed`` is set. Above the atmosphere model's top (1000 km) the air is vacuum.

Integration: RK4 (``models.integrator``) in substeps of at most ``substep_s`` over each bus
step, holding that step's inputs (thrust, ACS forces, mass properties, wind gust sampled
per stage) constant. 5 ms substeps agree with 1 ms ones to 0.02 m (1.3e-5) on a 1.4 km
apogee (bench/vs_rocketpy.py). The loads in the substeps are evaluated in floats
(``models.aero_tables.TabulatedAero``, ``models.atmosphere.FastAtmosphere``: the models
tabulated per Mach / per layer, tested equal to them) and the RK4 stages move the packed
13 floats (``models.integrator.rk4_step_floats``): numpy on 3-vectors costs more than the
arithmetic.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar, NamedTuple

import numpy as np

from hybrid_sitl import topics
from hybrid_sitl.components.base import Component, Inputs, Outputs, component_rng
from hybrid_sitl.components.vehicle_params import ThrusterLayout, VehicleParams
from hybrid_sitl.models import ground, rail
from hybrid_sitl.models import rigid_body as rb
from hybrid_sitl.models.aero_tables import TabulatedAero
from hybrid_sitl.models.atmosphere import AtmosphereState, FastAtmosphere
from hybrid_sitl.models.errors import ModelWarning, ParameterError
from hybrid_sitl.models.gravity import gravity_m_s2
from hybrid_sitl.models.integrator import rk4_step, rk4_step_floats
from hybrid_sitl.models.mass_properties import MassState, mass_properties
from hybrid_sitl.models.parachute import Parachute
from hybrid_sitl.models.sensors import Barometer, Gps, Imu
from hybrid_sitl.models.wind import WindModel
from hybrid_sitl.timebase import NS_PER_S, ns_to_s

__all__ = ["ThrusterLayout", "Vehicle", "VehicleParams"]

DROGUE = 1
MAIN = 2
_ZERO3 = np.zeros(3)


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


class _Truth(NamedTuple):
    """What the sensors and the published messages see at one (time, state)."""

    accel_enu_m_s2: tuple[float, float, float]
    air: AtmosphereState
    gravity_m_s2: float
    wind_enu_m_s: tuple[float, float, float]
    air_velocity_enu_m_s: tuple[float, float, float]
    aero: tuple[float, float, float, float, float] | None   # TabulatedAero.coefficients
    chute_area_m2: float
    rotation: tuple[float, ...]                            # R(q) row by row


Loads = Callable[..., tuple[float, float, float, float, float, float]]


_NO_MSG: dict[str, Any] = {}


class Vehicle(Component):
    """Rigid-body vehicle: see the module docstring for I/O and parameters."""

    name: ClassVar[str] = "vehicle"
    subscribes: ClassVar[tuple[str, ...]] = (topics.FEED_STATE, topics.MOTOR_STATE,
                                             topics.THRUSTER_STATE, topics.RECOVERY_CMD)
    publishes: ClassVar[tuple[str, ...]] = (topics.ODOM, topics.MASS, topics.ENVIRONMENT,
                                            topics.IMU, topics.BARO, topics.GPS,
                                            topics.SIM_EVENTS)
    Params: ClassVar[type] = VehicleParams
    canonical_outputs: ClassVar[bool] = True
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
        self._aero = TabulatedAero(p.aero) if p.aero is not None else None
        self._fast_air = FastAtmosphere(p.atmosphere)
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
        self._truth_memo: tuple[Any, ...] | None = None
        self._any_deployed = False
        self._rail_dir_floats = tuple(self._rail_dir.tolist())
        self._bound_key: tuple[Any, ...] | None = None
        self._k1: tuple[float, Any, tuple[float, ...]] | None = None
        self._bind_loads()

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
        f = feed or _NO_MSG
        m = motor or _NO_MSG
        liquid = float(f.get("liquid_mass_kg", 0.0))
        vapour = float(f.get("vapour_mass_kg", 0.0))
        helium = float(f.get("helium_mass_kg", 0.0))
        rho_l = float(f.get("liquid_density_kg_m3", 800.0))
        grain = float(m.get("propellant_mass_kg", m.get("grain_mass_kg", 0.0)))
        port = float(m.get("port_diameter_m", 0.0))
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
        try:
            h.body = rb.BodyMass(ms.mass_kg, ms.inertia_flu_kg_m2)
        except ParameterError:
            # a point mass on the axis (no propellant, zero dry inertia): keep it finite
            h.body = rb.BodyMass(ms.mass_kg, ms.inertia_flu_kg_m2 + 1e-9 * np.eye(3))
        h.oxidiser_kg = max(liquid, 0.0) + max(vapour, 0.0)
        h.fuel_kg = max(grain, 0.0)
        (ixx, ixy, ixz), (_, iyy, iyz), (_, _, izz) = ms.inertia_flu_kg_m2.tolist()
        # /vehicle/mass without its header: changes only here, published every step
        self._mass_fields = {
            "mass_kg": ms.mass_kg, "propellant_mass_kg": ms.propellant_mass_kg,
            "oxidiser_mass_kg": h.oxidiser_kg, "fuel_mass_kg": h.fuel_kg,
            "cg_from_nose_m": ms.cg_from_nose_m,
            "ixx_kg_m2": ixx, "iyy_kg_m2": iyy, "izz_kg_m2": izz, "ixy_kg_m2": ixy,
            "ixz_kg_m2": ixz, "iyz_kg_m2": iyz,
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

    def _chute_area_m2(self, t_s: float) -> float:
        return sum(c.drag_area_m2(t_s) for c in self._chutes.values()
                   if c is not None and c.deployed)

    def _held_key(self) -> tuple[Any, ...]:
        """Everything ``_loads`` binds that can change between bus steps."""
        h = self.held
        return (h.thrust_n, h.acs_f, h.acs_m, self._mass_key, self._motor_on(),
                self._any_deployed, self.on_rail)

    def _bind_loads(self) -> None:
        """Bind this step's held inputs into the rate functions, unless they are the last
        step's (then the last rate evaluated at the current state is still this step's
        first RK4 stage: ``_k1``)."""
        key = self._held_key()
        if key == self._bound_key:
            return
        self._bound_key = key
        self._k1 = None
        self._held_loads = self._loads()
        if isinstance(self.state, rb.RigidBodyState):
            self._rate6 = self._rates_6dof()

    def _loads(self) -> Loads:
        """``loads(t, y)``: the total force (ENU) and moment about the CG (FLU) at a time
        and a packed 6-DOF state ``y`` (position, velocity ENU, quaternion, FLU body
        rates: 13 floats), with this step's held inputs bound. Floats throughout (the
        integrator's hot path: numpy on 3-vectors costs more than the arithmetic)."""
        p = self.params
        h = self.held
        m = h.body.mass_kg
        fx0, fy0, fz0 = h.thrust_n + h.acs_f[0], h.acs_f[1], h.acs_f[2]
        mx0, my0, mz0 = h.acs_m
        air = self._fast_air.at
        grav = p.gravity
        g_const = grav.g0_m_s2 if grav.model == "constant" else None
        site = p.atmosphere.launch_altitude_m
        wind = None if (self._calm or p.mode != "6dof") else self._wind.velocity_enu
        aero = None if self._aero is None else self._aero.bind(h.mass.cg_from_nose_m,
                                                              self._motor_on())
        moments = p.mode != "1dof"
        chutes = self._chute_area_m2 if self._any_deployed else None
        sqrt = math.sqrt

        def loads(t: float, y: list[float]) -> tuple[float, float, float, float, float, float]:
            _, _, z, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz = y
            rho, sound, _ = air(z)
            g = g_const if g_const is not None else gravity_m_s2(grav, site + z)
            # R(q) row by row (rigid_body.rotation_entries, written out: the hot path)
            r00 = 1.0 - 2.0 * (qy * qy + qz * qz)
            r01 = 2.0 * (qx * qy - qw * qz)
            r02 = 2.0 * (qx * qz + qw * qy)
            r10 = 2.0 * (qx * qy + qw * qz)
            r11 = 1.0 - 2.0 * (qx * qx + qz * qz)
            r12 = 2.0 * (qy * qz - qw * qx)
            r20 = 2.0 * (qx * qz - qw * qy)
            r21 = 2.0 * (qy * qz + qw * qx)
            r22 = 1.0 - 2.0 * (qx * qx + qy * qy)
            if wind is not None:
                ux, uy, uz = wind(t, max(z, 0.0)).tolist()
                vx, vy, vz = vx - ux, vy - uy, vz - uz
            fx, fy, fz, mx, my, mz = fx0, fy0, fz0, mx0, my0, mz0
            if aero is not None:
                ax, ay, az, amx, amy, amz = aero(
                    r00 * vx + r10 * vy + r20 * vz, r01 * vx + r11 * vy + r21 * vz,
                    r02 * vx + r12 * vy + r22 * vz, wx, wy, wz, rho, sound)
                fx, fy, fz = fx + ax, fy + ay, fz + az
                if moments:
                    mx, my, mz = mx + amx, my + amy, mz + amz
            ex = r00 * fx + r01 * fy + r02 * fz
            ey = r10 * fx + r11 * fy + r12 * fz
            ez = r20 * fx + r21 * fy + r22 * fz - m * g
            if chutes is not None:
                cds = chutes(t)
                if cds > 0.0:
                    k = 0.5 * rho * cds * sqrt(vx * vx + vy * vy + vz * vz)
                    ex, ey, ez = ex - k * vx, ey - k * vy, ez - k * vz
            return ex, ey, ez, mx, my, mz

        return loads

    def _rates_6dof(self) -> Callable[[float, list[float]], tuple[float, ...]]:
        """The 6-DOF rates of a packed state (``rigid_body.rates_6dof``; on the rail
        ``rail.constrained_rates``) with this step's loads."""
        loads = self._held_loads
        body = self.held.body
        if self.on_rail:
            m = body.mass_kg
            d = tuple(self._rail_dir.tolist())

            def on_rail(t: float, y: list[float]) -> tuple[float, ...]:
                ex, ey, ez, _, _, _ = loads(t, y)
                return rail.constrained_rates(y, ex, ey, ez, m, d)

            return on_rail

        def free(t: float, y: list[float]) -> tuple[float, ...]:
            return rb.rates_6dof(y, *loads(t, y), body)

        return free

    def _packed(self, s: Any) -> list[float]:
        """A typed state as the 13 floats of a 6-DOF one (1-DOF: vertical, at the rail's
        attitude, no rotation; 3-DOF attitude: at the pad, at rest)."""
        if isinstance(s, rb.RigidBodyState):
            return s.packed.tolist()
        if isinstance(s, rb.VerticalState):
            return [0.0, 0.0, s.height_m, 0.0, 0.0, s.velocity_up_m_s,
                    *self._q0.tolist(), 0.0, 0.0, 0.0]
        return [0.0] * 6 + s.attitude_wxyz.tolist() + s.omega_flu_rad_s.tolist()

    def _force_moment(self, t_s: float, s: Any) -> tuple[tuple[float, float, float],
                                                        tuple[float, float, float]]:
        """Total force (ENU) and moment about the CG (FLU) at a typed state."""
        ex, ey, ez, mx, my, mz = self._held_loads(t_s, self._packed(s))
        return (ex, ey, ez), (mx, my, mz)

    def _motor_on(self) -> bool:
        """Power-on drag while the motor burns: thrust, and not yet below the burnout
        fraction of its peak (a weak vapour tail flies the coast on power-off drag)."""
        return self.held.thrust_n > 0.0 and not self._burned_out

    def _observe(self, t_s: float, y: list[float], accel: tuple[float, float, float]
                 ) -> _Truth:
        """Air, wind and aero quantities at a packed state (for the sensors and messages)."""
        p = self.params
        _, _, z, vx, vy, vz, qw, qx, qy, qz, _, _, _ = y
        air = self._fast_air.state(z)
        g = gravity_m_s2(p.gravity, p.atmosphere.launch_altitude_m + z)
        r = rb.rotation_entries(qw, qx, qy, qz)
        if self._calm or p.mode != "6dof":
            wind = (0.0, 0.0, 0.0)
            v_air = (vx, vy, vz)
        else:
            wind = tuple(self._wind.velocity_enu(t_s, max(z, 0.0)).tolist())
            v_air = (vx - wind[0], vy - wind[1], vz - wind[2])
        coeffs = None
        if self._aero is not None:
            ux, uy, uz = v_air
            coeffs = self._aero.coefficients(
                r[0] * ux + r[3] * uy + r[6] * uz, r[1] * ux + r[4] * uy + r[7] * uz,
                r[2] * ux + r[5] * uy + r[8] * uz, air.speed_of_sound_m_s,
                self.held.mass.cg_from_nose_m, self._motor_on())
        chutes = self._chute_area_m2(t_s) if self._any_deployed else 0.0
        return _Truth(accel, air, g, wind, v_air, coeffs, chutes, r)

    def _rate(self, t_s: float, s: Any) -> Any:
        """Rates of the 1-DOF and 3-DOF states (6-DOF: ``_rate6`` on the packed floats)."""
        force, moment = self._force_moment(t_s, s)
        body = self.held.body
        if isinstance(s, rb.VerticalState):
            f_up = float(force[2])
            if s.height_m <= 0.0 and s.velocity_up_m_s <= 0.0 and f_up < 0.0 and (
                    not self.launched or self.on_rail):
                return rb.VerticalRate(0.0, 0.0)
            return rb.vertical_derivative(t_s, s, f_up, body.mass_kg)
        return rb.attitude_derivative(t_s, s, moment, body)

    # --- stepping ------------------------------------------------------------------------

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        self._events = []
        self._truth_memo = None   # the held inputs change below
        for msgs in self._sensor_msgs.values():
            msgs.clear()
        self._apply_inputs(inputs)
        self._bind_loads()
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
        six_dof = isinstance(s, rb.RigidBodyState)
        for i in range(n):
            t = t0_s + i * dt
            if six_dof:   # RK4 on the packed floats (models.integrator.rk4_step_floats)
                k1 = self._k1
                self._k1 = None
                if k1 is None or k1[0] != t or k1[1] is not s:
                    k1 = None
                nxt = rb.RigidBodyState.from_packed(rb.projected_packed(rk4_step_floats(
                    self._rate6, t, s.packed.tolist(), dt, None if k1 is None else k1[2])))
            else:
                nxt = rk4_step(self._rate, t, s, dt)
            on_rail = self.on_rail
            if self._transitions(t, dt, s, nxt):
                # landed: the state is frozen, so the rest of the step's samples are taken
                # now (at the step's end), not one step late
                self._sample_sensors(t0_ns + span_ns, self.state)
                break
            s = nxt
            self.state = s
            if six_dof and on_rail and not self.on_rail:
                self._bind_loads()   # off the rail: free flight
            self._sample_sensors(t0_ns + span_ns * (i + 1) // n, s)

    def _transitions(self, t: float, dt: float, s0: Any, s1: Any) -> bool:
        """Rail exit, lift-off, apogee and touchdown between two substep states.

        Returns True if the flight ended inside the substep (state already frozen)."""
        if isinstance(s0, rb.AttitudeState):
            return False
        z0, z1 = self._height(s0), self._height(s1)
        if self.launched and not self.on_rail and z1 > 0.0 and self._past_apogee:
            return False   # descending in the air: nothing to locate (the common case)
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
        if self.launched and z1 <= 0.0:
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
        imu, baro, gps = self._imu, self._baro, self._gps
        if not ((imu is not None and imu.due(t_ns)) or (baro is not None and baro.due(t_ns))
                or (gps is not None and gps.due(t_ns))):
            return
        truth = self._truth(ns_to_s(t_ns), s)
        if imu is not None:
            ax, ay, az = truth.accel_enu_m_s2
            az += truth.gravity_m_s2
            r = truth.rotation   # specific force in the body frame: R^T (a - g)
            f = (r[0] * ax + r[3] * ay + r[6] * az, r[1] * ax + r[4] * ay + r[7] * az,
                 r[2] * ax + r[5] * ay + r[8] * az)
            self._sensor_msgs[topics.IMU] += imu.samples(
                t_ns, specific_force_flu_m_s2=f, omega_flu_rad_s=self._omega(s).tolist())
        if baro is not None:
            self._sensor_msgs[topics.BARO] += baro.samples(
                t_ns, pressure_pa=truth.air.pressure_pa)
        if gps is not None:
            self._sensor_msgs[topics.GPS] += gps.samples(
                t_ns, position_enu_m=self._position_enu(s))

    def _truth(self, t_s: float, s: Any) -> _Truth:
        """``_observe`` at a state with its acceleration, computed once per (time, state)
        within a step: the sensors sampled at the step's end and the outputs share it. The
        6-DOF rate evaluated here is kept as the next RK4 step's first stage (``_k1``)."""
        memo = self._truth_memo
        if memo is not None and memo[0] == t_s and memo[1] is s:
            return memo[2]
        y = self._packed(s)
        if self.landed:
            accel = (0.0, 0.0, 0.0)
        elif isinstance(s, rb.RigidBodyState):
            rate = self._rate6(t_s, y)
            self._k1 = (t_s, s, rate)
            accel = (rate[3], rate[4], rate[5])
        else:
            rate = self._rate(t_s, s)
            up = rate.acceleration_up_m_s2 if isinstance(rate, rb.VerticalRate) else 0.0
            accel = (0.0, 0.0, up)
        truth = self._observe(t_s, y, accel)
        self._truth_memo = (t_s, s, truth)
        return truth

    def _outputs(self, t_ns: int) -> Outputs:
        s = self.state
        truth = self._truth(ns_to_s(t_ns), s)
        px, py, pz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz = self._packed(s)
        r = truth.rotation
        h = self.held
        air = truth.air
        aero = truth.aero
        accel = truth.accel_enu_m_s2
        wind = truth.wind_enu_m_s
        ux, uy, uz = truth.air_velocity_enu_m_s
        airspeed = math.sqrt(ux * ux + uy * uy + uz * uz)
        odom = {
            "header": {"stamp": t_ns, "frame_id": "world"},
            "child_frame_id": "base_link",
            "pose": {"pose": {"position": {"x": px, "y": py, "z": pz},
                              "orientation": {"x": qx, "y": qy, "z": qz, "w": qw}},
                     "covariance": [0.0] * 36},
            "twist": {"twist": {"linear": {"x": r[0] * vx + r[3] * vy + r[6] * vz,
                                           "y": r[1] * vx + r[4] * vy + r[7] * vz,
                                           "z": r[2] * vx + r[5] * vy + r[8] * vz},
                                "angular": {"x": wx, "y": wy, "z": wz}},
                      "covariance": [0.0] * 36},
        }
        if isinstance(s, rb.RigidBodyState):
            dx, dy, dz = self._rail_dir_floats
            travel = px * dx + py * dy + pz * dz   # rail.distance_along_m
        else:
            travel = pz
        drogue, main = self._chutes[DROGUE], self._chutes[MAIN]
        env = {
            "header": {"stamp": t_ns, "frame_id": "world"},
            "altitude_agl_m": pz,
            "altitude_asl_m": self.params.atmosphere.launch_altitude_m + pz,
            "ambient_pressure_pa": air.pressure_pa,
            "density_kg_m3": air.density_kg_m3,
            "temperature_k": air.temperature_k,
            "speed_of_sound_m_s": air.speed_of_sound_m_s,
            "gravity_m_s2": truth.gravity_m_s2,
            "wind_east_m_s": wind[0],
            "wind_north_m_s": wind[1],
            "wind_up_m_s": wind[2],
            "airspeed_m_s": airspeed,
            "mach": airspeed / air.speed_of_sound_m_s,
            "dynamic_pressure_pa": 0.5 * air.density_kg_m3 * airspeed * airspeed,
            "angle_of_attack_rad": aero[1] if aero else 0.0,
            "drag_coefficient": aero[2] if aero else 0.0,
            "cp_from_nose_m": aero[3] if aero else math.nan,
            "cg_from_nose_m": h.mass.cg_from_nose_m,
            "static_margin_cal": aero[4] if aero else math.nan,
            "thrust_n": h.thrust_n,
            "acceleration_east_m_s2": accel[0],
            "acceleration_north_m_s2": accel[1],
            "acceleration_up_m_s2": accel[2],
            "distance_along_rail_m": min(travel, self.params.rail.length_m),
            "on_rail": self.on_rail,
            "landed": self.landed,
            "drogue_deployed": drogue is not None and drogue.deployed,
            "main_deployed": main is not None and main.deployed,
            "parachute_drag_area_m2": truth.chute_area_m2,
        }
        out: Outputs = {topics.ODOM: [odom],
                        topics.MASS: [{"header": {"stamp": t_ns, "frame_id": "base_link"},
                                       **self._mass_fields}],
                        topics.ENVIRONMENT: [env]}
        for name, msgs in self._sensor_msgs.items():
            out[name] = list(msgs)
        out[topics.SIM_EVENTS] = [{"header": {"stamp": t_ns, "frame_id": ""}, "name": n,
                                   "detail": d} for n, d in self._events]
        return out

    def finished(self) -> bool:
        return self.landed


def _last(inputs: Inputs, topic: str) -> dict[str, Any] | None:
    msgs = inputs.get(topic, ())
    return msgs[-1] if msgs else None


def _hermite_peak(z0: float, z1: float, v0: float, v1: float, dt: float) -> float:
    """Height at the zero of the linearly interpolated vertical velocity (exact for
    constant acceleration)."""
    f = v0 / (v0 - v1)
    return z0 + v0 * f * dt + 0.5 * (v1 - v0) / dt * (f * dt) ** 2
