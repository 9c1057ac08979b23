"""The compiled 6-DOF kernel (models/dynamics/_kernel6.c) gives the interpreted path's bits:
its rates, RK4 substeps and environment at random poses, and whole flights' messages; the
integrator's kept first stage; an internal load (the fuel-slosh plug-in) moving with the
rigid body."""

from __future__ import annotations

import math
import struct

import numpy as np
import pytest

from hybrid_sitl import topics
from hybrid_sitl.components.base import header
from hybrid_sitl.components.vehicle import ThrusterLayout, Vehicle, VehicleParams
from hybrid_sitl.models import rail
from hybrid_sitl.models.atmosphere import AtmosphereParams
from hybrid_sitl.models.dynamics import RigidBody6, compiled
from hybrid_sitl.models.gravity import GravityParams
from hybrid_sitl.models.integrator import Rk4
from hybrid_sitl.models.loads import HeldInputs, VehicleLoads
from hybrid_sitl.models.mass_properties import mass_properties
from hybrid_sitl.models.parachute import ParachuteParams
from hybrid_sitl.models.rigid_body import BodyMass, rates_6dof
from hybrid_sitl.models.sensors import BaroParams, GpsParams, ImuParams
from hybrid_sitl.timebase import s_to_ns

from .test_vehicle_component import aero_params, mass_params


def test_the_kernel_is_built() -> None:
    """``make setup`` builds it; without it every test below would test nothing."""
    assert compiled.Kernel is not None, "the C kernel is not built: run `make kernel`"


def bits(x: object) -> object:
    """A value with every float replaced by its bytes (so -0.0 != 0.0 and NaN == NaN)."""
    if isinstance(x, float):
        return struct.pack("<d", x)
    if isinstance(x, dict):
        return {k: bits(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [bits(v) for v in x]
    return x


def held(loads: VehicleLoads, thrust: float, grain: float, motor_on: bool,
         chutes: tuple = ()) -> HeldInputs:
    ms = mass_properties(mass_params(), liquid_n2o_kg=1.0, liquid_density_kg_m3=800.0,
                         vapour_n2o_kg=0.1, helium_kg=0.0, grain_mass_kg=grain,
                         grain_port_diameter_m=0.03)
    body = BodyMass(ms.mass_kg, ms.inertia_flu_kg_m2)
    return HeldInputs(thrust, (1.0, -2.0, 0.5), (0.3, -0.1, 0.2), (grain,), motor_on, chutes,
                      ms, body)


def interpreted(f, h: HeldInputs, on_rail: bool, d: tuple[float, float, float]):
    """The interpreted rates of ``RigidBody6`` for the loads ``f``."""
    def rates(t, y):
        if on_rail:
            ex, ey, ez, *_ = f(t, y)
            return rail.constrained_rates(y, ex, ey, ez, h.body.mass_kg, d)
        return rates_6dof(y, *f(t, y), h.body)
    return rates


@pytest.mark.parametrize("source", ["barrowman", "table"])
@pytest.mark.parametrize("gravity", ["constant", "inverse_square"])
def test_kernel_equals_the_interpreted_rates(source: str, gravity: str) -> None:
    """Random poses from rest to Mach 7 (above the aero grid: the exact sums), on and off
    the rail, with canopies lagging and inflating: rates, RK4 substeps and the environment
    are the interpreted ones, bit for bit."""
    kw = {}
    if source == "table":
        kw = dict(cn_source="table", table_mach=(0.0, 0.5, 1.5), table_cn_alpha_per_rad=(
            10.0, 11.0, 8.0), table_cp_from_nose_m=(1.5, 1.52, 1.4))
    loads = VehicleLoads(AtmosphereParams(launch_altitude_m=1190.0, temperature_offset_k=4.0),
                         GravityParams(model=gravity), aero_params(**kw), None, moments=True)
    kernel = compiled.Kernel6(loads)
    rp = rail.RailParams(length_m=3.0, elevation_deg=84.0, azimuth_deg=30.0)
    d = tuple(rail.rail_direction_enu(rp).tolist())
    rng = np.random.default_rng(7)
    canopies = ((ParachuteParams(cd_s_m2=0.8, deploy_lag_s=0.5, inflation_time_s=1.0), 1.0),
                (ParachuteParams(cd_s_m2=3.0), 2.0))
    for case in range(300):
        h = held(loads, float(rng.uniform(0, 900)), float(rng.uniform(0, 1)), case % 2 == 0,
                 canopies[:case % 3])
        on_rail = case % 5 == 0
        kernel.hold(h, on_rail, d)
        f = loads.bind(h)
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        speed = [0.0, 30.0, 300.0, 2400.0][case % 4]
        y = (*rng.normal(0, 500, 2), float(rng.uniform(-10, 40_000)),
             *(rng.normal(0, 1, 3) * speed), *q, *rng.normal(0, 2, 3))
        y = tuple(float(v) for v in y)
        t = float(rng.uniform(0, 4))
        rates = interpreted(f, h, on_rail, d)
        assert bits(kernel.rates(t, y)) == bits(rates(t, y)), case
        rk4 = Rk4(13)
        rk4.bind(rates)
        assert bits(kernel.rk4(t, y, 0.005, None)) == bits(rk4.step(t, y, 0.005)), case
        env = kernel.environment(t, y)
        assert bits(tuple(env)) == bits(tuple(loads.environment(t, y, h))), case


def flight_params(**kw) -> VehicleParams:
    """A finned 6-DOF rocket with sensors, a drogue and a main, ACS thrusters."""
    lay = ThrusterLayout(position_from_nose_m=(0.2, 0.2), position_y_m=(0.05, -0.05),
                         position_z_m=(0.0, 0.0), direction_x=(0.0, 0.0),
                         direction_y=(0.0, 0.0), direction_z=(1.0, -1.0))
    base = dict(mass=mass_params(), aero=aero_params(), step_s=0.01, substep_s=0.005,
                rail=rail.RailParams(length_m=3.0, elevation_deg=82.0, azimuth_deg=45.0),
                gravity=GravityParams(model="inverse_square"),
                atmosphere=AtmosphereParams(launch_altitude_m=600.0),
                drogue=ParachuteParams(cd_s_m2=0.3, deploy_lag_s=0.5, inflation_time_s=0.4),
                main=ParachuteParams(cd_s_m2=2.0, deploy_lag_s=0.0, inflation_time_s=0.0),
                imu=ImuParams(rate_hz=400.0), baro=BaroParams(rate_hz=50.0),
                gps=GpsParams(rate_hz=5.0), thrusters=lay)
    base.update(kw)
    return VehicleParams(**base)


def acs_flight(params: VehicleParams) -> list:
    """``fly`` with a thrust ramp, drogue at apogee, main below 150 m, and ACS pulses."""
    veh = Vehicle(params)
    outs, inputs, k = [], {}, 0
    past_apogee = False
    while k < 20_000 and not veh.landed:
        t = k * params.step_s
        t_ns = s_to_ns(t)
        out = veh.step(t_ns, inputs)
        outs.append(out)
        env = out[topics.ENVIRONMENT][0]
        thrust = min(1.0, t / 0.5) * 600.0 if t < 3.0 else 0.0
        inputs = {topics.MOTOR_STATE: [{"header": header(t_ns), "thrust_n": thrust,
                                        "grain_mass_kg": max(0.0, 1.5 - 0.5 * t),
                                        "port_diameter_m": 0.03}],
                  topics.THRUSTER_STATE: [{"header": header(t_ns),
                                           "thrust_n": [2.0 * (k % 40 < 5), 0.0]}]}
        past_apogee = past_apogee or any(e["name"] == "APOGEE" for e in out[topics.SIM_EVENTS])
        stages = ([1] if past_apogee else []) + ([2] if past_apogee
                                                 and env["altitude_agl_m"] < 150 else [])
        inputs[topics.RECOVERY_CMD] = [{"header": header(t_ns), "stage": s} for s in stages]
        k += 1
    return outs


def test_a_flight_is_the_same_compiled_and_interpreted(monkeypatch) -> None:
    """Pad to touchdown (thrust ramp, ACS pulses, rail exit, apogee, both canopies,
    inverse-square gravity, IMU at 400 Hz inside 5 ms substeps): every published field of
    every step has the same bits in both paths, and the compiled path was the one used."""
    params = flight_params()
    compiled_outs = acs_flight(params)
    assert isinstance(Vehicle(params).dynamics, RigidBody6)
    assert Vehicle(params).dynamics._kernel is not None
    monkeypatch.setenv(compiled.INTERPRETED_ENV, "1")
    assert Vehicle(params).dynamics._kernel is None
    interpreted_outs = acs_flight(params)
    names = [e["name"] for o in compiled_outs for e in o[topics.SIM_EVENTS]]
    assert names == ["RAIL_EXIT", "BURNOUT", "APOGEE", "DROGUE_DEPLOYED", "MAIN_DEPLOYED",
                     "TOUCHDOWN"]
    assert len(compiled_outs) == len(interpreted_outs)
    for k, (a, b) in enumerate(zip(compiled_outs, interpreted_outs, strict=True)):
        assert bits(a) == bits(b), k


def test_wind_runs_the_interpreted_path() -> None:
    """The gusts share the sensors' generator: a vehicle in wind keeps the Python loads."""
    from hybrid_sitl.models.wind import WindParams

    windy = flight_params(wind=WindParams(speed_m_s=(5.0,), direction_deg=(90.0,)))
    assert Vehicle(windy).dynamics._kernel is None
    assert Vehicle(flight_params()).dynamics._kernel is not None


def test_kept_first_stage_is_used_once_and_forgotten_on_bind() -> None:
    """``Rk4.rate`` keeps its evaluation for the next step from the same (t, y): the step is
    the same bits as without it, the rate function is not called again for it, and
    ``bind`` (new held inputs) forgets it."""
    calls = []

    def f(t, y):
        calls.append(t)
        return [y[1], -y[0] + 0.1 * t]

    rk4 = Rk4(2)
    rk4.bind(f)
    y = (1.0, 0.5)
    fresh = rk4.step(0.0, y, 0.1)
    calls.clear()
    rk4.rate(0.0, y)
    assert rk4.step(0.0, y, 0.1) == fresh
    assert calls == [0.0, 0.05, 0.05, 0.1]     # k1 once (by rate), then k2 .. k4
    calls.clear()
    rk4.step(0.0, y, 0.1)
    assert len(calls) == 4                     # used once
    rk4.rate(0.0, y)
    rk4.bind(f)
    calls.clear()
    rk4.step(0.0, y, 0.1)
    assert len(calls) == 4                     # forgotten on bind
    rk4.rate(0.0, y)
    calls.clear()
    rk4.step(0.0, (1.0, 0.25), 0.1)
    assert len(calls) == 4                     # another state: not used


class Clock:
    """An internal load with one state that counts time and pushes nothing."""

    size = 1

    def initial(self) -> list[float]:
        return [0.0]

    def force_moment(self, t_s, pose, x, held):
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)

    def rates(self, t_s, pose, x, accel_enu, alpha_flu, held):
        return [1.0]


def test_internal_load_states_move_with_the_rigid_body() -> None:
    """``RigidBody6(internal=...)``: the internal states ride in the same RK4 (a clock reads
    the elapsed flight time exactly) and a load that pushes nothing leaves the flight as
    it is."""
    loads = VehicleLoads(AtmosphereParams(), GravityParams(), aero_params(), None, True)
    rp = rail.RailParams(length_m=0.0, elevation_deg=85.0)
    plain = RigidBody6(loads, rp, rp.attitude_wxyz)
    clocked = RigidBody6(loads, rp, rp.attitude_wxyz, internal=[Clock()])
    h = held(loads, 400.0, 0.5, True)
    for dyn in (plain, clocked):
        dyn.bind(h, on_rail=False, launched=True)
        for i in range(200):
            dyn.commit(dyn.step(i * 0.01, 0.01))
    assert clocked.internal_state == pytest.approx([2.0], abs=1e-12)
    np.testing.assert_allclose(clocked.state, plain.state, rtol=1e-12, atol=1e-12)
    assert plain.state.up_m > 10.0 and math.isfinite(plain.state.up_m)


def test_interpreted_switch(monkeypatch) -> None:
    monkeypatch.setenv(compiled.INTERPRETED_ENV, "1")
    assert not compiled.available()
    monkeypatch.delenv(compiled.INTERPRETED_ENV)
    assert compiled.available()
