"""Every /fc/events detail says what was detected, in words, and carries the figures.

The figures are the flight computer's own values at the step of the event: the same step's
/fc/state shows them (to the 6 digits a detail keeps), and each is on the right side of the
threshold its words name. The summary keeps each detail and the CLI prints its words.
"""

from __future__ import annotations

import pytest
from fc_toy_plant import ToyConfig, fly

from hybrid_sitl.cli.common import print_summary
from hybrid_sitl.components import flight_events as ev
from hybrid_sitl.components.flight_computer import FlightComputer, Params
from hybrid_sitl.params import build
from hybrid_sitl.summary.flight import summarize
from hybrid_sitl.summary.vehicle import parse_detail
from hybrid_sitl.topics import FC_EVENTS, FC_STATE

REL = 1e-5   # a figure keeps 6 significant digits


@pytest.fixture(scope="module")
def flight():
    fc = FlightComputer(Params())
    _, records = fly(fc, ToyConfig(), t_end_s=200.0, stop_when=lambda f, p: f.finished())
    events = {r.msg["name"]: r for r in records if r.topic == FC_EVENTS}
    states = {r.t_ns: r.msg for r in records if r.topic == FC_STATE}
    return fc.params, records, events, states


def _figures(record) -> dict[str, float]:
    return parse_detail(record.msg["detail"])


def test_every_detail_has_words_then_figures(flight) -> None:
    _, records, events, _ = flight
    assert len(events) >= 11
    for name, r in events.items():
        words = ev.detail_words(r.msg["detail"])
        assert words and "=" not in words, name
        figures = r.msg["detail"][len(words):].split()
        assert all("=" in f for f in figures), name
    assert [e["detail"] for e in summarize(records)["events"]] == [
        r.msg["detail"] for r in records if r.topic == FC_EVENTS]


def test_countdown_says_who_armed_and_launched(flight) -> None:
    _, _, events, _ = flight
    assert ev.detail_words(events["ARMED"].msg["detail"]) == "armed on the pad by the countdown"
    assert "by the countdown" in events["LAUNCH_COMMANDED"].msg["detail"]
    assert _figures(events["LAUNCH_COMMANDED"]) == {"valve_delay_s": 0.3}
    assert _figures(events["IGNITER_FIRED"]) == {"igniter_on_s": 2.0}
    assert _figures(events["VALVE_OPENED"]) == {"position": 1.0}


def test_ignition_and_lift_off_figures_pass_their_thresholds(flight) -> None:
    params, _, events, states = flight
    ign = _figures(events["IGNITION"])
    assert ign["threshold_pa"] == params.ignition.chamber_pressure_threshold_pa
    assert ign["chamber_pressure_pa"] > ign["threshold_pa"]
    lift = events["LAUNCH_DETECTED"]
    fig = _figures(lift)
    assert "axial specific force above 14 m/s^2 for 0.05 s" in lift.msg["detail"]
    assert fig["axial_accel_m_s2"] > params.ignition.launch_accel_m_s2
    assert fig["altitude_m"] == pytest.approx(states[lift.t_ns]["altitude_m"], rel=REL,
                                              abs=1e-6)


def test_burnout_names_the_pressure_fall_or_the_acceleration(flight) -> None:
    """The toy's chamber pressure and thrust stop together; whichever criterion held, the
    detail names it and its figures are below its threshold."""
    params, _, events, states = flight
    burnout = events["BURNOUT"]
    fig = _figures(burnout)
    assert fig["altitude_m"] == pytest.approx(states[burnout.t_ns]["altitude_m"], rel=REL)
    if burnout.msg["detail"].startswith("chamber pressure below 40% of its peak for 0.1 s"):
        assert fig["chamber_pressure_pa"] < (params.mission.burnout_pressure_fraction
                                             * fig["peak_chamber_pressure_pa"])
    else:
        assert burnout.msg["detail"].startswith("axial specific force below 2 m/s^2")
        assert fig["axial_accel_m_s2"] < params.mission.burnout_accel_m_s2


def test_recovery_figures(flight) -> None:
    params, _, events, states = flight
    apogee = events["APOGEE"]
    assert _figures(apogee)["altitude_m"] == pytest.approx(
        states[apogee.t_ns]["apogee_altitude_m"], rel=REL)
    drogue = _figures(events["DROGUE_DEPLOYED"])
    assert "drogue commanded at apogee" in events["DROGUE_DEPLOYED"].msg["detail"]
    assert drogue["vertical_velocity_m_s"] <= 0.0
    main = events["MAIN_DEPLOYED"]
    fig = _figures(main)
    assert fig["altitude_m"] <= params.recovery.main_altitude_m
    assert fig["vertical_velocity_m_s"] < 0.0
    assert fig["altitude_m"] == pytest.approx(states[main.t_ns]["altitude_m"], rel=REL)
    landed = _figures(events["LANDED"])
    assert abs(landed["baro_slope_m_s"]) < params.recovery.landed_speed_m_s


def test_static_fire_burnout_by_chamber_pressure() -> None:
    fc = FlightComputer(build(Params, {"mission": {"kind": "static_fire"}}))
    _, records = fly(fc, ToyConfig(on_stand=True, burn_s=4.0), t_end_s=12.0)
    burnout = next(r for r in records if r.topic == FC_EVENTS and r.msg["name"] == "BURNOUT")
    assert ev.detail_words(burnout.msg["detail"]) == (
        "chamber pressure below 40% of its peak for 0.1 s")
    fig = _figures(burnout)
    assert fig["chamber_pressure_pa"] < 0.4 * fig["peak_chamber_pressure_pa"]
    assert fig["peak_chamber_pressure_pa"] > 20e5


def test_service_calls_say_so() -> None:
    fc = FlightComputer(build(Params, {"countdown": {"manual": True}}))
    fc.step(0, {})
    assert fc.arm(1)[0] and fc.launch(2)[0]
    out = fc.step(5_000_000, {})[FC_EVENTS]
    assert [(m["name"], ev.detail_words(m["detail"])) for m in out] == [
        ("ARMED", "armed on the pad by /fc/arm"),
        ("LAUNCH_COMMANDED", "ignition sequence started by /fc/launch: igniter now, main "
                             "valve in 0.3 s"),
        ("IGNITER_FIRED", "igniter commanded on for 2 s")]


def test_detail_round_trip() -> None:
    detail = ev.event_detail("lift-off: estimated altitude above 10 m", altitude_m=10.25,
                             axial_accel_m_s2=-3.5e-7)
    assert detail == "lift-off: estimated altitude above 10 m altitude_m=10.25 " \
                     "axial_accel_m_s2=-3.5e-07"
    assert ev.detail_words(detail) == "lift-off: estimated altitude above 10 m"
    assert parse_detail(detail) == {"altitude_m": 10.25, "axial_accel_m_s2": -3.5e-7}
    assert ev.detail_words("t_s=1.5 altitude_m=3") == ""   # a truth event: figures only


def test_cli_prints_the_words(capsys) -> None:
    print_summary({"scenario": "x", "events": [
        {"name": "BURNOUT", "time_s": 16.14, "altitude_m": 1834.3,
         "detail": ev.event_detail("chamber pressure below 40% of its peak",
                                   chamber_pressure_pa=4e5)}]})
    out = capsys.readouterr().out
    line = next(ln for ln in out.splitlines() if "BURNOUT" in ln)
    assert line.split() == ["16.140", "s", "BURNOUT", "1834.3", "m", "chamber", "pressure",
                            "below", "40%", "of", "its", "peak"]
