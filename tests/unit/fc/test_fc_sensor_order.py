"""The FC takes its motion samples in stamp order, IMU before baro on equal stamps.

Each step may bring any number of /sensors/imu and /sensors/baro messages; the FC handles
them as a stable sort of both lists by (stamp, IMU first) would order them, whatever order
they arrive in (one IMU sample per step is the usual case and has its own short path).
"""

from __future__ import annotations

from fc_toy_plant import ToyConfig, fly

from hybrid_sitl.components.flight_computer import FlightComputer, Params
from hybrid_sitl.topics import BARO, FC_STATE, IMU


def _imu(stamp_ns: int, tag: str = "") -> dict:
    v = {"x": 0.0, "y": 0.0, "z": 0.0}
    return {"header": {"stamp": stamp_ns, "frame_id": tag}, "linear_acceleration": dict(v),
            "angular_velocity": dict(v)}


def _baro(stamp_ns: int, tag: str = "") -> dict:
    return {"header": {"stamp": stamp_ns, "frame_id": tag}, "fluid_pressure": 101_325.0}


def _spied() -> tuple[FlightComputer, list[tuple[str, int, str]]]:
    fc = FlightComputer(Params())
    calls: list[tuple[str, int, str]] = []

    def spy(kind: str):
        return lambda msg, *flags: calls.append((kind, msg["header"]["stamp"],
                                                 msg["header"]["frame_id"]))

    fc.estimator.on_imu = spy("imu")  # type: ignore[method-assign]
    fc.estimator.on_baro = spy("baro")  # type: ignore[method-assign]
    return fc, calls


def test_merge_in_stamp_order_imu_first_on_ties() -> None:
    fc, calls = _spied()
    fc.step(0, {IMU: [_imu(30), _imu(10), _imu(20, "a"), _imu(20, "b")],
                BARO: [_baro(20), _baro(5)]})
    assert calls == [("baro", 5, ""), ("imu", 10, ""), ("imu", 20, "a"), ("imu", 20, "b"),
                     ("baro", 20, ""), ("imu", 30, "")]


def test_single_kind_steps() -> None:
    fc, calls = _spied()
    fc.step(0, {IMU: [_imu(40)]})
    fc.step(1, {IMU: [_imu(60, "a"), _imu(50), _imu(60, "b")], BARO: []})
    fc.step(2, {BARO: [_baro(80), _baro(70)], IMU: []})
    fc.step(3, {})
    assert calls == [("imu", 40, ""), ("imu", 50, ""), ("imu", 60, "a"), ("imu", 60, "b"),
                     ("baro", 70, ""), ("baro", 80, "")]


def test_state_reports_the_estimator() -> None:
    """/fc/state carries the attitude and filter the FC holds (``q`` and ``kf``)."""
    fc = FlightComputer(Params())
    _, records = fly(fc, ToyConfig(), t_end_s=8.0)
    state = [r.msg for r in records if r.topic == FC_STATE][-1]
    q, kf = fc.q, fc.kf
    assert (state["attitude_w"], state["attitude_x"], state["attitude_y"],
            state["attitude_z"]) == (q.w, q.x, q.y, q.z)
    assert state["altitude_m"] == kf.altitude_m and state["altitude_m"] > 10.0
    assert state["altitude_sigma_m"] == kf.altitude_sigma_m
    assert state["vertical_velocity_m_s"] == kf.vertical_velocity_m_s
    assert state["accel_bias_m_s2"] == kf.accel_bias_m_s2
