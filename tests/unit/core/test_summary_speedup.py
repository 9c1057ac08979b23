"""hybrid_sitl.summary after its single-pass rewrite: the records are grouped by topic once
and handed to every area; each area gives the same figures with or without the grouping,
on interleaved topics, unsorted odometry, missing fields and integer-valued messages."""

from __future__ import annotations

import math

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.record import Record
from hybrid_sitl.summary import (
    column,
    flight,
    float_column,
    group_by_topic,
    messages,
    propulsion,
    summarize,
    times_s,
    topic_records,
    vehicle,
)
from hybrid_sitl.timebase import ns_to_s

STEP_NS = 5_000_000


def _records() -> list[Record]:
    """A small flight: motor, feed, environment, odometry, FC and vehicle events, clock and
    step-done noise in between; some values are ints, one odom sample is out of order."""
    recs: list[Record] = []
    for k in range(400):
        t_ns = k * STEP_NS
        t = ns_to_s(t_ns)
        thrust = max(0.0, 1000.0 - 300.0 * abs(t - 0.7)) if t < 1.5 else 0
        z = 60.0 * t - 4.9 * t * t
        recs.append(Record(topics.CLOCK_TOPIC, t_ns, {"clock": t_ns}))
        motor = {"thrust_n": thrust, "chamber_pressure_pa": 2e3 * thrust + 101325,
                 "fuel_burned_kg": 0.001 * k}
        if k == 7:
            del motor["chamber_pressure_pa"]
        recs.append(Record(topics.MOTOR_STATE, t_ns, motor))
        recs.append(Record(topics.FEED_STATE, t_ns, {
            "phase": 1 if t < 1.2 else 2, "oxidiser_mass_flow_kg_s": 0.5 if k else 0}))
        recs.append(Record(topics.ENVIRONMENT, t_ns, {
            "altitude_agl_m": z, "altitude_asl_m": 100 + z,
            "dynamic_pressure_pa": 0.6 * (60.0 - 9.8 * t) ** 2, "mach": abs(60 - 9.8 * t) / 340,
            "static_margin_cal": 2 if k % 50 else math.nan, "acceleration_east_m_s2": 0,
            "acceleration_north_m_s2": 1, "acceleration_up_m_s2": -9.8 + (k < 100)}))
        stamp = t_ns if k != 200 else t_ns + 3 * STEP_NS        # one sample out of order
        recs.append(Record(topics.ODOM, t_ns, {
            "header": {"stamp": stamp, "frame_id": "world"},
            "pose": {"pose": {"position": {"x": 0.0, "y": 0.0, "z": z}}},
            "twist": {"twist": {"linear": {"x": 1, "y": 0.5, "z": 60.0 - 9.8 * t}}}}))
        recs.append(Record(topics.FC_STATE, t_ns, {"phase": 4 if t > 1.0 else 3,
                                                   "apogee_altitude_m": 183.0}))
        recs.append(Record(topics.STEP_DONE, t_ns, {"node": "/x", "step": k}))
    recs += [
        Record(topics.FC_EVENTS, 900_000_000, {"header": {"stamp": 890_000_000},
                                               "name": "LAUNCH_DETECTED", "detail": ""}),
        Record(topics.FC_EVENTS, 1_900_000_000, {"name": "APOGEE", "detail": ""}),
        Record(topics.FC_EVENTS, 1_950_000_000, {"name": "ABORT", "detail": "test"}),
        Record(topics.SIM_EVENTS, 100_000_000, {"name": "RAIL_EXIT",
                                                "detail": "t_s=0.1 speed_m_s=20"}),
        Record(topics.SIM_EVENTS, 1_500_000_000, {"name": "DROGUE_DEPLOYED",
                                                  "detail": "t_s=1.5 altitude_m=80"}),
    ]
    return recs


def test_group_by_topic_keeps_the_recorded_order():
    recs = _records()
    groups = group_by_topic(recs)
    assert set(groups) == {r.topic for r in recs}
    for topic, group in groups.items():
        assert group == [r for r in recs if r.topic == topic]
        assert topic_records(recs, groups, topic) is group
        assert topic_records(recs, None, topic) == group
    assert topic_records(recs, groups, "/nothing") == ()


def test_column_helpers():
    recs = group_by_topic(_records())[topics.ODOM][:3]
    msgs = messages(recs)
    assert msgs == [r.msg for r in recs]
    assert times_s(recs) == [ns_to_s(r.t_ns) for r in recs]
    assert column(msgs, "twist", "twist", "linear", "x") == [1, 1, 1]
    xs = float_column(msgs, "twist", "twist", "linear", "x")
    assert xs == [1.0, 1.0, 1.0] and all(type(x) is float for x in xs)
    assert float_column([], "a") == [] and column([], "a", "b") == []


@pytest.mark.parametrize("area", [propulsion, vehicle, flight])
def test_areas_equal_with_and_without_the_grouping(area):
    recs = _records()
    assert area.summarize(recs, group_by_topic(recs)) == area.summarize(recs)


def test_run_summary_merges_the_areas():
    recs = _records()
    s = summarize(recs, engine="batch", seed=3)
    assert s["engine"] == "batch" and s["seed"] == 3
    for area in (propulsion, vehicle, flight):
        for key, value in area.summarize(recs).items():
            if isinstance(value, float) and math.isnan(value):
                assert s[key] is None
            else:
                assert s[key] == value, key
    assert s["peak_chamber_pressure_pa"] == 2e3 * 1000.0 + 101325
    assert s["liquid_depletion_time_s"] == pytest.approx(1.2)
    assert s["max_speed_m_s"] == pytest.approx(math.sqrt(1.25 + 3600.0))
    assert s["max_acceleration_m_s2"] == pytest.approx(math.sqrt(1 + 9.8 ** 2))
    assert type(s["max_acceleration_m_s2"]) is float and type(s["max_mach"]) is float
    assert s["min_static_margin_cal"] == 2.0
    assert s["parachute_deployments"] == [{"stage": 1, "time_s": 1.5, "altitude_m": 80.0}]
    assert [e["name"] for e in s["events"]] == ["LAUNCH_DETECTED", "APOGEE", "ABORT"]
    assert s["fc_abort_reason"] == "test" and s["fc_apogee_estimate_m"] == 183.0


def test_empty_run():
    s = summarize([])
    assert s["events"] == [] and s["peak_thrust_n"] == 0.0
    assert s["liquid_depletion_time_s"] is None
