"""summary.vehicle: figures from recorded messages, max q between samples."""

from __future__ import annotations

import math

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.record import Record
from hybrid_sitl.summary.vehicle import parse_detail, summarize
from hybrid_sitl.timebase import s_to_ns

STEP = 0.005


def _env(t: float, q: float, z: float, **kw) -> Record:
    msg = {"altitude_agl_m": z, "altitude_asl_m": 1400.0 + z, "dynamic_pressure_pa": q,
           "mach": kw.get("mach", 0.1), "static_margin_cal": kw.get("margin", 2.0),
           "acceleration_east_m_s2": 0.0, "acceleration_north_m_s2": 0.0,
           "acceleration_up_m_s2": kw.get("acc", 1.0)}
    return Record(topics.ENVIRONMENT, s_to_ns(t), msg)


def _event(t: float, name: str, detail: str) -> Record:
    return Record(topics.SIM_EVENTS, s_to_ns(t), {"header": {"stamp": s_to_ns(t)},
                                                  "name": name, "detail": detail})


def test_max_q_located_between_samples() -> None:
    """A parabolic q(t) peaking off the sample grid is recovered exactly; a Gaussian
    peak to a small fraction of a step; the altitude at max q by the same interpolation."""
    t_star, q_star = 30.0 + 0.37 * STEP, 35_000.0
    recs = []
    for k in range(int(60 / STEP)):
        t = k * STEP
        recs.append(_env(t, q_star - 500.0 * (t - t_star) ** 2, 100.0 * t))
    s = summarize(recs)
    assert s["max_q_time_s"] == pytest.approx(t_star, abs=1e-9)
    assert s["max_q_pa"] == pytest.approx(q_star, rel=1e-12)
    assert s["max_q_altitude_m"] == pytest.approx(100.0 * t_star, rel=1e-12)
    gauss = [_env(k * STEP, q_star * math.exp(-((k * STEP - t_star) / 3.0) ** 2), k * STEP)
             for k in range(int(60 / STEP))]
    s = summarize(gauss)
    assert abs(s["max_q_time_s"] - t_star) < 0.01 * STEP
    assert s["max_q_pa"] == pytest.approx(q_star, rel=1e-9)


def test_max_q_is_the_ascent_maximum() -> None:
    """A larger q after apogee (ballistic re-entry) does not count."""
    recs = [_env(0.0, 0.0, 0.0), _env(1.0, 10.0, 5.0), _env(2.0, 5.0, 8.0),
            _env(3.0, 0.0, 9.0), _env(4.0, 50.0, 4.0), _env(5.0, 60.0, 1.0)]
    recs.append(_event(3.0, "APOGEE", "t_s=3.0 altitude_m=9.0 speed_m_s=1.0"))
    s = summarize(recs)
    assert s["max_q_pa"] < 11.0
    assert s["apogee_m"] == 9.0
    assert s["launch_altitude_m"] == 1400.0


def test_events_become_figures() -> None:
    recs = [_env(0.0, 0.0, 0.0, margin=1.0), _env(1.0, 100.0, 50.0, margin=1.8),
            _env(2.0, 50.0, 60.0, margin=2.5), _env(3.0, 10.0, 61.0, margin=0.5)]
    recs += [
        _event(0.5, "RAIL_EXIT", "t_s=0.51 altitude_m=4.9 speed_m_s=25.5"),
        _event(1.5, "BURNOUT", "t_s=1.5 altitude_m=55.0 speed_m_s=120.0"),
        _event(2.6, "APOGEE", "t_s=2.6 altitude_m=61.5 speed_m_s=3.0"),
        _event(2.6, "DROGUE_DEPLOYED", "t_s=2.6 altitude_m=61.5 speed_m_s=3.0"),
        _event(9.0, "MAIN_DEPLOYED", "t_s=9.0 altitude_m=30.0 speed_m_s=20.0"),
        _event(20.0, "TOUCHDOWN", "t_s=19.99 altitude_m=0 speed_m_s=5.5 east_m=3 north_m=4 "
                                  "distance_m=5"),
    ]
    s = summarize(recs)
    assert s["rail_exit_speed_m_s"] == 25.5
    assert (s["thrust_end_time_s"], s["thrust_end_altitude_m"], s["thrust_end_speed_m_s"]) == (
        1.5, 55.0, 120.0)
    assert (s["touchdown_time_s"], s["touchdown_speed_m_s"], s["touchdown_distance_m"]) == (
        19.99, 5.5, 5.0)
    assert s["parachute_deployments"] == [{"stage": 1, "time_s": 2.6, "altitude_m": 61.5},
                                          {"stage": 2, "time_s": 9.0, "altitude_m": 30.0}]
    # margins between rail exit (0.51 s) and apogee (2.6 s): samples at 1 s and 2 s
    assert s["min_static_margin_cal"] == 1.8
    assert s["max_speed_m_s"] is None   # no odometry recorded
    assert parse_detail("a=1 b=x c=2.5") == {"a": 1.0, "c": 2.5}
