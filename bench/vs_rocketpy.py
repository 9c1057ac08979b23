"""Our batch engine against RocketPy 1.13 on one finned rocket with a thrust-curve motor.

Both fly the same vehicle: dry mass, CG and inertia, a 4-fin ogive rocket, the same Cd(Mach)
tables (linear interpolation, end values held), the same thrust curve with the propellant
mass falling as impulse / exhaust velocity (RocketPy's GenericMotor rule; our
models/thrust_curve.py) as a solid cylinder, a 5 m rail at 85 deg, no wind, constant gravity
9.80665 m/s^2, the standard atmosphere, and RocketPy's Earth rotation (Coriolis) switched off
as ours has none. Ours is a real batch run (``hybrid_sitl.engine.batch.run_batch``) of the
flight computer at 200 Hz (bus step 5 ms), the ``motor`` in ``thrust_curve`` mode and the
``vehicle`` with its IMU, barometer and GPS feeding the FC: the FC counts down, fires the
igniter, the motor lights 0.1 s later and the run ends at the vehicle's APOGEE event. Our
times are counted from the motor's ignition. RocketPy's timing includes building its
Functions, ours building the components (from the scenario dict) and the countdown on the
pad (1.1 s of simulated time before ignition).

Run: ``PYTHONPATH=nodes python bench/vs_rocketpy.py`` prints apogee, apogee time, maximum
speed and rail-exit speed of both; the wall times of five alternating rounds (their ranges
and the range of the ratio; timing includes building); then where our time goes (one more
run with each component's step timed: flight computer, motor, vehicle, and the engine loop
with its records and the summary), then the share of the vehicle's dynamics and the engine's
floor (``floor_times``). The vehicle runs its compiled kernel when it is built (``make
setup``; ``HYBRID_SITL_INTERPRETED=1`` for the interpreted path). ``tests/validation/
test_rocketpy_crosscheck.py`` imports this module for the same two flights.
"""

from __future__ import annotations

import math
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hybrid_sitl import topics
from hybrid_sitl.timebase import ns_to_s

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


def curve_file(directory: Path) -> Path:
    """The bench thrust curve as a CSV file (``time_s,thrust_n``) for the motor node."""
    path = directory / "vs_rocketpy_curve.csv"
    path.write_text("time_s,thrust_n\n" + "".join(
        f"{t!r},{f!r}\n" for t, f in zip(THRUST_T_S, THRUST_N, strict=True)))
    return path


def scenario(curve: Path, step_s: float = 0.005, substep_s: float = 0.005,
             t_end_s: float = 120.0) -> dict[str, Any]:
    """The batch scenario: flight computer, thrust-curve motor and vehicle (with its IMU at
    200 Hz, barometer and GPS feeding the FC), ending at the vehicle's APOGEE event."""
    return {
        "/**": {"step_s": step_s, "seed": 0},
        "sim_clock": {"t_end_s": t_end_s, "end_on_events": ["APOGEE"]},
        "flight_computer": {"countdown": {"arm_time_s": 0.5, "launch_time_s": 1.0}},
        "motor": {"mode": "thrust_curve",
                  "thrust_curve": {"file": str(curve), "propellant_mass_kg": PROPELLANT_KG}},
        "vehicle": {
            "mode": "6dof", "substep_s": substep_s,
            "rail": {"length_m": RAIL_M, "elevation_deg": ELEVATION_DEG,
                     "azimuth_deg": AZIMUTH_DEG},
            "gravity": {"model": "constant", "g0_m_s2": G0},
            "atmosphere": {"model": "us76"},
            "mass": {"dry_mass_kg": DRY_MASS_KG, "dry_cg_from_nose_m": DRY_CG_M,
                     "dry_ixx_kg_m2": DRY_I_AXIAL, "dry_iyy_kg_m2": DRY_I_TRANS,
                     "dry_izz_kg_m2": DRY_I_TRANS, "body_length_m": BODY_LENGTH_M,
                     "tank_top_from_nose_m": 0.9, "tank_inner_diameter_m": 0.1,
                     "tank_length_m": 0.6, "grain_centre_from_nose_m": GRAIN_CENTRE_M,
                     "grain_outer_diameter_m": GRAIN_OD_M, "grain_length_m": GRAIN_LENGTH_M},
            "aero": {"body_diameter_m": DIAMETER_M, "body_length_m": BODY_LENGTH_M,
                     "nose_length_m": NOSE_LENGTH_M, "nose_shape": "ogive",
                     "fin_count": FIN["n"], "fin_root_chord_m": FIN["root"],
                     "fin_tip_chord_m": FIN["tip"], "fin_span_m": FIN["span"],
                     "fin_sweep_m": FIN["sweep"], "fin_leading_edge_from_nose_m": FIN["le"],
                     "mach": list(MACH), "cd_power_off": list(CD_OFF),
                     "cd_power_on": list(CD_ON)},
            "imu": {"rate_hz": 200.0}, "baro": {"rate_hz": 50.0}, "gps": {"rate_hz": 10.0},
        },
    }


def _detail(msg: dict[str, Any]) -> dict[str, float]:
    return {k: float(v) for k, v in (x.split("=") for x in msg["detail"].split())}


def run_ours(step_s: float = 0.005, substep_s: float = 0.005, t_end_s: float | None = None
             ) -> Trajectory:
    """Fly the bench rocket in a batch run (FC + thrust-curve motor + vehicle) to apogee
    (or ``t_end_s`` after ignition); times are from the motor's ignition."""
    from hybrid_sitl.engine.batch import run_batch
    from hybrid_sitl.models.rigid_body import quat_to_matrix

    with tempfile.TemporaryDirectory() as tmp:
        curve = curve_file(Path(tmp))
        sc = scenario(curve, step_s, substep_s)
        if t_end_s is not None:
            sc["sim_clock"] = {"t_end_s": t_end_s + 10.0, "end_on_events": []}
        wall0 = time.perf_counter()
        result = run_batch(sc)
        wall = time.perf_counter() - wall0
    ignition_ns = next(r.t_ns for r in result.records
                       if r.topic == topics.MOTOR_STATE and r.msg["ignited"])
    ts, ps, vs, ns = [], [], [], []
    events: dict[str, dict[str, float]] = {}
    for r in result.records:
        if r.topic == topics.SIM_EVENTS:
            events.setdefault(r.msg["name"], _detail(r.msg))
        if r.topic != topics.ODOM or r.t_ns < ignition_ns:
            continue
        t = ns_to_s(r.t_ns - ignition_ns)
        if t_end_s is not None and t > t_end_s + 1e-9:
            break
        pose, twist = r.msg["pose"]["pose"], r.msg["twist"]["twist"]["linear"]
        q = pose["orientation"]
        rot = quat_to_matrix(np.array([q["w"], q["x"], q["y"], q["z"]]))
        ts.append(t)
        ps.append([pose["position"][a] for a in "xyz"])
        vs.append(rot @ np.array([twist[a] for a in "xyz"]))
        ns.append(rot[:, 0])
    t_ig = ns_to_s(ignition_ns)
    apogee = events.get("APOGEE", {"altitude_m": math.nan, "t_s": math.nan})
    v = np.array(vs)
    return Trajectory(np.array(ts), np.array(ps), v, np.array(ns), apogee["altitude_m"],
                      apogee["t_s"] - t_ig, float(np.max(np.linalg.norm(v, axis=1))),
                      events.get("RAIL_EXIT", {}).get("speed_m_s", math.nan), wall)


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


@contextmanager
def _patched_steps(wrap: Callable[[Any], Callable[[int, Any], Any]]) -> Iterator[None]:
    """Within the block, every batch run's components step through ``wrap(component)``
    (given the component, returns its new ``step``)."""
    from hybrid_sitl.engine import batch

    build = batch.build_components

    def patched_build(*args: Any) -> list[Any]:
        comps = build(*args)
        for comp in comps:
            comp.step = wrap(comp)
        return comps

    batch.build_components = patched_build
    try:
        yield
    finally:
        batch.build_components = build


def component_times(step_s: float = 0.005, substep_s: float = 0.005) -> dict[str, float]:
    """One more batch run with each component's ``step`` timed: seconds per component and
    ``run_batch`` in all (the rest is the engine loop, the records, building and the
    summary). The timers cost about 1 us per call, so this run is not the timed one."""
    spent: dict[str, float] = {}

    def timed(comp: Any) -> Callable[[int, Any], Any]:
        def step(t_ns: int, inputs: Any, _step: Any = comp.step, _name: str = comp.name
                 ) -> Any:
            t0 = time.perf_counter()
            out = _step(t_ns, inputs)
            spent[_name] = spent.get(_name, 0.0) + time.perf_counter() - t0
            return out
        return step

    with _patched_steps(timed):
        spent["run_batch"] = run_ours(step_s, substep_s).wall_s
    return spent


def floor_times(step_s: float = 0.005, substep_s: float = 0.005) -> dict[str, float]:
    """What the target is up against, from two more runs (best of three each):

    - ``physics``: seconds spent in the vehicle's dynamics (``models.dynamics.RigidBody6``:
      its RK4 substeps, the acceleration for the IMU and the environment for the sensors
      and messages; every force and moment model: atmosphere, aero tables, gravity, rail,
      rigid body) in one run, compiled or interpreted as the run is;
    - ``engine floor``: the batch engine, its records and the summary with each component's
      recorded outputs replayed instead of computed (the cost of the message traffic
      alone, without any component work).
    """
    from hybrid_sitl.models.dynamics import RigidBody6

    spent = [0.0]
    methods = {name: getattr(RigidBody6, name)
               for name in ("step", "acceleration_enu", "environment")}

    def timed(method: Callable[..., Any]) -> Callable[..., Any]:
        def call(*args: Any) -> Any:
            t0 = time.perf_counter()
            out = method(*args)
            spent[0] += time.perf_counter() - t0
            return out
        return call

    physics = math.inf
    try:
        for name, method in methods.items():
            setattr(RigidBody6, name, timed(method))
        for _ in range(3):
            spent[0] = 0.0
            run_ours(step_s, substep_s)
            physics = min(physics, spent[0])
    finally:
        for name, method in methods.items():
            setattr(RigidBody6, name, method)

    recorded: dict[str, list[Any]] = {}

    def recording(comp: Any) -> Callable[[int, Any], Any]:
        log = recorded.setdefault(comp.name, [])

        def step(t_ns: int, inputs: Any, _step: Any = comp.step) -> Any:
            out = _step(t_ns, inputs)
            log.append(out)
            return out
        return step

    def replaying(comp: Any) -> Callable[[int, Any], Any]:
        outs = iter(recorded[comp.name])
        return lambda t_ns, inputs: next(outs)

    with _patched_steps(recording):
        run_ours(step_s, substep_s)
    with _patched_steps(replaying):
        floor = min(run_ours(step_s, substep_s).wall_s for _ in range(3))
    return {"physics": physics, "engine floor": floor}


def _span(xs: list[float]) -> str:
    return f"{min(xs):.3f}-{max(xs):.3f}"


def main(rounds: int = 5) -> None:
    """Fly both and print the comparison, then the wall times of ``rounds`` alternating
    runs of each (their ranges, and the range of the ratio within each round), where our
    time goes and the floors."""
    from hybrid_sitl.models.dynamics import compiled

    path = "compiled kernel" if compiled.available() else "interpreted (no kernel)"
    print(f"vehicle dynamics: {path}")
    rp = run_rocketpy()
    for step_s, substep_s in ((0.005, 0.005), (0.005, 0.001)):
        ours = run_ours(step_s, substep_s)
        print(f"\nbus step {step_s * 1e3:g} ms, RK4 substep {substep_s * 1e3:g} ms")
        print(f"{'':24s}{'RocketPy':>12s}{'ours':>12s}{'diff %':>9s}")
        for name in ("apogee_m", "apogee_time_s", "max_speed_m_s", "rail_exit_speed_m_s"):
            a, b = getattr(rp, name), getattr(ours, name)
            print(f"{name:24s}{a:12.3f}{b:12.3f}{100 * (b - a) / a:9.3f}")
    walls_rp, walls_ours = [], []
    for _ in range(rounds):
        walls_rp.append(run_rocketpy().wall_s)
        walls_ours.append(run_ours().wall_s)
    ratios = [o / r for o, r in zip(walls_ours, walls_rp, strict=True)]
    print(f"\nwall time over {rounds} alternating rounds (bus and substep 5 ms):")
    print(f"  RocketPy {_span(walls_rp)} s, ours {_span(walls_ours)} s")
    print(f"  ratio ours/RocketPy per round {_span(ratios)}, best against best "
          f"{min(walls_ours) / min(walls_rp):.3f}")
    spent = component_times()
    total = spent.pop("run_batch")
    spent["engine, records, summary"] = total - sum(spent.values())
    print("\nwhere our time goes (one instrumented run, bus and substep 5 ms):")
    for name, seconds in spent.items():
        print(f"  {name:26s}{seconds:8.3f} s {100 * seconds / total:5.1f} %")
    floor = floor_times()
    best_rp = min(walls_rp)
    print(f"\nphysics (the vehicle's dynamics: RK4 substeps, IMU acceleration, environment): "
          f"{floor['physics']:.3f} s, {floor['physics'] / best_rp:.2f} x RocketPy's flight")
    print(f"engine floor (outputs replayed, no component work): {floor['engine floor']:.3f} s, "
          f"{floor['engine floor'] / best_rp:.2f} x RocketPy")


if __name__ == "__main__":
    main()
