"""Service interlocks (/fc/arm, /fc/disarm, /fc/launch, /fc/abort) and manual mode."""

from __future__ import annotations

import pytest
from fc_toy_plant import ToyConfig, events, fly

from hybrid_sitl.components.flight_computer import FlightComputer, Params
from hybrid_sitl.components.flight_phases import Phase
from hybrid_sitl.params import build
from hybrid_sitl.topics import FC_EVENTS, IGNITER_CMD, VALVE_CMD

MANUAL = {"countdown": {"manual": True}}


def _fc() -> FlightComputer:
    fc = FlightComputer(build(Params, MANUAL))
    fc.step(0, {})
    return fc


def test_manual_mode_waits_for_services() -> None:
    """No arm, no launch for 10 s without service calls: valve and igniter never change."""
    fc = FlightComputer(build(Params, MANUAL))
    _, records = fly(fc, ToyConfig(), t_end_s=10.0)
    assert fc.phase == Phase.PAD and not fc.armed
    assert [r.msg["position"] for r in records if r.topic == VALVE_CMD] == [0.0]
    assert [r.msg["fire"] for r in records if r.topic == IGNITER_CMD] == [False]
    assert not [r for r in records if r.topic == FC_EVENTS]


def test_manual_mode_flies_on_service_calls() -> None:
    fc = FlightComputer(build(Params, MANUAL))
    _, records = fly(fc, ToyConfig(), t_end_s=12.0, services={2.0: "arm", 5.0: "launch"})
    ev = events(records)
    assert ev["ARMED"] == pytest.approx(2.0)
    assert ev["IGNITER_FIRED"] == pytest.approx(5.0)
    assert ev["VALVE_OPENED"] == pytest.approx(5.3)
    assert "LAUNCH_DETECTED" in ev


def test_launch_refused_unless_armed() -> None:
    fc = _fc()
    ok, msg = fc.launch(1)
    assert not ok and "launch only when armed" in msg and "PAD" in msg
    assert fc.phase == Phase.PAD and not fc.igniter_fire


def test_arm_only_on_the_pad() -> None:
    fc = _fc()
    assert fc.arm(1) == (True, "armed")
    ok, msg = fc.arm(2)
    assert not ok and "arm only on the pad" in msg and "ARMED" in msg
    assert fc.disarm(3) == (True, "disarmed")
    assert fc.phase == Phase.PAD and not fc.armed
    ok, msg = fc.disarm(4)
    assert not ok and "disarm only when armed" in msg


def test_abort_refused_on_the_pad_accepted_in_ignition() -> None:
    fc = _fc()
    ok, msg = fc.abort(1)
    assert not ok and "nothing to abort" in msg
    fc.arm(2)
    ok, _ = fc.launch(3)
    assert ok and fc.phase == Phase.IGNITION and fc.igniter_fire
    ok, msg = fc.disarm(4)
    assert not ok and "use /fc/abort" in msg
    assert fc.abort(5) == (True, "abort commanded")
    out = fc.step(10_000_000, {})
    assert fc.phase == Phase.ABORT and fc.valve_position == 0.0 and not fc.igniter_fire
    names = [m["name"] for m in out[FC_EVENTS]]
    assert names[-1] == "ABORT"
    ok, msg = fc.abort(6)
    assert not ok and "already aborted" in msg
    ok, msg = fc.arm(7)
    assert not ok and "aborted" in msg


def test_service_effects_appear_at_the_next_step() -> None:
    fc = _fc()
    fc.arm(5_000_000)
    fc.launch(5_000_000)
    out = fc.step(10_000_000, {})
    assert [m["name"] for m in out[FC_EVENTS]] == ["ARMED", "LAUNCH_COMMANDED", "IGNITER_FIRED"]
    assert out[IGNITER_CMD] == [{"header": {"stamp": 10_000_000, "frame_id": ""}, "fire": True}]
    assert out[VALVE_CMD] == []  # opens after the 0.3 s delay
