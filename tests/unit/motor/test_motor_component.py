"""The motor component: contract (topics, per-step), ignition, thrust, conservation."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from hybrid_sitl import topics
from hybrid_sitl.components.motor import Motor, MotorParams
from hybrid_sitl.models import grain as grain_model
from hybrid_sitl.models.errors import ModelWarning, ParameterError
from hybrid_sitl.params import build

from .conftest import PHOENIX, prescribed_feed, static_fire


def _motor(n2o_table, **extra):
    return Motor(build(MotorParams, {**PHOENIX, **extra}), table=n2o_table)


def test_no_ignition_no_thrust(n2o_table):
    m = _motor(n2o_table)
    states = static_fire(m, lambda t: 1.5, 1.0, 0.005, fire_at_s=-1.0)
    assert max(s["thrust_n"] for s in states) == 0.0
    assert not any(s["burning"] for s in states)
    assert states[-1]["chamber_pressure_pa"] == pytest.approx(101325.0)
    assert states[-1]["grain_mass_kg"] == pytest.approx(states[0]["grain_mass_kg"])


def test_igniter_without_oxidiser_does_not_light(n2o_table):
    m = _motor(n2o_table)
    states = static_fire(m, lambda t: 0.0, 1.0, 0.005)
    assert not any(s["burning"] for s in states)
    assert states[-1]["igniter_burning"]


def test_steady_state_pressure_is_mdot_cstar_over_at(n2o_table):
    """At steady state Pc = (m_ox + m_f) eta c* / A_t and F = CF Pc A_t (HRPC eqs 17, 22, 23)."""
    m = _motor(n2o_table)
    s = static_fire(m, lambda t: 1.6, 2.0, 0.005)[-1]
    at = math.pi / 4 * 0.0298 ** 2
    mdot = s["oxidiser_mass_flow_kg_s"] + s["fuel_mass_flow_kg_s"]
    assert s["burning"] and s["nozzle_regime"] == 3
    assert s["chamber_pressure_pa"] == pytest.approx(mdot * s["c_star_m_s"] / at, rel=2e-3)
    assert s["nozzle_mass_flow_kg_s"] == pytest.approx(mdot, rel=2e-3)
    assert s["thrust_n"] == pytest.approx(s["thrust_coefficient"] * s["chamber_pressure_pa"]
                                          * at, rel=1e-9)
    assert 5.5 < s["of_ratio"] < 7.5
    assert 25e5 < s["chamber_pressure_pa"] < 50e5


def test_ignition_delay_and_state_flags(n2o_table):
    m = _motor(n2o_table, ignition={"ignition_delay_s": 0.2})
    states = static_fire(m, lambda t: 1.6, 1.0, 0.005)
    first = next(i for i, s in enumerate(states) if s["burning"])
    # flow first seen at step 1 (published at t0), igniter at step 1: lit 0.2 s later.
    assert first * 0.005 == pytest.approx(0.005 + 0.2, abs=0.006)
    assert states[-1]["ignited"] and not states[-1]["burnt_through"]


def test_fuel_burned_equals_grain_volume_change_times_density(n2o_table):
    m = _motor(n2o_table)
    states = static_fire(m, lambda t: 1.6 if t < 3.0 else 0.0, 4.0, 0.005)
    s0, s1 = states[0], states[-1]
    p = m.params.grain
    dv = p.port_count * math.pi * p.length_m * (
        (s1["port_diameter_m"] / 2) ** 2 - (s0["port_diameter_m"] / 2) ** 2)
    assert s1["fuel_burned_kg"] == pytest.approx(p.density_kg_m3 * dv, rel=1e-3)
    assert s0["grain_mass_kg"] - s1["grain_mass_kg"] == pytest.approx(p.density_kg_m3 * dv,
                                                                      rel=1e-9)
    # flow seen from t = 0.005 s to 3.005 s (one-step lockstep delay), lit after 0.1 s
    assert s1["oxidiser_burned_kg"] == pytest.approx(1.6 * (3.0 - 0.1), rel=2e-3)
    assert not s1["burning"] and s1["thrust_n"] == 0.0


def test_burn_through_ends_fuel_flow(n2o_table):
    """A thin grain burns through: fuel flow stops, flame out, sliver mass is left."""
    m = _motor(n2o_table, grain={**PHOENIX["grain"], "outer_diameter_m": 0.056,
                                 "port_diameter_m": 0.05})
    states = static_fire(m, lambda t: 1.6, 3.0, 0.005)
    s = states[-1]
    assert s["burnt_through"] and not s["burning"]
    assert s["fuel_mass_flow_kg_s"] == 0.0
    assert s["port_diameter_m"] == pytest.approx(0.056, rel=1e-9)
    assert s["grain_mass_kg"] == pytest.approx(0.0, abs=1e-9)
    assert s["thrust_n"] < 1.0


def test_ambient_pressure_from_environment(n2o_table):
    sea = static_fire(_motor(n2o_table), lambda t: 1.6, 1.0, 0.005)[-1]
    # lights at 1 kPa: below the table
    with pytest.warns(ModelWarning, match="outside the table"):
        vac = static_fire(_motor(n2o_table), lambda t: 1.6, 1.0, 0.005,
                          environment=lambda t: 1000.0)[-1]
    at = math.pi / 4 * 0.0298 ** 2
    assert vac["ambient_pressure_pa"] == 1000.0
    assert vac["thrust_n"] - sea["thrust_n"] == pytest.approx(
        (101325.0 - 1000.0) * 5.99 * at, rel=0.02)


def test_per_step_topics_and_empty_thruster_state(n2o_table):
    m = _motor(n2o_table)
    out = m.step(0, {})
    assert len(out[topics.MOTOR_STATE]) == 1 and len(out[topics.THRUSTER_STATE]) == 1
    ts = out[topics.THRUSTER_STATE][0]
    assert ts["thrust_n"] == [] and ts["on"] == []
    assert out[topics.CHAMBER_PRESSURE][0]["header"]["frame_id"] == "chamber"


def test_chamber_pressure_sensor_rate(n2o_table):
    m = _motor(n2o_table, chamber_pressure_sensor={"rate_hz": 50.0, "noise_std_pa": 100.0})
    samples = []
    for k in range(201):
        samples += m.step(k * 5_000_000, {}).get(topics.CHAMBER_PRESSURE, [])
    assert len(samples) == 51                          # 1 s at 50 Hz, both ends included
    values = [s["fluid_pressure"] for s in samples]
    assert 30.0 < float(np.std(values)) < 200.0        # the seeded noise (std 100 Pa)
    assert abs(float(np.mean(values)) - 101325.0) < 60.0


def test_chamber_pressure_sensor_lags(n2o_table):
    """The transducer (second-order lag, USU Table 4.1) trails the chamber on the rise."""
    m = _motor(n2o_table, chamber_pressure_sensor={"rate_hz": 200.0})
    sensed, true = [], []
    inputs = {}
    for k in range(121):
        out = m.step(k * 5_000_000, inputs)
        sensed += [s["fluid_pressure"] for s in out.get(topics.CHAMBER_PRESSURE, [])]
        true.append(out[topics.MOTOR_STATE][0]["chamber_pressure_pa"])
        inputs = {topics.FEED_STATE: [prescribed_feed(1.6)],
                  topics.IGNITER_CMD: [{"fire": True}] if k == 0 else []}
    assert true[-1] > 20e5
    assert 101325.0 < sensed[-1] < true[-1]


def test_thruster_bank_commands(n2o_table):
    m = _motor(n2o_table, acs={"count": 2})
    m.step(0, {})
    out = m.step(5_000_000, {topics.THRUSTER_CMD: [{"on": [True, False]}]})
    ts = out[topics.THRUSTER_STATE][0]
    assert ts["on"] == [True, False]
    # USU thruster (eps 9.44) at sea level: over-expanded, 18.6 N instead of 29.9 N at 15.5 kPa
    assert 15.0 < ts["thrust_n"][0] < 25.0 and ts["thrust_n"][1] == 0.0
    with pytest.raises(ParameterError):
        m.step(10_000_000, {topics.THRUSTER_CMD: [{"on": [True]}]})


def test_thrust_curve_mode(tmp_path):
    eng = tmp_path / "m.eng"
    eng.write_text("T 75 500 0 1.5 3.0 X\n0.5 1000.0\n1.0 0.0\n")
    m = Motor(build(MotorParams, {"mode": "thrust_curve", "thrust_curve": {"file": str(eng)},
                                  "ignition": {"ignition_delay_s": 0.0}}))
    states = static_fire(m, lambda t: 0.0, 6.0, 0.005)
    assert states[-1]["total_impulse_n_s"] == pytest.approx(500.0, rel=1e-9)
    assert states[-1]["propellant_mass_kg"] == pytest.approx(0.0, abs=1e-9)
    assert max(s["thrust_n"] for s in states) == pytest.approx(1000.0, rel=0.02)
    # burning while the curve runs (1 s from ignition), not after it; the igniter is spent
    # after igniter_burn_time_s (5 s) even if it stays energised
    lit = [s["header"]["stamp"] for s in states if s["burning"]]
    assert lit and (lit[-1] - lit[0]) / 1e9 == pytest.approx(1.0, abs=0.006)
    assert states[400]["igniter_burning"]     # 2 s: energised since 0.005 s
    assert not states[-1]["igniter_burning"] and not states[-1]["burning"]


def test_bad_parameters():
    with pytest.raises(ParameterError) as err:
        build(MotorParams, {**PHOENIX, "grain": {**PHOENIX["grain"], "port_diameter_m": 0.2}})
    assert err.value.param.startswith("grain") and "fit" in str(err.value)
    with pytest.raises(ParameterError):
        build(MotorParams, {"nozzle": PHOENIX["nozzle"]})           # no grain
    with pytest.raises(ParameterError):
        build(MotorParams, {**PHOENIX, "thermo": {"propellant": "unobtainium"}})


def test_user_table_motor_vt_like():
    """A motor on the VT c*/k table (no CEA) reaches Pc = m_dot eta c*(O/F) / A_t."""
    from .test_thermochem import VT_CSTAR, VT_K, VT_OF
    params = build(MotorParams, {
        "grain": {"length_m": 30.2371738789983, "outer_diameter_m": 3.81,
                  "port_diameter_m": 2 * 0.363557686863076, "density_kg_m3": 913.436110336788,
                  "regression_a": 3.045015375e-05, "regression_n": 0.680825577,
                  "port_count": 7, "port_ring_diameter_m": 2.54, "central_port": True},
        "nozzle": {"throat_diameter_m": math.sqrt(4 * 1.64750631789099 / math.pi),
                   "expansion_ratio": 12.7187487741184 / 1.64750631789099, "cf_model": "ideal"},
        "chamber": {"combustion_efficiency": 0.95},
        "thermo": {"source": "table", "table_of_ratio": list(VT_OF),
                   "table_c_star_m_s": list(VT_CSTAR), "table_gamma": list(VT_K)},
        "max_substep_s": 0.01, "step_s": 0.1})
    m = Motor(params)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s = static_fire(m, lambda t: 3096.55536595829, 5.0, 0.1)[-1]
    g = m.params.grain
    r = grain_model.regression_rate_m_s(g, s["port_diameter_m"] / 2, 3096.55536595829)
    assert s["regression_rate_m_s"] == pytest.approx(r, rel=1e-3)
    assert 1.7 < s["of_ratio"] < 2.3                       # designed for O/F 2.0 at start
    at = 1.64750631789099
    mdot = 3096.55536595829 + s["fuel_mass_flow_kg_s"]
    assert s["chamber_pressure_pa"] == pytest.approx(mdot * s["c_star_m_s"] / at, rel=5e-3)


def test_messages_match_their_msg_files(n2o_table):
    """Every published dict has exactly the fields of its .msg (canonical() would pad)."""
    from hybrid_sitl.messages import field_names
    m = _motor(n2o_table, acs={"count": 1})
    out = m.step(0, {})
    for topic, typename in ((topics.MOTOR_STATE, "hybrid_msgs/msg/MotorState"),
                            (topics.THRUSTER_STATE, "hybrid_msgs/msg/ThrusterState")):
        assert set(out[topic][0]) == set(field_names(typename))
    assert set(field_names("hybrid_msgs/msg/ThrusterCommand")) == {"header", "on"}


def test_user_table_errors_name_the_parameter():
    base = {**PHOENIX, "thermo": {"source": "table", "table_of_ratio": [1, 2, 3, 4],
                                  "table_c_star_m_s": [1500, 1600, 1700],
                                  "table_gamma": [1.2, 1.2, 1.2, 1.2]}}
    with pytest.raises(ParameterError) as err:
        build(MotorParams, base)
    assert err.value.param == "thermo.table_c_star_m_s"


def test_stiff_chamber_is_stable_with_fixed_large_substeps(n2o_table):
    """A tiny free volume (time constant ~0.05 ms) with fixed 5 ms substeps: the exponential
    integrator stays bounded and reaches the same steady Pc as fine adaptive substeps."""
    stiff = {**PHOENIX, "chamber": {"free_volume_m3": 0.0, "combustion_efficiency": 0.9},
             "grain": {**PHOENIX["grain"], "length_m": 0.01}}
    coarse = Motor(build(MotorParams, {**stiff, "substep_tolerance": 0.0,
                                       "max_substep_s": 0.005}), table=n2o_table)
    fine = Motor(build(MotorParams, stiff), table=n2o_table)
    a = static_fire(coarse, lambda t: 1.0, 0.5, 0.005)
    b = static_fire(fine, lambda t: 1.0, 0.5, 0.005)
    pa = [s["chamber_pressure_pa"] for s in a]
    assert all(math.isfinite(p) and 0 < p < 100e5 for p in pa)
    assert a[-1]["chamber_pressure_pa"] == pytest.approx(b[-1]["chamber_pressure_pa"], rel=1e-3)


# --- published messages are canonical (Motor.canonical_outputs) ------------------------------
_TYPES = {topics.MOTOR_STATE: "hybrid_msgs/msg/MotorState",
          topics.THRUSTER_STATE: "hybrid_msgs/msg/ThrusterState",
          topics.CHAMBER_PRESSURE: "sensor_msgs/msg/FluidPressure"}


def _identical(a, b) -> bool:
    """Equal values of identical types, dict keys in the same order, at every level."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return list(a) == list(b) and all(_identical(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(_identical(x, y) for x, y in zip(a, b, strict=True))
    return a == b or (a != a and b != b)                 # NaN equals NaN here


def _drive(motor, steps: int, flow) -> list[dict]:
    """Step a motor with igniter, oxidiser, falling ambient (and thruster commands when it
    has 2 thrusters); return every step's outputs."""
    outputs, inputs = [], {}
    for k in range(steps):
        outputs.append(motor.step(k * 5_000_000, inputs))
        inputs = {topics.FEED_STATE: [prescribed_feed(flow(k * 0.005))],
                  topics.ENVIRONMENT: [{"ambient_pressure_pa": 101325.0 - 20.0 * k}]}
        if k == 2:
            inputs[topics.IGNITER_CMD] = [{"fire": True}]
        if k in (5, 60) and motor.params.acs.count == 2:
            inputs[topics.THRUSTER_CMD] = [{"on": [k == 5, False]}]
    return outputs


def _assert_canonical(outputs: list[dict]) -> None:
    from hybrid_sitl.messages import canonical
    assert Motor.canonical_outputs
    for out in outputs:
        for topic, msgs in out.items():
            for msg in msgs:
                assert _identical(msg, canonical(_TYPES[topic], msg)), (topic, msg)


def test_messages_are_canonical_in_chamber_mode(n2o_table):
    m = _motor(n2o_table, acs={"count": 2},
               chamber_pressure_sensor={"noise_std_pa": 50.0, "bias_pa": 3.0})
    outputs = _drive(m, 400, lambda t: 1.6 if t < 1.5 else 0.0)
    assert any(out[topics.MOTOR_STATE][0]["burning"] for out in outputs)
    _assert_canonical(outputs)


def test_messages_are_canonical_in_thrust_curve_mode(tmp_path):
    eng = tmp_path / "m.eng"
    eng.write_text("T 75 500 0 1.5 3.0 X\n0.1 800.0\n0.5 1000.0\n1.0 0.0\n")
    m = Motor(build(MotorParams, {"mode": "thrust_curve", "thrust_curve": {"file": str(eng)},
                                  "acs": {"count": 2},
                                  "chamber_pressure_sensor": {"noise_std_pa": 50.0}}))
    outputs = _drive(m, 300, lambda t: 0.0)
    assert max(out[topics.MOTOR_STATE][0]["thrust_n"] for out in outputs) > 900.0
    _assert_canonical(outputs)


@pytest.mark.parametrize("mode", ["chamber", "thrust_curve"])
def test_chamber_pressure_sensor_is_the_transducer_model(mode, n2o_table, tmp_path):
    """The chamber transducer samples on the schedule every sensor uses (sample k at
    k * round(1e9 / rate_hz) ns, stamped at its own time, several in a step when the rate
    is above the bus rate); in thrust-curve mode, where the chamber is the constant ambient,
    its readings are exactly models/pressure_transducer.PressureTransducer's."""
    from hybrid_sitl.components.base import component_rng
    from hybrid_sitl.models import pressure_transducer as pt
    sensor = {"noise_std_pa": 40.0, "bias_pa": 7.0, "rate_hz": 450.0}
    if mode == "chamber":
        m = _motor(n2o_table, chamber_pressure_sensor=sensor)
    else:
        eng = tmp_path / "m.eng"
        eng.write_text("T 75 500 0 1.5 3.0 X\n0.5 1000.0\n1.0 0.0\n")
        m = Motor(build(MotorParams, {"mode": "thrust_curve",
                                      "thrust_curve": {"file": str(eng)},
                                      "chamber_pressure_sensor": sensor}))
    if mode == "chamber":
        outputs = _drive(m, 300, lambda t: 1.6)
    else:   # the ambient held: the transducer's truth is a constant
        outputs = [m.step(k * 5_000_000, {} if k != 3 else {topics.IGNITER_CMD: [
            {"fire": True}]}) for k in range(300)]
    period = round(1e9 / 450.0)
    got = [(s["header"]["stamp"], s["fluid_pressure"], k) for k, out in enumerate(outputs)
           for s in out.get(topics.CHAMBER_PRESSURE, [])]
    assert [t for t, _, _ in got] == [i * period for i in range(len(got))]
    assert len(got) == (299 * 5_000_000) // period + 1
    assert all((k - 1) * 5_000_000 < t <= k * 5_000_000 for t, _, k in got if k)
    if mode == "thrust_curve":
        ref = pt.PressureTransducer(m.params.chamber_pressure_sensor,
                                    component_rng(m.seed, "motor.chamber_pressure"),
                                    m.params.default_ambient_pressure_pa)
        expected = [v for k in range(300) for _, v in ref.samples(k * 5_000_000, 101325.0)]
        assert [v for _, v, _ in got] == expected


# --- the coupled feed and motor (components/feed_link.py) ------------------------------------
def _coupled(n2o_table, method: str, steps: int, step_s: float = 0.01):
    """An OxidiserFeed and a Motor stepped in lockstep (each sees the other's step k-1
    outputs), valve commanded open at step 1 and the igniter fired at step 0."""
    from hybrid_sitl.components.oxidiser_feed import OxidiserFeed
    feed_cfg = {"step_s": step_s, "mode": "ideal", "method": method, "max_substep_s": step_s,
                "tank": {"volume_m3": 0.004, "n2o_mass_kg": 2.0, "helium_mass_kg": 0.0,
                         "temperature_k": 288.0, "wall_mass_kg": 0.5},
                "injector": {"model": "spi", "orifice_count": 1, "orifice_diameter_m": 0.005,
                             "discharge_coefficient": 0.6, "feed_loss_pa": 5e5},
                "valve": {"opening_time_s": 0.1, "closing_time_s": 0.1},
                "flow": {"tank_pressure_pa": 45e5}}
    feed = OxidiserFeed(build(OxidiserFeed.Params, feed_cfg))
    motor = _motor(n2o_table, step_s=step_s)
    ns = round(step_s * 1e9)
    f_out, m_out = feed.step(0, {}), motor.step(0, {})
    feeds, motors = [f_out[topics.FEED_STATE][0]], [m_out[topics.MOTOR_STATE][0]]
    for k in range(1, steps):
        cmd = [{"header": {"stamp": (k - 1) * ns, "frame_id": ""}, "position": 1.0}] \
            if k == 1 else []
        fire = [{"header": {"stamp": 0, "frame_id": ""}, "fire": True}] if k == 1 else []
        f_in = {topics.MOTOR_STATE: m_out[topics.MOTOR_STATE], topics.VALVE_CMD: cmd}
        m_in = {topics.FEED_STATE: f_out[topics.FEED_STATE], topics.VALVE_CMD: cmd,
                topics.IGNITER_CMD: fire}
        f_out, m_out = feed.step(k * ns, f_in), motor.step(k * ns, m_in)
        feeds.append(f_out[topics.FEED_STATE][0])
        motors.append(m_out[topics.MOTOR_STATE][0])
    return feeds, motors, motor


@pytest.mark.parametrize("method", ["tank", "constant_tank_pressure"])
def test_coupled_feed_removes_exactly_what_the_motor_drew(n2o_table, method):
    """Blow-down tank and regulated (45 bar) tank, 2 kg: the motor lights, burns the load
    and the feed's expelled N2O at step k + 1 is the motor's drawn total at step k (1e-12
    of the load); the regulated tank runs dry (EMPTY) with exactly its load drawn (the
    motor never draws more N2O than the feed holds) and the flame goes out."""
    feeds, motors, _ = _coupled(n2o_table, method, 400)
    assert any(m["burning"] for m in motors) and motors[-1]["feed_coupled"]
    worst = max(abs(f["n2o_expelled_kg"] - m["oxidiser_drawn_kg"])
                for f, m in zip(feeds[1:], motors[:-1], strict=True))
    assert worst <= 1e-12 * 2.0
    assert motors[-1]["oxidiser_drawn_kg"] > 1.5
    if method == "constant_tank_pressure":
        assert feeds[-1]["phase"] == 3 and feeds[-1]["flow_law"] == 0
        assert motors[-1]["oxidiser_drawn_kg"] == pytest.approx(2.0, rel=1e-12)
        assert feeds[-1]["n2o_expelled_kg"] == pytest.approx(2.0, rel=1e-12)
        assert not motors[-1]["burning"]


def test_motor_valve_copy_follows_the_feeds_valve(n2o_table):
    """The command stamped t = 0 moves the feed's valve over the first step (0.1 of its
    0.1 s stroke at 10 ms) and the motor's copy alike: the flow crosses the 0.01 kg/s
    threshold when the opening reaches 0.01 / (full-open flow), and the grain lights the
    ignition delay (0.1 s) after that instant, to 1e-9 s, whatever the bus step."""
    from hybrid_sitl.components.feed_link import OutletReader
    from hybrid_sitl.models.injector import upstream_mass_flow
    feeds, motors, motor = _coupled(n2o_table, "tank", 40)
    assert feeds[1]["valve_position"] == pytest.approx(0.1, abs=1e-12)
    up = OutletReader()(feeds[0]).upstream
    full = upstream_mass_flow(up, 101325.0, 1.0)[0]
    crossing_s = 0.1 * 0.01 / full          # stroke time x threshold opening
    assert motor._ignition_t_s == pytest.approx(crossing_s + 0.1, abs=1e-9)
    lit = next(k for k, m in enumerate(motors) if m["burning"])
    assert lit == 11                         # first step ending after 0.1 + crossing_s
