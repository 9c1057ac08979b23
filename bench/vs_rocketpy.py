"""Our vehicle against RocketPy 1.13 on one finned rocket with a thrust-curve motor.

Both fly the same vehicle: dry mass, CG and inertia, a 4-fin ogive rocket, the same Cd(Mach)
tables (linear interpolation, end values held), the same thrust curve with the propellant
mass falling as impulse / exhaust velocity (RocketPy's GenericMotor rule) as a solid
cylinder, a 5 m rail at 85 deg, no wind, constant gravity 9.80665 m/s^2, the standard
atmosphere, and RocketPy's Earth rotation (Coriolis) switched off as ours has none. Ours
is driven in-process (the ``vehicle`` component alone, with a prescribed ``/motor/state``
stream, built before the clock starts), so the comparison isolates the vehicle dynamics.
Timing is best of three; RocketPy's includes building its Functions, ours building the
component.

Run: ``PYTHONPATH=nodes python bench/vs_rocketpy.py`` prints apogee, apogee time, maximum
speed, both wall times and their ratio. ``tests/validation/test_rocketpy_crosscheck.py``
imports this module for the same two flights.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from hybrid_sitl import topics
from hybrid_sitl.components.base import header
from hybrid_sitl.components.vehicle import Vehicle, VehicleParams
from hybrid_sitl.models.aero import AeroParams
from hybrid_sitl.models.atmosphere import AtmosphereParams
from hybrid_sitl.models.gravity import GravityParams
from hybrid_sitl.models.mass_properties import MassParams
from hybrid_sitl.models.rail import RailParams
from hybrid_sitl.timebase import s_to_ns

# --- the vehicle, once -----------------------------------------------------------------------
BODY_LENGTH_M = 2.5
DIAMETER_M = 0.127
NOSE_LENGTH_M = 0.5
FIN = {"n": 4, "root": 0.25, "tip": 0.10, "span": 0.12, "sweep": 0.10, "le": 2.20}
DRY_MASS_KG = 15.0
DRY_CG_M = 1.35
DRY_I_TRANS = 7.5
DRY_I_AXIAL = 0.04
GRAIN_CENTRE_M = 2.20
GRAIN_LENGTH_M = 0.40
GRAIN_OD_M = 0.10
PROPELLANT_KG = 1.8
THRUST_T_S = (0.0, 0.1, 3.0, 3.2)
THRUST_N = (0.0, 1200.0, 1000.0, 0.0)
MACH = (0.0, 0.5, 0.9, 1.1, 2.0)
CD_OFF = (0.45, 0.47, 0.55, 0.70, 0.50)
CD_ON = tuple(c - 0.05 for c in CD_OFF)
RAIL_M, ELEVATION_DEG, AZIMUTH_DEG = 5.0, 85.0, 30.0
G0 = 9.80665


def total_impulse_ns() -> float:
    """Trapezoid integral of the piecewise-linear thrust curve (exact)."""
    return float(np.trapezoid(THRUST_N, THRUST_T_S))


def thrust_n(t_s: float) -> float:
    """The thrust curve, linear between points, zero outside."""
    return float(np.interp(t_s, THRUST_T_S, THRUST_N, left=0.0, right=0.0))


def propellant_kg(t_s: float) -> float:
    """m0 - I(t) / ve with ve = I_total / m0 (RocketPy GenericMotor's mass flow rule)."""
    t = min(max(t_s, 0.0), THRUST_T_S[-1])
    ts = [x for x in THRUST_T_S if x < t] + [t]
    fs = [thrust_n(x) for x in ts]
    impulse = float(np.trapezoid(fs, ts)) if len(ts) > 1 else 0.0
    return PROPELLANT_KG * (1.0 - impulse / total_impulse_ns())


def our_params(step_s: float = 0.005, substep_s: float = 0.005) -> VehicleParams:
    """Our VehicleParams for the bench rocket (grain = the motor's propellant cylinder)."""
    mass = MassParams(dry_mass_kg=DRY_MASS_KG, dry_cg_from_nose_m=DRY_CG_M,
                      dry_ixx_kg_m2=DRY_I_AXIAL, dry_iyy_kg_m2=DRY_I_TRANS,
                      dry_izz_kg_m2=DRY_I_TRANS, body_length_m=BODY_LENGTH_M,
                      tank_top_from_nose_m=0.9, tank_inner_diameter_m=0.1, tank_length_m=0.6,
                      grain_centre_from_nose_m=GRAIN_CENTRE_M,
                      grain_outer_diameter_m=GRAIN_OD_M, grain_length_m=GRAIN_LENGTH_M)
    aero = AeroParams(body_diameter_m=DIAMETER_M, body_length_m=BODY_LENGTH_M,
                      nose_length_m=NOSE_LENGTH_M, nose_shape="ogive", fin_count=FIN["n"],
                      fin_root_chord_m=FIN["root"], fin_tip_chord_m=FIN["tip"],
                      fin_span_m=FIN["span"], fin_sweep_m=FIN["sweep"],
                      fin_leading_edge_from_nose_m=FIN["le"], mach=MACH, cd_power_off=CD_OFF,
                      cd_power_on=CD_ON)
    return VehicleParams(mass=mass, aero=aero, mode="6dof", step_s=step_s, substep_s=substep_s,
                         rail=RailParams(length_m=RAIL_M, elevation_deg=ELEVATION_DEG,
                                         azimuth_deg=AZIMUTH_DEG),
                         gravity=GravityParams(model="constant", g0_m_s2=G0),
                         atmosphere=AtmosphereParams(model="us76"))


@dataclass
class Trajectory:
    """Samples of one flight: time, CG position/velocity (ENU) and the nose direction."""

    t_s: np.ndarray
    position_enu_m: np.ndarray
    velocity_enu_m_s: np.ndarray
    nose_enu: np.ndarray
    apogee_m: float
    apogee_time_s: float
    max_speed_m_s: float
    rail_exit_speed_m_s: float
    wall_s: float


def run_ours(step_s: float = 0.005, substep_s: float = 0.005, t_end_s: float | None = None
             ) -> Trajectory:
    """Fly the bench rocket with our vehicle component to apogee (or ``t_end_s``)."""
    from hybrid_sitl.models.rigid_body import quat_to_matrix

    n_max = round((t_end_s or 120.0) / step_s) + 1
    stream = [{topics.MOTOR_STATE: [{"header": header(s_to_ns(k * step_s)),
                                     "thrust_n": thrust_n(k * step_s),
                                     "grain_mass_kg": propellant_kg(k * step_s),
                                     "port_diameter_m": 0.0}]}
              for k in range(int(THRUST_T_S[-1] / step_s) + 2)]
    coast = {topics.MOTOR_STATE: [{"header": header(0), "thrust_n": 0.0, "grain_mass_kg": 0.0,
                                   "port_diameter_m": 0.0}]}
    wall0 = time.perf_counter()
    veh = Vehicle(our_params(step_s, substep_s))
    inputs: dict[str, list[dict]] = {}
    ts, ps, vs, ns = [], [], [], []
    apogee = (math.nan, math.nan)
    rail_exit = math.nan
    k = 0
    while True:
        t_ns = s_to_ns(k * step_s)
        out = veh.step(t_ns, inputs)
        t = k * step_s
        inputs = stream[k] if k < len(stream) else coast
        odom = out[topics.ODOM][0]
        pose = odom["pose"]["pose"]
        q = pose["orientation"]
        ts.append(t)
        ps.append([pose["position"][a] for a in "xyz"])
        vs.append(veh._velocity_enu().copy())
        ns.append(quat_to_matrix(np.array([q["w"], q["x"], q["y"], q["z"]]))[:, 0])
        done = False
        for e in out[topics.SIM_EVENTS]:
            kv = dict(x.split("=") for x in e["detail"].split())
            if e["name"] == "APOGEE":
                apogee = (float(kv["altitude_m"]), float(kv["t_s"]))
                done = t_end_s is None
            if e["name"] == "RAIL_EXIT":
                rail_exit = float(kv["speed_m_s"])
        if done or (t_end_s is not None and t >= t_end_s) or veh.landed or k >= n_max:
            break
        k += 1
    wall = time.perf_counter() - wall0
    v = np.array(vs)
    return Trajectory(np.array(ts), np.array(ps), v, np.array(ns), apogee[0], apogee[1],
                      float(np.max(np.linalg.norm(v, axis=1))), rail_exit, wall)


def run_rocketpy(t_end_s: float | None = None, max_time_step_s: float = math.inf
                 ) -> Trajectory:
    """Fly the bench rocket with RocketPy (LSODA, rtol 1e-6), terminating at apogee."""
    from rocketpy import Environment, Flight, GenericMotor, Rocket

    wall0 = time.perf_counter()
    env = Environment(gravity=G0, latitude=0.0, longitude=0.0, elevation=0.0)
    env.set_atmospheric_model(type="standard_atmosphere")
    env.earth_rotation_vector = [0.0, 0.0, 0.0]   # ours is a flat, non-rotating Earth
    motor = GenericMotor(
        thrust_source=list(zip(THRUST_T_S, THRUST_N, strict=True)),
        burn_time=(0.0, THRUST_T_S[-1]),
        chamber_radius=GRAIN_OD_M / 2, chamber_height=GRAIN_LENGTH_M,
        chamber_position=BODY_LENGTH_M - GRAIN_CENTRE_M, propellant_initial_mass=PROPELLANT_KG,
        nozzle_radius=0.03, dry_mass=0.0, dry_inertia=(0.0, 0.0, 0.0),
        center_of_dry_mass_position=0.0, nozzle_position=0.0)
    rocket = Rocket(radius=DIAMETER_M / 2, mass=DRY_MASS_KG,
                    inertia=(DRY_I_TRANS, DRY_I_TRANS, DRY_I_AXIAL),
                    power_off_drag=list(zip(MACH, CD_OFF, strict=True)),
                    power_on_drag=list(zip(MACH, CD_ON, strict=True)),
                    center_of_mass_without_motor=DRY_CG_M,
                    coordinate_system_orientation="nose_to_tail")
    rocket.add_motor(motor, position=BODY_LENGTH_M)
    rocket.add_nose(length=NOSE_LENGTH_M, kind="tangent", position=0.0)
    rocket.add_trapezoidal_fins(n=FIN["n"], root_chord=FIN["root"], tip_chord=FIN["tip"],
                                span=FIN["span"], position=FIN["le"],
                                sweep_length=FIN["sweep"])
    flight = Flight(rocket=rocket, environment=env, rail_length=RAIL_M,
                    inclination=ELEVATION_DEG, heading=AZIMUTH_DEG,
                    terminate_on_apogee=t_end_s is None, max_time=t_end_s or 600,
                    max_time_step=max_time_step_s)
    wall = time.perf_counter() - wall0
    sol = np.array(flight.solution)
    t = sol[:, 0]
    pos = sol[:, 1:4] - np.array([0.0, 0.0, env.elevation])
    vel = sol[:, 4:7]
    e = sol[:, 7:11]
    # RocketPy's body axis 3 points to the nose: its column in the rotation matrix.
    e0, e1, e2, e3 = e.T
    nose = np.column_stack([2 * (e1 * e3 + e0 * e2), 2 * (e2 * e3 - e0 * e1),
                            1 - 2 * (e1 ** 2 + e2 ** 2)])
    return Trajectory(t, pos, vel, nose, float(flight.apogee - env.elevation),
                      float(flight.apogee_time), float(np.max(np.linalg.norm(vel, axis=1))),
                      float(flight.out_of_rail_velocity), wall)


def main() -> None:
    """Fly both and print the comparison and the wall times (best of three each)."""
    rp = min((run_rocketpy() for _ in range(3)), key=lambda r: r.wall_s)
    for step_s, substep_s in ((0.005, 0.005), (0.005, 0.001), (0.02, 0.02)):
        ours = min((run_ours(step_s, substep_s) for _ in range(3)), key=lambda r: r.wall_s)
        print(f"\nbus step {step_s * 1e3:g} ms, RK4 substep {substep_s * 1e3:g} ms")
        print(f"{'':24s}{'RocketPy':>12s}{'ours':>12s}{'diff %':>9s}")
        for name in ("apogee_m", "apogee_time_s", "max_speed_m_s", "rail_exit_speed_m_s"):
            a, b = getattr(rp, name), getattr(ours, name)
            print(f"{name:24s}{a:12.3f}{b:12.3f}{100 * (b - a) / a:9.3f}")
        print(f"{'wall_s':24s}{rp.wall_s:12.3f}{ours.wall_s:12.3f}")
        print(f"ratio ours/RocketPy wall time: {ours.wall_s / rp.wall_s:.3f}")


if __name__ == "__main__":
    main()
