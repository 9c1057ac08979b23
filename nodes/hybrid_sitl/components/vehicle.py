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
absent: none), ``thrusters`` (parallel lists; directions unit vectors), ``imu`` / ``baro`` /
``gps`` (absent: not simulated), ``initial_omega_flu_rad_s``, ``burnout_thrust_fraction``,
``slosh`` (``models.slosh.SloshParams``; absent: no fuel slosh; 6-DOF and 3-DOF attitude
modes), ``attitude_only`` (3-DOF attitude mode: the CG's height above the pad and the
attitude at t = 0; absent: on the pad at the rail's attitude).

Modes: 6-DOF (quaternion; rail-constrained until the CG has travelled the rail length);
1-DOF vertical (VT paper section 1.4: thrust, drag and parachutes along the vertical, wind
ignored, rail elevation ignored); 3-DOF attitude only (USU thesis: rotation under the ACS
and any aero moment, translation frozen at the pad or at ``attitude_only.altitude_m``).
Fuel slosh (``models.slosh.SloshLoad``, USU chapter 5) is an internal load of the 6-DOF and
3-DOF dynamics; with it the pitch and yaw inertia the dynamics use lose the sloshing
fluid's share (``SloshLoad.inertia_loss``), while ``/vehicle/mass`` reports the whole
vehicle.
Ground contact (CG back at the pad's height after lift-off) ends the flight: the state
freezes and ``landed`` is set. Above the atmosphere model's top (1000 km) the air is vacuum.

Structure: each mode is a dynamics object behind one interface (``models.dynamics``:
``RigidBody6``, ``Vertical1``, ``AttitudeOnly``), every load and the frame transforms are in
``models.loads`` and ``models.frames``; this component turns messages into held inputs
(``models.loads.HeldInputs``), steps the dynamics, locates the flight events between
substeps, samples the sensors (``models.sensors``) and builds the messages from poses.

Integration: RK4 (``models.integrator.Rk4``) in substeps of at most ``substep_s`` over each
bus step, holding that step's inputs (thrust, ACS forces, mass properties, wind gust sampled
per stage) constant. 5 ms substeps agree with 1 ms ones to 0.02 m (1.3e-5) on a 1.4 km
apogee (bench/vs_rocketpy.py). The loads in the substeps are evaluated in floats
(``models.aero_tables.TabulatedAero``, ``models.atmosphere.FastAtmosphere``: the models
tabulated per Mach / per layer, tested equal to them); in 6-DOF in still air one substep is
one call into the compiled kernel when it is built (``models.dynamics.compiled``).
"""

from __future__ import annotations

import math
import warnings
from typing import Any, ClassVar

import numpy as np

from hybrid_sitl import topics
from hybrid_sitl.components import vehicle_messages as msgs
from hybrid_sitl.components.base import Component, Inputs, Outputs, component_rng
from hybrid_sitl.components.recovery_stages import DEPLOYED_EVENT, DROGUE, MAIN
from hybrid_sitl.components.vehicle_params import ThrusterLayout, VehicleParams
from hybrid_sitl.models import ground
from hybrid_sitl.models import rigid_body as rb
from hybrid_sitl.models.aero_tables import TabulatedAero
from hybrid_sitl.models.dynamics import Dynamics, Pose, dynamics_class, make_dynamics
from hybrid_sitl.models.errors import ModelWarning, ParameterError
from hybrid_sitl.models.frames import to_body
from hybrid_sitl.models.gravity import gravity_m_s2
from hybrid_sitl.models.loads import Environment, HeldInputs, VehicleLoads, thruster_force_moment
from hybrid_sitl.models.mass_properties import mass_properties
from hybrid_sitl.models.parachute import Parachute
from hybrid_sitl.models.sensors import Barometer, Gps, Imu
from hybrid_sitl.models.slosh import SloshLoad
from hybrid_sitl.models.wind import WindModel
from hybrid_sitl.timebase import NS_PER_S, ns_to_s

__all__ = ["ThrusterLayout", "Vehicle", "VehicleParams"]

_NO_MSG: dict[str, Any] = {}
Vec3 = tuple[float, float, float]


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
    dynamics: Dynamics[Any]

    # --- lifecycle -----------------------------------------------------------------------

    def reset(self) -> None:
        p = self.params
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
        mode = dynamics_class(p.mode)
        calm = p.wind.gust_intensity_m_s == 0.0 and not any(p.wind.speed_m_s)
        self.loads = VehicleLoads(p.atmosphere, p.gravity, p.aero,
                                  None if calm or not mode.feels_wind else self._wind,
                                  moments=mode.aero_moments)
        if self.loads.aero is not None and mode.feels_wind:
            self._warn_if_unstable(self.loads.aero)
        site, grav = p.atmosphere.launch_altitude_m, p.gravity
        self.slosh = None if p.slosh is None else SloshLoad(
            p.slosh, lambda z: gravity_m_s2(grav, site + z))
        held = p.attitude_only
        self.dynamics = make_dynamics(
            p.mode, self.loads, p.rail, p.initial_omega_flu_rad_s,
            () if self.slosh is None else (self.slosh,),
            None if held is None else held.quaternion(),
            (0.0, 0.0, 0.0 if held is None else held.altitude_m))
        self._thrust_n = 0.0
        self._acs: tuple[Vec3, Vec3] = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        self._thr_key: tuple[object, ...] | None = None
        self._mass_key: tuple[float, ...] = ()   # () until the first _update_mass
        self._feed_seen: dict[str, Any] | None = None
        self._motor_seen: dict[str, Any] | None = None
        self._update_mass(None, None)
        self.t_s = 0.0
        self._k = 0
        self.on_rail = mode.translates
        self.launched = False
        self.landed = False
        self.touchdown: ground.Touchdown | None = None
        self._past_apogee = False
        self._peak_thrust_n = 0.0
        self._burned_out = False
        self._events: list[tuple[str, str]] = []
        self._sensor_msgs: dict[str, list[dict[str, Any]]] = {
            topics.IMU: [], topics.BARO: [], topics.GPS: []}
        self._deployed = 0
        self._held_key: tuple[object, ...] | None = None
        self._hold()

    def _warn_if_unstable(self, aero: TabulatedAero) -> None:
        """Unstable vehicles may fly (warn); the static margin uses the dry CG at Mach 0."""
        cg = self.params.mass.dry_cg_from_nose_m
        _, _, _, cp, margin = aero.coefficients(1.0, 0.0, 0.0, 340.0, cg, False)
        if margin < 0.0:
            warnings.warn(f"vehicle: static margin {margin:.2f} cal < 0 (CP {cp:.3f} m ahead "
                          f"of the dry CG {cg:.3f} m): the vehicle is aerodynamically "
                          "unstable", ModelWarning, stacklevel=2)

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
        self._mass = ms
        inertia = ms.inertia_flu_kg_m2
        if self.slosh is not None:
            try:
                inertia = self.slosh.rigid_inertia(inertia, ms.cg_from_nose_m)
            except ParameterError as exc:
                raise exc.prefixed("slosh") from None
        try:
            self._body = rb.BodyMass(ms.mass_kg, inertia)
        except ParameterError:
            # a point mass on the axis (no propellant, zero dry inertia): keep it finite
            self._body = rb.BodyMass(ms.mass_kg, inertia + 1e-9 * np.eye(3))
        # /vehicle/mass without its header: changes only here, published every step
        self._mass_fields = msgs.mass_fields(ms, max(liquid, 0.0) + max(vapour, 0.0),
                                             max(grain, 0.0))

    def _apply_inputs(self, inputs: Inputs) -> None:
        feed = _last(inputs, topics.FEED_STATE)
        motor = _last(inputs, topics.MOTOR_STATE)
        if feed is not None or motor is not None:
            self._update_mass(feed if feed is not None else self._feed_seen,
                              motor if motor is not None else self._motor_seen)
        self._feed_seen = feed if feed is not None else self._feed_seen
        self._motor_seen = motor if motor is not None else self._motor_seen
        if motor is not None:
            self._thrust_n = max(float(motor.get("thrust_n", 0.0)), 0.0)
            self._check_burnout(motor)
        thr = _last(inputs, topics.THRUSTER_STATE)
        n = self.params.thrusters.count
        if thr is not None and n:
            thrusts = thr.get("thrust_n", ())
            key = (tuple(thrusts[:n]), self._mass.cg_from_nose_m)
            if key != self._thr_key:    # most steps repeat the last (all off, or steady)
                self._thr_key = key
                f = np.asarray(thrusts, float)
                f = np.concatenate([f[:n], np.zeros(max(n - len(f), 0))])
                self._acs = thruster_force_moment(self._thr_dir, self._thr_pos, f,
                                                  self._mass.cg_from_nose_m)
        for cmd in inputs.get(topics.RECOVERY_CMD, ()):
            self._deploy(int(cmd.get("stage", 0)), ns_to_s(int(cmd["header"]["stamp"])))

    def _hold(self) -> None:
        """This step's held inputs into the dynamics (nothing to do when unchanged)."""
        key = (self._thrust_n, self._acs, self._mass_key, self._motor_on(), self._deployed,
               self.on_rail, self.launched)
        if key == self._held_key:
            return
        self._held_key = key
        chutes = tuple((c.params, c.deploy_time_s) for c in self._chutes.values()
                       if c is not None and c.deploy_time_s is not None)
        self.held = HeldInputs(self._thrust_n, self._acs[0], self._acs[1], self._mass_key,
                               self._motor_on(), chutes, self._mass, self._body)
        self.dynamics.bind(self.held, self.on_rail, self.launched)

    def _check_burnout(self, motor: dict[str, Any]) -> None:
        thrust = max(float(motor.get("thrust_n", 0.0)), 0.0)
        self._peak_thrust_n = max(self._peak_thrust_n, thrust)
        if (not self._burned_out and self._peak_thrust_n > 0.0
                and thrust <= self.params.burnout_thrust_fraction * self._peak_thrust_n):
            self._burned_out = True
            t = ns_to_s(int(motor["header"]["stamp"])) if "header" in motor else self.t_s
            pose = self._pose()
            self._event("BURNOUT", t, pose[2], _norm(pose[3:6]))

    def _deploy(self, stage: int, t_s: float) -> None:
        chute = self._chutes.get(stage)
        if chute is None or chute.deployed or self.landed:
            return
        chute.deploy(t_s)
        self._deployed += 1
        pose = self._pose()
        self._event(DEPLOYED_EVENT[stage], t_s, pose[2], _norm(pose[3:6]))

    def _motor_on(self) -> bool:
        """Power-on drag while the motor burns: thrust, and not yet below the burnout
        fraction of its peak (a weak vapour tail flies the coast on power-off drag)."""
        return self._thrust_n > 0.0 and not self._burned_out

    def _pose(self) -> Pose:
        return self.dynamics.pose(self.dynamics.state)

    def _event(self, name: str, t_s: float, altitude_m: float, speed_m_s: float,
               **extra: float) -> None:
        detail = f"t_s={t_s:.9f} altitude_m={altitude_m:.6f} speed_m_s={speed_m_s:.6f}"
        for k, v in extra.items():
            detail += f" {k}={v:.6f}"
        self._events.append((name, detail))

    # --- stepping ------------------------------------------------------------------------

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        self._events = []
        for samples in self._sensor_msgs.values():
            samples.clear()
        self._apply_inputs(inputs)
        self._hold()
        t_s = ns_to_s(t_ns)
        if self._k > 0 and not self.landed and t_s > self.t_s:
            self._integrate(self.t_s, t_s)
        # the sensors due at the step's end and the messages share one truth
        truth = self._truth(t_s)
        self._sample_sensors(t_ns, truth)
        self.t_s = t_s
        self._k += 1
        return self._outputs(t_ns, truth)

    def _integrate(self, t0_s: float, t1_s: float) -> None:
        """Substeps from ``t0_s`` to ``t1_s``, sampling the sensors due inside (those due at
        ``t1_s`` are the caller's); stops early on touchdown (the state is then frozen)."""
        p = self.params
        n = max(1, math.ceil((t1_s - t0_s) / p.substep_s - 1e-9))
        dt = (t1_s - t0_s) / n
        t0_ns = round(t0_s * NS_PER_S)
        span_ns = round((t1_s - t0_s) * NS_PER_S)
        dyn = self.dynamics
        for i in range(n):
            t = t0_s + i * dt
            s0 = dyn.state
            s1 = dyn.step(t, dt)
            flags = (self.on_rail, self.launched)
            if dyn.translates and self._transitions(t, dt, s0, s1):
                return   # landed: frozen
            dyn.commit(s1)
            if flags != (self.on_rail, self.launched):
                self._hold()   # off the rail (or off the pad): free flight
            if i < n - 1:
                t_ns = t0_ns + span_ns * (i + 1) // n
                if self._due(t_ns):
                    self._sample_sensors(t_ns, self._truth(ns_to_s(t_ns)))

    def _transitions(self, t: float, dt: float, s0: Any, s1: Any) -> bool:
        """Rail exit, lift-off, apogee and touchdown between two substep states.

        Returns True if the flight ended inside the substep (state already frozen)."""
        dyn = self.dynamics
        p0, p1 = dyn.pose(s0), dyn.pose(s1)
        z0, z1 = p0[2], p1[2]
        if self.launched and not self.on_rail and z1 > 0.0 and self._past_apogee:
            return False   # descending in the air: nothing to locate (the common case)
        if not self.launched and z1 > 0.0:
            self.launched = True
        if self.on_rail and self.launched:
            length = self.params.rail.length_m
            frac = dyn.rail_exit(s0, s1, length, dt)
            if frac is not None:
                self.on_rail = False
                speed = _norm(_lerp(p0[3:6], p1[3:6], frac))   # linear in t: exact
                self._event("RAIL_EXIT", t + frac * dt, z0 + frac * (z1 - z0), speed)
        w0, w1 = p0[5], p1[5]
        if self.launched and not self._past_apogee and w0 > 0.0 >= w1:
            self._past_apogee = True
            f = w0 / (w0 - w1)
            z_top = _hermite_peak(z0, z1, w0, w1, dt)
            self._event("APOGEE", t + f * dt, z_top, _norm(_lerp(p0[3:6], p1[3:6], f)))
        if self.launched and z1 <= 0.0:
            td = ground.touchdown(t, dt, np.array(p0[0:3]), np.array(p0[3:6]),
                                  np.array(p1[0:3]), np.array(p1[3:6]))
            if td is not None:
                self._land(td, s1)
                return True
        return False

    def _land(self, td: ground.Touchdown, s1: Any) -> None:
        self.landed = True
        self.on_rail = False
        self.touchdown = td
        x, y, z = td.position_enu_m.tolist()
        self.dynamics.commit(self.dynamics.landed((x, y, z), s1))
        self._event("TOUCHDOWN", td.time_s, 0.0, td.speed_m_s, east_m=x, north_m=y,
                    distance_m=td.distance_m)

    # --- outputs -------------------------------------------------------------------------

    def _due(self, t_ns: int) -> bool:
        imu, baro, gps = self._imu, self._baro, self._gps
        return ((imu is not None and imu.due(t_ns)) or (baro is not None and baro.due(t_ns))
                or (gps is not None and gps.due(t_ns)))

    def _truth(self, t_s: float) -> tuple[Pose, Vec3, Environment]:
        """The pose, its acceleration and its environment at ``t_s`` (current state)."""
        dyn = self.dynamics
        pose = dyn.pose(dyn.state)
        accel = (0.0, 0.0, 0.0) if self.landed else dyn.acceleration_enu(t_s)
        return pose, accel, dyn.environment(t_s, pose, self.held)

    def _sample_sensors(self, t_ns: int, truth: tuple[Pose, Vec3, Environment]) -> None:
        pose, (ax, ay, az), env = truth
        imu, baro, gps = self._imu, self._baro, self._gps
        if imu is not None and imu.due(t_ns):
            # specific force in the body frame: R^T (a - g)
            f = to_body(env.rotation, ax, ay, az + env.gravity_m_s2)
            self._sensor_msgs[topics.IMU] += msgs.imu_msgs(imu.samples(
                t_ns, specific_force_flu_m_s2=f, omega_flu_rad_s=list(pose[10:13])), imu)
        if baro is not None and baro.due(t_ns):
            self._sensor_msgs[topics.BARO] += msgs.baro_msgs(baro.samples(
                t_ns, pressure_pa=env.air.pressure_pa), baro)
        if gps is not None and gps.due(t_ns):
            self._sensor_msgs[topics.GPS] += msgs.gps_msgs(gps.samples(
                t_ns, position_enu_m=np.array(pose[0:3])), gps)

    def _outputs(self, t_ns: int, truth: tuple[Pose, Vec3, Environment]) -> Outputs:
        pose, accel, env = truth
        drogue, main = self._chutes[DROGUE], self._chutes[MAIN]
        travel = min(self.dynamics.rail_travel_m(pose), self.params.rail.length_m)
        out: Outputs = {
            topics.ODOM: [msgs.odometry(t_ns, pose, env.rotation)],
            topics.MASS: [{"header": {"stamp": t_ns, "frame_id": "base_link"},
                           **self._mass_fields}],
            topics.ENVIRONMENT: [msgs.environment(
                t_ns, pose, accel, env, self.params.atmosphere.launch_altitude_m,
                self._mass.cg_from_nose_m, self._thrust_n, travel, self.on_rail, self.landed,
                drogue is not None and drogue.deployed, main is not None and main.deployed)]}
        for name, samples in self._sensor_msgs.items():
            out[name] = list(samples)
        out[topics.SIM_EVENTS] = [{"header": {"stamp": t_ns, "frame_id": ""}, "name": n,
                                   "detail": d} for n, d in self._events]
        return out

    def finished(self) -> bool:
        return self.landed


def _last(inputs: Inputs, topic: str) -> dict[str, Any] | None:
    msgs = inputs.get(topic, ())
    return msgs[-1] if msgs else None


def _lerp(a: tuple[float, ...], b: tuple[float, ...], f: float) -> np.ndarray:
    """``a + f (b - a)`` of two 3-vectors (as numpy, as the event speeds always were)."""
    a0 = np.array(a)
    return a0 + f * (np.array(b) - a0)


def _norm(v: Any) -> float:
    """The Euclidean norm (numpy's, as the event speeds always were)."""
    return float(np.linalg.norm(np.asarray(v, dtype=float)))


def _hermite_peak(z0: float, z1: float, v0: float, v1: float, dt: float) -> float:
    """Height at the zero of the linearly interpolated vertical velocity (exact for
    constant acceleration)."""
    f = v0 / (v0 - v1)
    return z0 + v0 * f * dt + 0.5 * (v1 - v0) / dt * (f * dt) ** 2
