"""Nominal flight of the FC against the closed-loop toy plant (analytic boost and coast).

Truth: constant specific force 50 m/s^2 for 3.5 s at 3 deg tilt, local g = 9.7962 m/s^2,
ballistic coast, so apogee is analytic: t = t_ign + T_b + v_b / g, h = h_b + v_b^2 / (2 g).
Sensors: IMU 200 Hz (0.3 m/s^2 noise, ~0.1 m/s^2 bias, gyro bias 2e-3 rad/s), baro 50 Hz
(10 Pa noise, ~0.9 m), pressures 100 Hz. Requirements (issue 5): APOGEE within 1 s of the
true apogee, estimated apogee within 2 %, main within 40 m of 457.2 m.
"""

from __future__ import annotations

import pytest
from fc_toy_plant import ToyConfig, events, fly

from hybrid_sitl.components.flight_computer import FlightComputer, Params
from hybrid_sitl.components.flight_phases import Phase
from hybrid_sitl.summary.flight import summarize
from hybrid_sitl.topics import FC_STATE, IGNITER_CMD, RECOVERY_CMD, VALVE_CMD, topic


@pytest.fixture(scope="module")
def nominal():
    fc = FlightComputer(Params())
    cfg = ToyConfig()
    plant, records = fly(fc, cfg, t_end_s=200.0, stop_when=lambda f, p: f.finished())
    return fc, cfg, plant, records


def test_event_sequence(nominal) -> None:
    fc, _, _, records = nominal
    names = [e["name"] for e in summarize(records)["events"]]
    expected = ["ARMED", "LAUNCH_COMMANDED", "IGNITER_FIRED", "VALVE_OPENED", "IGNITION",
                "LAUNCH_DETECTED", "BURNOUT", "APOGEE", "DROGUE_DEPLOYED", "MAIN_DEPLOYED",
                "LANDED"]
    assert [n for n in names if n in expected] == expected
    assert "ABORT" not in names
    assert fc.phase == Phase.LANDED and fc.finished()


def test_ignition_sequence_follows_stanford_table_1(nominal) -> None:
    """Igniter at the countdown's launch time (3.0 s), valve 0.3 s later (Table 1)."""
    _, _, plant, records = nominal
    ev = events(records)
    assert ev["IGNITER_FIRED"] == pytest.approx(3.0, abs=1e-9)
    assert ev["VALVE_OPENED"] - ev["IGNITER_FIRED"] == pytest.approx(0.3, abs=1e-9)
    assert plant.t_valve_open == pytest.approx(3.3, abs=1e-9)
    fire = [(r.t_ns / 1e9, r.msg["fire"]) for r in records if r.topic == IGNITER_CMD]
    assert fire == [(0.0, False), (3.0, True), (5.0, False)]  # igniter_on_s = 2 s


def test_apogee_time_and_estimate(nominal) -> None:
    fc, cfg, plant, records = nominal
    t_apo, h_apo = cfg.apogee_truth(plant.t_ignition)
    ev = events(records)
    assert abs(ev["APOGEE"] - t_apo) < 1.0
    assert abs(ev["APOGEE"] - t_apo) < 0.2       # what the filter actually achieves
    summary = summarize(records)
    est = summary["fc_apogee_estimate_m"]
    assert abs(est - h_apo) / h_apo < 0.02
    assert abs(est - h_apo) < 3.0
    # the recorded truth agrees with the analytic apogee (harness check)
    apo = next(e for e in summary["events"] if e["name"] == "APOGEE")
    assert apo["altitude_m"] == pytest.approx(h_apo, abs=1.0)


def test_drogue_at_apogee_main_at_its_altitude(nominal) -> None:
    _, _, _, records = nominal
    summary = summarize(records)
    by_name = {e["name"]: e for e in summary["events"]}
    assert by_name["DROGUE_DEPLOYED"]["time_s"] == by_name["APOGEE"]["time_s"]
    assert abs(by_name["MAIN_DEPLOYED"]["altitude_m"] - 457.2) < 40.0
    assert abs(by_name["MAIN_DEPLOYED"]["altitude_m"] - 457.2) < 5.0
    stages = [r.msg["stage"] for r in records if r.topic == RECOVERY_CMD]
    assert stages == [1, 2]


def test_landing_detected_after_touchdown(nominal) -> None:
    _, _, _, records = nominal
    summary = summarize(records)
    landed = next(e for e in summary["events"] if e["name"] == "LANDED")
    touchdown = next(r.t_ns / 1e9 for r in records
                     if r.topic == "/vehicle/odom" and r.t_ns > 30e9
                     and r.msg["pose"]["pose"]["position"]["z"] == 0.0)
    assert 0.0 < landed["time_s"] - touchdown < 4.0
    assert landed["altitude_m"] == 0.0


def test_launch_and_burnout_detection_times(nominal) -> None:
    _, cfg, plant, records = nominal
    ev = events(records)
    assert 0.0 < ev["LAUNCH_DETECTED"] - plant.t_liftoff < 0.1
    assert 0.0 < ev["IGNITION"] - plant.t_ignition < 0.1
    assert 0.0 < ev["BURNOUT"] - (plant.t_ignition + cfg.burn_s) < 0.3


def test_commands_and_state_publication(nominal) -> None:
    """Valve/igniter at step 0 and on change only; /fc/state every step."""
    _, _, _, records = nominal
    valve = [(r.t_ns / 1e9, r.msg["position"]) for r in records if r.topic == VALVE_CMD]
    assert valve[0] == (0.0, 0.0)
    assert valve[1] == (pytest.approx(3.3), 1.0)
    assert valve[-1][1] == 0.0 and len(valve) == 3  # closed at landing
    states = [r for r in records if r.topic == FC_STATE]
    steps = {r.t_ns for r in records if r.topic == "/vehicle/odom"}
    assert len(states) == len(steps)
    phases = [s.msg["phase"] for s in states]
    assert phases[0] == Phase.PAD and phases[-1] == Phase.LANDED
    assert all(b >= a for a, b in zip(phases[:-1], phases[1:], strict=True))  # monotone
    apo_states = [s.msg for s in states if s.msg["phase"] == Phase.COAST]
    assert max(abs(s["tilt_rad"] - 0.0523599) for s in apo_states) < 0.01  # 3 deg launch tilt


@pytest.mark.parametrize(("imu_hz", "baro_hz", "step_s", "lag_s"), [
    (100.0, 20.0, 0.01, 0.0),    # slow sensors, one IMU sample per 10 ms step
    pytest.param(400.0, 100.0, 0.01, 0.0, marks=pytest.mark.slow),  # 4 IMU samples a step
    (400.0, 50.0, 0.005, 0.1),   # a barometer with a 0.1 s lag
])
def test_accuracy_does_not_depend_on_rates(imu_hz, baro_hz, step_s, lag_s) -> None:
    """The three requirements hold for other sensor rates, bus steps and a lagging baro."""
    cfg = ToyConfig(imu_rate_hz=imu_hz, baro_rate_hz=baro_hz, baro_lag_s=lag_s, seed=7)
    fc = FlightComputer(Params())
    plant, records = fly(fc, cfg, t_end_s=80.0, step_s=step_s,
                         stop_when=lambda f, p: f.main_deployed)
    t_apo, h_apo = cfg.apogee_truth(plant.t_ignition)
    summary = summarize(records)
    by_name = {e["name"]: e for e in summary["events"]}
    assert abs(by_name["APOGEE"]["time_s"] - t_apo) < 1.0
    assert abs(summary["fc_apogee_estimate_m"] - h_apo) / h_apo < 0.02
    assert abs(by_name["MAIN_DEPLOYED"]["altitude_m"] - 457.2) < 40.0


@pytest.mark.slow
def test_accuracy_over_seeds() -> None:
    """Ten noise seeds: worst apogee-time error < 1 s, estimate < 2 %, main < 40 m."""
    worst = [0.0, 0.0, 0.0]
    for seed in range(10):
        cfg = ToyConfig(seed=100 + seed)
        fc = FlightComputer(Params())
        plant, records = fly(fc, cfg, t_end_s=80.0, stop_when=lambda f, p: f.main_deployed)
        t_apo, h_apo = cfg.apogee_truth(plant.t_ignition)
        summary = summarize(records)
        by_name = {e["name"]: e for e in summary["events"]}
        worst[0] = max(worst[0], abs(by_name["APOGEE"]["time_s"] - t_apo))
        worst[1] = max(worst[1], abs(summary["fc_apogee_estimate_m"] - h_apo) / h_apo)
        worst[2] = max(worst[2], abs(by_name["MAIN_DEPLOYED"]["altitude_m"] - 457.2))
    print("worst apogee time error s, estimate rel error, main error m:", worst)
    assert worst[0] < 1.0 and worst[1] < 0.02 and worst[2] < 40.0


def test_coast_with_drag() -> None:
    """Quadratic coast drag along the body (k = 4.4e-4 1/m, v_t = 149 m/s): analytic
    apogee t_up = v_t/g atan(v_b/v_t), h_up = v_t^2/(2g) ln(1 + (v_b/v_t)^2). The
    accelerometer now reads -k v^2 in coast, so the vertical channel uses the attitude."""
    cfg = ToyConfig(coast_drag_per_m=4.4e-4, seed=11)
    fc = FlightComputer(Params())
    plant, records = fly(fc, cfg, t_end_s=80.0, stop_when=lambda f, p: f.main_deployed)
    t_apo, h_apo = cfg.apogee_truth(plant.t_ignition)
    summary = summarize(records)
    by_name = {e["name"]: e for e in summary["events"]}
    assert by_name["APOGEE"]["altitude_m"] == pytest.approx(h_apo, abs=1.0)  # harness
    assert abs(by_name["APOGEE"]["time_s"] - t_apo) < 1.0
    assert abs(summary["fc_apogee_estimate_m"] - h_apo) / h_apo < 0.02
    assert abs(by_name["MAIN_DEPLOYED"]["altitude_m"] - 457.2) < 40.0
    assert 0.0 < by_name["BURNOUT"]["time_s"] - (plant.t_ignition + cfg.burn_s) < 0.3


@pytest.mark.slow
def test_main_deploys_on_time_while_tumbling_under_drogue() -> None:
    """Under the drogue the body tumbles at 8 rad/s and the gyro saturates at 5 rad/s, so
    the gyro attitude is wrong. With the descent input |f| - g main opens 0.4 m from its
    altitude (seed 5); feeding the spoilt attitude instead gave 1.9 m here (the baro
    limits the damage in this toy). Requirement 40 m; regression bound 5 m."""
    cfg = ToyConfig(descent_tumble_rate_rad_s=8.0, gyro_range_rad_s=5.0, seed=5)
    fc = FlightComputer(Params())
    _, records = fly(fc, cfg, t_end_s=80.0, stop_when=lambda f, p: f.main_deployed)
    main = next(e for e in summarize(records)["events"] if e["name"] == "MAIN_DEPLOYED")
    assert abs(main["altitude_m"] - 457.2) < 40.0
    assert abs(main["altitude_m"] - 457.2) < 5.0


def test_outputs_are_canonical_messages(nominal) -> None:
    """Every FC output survives the ROS round trip unchanged (hybrid_sitl.messages)."""
    messages = pytest.importorskip("hybrid_sitl.messages")
    _, _, _, records = nominal
    seen = set()
    for r in records:
        if r.topic in FlightComputer.publishes:
            assert messages.canonical(topic(r.topic).type, r.msg) == r.msg, r.topic
            seen.add(r.topic)
    assert seen == set(FlightComputer.publishes)
