"""Static fire: same countdown and ignition sequence, ground phases only, valve closing."""

from __future__ import annotations

import pytest
from fc_toy_plant import ToyConfig, events, fly

from hybrid_sitl.components.flight_computer import FlightComputer, Params
from hybrid_sitl.components.flight_phases import GROUND_PHASES, Phase
from hybrid_sitl.params import build
from hybrid_sitl.summary.flight import summarize
from hybrid_sitl.topics import FC_STATE, ODOM, RECOVERY_CMD, VALVE_CMD

STAND = ToyConfig(on_stand=True, burn_s=4.0)


def _run(mapping: dict, t_end_s: float = 12.0):
    fc = FlightComputer(build(Params, {"mission": {"kind": "static_fire", **mapping}}))
    plant, records = fly(fc, STAND, t_end_s=t_end_s)
    return fc, plant, records


def test_closes_valve_when_chamber_pressure_falls() -> None:
    """Burn ends 4.0 s after ignition; p_c decays with tau = 0.1 s from 25 bar: below
    0.4 x peak after 0.1 ln(25/10 ...) ~ 0.1 s, plus the 0.1 s hold -> valve closed 0.1-0.4 s
    after the end of the burn."""
    fc, plant, records = _run({})
    ev = events(records)
    burn_end = plant.t_ignition + STAND.burn_s
    assert 0.1 <= ev["BURNOUT"] - burn_end <= 0.4
    assert ev["VALVE_CLOSED"] == ev["BURNOUT"]
    assert "IGNITION" in ev and "STATIC_FIRE_COMPLETE" in ev
    for name in ("LAUNCH_DETECTED", "APOGEE", "DROGUE_DEPLOYED", "ABORT"):
        assert name not in ev
    phases = {Phase(r.msg["phase"]) for r in records if r.topic == FC_STATE}
    assert phases <= GROUND_PHASES
    assert fc.phase == Phase.PAD and not fc.armed and fc.finished()
    assert not [r for r in records if r.topic == RECOVERY_CMD]
    ok, msg = fc.arm(int(13e9))
    assert not ok and "static fire complete" in msg


def test_closes_valve_at_configured_burn_end() -> None:
    fc, _, records = _run({"static_fire_burn_s": 2.5})
    ev = events(records)
    assert ev["VALVE_CLOSED"] == pytest.approx(ev["VALVE_OPENED"] + 2.5, abs=1e-9)
    valve = [r.msg["position"] for r in records if r.topic == VALVE_CMD]
    assert valve == [0.0, 1.0, 0.0]


def test_static_fire_no_ignition_aborts() -> None:
    fc = FlightComputer(build(Params, {"mission": {"kind": "static_fire"}}))
    _, records = fly(fc, ToyConfig(on_stand=True, ignites=False), t_end_s=6.0)
    assert events(records)["ABORT"] == pytest.approx(4.3)
    assert fc.finished()


def test_summary_altitudes_are_zero_without_odometry() -> None:
    _, _, records = _run({})
    summary = summarize([r for r in records if r.topic != ODOM])
    assert summary["events"] and all(e["altitude_m"] == 0.0 for e in summary["events"])
    assert summary["fc_apogee_estimate_m"] is None
    assert summary["fc_final_phase"] == "PAD"
