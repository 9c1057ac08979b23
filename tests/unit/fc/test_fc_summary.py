"""summary/flight.py on hand-made records: interpolation of the true altitude."""

from __future__ import annotations

import pytest

from hybrid_sitl.engine.record import Record
from hybrid_sitl.summary import summarize as summarize_all
from hybrid_sitl.summary.flight import summarize
from hybrid_sitl.topics import FC_EVENTS, FC_STATE, ODOM


def _odom(t_ns: int, z: float) -> Record:
    return Record(ODOM, t_ns, {"header": {"stamp": t_ns, "frame_id": "world"},
                               "pose": {"pose": {"position": {"x": 0.0, "y": 0.0, "z": z}}}})


def _event(t_ns: int, name: str, detail: str = "") -> Record:
    return Record(FC_EVENTS, t_ns, {"header": {"stamp": t_ns, "frame_id": ""},
                                    "name": name, "detail": detail})


def _state(t_ns: int, phase: int, apogee: float) -> Record:
    return Record(FC_STATE, t_ns, {"header": {"stamp": t_ns, "frame_id": ""}, "phase": phase,
                                   "apogee_altitude_m": apogee})


def test_event_altitude_is_interpolated_truth() -> None:
    """Odom z = 100 t (1 s samples); events at 2.25 s and 7.5 s -> 225 m and 750 m;
    before the first sample and after the last: clamped."""
    recs = [_odom(int(t * 1e9), 100.0 * t) for t in range(1, 11)]
    recs += [_event(2_250_000_000, "LAUNCH_DETECTED"), _event(7_500_000_000, "APOGEE"),
             _event(500_000_000, "ARMED"), _event(12_000_000_000, "ABORT", "tilt 31 deg"),
             _state(12_000_000_000, 9, 812.5)]
    s = summarize(recs)
    alt = {e["name"]: e["altitude_m"] for e in s["events"]}
    assert alt["LAUNCH_DETECTED"] == pytest.approx(225.0)
    assert alt["APOGEE"] == pytest.approx(750.0)
    assert alt["ARMED"] == pytest.approx(100.0)
    assert alt["ABORT"] == pytest.approx(1000.0)
    assert [e["time_s"] for e in s["events"]] == [2.25, 7.5, 0.5, 12.0]
    assert s["fc_apogee_estimate_m"] == 812.5
    assert s["fc_final_phase"] == "ABORT" and s["fc_abort_reason"] == "tilt 31 deg"


def test_registered_in_the_run_summary() -> None:
    recs = [_event(1_000_000_000, "ARMED", "armed on the pad"), _state(1_000_000_000, 1, 0.0)]
    s = summarize_all(recs)
    assert s["events"] == [{"name": "ARMED", "time_s": 1.0, "altitude_m": 0.0,
                            "detail": "armed on the pad"}]
    assert s["fc_final_phase"] == "ARMED"
