"""summary.propulsion on synthetic records with known answers."""

from __future__ import annotations

import math

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.record import Record
from hybrid_sitl.summary.propulsion import summarize


def _records():
    recs = []
    for k in range(0, 1001):                     # 0 .. 10 s at 100 Hz
        t = k * 0.01
        if t <= 2.0:
            thrust = 1000.0 * t
        else:
            thrust = 2000.0 if t <= 8.0 else max(0.0, 2000.0 - 1000.0 * (t - 8.0))
        recs.append(Record(topics.MOTOR_STATE, round(t * 1e9),
                           {"thrust_n": thrust, "chamber_pressure_pa": 10.0 * thrust,
                            "fuel_burned_kg": 0.1 * t}))
        phase = 1 if t < 7.0 else 2
        recs.append(Record(topics.FEED_STATE, round(t * 1e9),
                           {"phase": phase, "oxidiser_mass_flow_kg_s": 1.0 if t > 0 else 0.0}))
    return recs


def test_known_answers():
    s = summarize(_records())
    assert s["peak_thrust_n"] == pytest.approx(2000.0)
    assert s["peak_thrust_time_s"] == pytest.approx(2.0)
    assert s["peak_chamber_pressure_pa"] == pytest.approx(20000.0)
    # trapezoid of the piecewise-linear curve is exact: 2000 + 12000 + 2000
    assert s["total_impulse_n_s"] == pytest.approx(16000.0, rel=1e-9)
    # above 100 N: from t = 0.11 s (first sample > 100) to t = 9.89 s
    assert s["burn_time_s"] == pytest.approx(9.89 - 0.11, abs=1e-9)
    assert s["liquid_depletion_time_s"] == pytest.approx(7.0)
    assert s["oxidiser_expelled_kg"] == pytest.approx(10.0, rel=1e-9)
    assert s["fuel_burned_kg"] == pytest.approx(1.0)


def test_expelled_field_wins_and_empty_run():
    recs = _records() + [Record(topics.FEED_STATE, 10_010_000_000,
                                {"phase": 3, "n2o_expelled_kg": 9.5})]
    assert summarize(recs)["oxidiser_expelled_kg"] == 9.5
    empty = summarize([])
    assert empty["peak_thrust_n"] == 0.0 and empty["burn_time_s"] == 0.0
    assert math.isnan(empty["liquid_depletion_time_s"])
