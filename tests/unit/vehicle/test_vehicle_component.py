"""The vehicle component against closed-form flight: rocket equation, vacuum ballistics,
energy conservation, terminal descent, rail exit, recovery idempotence, ACS torque."""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import numpy as np
import pytest

from hybrid_sitl import topics
from hybrid_sitl.components.base import header
from hybrid_sitl.components.vehicle import ThrusterLayout, Vehicle, VehicleParams
from hybrid_sitl.models.aero import AeroParams, aero_loads
from hybrid_sitl.models.aero_tables import TabulatedAero
from hybrid_sitl.models.atmosphere import AtmosphereParams, atmosphere
from hybrid_sitl.models.errors import ModelWarning, ParameterError
from hybrid_sitl.models.gravity import GravityParams
from hybrid_sitl.models.mass_properties import MassParams
from hybrid_sitl.models.parachute import ParachuteParams
from hybrid_sitl.models.rail import RailParams
from hybrid_sitl.models.sensors import BaroParams, ImuParams
from hybrid_sitl.params import build
from hybrid_sitl.timebase import s_to_ns

G = 9.80665
DRY_KG = 10.0
PROP_KG = 5.0


def mass_params(**kw) -> MassParams:
    base = dict(dry_mass_kg=DRY_KG, dry_cg_from_nose_m=1.0, dry_ixx_kg_m2=0.05,
                dry_iyy_kg_m2=4.0, dry_izz_kg_m2=4.0, body_length_m=2.0,
                tank_top_from_nose_m=0.5, tank_inner_diameter_m=0.1, tank_length_m=0.6,
                grain_centre_from_nose_m=1.5, grain_outer_diameter_m=0.1, grain_length_m=0.3)
    base.update(kw)
    return MassParams(**base)


def aero_params(**kw) -> AeroParams:
    base = dict(body_diameter_m=0.1, body_length_m=2.0, nose_length_m=0.4, fin_count=4,
                fin_root_chord_m=0.2, fin_tip_chord_m=0.1, fin_span_m=0.1, fin_sweep_m=0.1,
                fin_leading_edge_from_nose_m=1.75, mach=(0.0, 0.8, 1.2, 2.0),
                cd_power_off=(0.5, 0.55, 0.7, 0.5), cd_power_on=(0.45, 0.5, 0.65, 0.45),
                pitch_damping_cmq=-2.0, roll_damping_clp=-0.1)
    base.update(kw)
    return AeroParams(**base)


def fly(params: VehicleParams, motor=None, t_end_s: float = 60.0, commands=None,
        until_landed: bool = True):
    """Step the component; ``motor(t) -> (thrust_n, grain_kg)``; ``commands(t, env)`` ->
    list of recovery stages to command at that step. Returns (vehicle, outputs list)."""
    veh = Vehicle(params)
    dt = params.step_s
    outs = []
    inputs: dict = {}
    k = 0
    while k * dt <= t_end_s + 1e-12:
        t_ns = s_to_ns(k * dt)
        out = veh.step(t_ns, inputs)
        outs.append(out)
        inputs = {}
        if motor is not None:
            thrust, grain = motor(k * dt)
            inputs[topics.MOTOR_STATE] = [{"header": header(t_ns), "thrust_n": thrust,
                                           "grain_mass_kg": grain, "port_diameter_m": 0.0}]
        if commands is not None:
            stages = commands(k * dt, out[topics.ENVIRONMENT][0])
            inputs[topics.RECOVERY_CMD] = [{"header": header(t_ns), "stage": st}
                                           for st in stages]
        if until_landed and veh.landed:
            break
        k += 1
    return veh, outs


def events(outs) -> dict[str, dict[str, float]]:
    found = {}
    for out in outs:
        for e in out[topics.SIM_EVENTS]:
            found.setdefault(e["name"], {k: float(v) for k, v in
                                         (x.split("=") for x in e["detail"].split())})
    return found


THRUST_N, VE_M_S = 600.0, 1200.0
MDOT = THRUST_N / VE_M_S
BURN_S = PROP_KG / MDOT   # 10 s, a whole number of bus steps


def constant_thrust(t: float) -> tuple[float, float]:
    if t < BURN_S:
        return THRUST_N, PROP_KG - MDOT * t
    return 0.0, 0.0


def vacuum(mode: str = "6dof", step_s: float = 0.005, **kw) -> VehicleParams:
    return VehicleParams(mass=mass_params(), aero=None, mode=mode, step_s=step_s,
                         substep_s=step_s, rail=kw.pop("rail", RailParams(length_m=3.0)),
                         **kw)


def rocket_equation(t: float) -> tuple[float, float]:
    """Vertical vacuum flight at constant thrust and mass flow (Tsiolkovsky with gravity)."""
    m0 = DRY_KG + PROP_KG
    m = m0 - MDOT * t
    v = VE_M_S * math.log(m0 / m) - G * t
    h = VE_M_S * (t + (m / MDOT) * math.log(m / m0)) - 0.5 * G * t * t
    return h, v


@pytest.mark.parametrize("mode", ["6dof", "1dof"])
def test_rocket_equation_at_constant_thrust(mode: str) -> None:
    """Burnout speed and height against v = ve ln(m0/m) - g t and its integral. The mass is
    a held input (the value at the start of each bus step), which lowers the burnout speed
    by the first-order bias (dt/2) mdot ve (1/m1 - 1/m0): ours must equal exact - bias to
    2 % of the bias (measured: 0.03 %). Then a vacuum coast: apogee = z_b + v_b^2 / 2g from
    our own burnout state, exactly (RK4 is exact for constant gravity)."""
    step = 0.02
    _, outs = fly(vacuum(mode, step_s=step), constant_thrust, t_end_s=50.0,
                  until_landed=False)
    ev = events(outs)
    h_b, v_b = rocket_equation(BURN_S)
    bias = 0.5 * step * MDOT * VE_M_S * (1.0 / DRY_KG - 1.0 / (DRY_KG + PROP_KG))
    assert ev["BURNOUT"]["t_s"] == pytest.approx(BURN_S, abs=1e-9)
    assert ev["BURNOUT"]["speed_m_s"] - v_b == pytest.approx(-bias, rel=0.02)
    # the same bias integrated: (dt/2) ve (ln(m0/m1) - mdot t_b / m0), 0.87 m here
    m0, m1 = DRY_KG + PROP_KG, DRY_KG
    bias_h = 0.5 * step * VE_M_S * (math.log(m0 / m1) - MDOT * BURN_S / m0)
    z_b = outs[round(BURN_S / step)][topics.ODOM][0]["pose"]["pose"]["position"]["z"]
    assert z_b - h_b == pytest.approx(-bias_h, rel=0.02)
    v_obs = ev["BURNOUT"]["speed_m_s"]
    # (the event detail carries 6 decimals)
    assert ev["APOGEE"]["altitude_m"] == pytest.approx(z_b + v_obs ** 2 / (2 * G), rel=1e-8)
    assert ev["APOGEE"]["t_s"] == pytest.approx(BURN_S + v_obs / G, abs=1e-7)


def test_held_mass_error_shrinks_with_the_bus_step() -> None:
    """The ZOH mass error is first order: 5x smaller step, 5x smaller error."""
    _, v_b = rocket_equation(BURN_S)
    errs = []
    for step in (0.02, 0.004):
        _, outs = fly(vacuum("1dof", step_s=step), constant_thrust, t_end_s=10.1,
                      until_landed=False)
        errs.append(abs(events(outs)["BURNOUT"]["speed_m_s"] - v_b))
    assert errs[0] / errs[1] == pytest.approx(5.0, rel=0.02)


def test_vacuum_ballistic_flight_and_energy() -> None:
    """Inclined launch in vacuum: after burnout the CG flies a parabola (closed-form
    touchdown time, point and speed from the burnout state) and v^2/2 + g z is constant."""
    rail = RailParams(length_m=3.0, elevation_deg=60.0, azimuth_deg=45.0)
    short = lambda t: (THRUST_N, PROP_KG - MDOT * t) if t < 3.0 else (0.0, PROP_KG - MDOT * 3.0)  # noqa: E731
    veh, outs = fly(vacuum(rail=rail, step_s=0.01), short, t_end_s=200.0)
    # state at a time well after burnout
    k0 = round(5.0 / 0.01)
    odom = outs[k0][topics.ODOM][0]
    p0 = np.array([odom["pose"]["pose"]["position"][a] for a in "xyz"])
    env = outs[k0][topics.ENVIRONMENT][0]
    energies = []
    for out in outs[k0::100]:
        o = out[topics.ODOM][0]
        e = out[topics.ENVIRONMENT][0]
        if e["landed"]:
            break
        z = o["pose"]["pose"]["position"]["z"]
        lin = o["twist"]["twist"]["linear"]
        speed2 = lin["x"] ** 2 + lin["y"] ** 2 + lin["z"] ** 2
        energies.append(0.5 * speed2 + G * z)
    assert max(energies) - min(energies) < 1e-9 * max(energies)
    # closed-form touchdown from the state at k0
    q = outs[k0][topics.ODOM][0]["pose"]["pose"]["orientation"]
    from hybrid_sitl.models.rigid_body import quat_to_matrix
    r = quat_to_matrix(np.array([q["w"], q["x"], q["y"], q["z"]]))
    lin = odom["twist"]["twist"]["linear"]
    v0 = r @ np.array([lin["x"], lin["y"], lin["z"]])
    t_f = (v0[2] + math.sqrt(v0[2] ** 2 + 2 * G * p0[2])) / G
    td = events(outs)["TOUCHDOWN"]
    assert td["t_s"] == pytest.approx(5.0 + t_f, abs=1e-6)
    assert td["east_m"] == pytest.approx(p0[0] + v0[0] * t_f, abs=1e-5)
    assert td["north_m"] == pytest.approx(p0[1] + v0[1] * t_f, abs=1e-5)
    assert td["speed_m_s"] == pytest.approx(math.sqrt(v0 @ v0 + 2 * G * p0[2]), rel=1e-8)
    assert env["on_rail"] is False
    # the flight direction stayed in the rail's vertical plane (azimuth 45 deg)
    assert td["east_m"] == pytest.approx(td["north_m"], rel=1e-9)


def test_rail_exit_speed_and_pad_rest() -> None:
    """On the rail a = T/m - g sin(el) (mass held): exit speed sqrt(2 a L); before the
    motor lights the vehicle rests on the pad and the IMU reads +g along body x."""
    rail = RailParams(length_m=4.0, elevation_deg=80.0, azimuth_deg=0.0)
    p = VehicleParams(mass=mass_params(), rail=rail, imu=ImuParams(
        rate_hz=100.0, accel_noise_density_m_s2_rthz=0.0, gyro_noise_density_rad_s_rthz=0.0,
        accel_bias_std_m_s2=0.0, gyro_bias_std_rad_s=0.0, accel_bias_random_walk_m_s3_rthz=0.0,
        gyro_bias_random_walk_rad_s2_rthz=0.0), baro=BaroParams(noise_std_pa=0.0))

    def motor(t):
        return (THRUST_N, 0.0) if t >= 1.0 else (0.0, 0.0)

    veh, outs = fly(p, motor, t_end_s=3.0, until_landed=False)
    imu = [m for o in outs[:150] for m in o[topics.IMU]]
    assert len(imu) == 75   # 100 Hz over the first 150 steps (0 .. 0.745 s)
    # the rail and pad carry the weight: specific force = -g in the body frame
    el = math.radians(80.0)
    assert imu[10]["linear_acceleration"]["x"] == pytest.approx(G * math.sin(el), abs=1e-9)
    assert imu[10]["linear_acceleration"]["y"] == pytest.approx(0.0, abs=1e-9)
    assert imu[10]["linear_acceleration"]["z"] == pytest.approx(G * math.cos(el), abs=1e-9)
    baro = [m for o in outs[:100] for m in o[topics.BARO]]
    assert baro[3]["fluid_pressure"] == pytest.approx(101325.0, abs=1e-6)
    a = THRUST_N / DRY_KG - G * math.sin(math.radians(80.0))
    ev = events(outs)["RAIL_EXIT"]
    assert ev["speed_m_s"] == pytest.approx(math.sqrt(2 * a * 4.0), rel=1e-7)
    # the message stamped 1.0 s is applied over [1.0, 1.005] s and after
    assert ev["t_s"] == pytest.approx(1.0 + math.sqrt(2 * 4.0 / a), abs=1e-8)


def test_terminal_descent_under_parachute() -> None:
    """Vacuum body + a drogue (drag area 1 m^2) opened at apogee: the landing speed is
    sqrt(2 m g / (rho0 CdS)) at the pad's density (quasi-steady, within 0.3 %)."""
    chute = ParachuteParams(cd_s_m2=1.0, deploy_lag_s=0.5, inflation_time_s=1.0)
    p = vacuum("6dof", step_s=0.02, drogue=chute,
               rail=RailParams(length_m=3.0, elevation_deg=89.0))

    def cmd(t, env):
        return [1] if env["acceleration_up_m_s2"] < 0 and env["altitude_agl_m"] > 100 and \
            env["thrust_n"] == 0.0 else []

    short = lambda t: (THRUST_N, 0.0) if t < 2.0 else (0.0, 0.0)  # noqa: E731
    veh, outs = fly(p, short, t_end_s=400.0, commands=cmd)
    td = events(outs)["TOUCHDOWN"]
    rho0 = atmosphere(AtmosphereParams(), 0.0).density_kg_m3
    v_t = math.sqrt(2 * DRY_KG * G / (rho0 * 1.0))
    assert td["speed_m_s"] == pytest.approx(v_t, rel=3e-3)
    assert veh.landed


def test_recovery_is_idempotent() -> None:
    """Repeating DROGUE every step changes nothing against commanding it once."""
    chute = ParachuteParams(cd_s_m2=0.5)
    p = vacuum("1dof", step_s=0.01, drogue=chute)
    short = lambda t: (THRUST_N, 0.0) if t < 2.0 else (0.0, 0.0)  # noqa: E731
    _, once = fly(p, short, t_end_s=20.0, commands=lambda t, e: [1] if round(t / 0.01) == 800
                  else [], until_landed=False)
    _, many = fly(p, short, t_end_s=20.0, commands=lambda t, e: [1, 1] if round(t / 0.01) >= 800
                  else [], until_landed=False)
    z1 = [o[topics.ODOM][0]["pose"]["pose"]["position"]["z"] for o in once]
    z2 = [o[topics.ODOM][0]["pose"]["pose"]["position"]["z"] for o in many]
    assert z1 == z2
    assert sum(e["name"] == "DROGUE_DEPLOYED" for o in many for e in o[topics.SIM_EVENTS]) == 1
    # a main command for a vehicle without a main parachute is ignored
    _, none = fly(p, short, t_end_s=10.0, commands=lambda t, e: [2], until_landed=False)
    assert not any(o[topics.SIM_EVENTS] and o[topics.SIM_EVENTS][0]["name"] ==
                   "MAIN_DEPLOYED" for o in none)


def test_acs_thruster_torque_in_attitude_mode() -> None:
    """3-DOF attitude: a thruster at the nose tip pushing +y makes a +z (yaw) moment
    (CG 1 m aft): w_z = T L t / Izz, and no other axis moves."""
    lay = ThrusterLayout(position_from_nose_m=(0.0,), position_y_m=(0.0,), position_z_m=(0.0,),
                         direction_x=(0.0,), direction_y=(1.0,), direction_z=(0.0,))
    p = VehicleParams(mass=mass_params(), mode="3dof_attitude", thrusters=lay)
    veh = Vehicle(p)
    thr = {topics.THRUSTER_STATE: [{"header": header(0), "thrust_n": [2.0]}]}
    veh.step(0, {})
    for k in range(1, 201):
        out = veh.step(s_to_ns(k * 0.005), thr)
    w = out[topics.ODOM][0]["twist"]["twist"]["angular"]
    assert w["z"] == pytest.approx(2.0 * 1.0 * 1.0 / 4.0, rel=1e-9)
    assert abs(w["x"]) < 1e-12 and abs(w["y"]) < 1e-12


@pytest.mark.parametrize("source", ["barrowman", "table"])
def test_fast_aero_equals_aero_loads(source: str) -> None:
    """The vehicle's tabulated float evaluator reproduces aero.aero_loads."""
    kw = {}
    if source == "table":
        kw = dict(cn_source="table", table_mach=(0.0, 0.5, 1.5), table_cn_alpha_per_rad=(
            10.0, 11.0, 8.0), table_cp_from_nose_m=(1.5, 1.52, 1.4))
    ap = aero_params(**kw)
    fast = TabulatedAero(ap)
    rng = np.random.default_rng(1)
    cases = [rng.normal([150, 0, 0], [120, 20, 20]) for _ in range(50)]
    cases += [np.array([400.0, 5.0, -3.0]), np.array([1000.0, 20.0, 10.0]),
              np.array([2200.0, 30.0, 0.0])]   # supersonic, and above the Mach 5 grid
    for v in cases:
        w = rng.normal(0, 1.0, 3)
        cg = rng.uniform(0.8, 1.3)
        ref = aero_loads(ap, velocity_air_flu_m_s=v, omega_flu_rad_s=w, density_kg_m3=0.9,
                         speed_of_sound_m_s=320.0, cg_from_nose_m=cg, motor_on=bool(v[0] > 150))
        got = fast.loads(*v, *w, 0.9, 320.0, cg, bool(v[0] > 150))
        want = np.concatenate([ref.force_flu_n, ref.moment_flu_nm])
        np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-9 * np.abs(want).max())
        mach, alpha, cd, cp, margin = fast.coefficients(*v, 320.0, cg, bool(v[0] > 150))
        assert (mach, alpha, cd) == pytest.approx((ref.mach, ref.alpha_total_rad, ref.cd),
                                                  rel=1e-12)
        assert (cp, margin) == pytest.approx((ref.cp_from_nose_m, ref.static_margin_cal),
                                             rel=1e-5)


def test_unstable_vehicle_warns_but_flies() -> None:
    """Fins removed and the CG aft of the nose CP: a ModelWarning, not an error."""
    ap = aero_params(fin_count=0)
    with pytest.warns(ModelWarning, match="unstable"):
        Vehicle(VehicleParams(mass=mass_params(), aero=ap))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Vehicle(VehicleParams(mass=mass_params(), aero=aero_params()))


def test_bad_input() -> None:
    with pytest.raises(ParameterError, match="aero.body_length_m"):
        VehicleParams(mass=mass_params(), aero=aero_params(body_length_m=2.5,
                                                           fin_leading_edge_from_nose_m=2.0))
    with pytest.raises(ParameterError, match="mode"):
        VehicleParams(mass=mass_params(), mode="2dof")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="position_y_m"):
        ThrusterLayout(position_from_nose_m=(0.0, 1.0), position_y_m=(0.0,))
    with pytest.raises(ParameterError, match="direction_x"):
        ThrusterLayout(position_from_nose_m=(0.0,), position_y_m=(0.0,), position_z_m=(0.0,),
                       direction_x=(0.0,), direction_y=(0.0,), direction_z=(0.0,))
    with pytest.raises(ParameterError, match="rail.elevation_deg"):
        build(VehicleParams, {"mass": {k: getattr(mass_params(), k) for k in (
            "dry_mass_kg", "dry_cg_from_nose_m", "dry_ixx_kg_m2", "dry_iyy_kg_m2",
            "dry_izz_kg_m2", "body_length_m", "tank_top_from_nose_m", "tank_inner_diameter_m",
            "tank_length_m", "grain_centre_from_nose_m", "grain_outer_diameter_m",
            "grain_length_m")}, "rail": {"elevation_deg": 95.0}})


def test_params_build_from_yaml_mapping() -> None:
    """The nested mapping a scenario file gives builds the whole parameter tree."""
    m = mass_params()
    mapping = {"mode": "1dof", "step_s": 0.01, "mass": {f: getattr(m, f) for f in (
        "dry_mass_kg", "dry_cg_from_nose_m", "dry_ixx_kg_m2", "dry_iyy_kg_m2", "dry_izz_kg_m2",
        "body_length_m", "tank_top_from_nose_m", "tank_inner_diameter_m", "tank_length_m",
        "grain_centre_from_nose_m", "grain_outer_diameter_m", "grain_length_m")},
        "drogue": {"cd_s_m2": 1.5}, "gravity": {"model": "inverse_square"},
        "atmosphere": {"launch_altitude_m": 1400.0}}
    p = build(VehicleParams, mapping)
    assert p.drogue.cd_s_m2 == 1.5 and p.main is None
    assert p.gravity == GravityParams(model="inverse_square")
    out = Vehicle(p).step(0, {})
    env = out[topics.ENVIRONMENT][0]
    assert env["altitude_asl_m"] == 1400.0
    assert env["ambient_pressure_pa"] == pytest.approx(
        atmosphere(AtmosphereParams(launch_altitude_m=1400.0), 0.0).pressure_pa)
    assert out[topics.MASS][0]["mass_kg"] == DRY_KG


@pytest.mark.parametrize("model", ["us76", "anderson_vt"])
def test_fast_air_equals_the_atmosphere_model(model: str) -> None:
    from hybrid_sitl.models.atmosphere import FastAtmosphere

    ap = AtmosphereParams(model=model, launch_altitude_m=1400.0, temperature_offset_k=5.0)
    fast = FastAtmosphere(ap)
    for z in np.concatenate([np.linspace(-1000.0, 120_000.0, 301), [9600.0, 10_000.0]]):
        ref = atmosphere(ap, float(z))
        rho, sound, p = fast.at(float(z))
        assert (rho, sound, p) == pytest.approx(
            (ref.density_kg_m3, ref.speed_of_sound_m_s, ref.pressure_pa), rel=1e-12)
    assert fast.at(2.0e6) == (0.0, fast.top.speed_of_sound_m_s, 0.0)   # vacuum above


def test_stable_rocket_weathercocks_into_the_wind() -> None:
    """A 10 m/s wind FROM the east (meteorological 90 deg) on a vertical launch: after rail
    exit the stable rocket turns its nose toward the east (into the wind) and the air it
    meets comes from the east; without wind it stays vertical."""
    from hybrid_sitl.models.wind import WindParams

    def motor(t):
        return (THRUST_N, 0.0) if t < 2.0 else (0.0, 0.0)

    def nose_east(outs, k):
        q = outs[k][topics.ODOM][0]["pose"]["pose"]["orientation"]
        from hybrid_sitl.models.rigid_body import quat_to_matrix
        return quat_to_matrix(np.array([q["w"], q["x"], q["y"], q["z"]]))[:, 0]

    base = dict(mass=mass_params(), aero=aero_params(), step_s=0.01, substep_s=0.01,
                rail=RailParams(length_m=2.0, elevation_deg=90.0))
    windy = VehicleParams(**base, wind=WindParams(speed_m_s=(10.0,), direction_deg=(90.0,)))
    _, outs = fly(windy, motor, t_end_s=3.0, until_landed=False)
    n = nose_east(outs, -1)
    assert n[0] > 0.02 and abs(n[1]) < 1e-9
    env = outs[-1][topics.ENVIRONMENT][0]
    assert env["wind_east_m_s"] == pytest.approx(-10.0)
    assert env["angle_of_attack_rad"] < math.radians(10.0)
    _, calm = fly(VehicleParams(**base), motor, t_end_s=3.0, until_landed=False)
    np.testing.assert_allclose(nose_east(calm, -1), [0, 0, 1], atol=1e-12)


def test_bus_rate_enters_only_through_the_held_inputs() -> None:
    """6-DOF finned rocket with a thrust ramp, substeps equal to the bus step. The bus step
    matters only through the held (zero-order) thrust and mass, a first-order effect:
    against a 2.5 ms reference, 20 ms and 10 ms differ in the ratio (20 - 2.5)/(10 - 2.5)
    = 2.33, and 10 ms is within 0.3 % of it at 6 s (measured 20 ms vs 5 ms: 0.5 %)."""
    def motor(t):
        return (min(1.0, t / 0.5) * THRUST_N, PROP_KG * max(0.0, 1.0 - t / 3.0)) if t < 3.0 \
            else (0.0, 0.0)

    res = {}
    for step in (0.02, 0.01, 0.0025):
        p = VehicleParams(mass=mass_params(), aero=aero_params(), step_s=step, substep_s=step,
                          rail=RailParams(length_m=3.0, elevation_deg=80.0, azimuth_deg=10.0))
        _, outs = fly(p, motor, t_end_s=6.0, until_landed=False)
        pos = outs[-1][topics.ODOM][0]["pose"]["pose"]["position"]
        res[step] = np.array([pos["x"], pos["y"], pos["z"]])
    ref = res[0.0025]
    e20 = np.linalg.norm(res[0.02] - ref)
    e10 = np.linalg.norm(res[0.01] - ref)
    assert e20 / e10 == pytest.approx(17.5 / 7.5, rel=0.1)
    assert e10 < 3e-3 * np.linalg.norm(ref)


def test_sensor_samples_are_published_in_their_own_step() -> None:
    """Every IMU and baro sample published at step k is stamped in (t_{k-1}, t_k], also at
    the step where the vehicle lands inside an early substep (4 substeps a step here): the
    rest of that step's samples come from the frozen state, not one step late (a consumer
    in the graph counts such a sample as late: seen at Phoenix-1A's touchdown)."""
    p = vacuum("6dof", step_s=0.02, imu=ImuParams(rate_hz=200.0), baro=BaroParams(rate_hz=50.0))
    p = replace(p, substep_s=0.005)
    short = lambda t: (THRUST_N, 0.0) if t < 2.0 else (0.0, 0.0)  # noqa: E731
    _, outs = fly(p, short, t_end_s=60.0, until_landed=False)
    td = events(outs)["TOUCHDOWN"]["t_s"]
    step_ns, sub_ns = s_to_ns(0.02), s_to_ns(0.005)
    td_ns = s_to_ns(td)
    assert td_ns % step_ns < step_ns - sub_ns    # landed before the step's last substep
    assert td < 59.0
    stamps = 0
    for k, out in enumerate(outs):
        for topic in (topics.IMU, topics.BARO):
            for msg in out[topic]:
                stamp = msg["header"]["stamp"]
                assert (k - 1) * step_ns < stamp <= k * step_ns, (topic, k, stamp)
                stamps += 1
    assert stamps == 60 * 200 + 60 * 50 + 2    # every sample once, t = 0 included
