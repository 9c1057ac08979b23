"""Full SITL flights in the batch engine: pad, burn, drogue, main, landing (issue 5).

Scenarios: ``params/stanford_3in_flight.yaml`` (Stanford paper, docs/validation.md) and
``params/phoenix_1a_flight.yaml`` (HRPC section 1 airframe, PV-1 motor of section 4). Every
input and assumption is written in the scenario files. 10 ms bus, seed 0. Measured
(batch engine):

Stanford 3 in (paper section V: apogee 2871 m AGL barometric, 2723 m integrated):
- apogee (truth, vehicle event) 3032 m: +5.6 % of 2871 m (+11.3 % of 2723 m); tolerance
  15 %. Without the paper's drag factor beta = 2 (eq. 14) it would be ~3990 m (+39 %).
- FC: APOGEE event 0.067 s after the true apogee (target 1 s); estimate 0.001 % from
  truth (target 2 %); MAIN_DEPLOYED 0.17 m from 457.2 m (target 40 m); landing 6.25 m/s
  under drogue + main (analytic terminal speed 6.26 m/s; tolerance 3 %).
Phoenix-1A (HRPC section 4: predicted 6 km for the oxidiser load, flown 2.5 km with a
damaged nozzle):
- apogee 5172 m, -13.8 % of the 6 km prediction (tolerance here 20 %: the airframe's
  diameter, drag and mass layout are assumptions; the 20.8 kg load is the static fire's).
- FC: APOGEE event 0.065 s after the true apogee; estimate 0.0004 % from truth;
  MAIN_DEPLOYED 0.35 m from 457.2 m; landing 6.84 m/s (analytic 6.84 m/s), 2.37 km
  downrange (85 deg rail, no wind).
Run time: about 28 000 steps each, ~2 min wall each in the batch engine.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np
import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.batch import BatchResult, run_batch
from hybrid_sitl.engine.record import Record
from hybrid_sitl.io.report import burn_window_s, fc_events, run_plot, series
from hybrid_sitl.models import grain as grain_model
from hybrid_sitl.models.atmosphere import AtmosphereParams, atmosphere
from hybrid_sitl.models.gravity import GravityParams, gravity_m_s2
from hybrid_sitl.params import build, load_yaml
from hybrid_sitl.summary.vehicle import parse_detail

REPO = Path(__file__).resolve().parents[2]
STANFORD = REPO / "params" / "stanford_3in_flight.yaml"
PHOENIX = REPO / "params" / "phoenix_1a_flight.yaml"
PHOENIX_STATIC = REPO / "params" / "phoenix_1a_static_fire.yaml"
FLIGHTS = (STANFORD, PHOENIX)
ORDER = ("LAUNCH_DETECTED", "BURNOUT", "APOGEE", "DROGUE_DEPLOYED", "MAIN_DEPLOYED", "LANDED")

STANFORD_APOGEE_BARO_M = 2871.0      # Stanford section V (G-Wiz, barometric)
STANFORD_APOGEE_TOL = 0.15           # docs/validation.md
PHOENIX_PREDICTED_APOGEE_M = 6000.0  # HRPC section 4
PHOENIX_APOGEE_TOL = 0.20


@functools.cache
def _flight(path: Path) -> BatchResult:
    return run_batch(load_yaml(path), scenario_name=path.stem)


def _event_time(summary: dict, name: str) -> float:
    return next(e["time_s"] for e in summary["events"] if e["name"] == name)


def _event(summary: dict, name: str) -> dict:
    return next(e for e in summary["events"] if e["name"] == name)


# ------------------------------------------------------------------ fast: the scenario files
def test_phoenix_propulsion_is_the_static_fire() -> None:
    """The flight's oxidiser_feed and motor sections equal the PV-1 static fire's, key by
    key (the header says so; a flight needs nothing different there)."""
    flight, static = load_yaml(PHOENIX), load_yaml(PHOENIX_STATIC)
    for node in ("oxidiser_feed", "motor"):
        assert flight[node] == static[node], node


@pytest.mark.parametrize(("path", "wet_kg"), [(STANFORD, 10.8), (PHOENIX, 95.0)])
def test_lift_off_mass_is_the_papers(path: Path, wet_kg: float) -> None:
    """Dry + N2O + helium + grain (models.grain.fuel_mass_kg of the scenario's grain) is
    the paper's wet mass: Stanford Table 2 10.8 kg (ours 10.800 kg), HRPC section 1 95 kg
    (ours 95.00 kg); tolerance 0.02 kg."""
    sc = load_yaml(path)
    grain = build(grain_model.GrainParams, sc["motor"]["grain"])
    fuel = grain_model.fuel_mass_kg(grain, 0.5 * grain.port_diameter_m)
    tank = sc["oxidiser_feed"]["tank"]
    total = (sc["vehicle"]["mass"]["dry_mass_kg"] + tank["n2o_mass_kg"]
             + tank.get("helium_mass_kg", 0.0) + fuel)
    assert total == pytest.approx(wet_kg, abs=0.02)


def test_stanford_tank_is_72_percent_liquid() -> None:
    """1.66 kg at 293.15 K in 2.7235 L: CoolProp's saturated densities (785.1 / 158.0 kg/m3,
    REFERENCES.md) give a liquid volume fraction of 72.0 % (Table 2 "72 % fill");
    tolerance 0.5 %-points."""
    from CoolProp.CoolProp import PropsSI

    tank = load_yaml(STANFORD)["oxidiser_feed"]["tank"]
    t_k, v, m = tank["temperature_k"], tank["volume_m3"], tank["n2o_mass_kg"]
    rho_l = PropsSI("D", "T", t_k, "Q", 0, "NitrousOxide")
    rho_v = PropsSI("D", "T", t_k, "Q", 1, "NitrousOxide")
    liquid_volume = (m - rho_v * v) / (rho_l - rho_v)
    assert liquid_volume / v == pytest.approx(0.72, abs=0.005)


# ------------------------------------------------------------------ fast: the run plot
def _synthetic_flight() -> list[Record]:
    """A 1-D flight: 2 s burn at 1000 N from t = 1 s, then ballistic, events marked."""
    recs = []
    for k in range(0, 2001):
        t = k * 0.01
        t_ns = int(round(t * 1e9))
        z = max(0.0, 100.0 * (t - 1.0) - 4.9 * (t - 1.0) ** 2) if t > 1.0 else 0.0
        vz = 100.0 - 9.8 * (t - 1.0) if 1.0 < t else 0.0
        hdr = {"stamp": t_ns, "frame_id": "world"}
        recs.append(Record(topics.ODOM, t_ns, {
            "header": hdr, "pose": {"pose": {"position": {"x": 0.0, "y": 0.0, "z": z}}},
            "twist": {"twist": {"linear": {"x": 0.0, "y": 0.0, "z": vz}}}}))
        recs.append(Record(topics.FC_STATE, t_ns, {"header": hdr, "altitude_m": z + 1.0,
                                                   "vertical_velocity_m_s": vz}))
        thrust = 1000.0 if 1.0 <= t < 3.0 else 0.0
        recs.append(Record(topics.MOTOR_STATE, t_ns, {"header": hdr, "thrust_n": thrust,
                                                      "chamber_pressure_pa": 2e6 * thrust
                                                      / 1000.0 + 1e5}))
    for t, name in ((1.0, "IGNITION"), (3.0, "BURNOUT"), (11.2, "APOGEE"), (0.5, "ARMED")):
        t_ns = int(t * 1e9)
        recs.append(Record(topics.FC_EVENTS, t_ns, {"header": {"stamp": t_ns},
                                                    "name": name, "detail": ""}))
    return recs


def test_report_helpers_numbers() -> None:
    """burn_window_s: thrust > 1 % of peak from 1.00 to 2.99 s, widened by 0.15 x 1.99 +
    0.3 = 0.5985 s each side; fc_events keeps the plotted names in time order (ARMED is
    not plotted); series reads nested fields."""
    recs = _synthetic_flight()
    t, thrust = series(recs, topics.MOTOR_STATE, "thrust_n")
    lo, hi = burn_window_s(t, thrust)
    assert lo == pytest.approx(1.0 - 0.5985, abs=1e-9)
    assert hi == pytest.approx(2.99 + 0.5985, abs=1e-9)
    assert burn_window_s(t, np.zeros_like(t)) is None
    names = ("IGNITION", "BURNOUT", "APOGEE")
    assert fc_events(recs, names) == [(1.0, "IGNITION"), (3.0, "BURNOUT"), (11.2, "APOGEE")]
    tz, z = series(recs, topics.ODOM, "pose.pose.position.z")
    assert len(tz) == 2001 and z.max() == pytest.approx(100.0 ** 2 / 19.6, rel=1e-3)


def test_run_plot_writes_pngs(tmp_path: Path) -> None:
    """A flight record and a static-fire record (no odometry) each give a PNG image of the
    figure size (11 x 8.5 in at 110 dpi = 1210 x 935 px)."""
    from matplotlib.image import imread

    flight = tmp_path / "sub" / "flight.png"
    run_plot(_synthetic_flight(), {"scenario": "toy", "apogee_m": 510.2}, flight)
    static = [r for r in _synthetic_flight() if r.topic == topics.MOTOR_STATE]
    static += [Record(topics.FEED_STATE, r.t_ns, {"header": r.msg["header"],
                                                  "tank_pressure_pa": 5e6,
                                                  "oxidiser_mass_flow_kg_s": 1.0})
               for r in static]
    fire = tmp_path / "fire.png"
    run_plot(static, {"scenario": "toy_fire", "peak_thrust_n": 1000.0}, fire)
    for png in (flight, fire):
        img = imread(png)
        assert img.shape[:2] == (935, 1210)
        assert float(img[..., :3].std()) > 0.05     # not a blank canvas


# ------------------------------------------------------------------ slow: the flights
@pytest.mark.slow
def test_stanford_apogee_within_15_percent() -> None:
    """Stanford section V: 2871 m AGL (barometric). Ours 3032 m (truth), +5.6 %;
    tolerance 15 % (docs/validation.md)."""
    s = _flight(STANFORD).summary
    assert s["apogee_m"] == pytest.approx(STANFORD_APOGEE_BARO_M, rel=STANFORD_APOGEE_TOL)


@pytest.mark.slow
def test_phoenix_apogee_near_the_prediction() -> None:
    """HRPC section 4: 6 km predicted for the oxidiser load (2.5 km flown with a damaged
    nozzle). Ours 5172 m, -13.8 %; tolerance 20 % (assumed airframe, see the file)."""
    s = _flight(PHOENIX).summary
    assert s["apogee_m"] == pytest.approx(PHOENIX_PREDICTED_APOGEE_M, rel=PHOENIX_APOGEE_TOL)
    assert s["apogee_m"] > 2500.0 * 1.5       # far above the damaged-nozzle flight


@pytest.mark.slow
@pytest.mark.parametrize("path", FLIGHTS, ids=lambda p: p.stem)
def test_events_in_order_through_landed(path: Path) -> None:
    """The FC publishes LAUNCH_DETECTED, BURNOUT, APOGEE, DROGUE_DEPLOYED, MAIN_DEPLOYED,
    LANDED once each, in that order, no ABORT, and the run ends on LANDED."""
    s = _flight(path).summary
    names = [e["name"] for e in s["events"] if e["name"] in ORDER + ("ABORT",)]
    assert names == list(ORDER)
    times = [_event_time(s, n) for n in ORDER]
    assert times == sorted(times)
    assert s["end_reason"] == "event LANDED"
    assert s["fc_final_phase"] == "LANDED"


@pytest.mark.slow
@pytest.mark.parametrize("path", FLIGHTS, ids=lambda p: p.stem)
def test_fc_apogee_event_and_estimate(path: Path) -> None:
    """APOGEE event within 1 s of the true apogee (vehicle event, interpolated in the
    substep) and the FC's apogee estimate within 2 % of the true apogee. Measured:
    Stanford +0.067 s, 0.001 %; Phoenix +0.065 s, 0.0004 % (targets 1 s, 2 %)."""
    s = _flight(path).summary
    assert abs(_event_time(s, "APOGEE") - s["apogee_time_s"]) < 1.0
    assert s["fc_apogee_estimate_m"] == pytest.approx(s["apogee_m"], rel=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("path", FLIGHTS, ids=lambda p: p.stem)
def test_main_deployed_at_its_altitude(path: Path) -> None:
    """The FC's MAIN_DEPLOYED event at a true height within 40 m of
    recovery.main_altitude_m (457.2 m both). Measured: Stanford 457.03 m (0.17 m off),
    Phoenix 456.85 m (0.35 m off)."""
    s = _flight(path).summary
    set_m = load_yaml(path)["flight_computer"]["recovery"]["main_altitude_m"]
    assert _event(s, "MAIN_DEPLOYED")["altitude_m"] == pytest.approx(set_m, abs=40.0)


@pytest.mark.slow
@pytest.mark.parametrize("path", FLIGHTS, ids=lambda p: p.stem)
def test_landing_speed_is_the_terminal_speed(path: Path) -> None:
    """Touchdown speed = sqrt(2 m g / (rho (CdS_drogue + CdS_main))) at the pad (both
    canopies stay attached), m the landing mass (last /vehicle/mass), rho US76 at the
    site, g inverse-square; within 3 % (the airframe's own drag and the residual swing are
    left out) and under 10 m/s. Measured: Stanford 6.25 m/s (analytic 6.26), Phoenix
    6.84 m/s (analytic 6.84)."""
    res = _flight(path)
    sc = load_yaml(path)
    veh = sc["vehicle"]
    site_m = veh["atmosphere"]["launch_altitude_m"]
    rho = atmosphere(build(AtmosphereParams, veh["atmosphere"]), 0.0).density_kg_m3
    g = gravity_m_s2(build(GravityParams, veh["gravity"]), site_m)
    mass = [r.msg["mass_kg"] for r in res.records if r.topic == topics.MASS][-1]
    cd_s = veh["drogue"]["cd_s_m2"] + veh["main"]["cd_s_m2"]
    v_t = math.sqrt(2.0 * mass * g / (rho * cd_s))
    landing = res.summary["touchdown_speed_m_s"]
    assert landing == pytest.approx(v_t, rel=0.03)
    assert landing < 10.0


@pytest.mark.slow
@pytest.mark.parametrize("path", FLIGHTS, ids=lambda p: p.stem)
def test_vehicle_touchdown_event_agrees_with_the_summary(path: Path) -> None:
    """The vehicle's TOUCHDOWN event (/sim/events) precedes the FC's LANDED by less than
    the FC's landed_hold_s + 1 s (2 s hold, default); measured 1.53 s (Stanford), 1.55 s
    (Phoenix). The recorded pad mass is the paper's wet mass (10.8 kg, 95 kg; 0.02 kg)."""
    res = _flight(path)
    touch = next(parse_detail(r.msg["detail"]) for r in res.records
                 if r.topic == topics.SIM_EVENTS and r.msg["name"] == "TOUCHDOWN")
    landed = _event_time(res.summary, "LANDED")
    assert 0.0 <= landed - touch["t_s"] < 3.0
    # The mass on the pad just before the valve opens (step 0 carries the dry mass only:
    # the vehicle has not heard the feed and motor yet, lockstep's one-step delay).
    t_valve = _event_time(res.summary, "VALVE_OPENED")
    pad_mass = [r.msg["mass_kg"] for r in res.records
                if r.topic == topics.MASS and 0.0 < r.t_ns * 1e-9 < t_valve][-1]
    assert pad_mass == pytest.approx(10.8 if path == STANFORD else 95.0, abs=0.02)
