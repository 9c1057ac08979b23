"""The ACS summary figures (summary/acs.py) on records with known answers."""

from __future__ import annotations

import math

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.record import Record
from hybrid_sitl.models.frames import quaternion_from_euler
from hybrid_sitl.summary import acs, summarize

DT_NS = 1_000_000
DEG = math.pi / 180.0


def thruster_records(n_steps: int, on_spans: list[tuple[int, int]], thrust_n: float,
                     tail_s: float) -> list[Record]:
    """One thruster on over each [start, stop) step span, an exponential tail after."""
    out = []
    for k in range(n_steps):
        on = any(a <= k < b for a, b in on_spans)
        thrust = 0.0
        if on:
            thrust = thrust_n
        else:
            ends = [b for a, b in on_spans if b <= k]
            if ends:
                thrust = thrust_n * math.exp(-(k - max(ends) + 1) * 1e-3 / tail_s)
        out.append(Record(topics.THRUSTER_STATE, k * DT_NS, {
            "header": {"stamp": k * DT_NS, "frame_id": "base_link"}, "on": [on, False],
            "thrust_n": [thrust, 0.0], "chamber_pressure_pa": [0.0, 0.0],
            "mass_flow_kg_s": [thrust * 1e-3, 0.0]}))
    return out


def state(k: int, t_min_s: float = 1.0) -> Record:
    return Record(topics.ACS_STATE, k * DT_NS, {
        "header": {"stamp": k * DT_NS, "frame_id": "base_link"}, "min_activation_time_s": t_min_s,
        "axis_enabled": [False, True, True], "target_bank_rad": 0.0,
        "target_elevation_rad": 0.0, "target_azimuth_rad": 90 * DEG})


def odom(k: int, elevation_deg: float, azimuth_deg: float) -> Record:
    q = quaternion_from_euler(0.0, elevation_deg * DEG, azimuth_deg * DEG)
    return Record(topics.ODOM, k * DT_NS, {
        "header": {"stamp": k * DT_NS, "frame_id": "world"},
        "pose": {"pose": {"orientation": dict(zip("wxyz", q, strict=True))}}})


def test_burns_impulse_bit_and_propellant() -> None:
    """Two burns of one thruster at 2 N, 1.0 s and 3.0 s, each with a 5 ms exponential tail:
    2 burns; J = 2 N x 1 s + the tail (sum of the held samples), from either burn (the long
    one counted over its first t_min only); propellant = the held flow, summed."""
    n = 8000
    recs = thruster_records(n, [(100, 1100), (3000, 6000)], 2.0, 0.005)
    fig = acs.summarize(recs + [state(0)])
    tail = sum(2.0 * math.exp(-j * 1e-3 / 0.005) for j in range(1, 1901))
    assert fig["acs_burns"] == 2
    assert fig["min_impulse_bit_n_s"] == pytest.approx((2.0 * 1000 + tail) * 1e-3, rel=1e-9)
    total = sum(r.msg["thrust_n"][0] for r in recs[:-1]) * 1e-3   # the last sample holds 0 s
    assert fig["acs_propellant_used_kg"] == pytest.approx(total * 1e-3, rel=1e-9)
    # without the controller's t_min every burn counts whole: the short one is the bit
    assert acs.summarize(recs)["min_impulse_bit_n_s"] == pytest.approx(
        fig["min_impulse_bit_n_s"], rel=1e-9)
    assert acs.summarize(thruster_records(n, [(100, 3100)], 2.0, 0.005))[
        "min_impulse_bit_n_s"] == pytest.approx((2.0 * 3000 + tail) * 1e-3, rel=1e-3)


def test_a_burn_still_on_at_the_end_does_not_count() -> None:
    fig = acs.summarize(thruster_records(2000, [(1500, 2000)], 2.0, 0.005) + [state(0)])
    assert fig["acs_burns"] == 1 and fig["min_impulse_bit_n_s"] is None


def test_deviation_and_final_window() -> None:
    """Nose 4 deg up at 10 s, 1.5 deg off in azimuth over the last 20 s of 60 s."""
    recs = [state(0)]
    for k in range(0, 60001, 100):
        t = k * 1e-3
        el = 4.0 if t == 10.0 else 0.0
        az = 90.0 + (1.5 if t >= 40.0 else 0.0)
        recs.append(odom(k, el, az))
    recs += thruster_records(3, [], 0.0, 0.005)
    fig = acs.summarize(recs)
    assert fig["max_attitude_deviation_deg"] == pytest.approx(4.0, abs=1e-9)
    assert fig["final_window_max_error_deg"] == pytest.approx(1.5, abs=1e-9)


def test_flights_without_thrusters_have_no_acs_figures() -> None:
    recs = [Record(topics.THRUSTER_STATE, 0, {"header": {"stamp": 0, "frame_id": ""},
                                              "on": [], "thrust_n": [],
                                              "chamber_pressure_pa": [],
                                              "mass_flow_kg_s": []})]
    out = summarize(recs)
    assert all(out[k] is None for k in acs.KEYS)
