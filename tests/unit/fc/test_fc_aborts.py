"""Aborts: no ignition, chamber and tank over-pressure, tilt in powered flight.

Each runs the FC against the toy plant (fc_toy_plant.py) with one fault injected.
"""

from __future__ import annotations

import math

import pytest
from fc_toy_plant import ToyConfig, events, fly

from hybrid_sitl.components.flight_computer import FlightComputer, Params
from hybrid_sitl.components.flight_phases import Phase
from hybrid_sitl.params import build
from hybrid_sitl.summary.flight import summarize
from hybrid_sitl.topics import FC_STATE, IGNITER_CMD, RECOVERY_CMD, VALVE_CMD


def _valve(records):
    return [(r.t_ns / 1e9, r.msg["position"]) for r in records if r.topic == VALVE_CMD]


def test_no_ignition_closes_valve_after_timeout() -> None:
    """Valve opens at 3.3 s; no chamber pressure rise: abort at 3.3 + 1.0 s, valve closed."""
    fc = FlightComputer(Params())
    plant, records = fly(fc, ToyConfig(ignites=False), t_end_s=8.0)
    ev = events(records)
    assert ev["ABORT"] == pytest.approx(4.3, abs=1e-9)
    assert _valve(records) == [(0.0, 0.0), (pytest.approx(3.3), 1.0), (pytest.approx(4.3), 0.0)]
    fire = [m for t, m in ((r.t_ns, r.msg["fire"]) for r in records if r.topic == IGNITER_CMD)]
    assert fire[-1] is False
    assert "no ignition" in fc.abort_reason
    assert "LAUNCH_DETECTED" not in ev and "DROGUE_DEPLOYED" not in ev
    assert fc.phase == Phase.ABORT and fc.finished() and not fc.armed
    assert plant.h == 0.0
    assert summarize(records)["fc_final_phase"] == "ABORT"


def test_ignition_timeout_is_configurable() -> None:
    params = build(Params, {"ignition": {"timeout_s": 0.5, "valve_delay_s": 0.7}})
    fc = FlightComputer(params)
    _, records = fly(fc, ToyConfig(ignites=False), t_end_s=6.0)
    ev = events(records)
    assert ev["VALVE_OPENED"] == pytest.approx(3.7, abs=1e-9)
    assert ev["ABORT"] == pytest.approx(4.2, abs=1e-9)


def _truth_apogee(cfg: ToyConfig, t_ign: float, t_cut: float) -> tuple[float, float]:
    a = cfg.thrust_accel_m_s2 * math.cos(cfg.tilt_rad) - cfg.g_m_s2
    tb = t_cut - t_ign
    v_b, h_b = a * tb, 0.5 * a * tb * tb
    return t_cut + v_b / cfg.g_m_s2, h_b + v_b ** 2 / (2.0 * cfg.g_m_s2)


def test_chamber_overpressure_in_flight_aborts_then_recovers() -> None:
    """A 70 bar spike (limit 60 bar) 1.0 s into the burn: valve closed within 50 ms of the
    spike, thrust cut; the drogue still opens at the (lower) apogee, within 1 s of truth."""
    cfg = ToyConfig(chamber_spike_pa=45.0e5, spike_start_s=1.0, spike_s=0.2)
    fc = FlightComputer(Params())
    plant, records = fly(fc, cfg, t_end_s=60.0,
                         stop_when=lambda f, p: f.main_deployed)
    ev = events(records)
    spike_t = plant.t_ignition + 1.0
    assert 0.0 < ev["ABORT"] - spike_t < 0.05
    assert "chamber over-pressure" in fc.abort_reason
    closed = [t for t, pos in _valve(records) if pos == 0.0 and t > 1.0]
    assert closed[0] == ev["ABORT"]
    t_apo, h_apo = _truth_apogee(cfg, plant.t_ignition, plant.t_burn_end)
    assert abs(ev["APOGEE"] - t_apo) < 1.0
    assert abs(fc.apogee_estimate_m - h_apo) / h_apo < 0.02
    assert ev["DROGUE_DEPLOYED"] == ev["APOGEE"]
    assert [r.msg["stage"] for r in records if r.topic == RECOVERY_CMD] == [1, 2]
    phases = {r.msg["phase"] for r in records if r.topic == FC_STATE and r.t_ns > 5e9}
    assert phases == {Phase.ABORT}


def test_tank_overpressure_on_the_pad_aborts_before_ignition() -> None:
    """Tank pressure rising 3 bar/s from 70 bar passes the 80 bar limit at 3.33 s: that is
    after the launch command (3.0 s) and valve opening (3.3 s) -> abort, valve closed."""
    cfg = ToyConfig(tank_pa=70.0e5, tank_ramp_pa_s=3.0e5, ignites=False)
    fc = FlightComputer(Params())
    _, records = fly(fc, cfg, t_end_s=6.0)
    ev = events(records)
    t_cross = (80.0e5 - 70.0e5) / 3.0e5
    assert ev["ABORT"] == pytest.approx(t_cross, abs=0.15)
    assert "tank over-pressure" in fc.abort_reason
    assert _valve(records)[-1][1] == 0.0


def test_tank_overpressure_while_armed_never_fires_the_igniter() -> None:
    cfg = ToyConfig(tank_pa=85.0e5)
    fc = FlightComputer(Params())
    _, records = fly(fc, cfg, t_end_s=5.0)
    ev = events(records)
    assert ev["ABORT"] == pytest.approx(1.0, abs=0.05)  # right after arming at 1.0 s
    assert "IGNITER_FIRED" not in ev and "VALVE_OPENED" not in ev
    assert ev["COUNTDOWN_HOLD"] == pytest.approx(3.0)
    assert all(not r.msg["fire"] for r in records if r.topic == IGNITER_CMD)


def test_tilt_abort_in_powered_flight() -> None:
    """Pitch rate 0.3 rad/s from 1 s after liftoff: tilt 3 deg -> 30 deg limit after
    (27 deg) / 0.3 rad/s = 1.571 s. Abort within 0.1 s of that, before burnout (3.5 s)."""
    cfg = ToyConfig(pitch_rate_rad_s=0.3, pitch_after_s=1.0)
    fc = FlightComputer(Params())
    plant, records = fly(fc, cfg, t_end_s=40.0, stop_when=lambda f, p: f.drogue_deployed)
    ev = events(records)
    t_cross = plant.t_liftoff + 1.0 + math.radians(27.0) / 0.3
    assert ev["ABORT"] - t_cross == pytest.approx(0.05, abs=0.06)  # 50 ms tilt_hold_s
    assert "tilt" in fc.abort_reason
    assert plant.t_burn_end == pytest.approx(ev["ABORT"] + 0.005, abs=0.011)
    assert "DROGUE_DEPLOYED" in ev and ev["DROGUE_DEPLOYED"] > ev["ABORT"]
