"""nodes/convert.py and the lockstep's raw stamp reader: core dicts <-> rclpy messages, exactly.

Needs the built workspace (``source ros2_ws/install/setup.bash``): the message classes.
"""

from __future__ import annotations

import struct
from pathlib import Path

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.batch import run_batch
from hybrid_sitl.messages import canonical
from hybrid_sitl.params import load_yaml

rclpy_serialization = pytest.importorskip("rclpy.serialization")
convert = pytest.importorskip("hybrid_sitl.nodes.convert")
lockstep = pytest.importorskip("hybrid_sitl.nodes.lockstep")

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def samples() -> dict[str, dict]:
    """One recorded message per topic of a 3 s Phoenix-1A batch run (ignition included)."""
    out: dict[str, dict] = {}
    for rec in run_batch(load_yaml(REPO / "params" / "phoenix_1a_flight.yaml"),
                         t_end_s=3.0).records:
        if rec.topic not in out or rec.t_ns > 2_500_000_000:
            out[rec.topic] = rec.msg
    return out


def test_round_trip_is_exact_for_every_recorded_type(samples: dict[str, dict]) -> None:
    assert len(samples) >= 15
    for topic, msg in samples.items():
        typename = topics.topic(topic).type
        ros = convert.to_ros(typename, msg)
        assert type(ros).__name__ == typename.rsplit("/", 1)[1]
        back = convert.from_ros(ros)
        assert back == canonical(typename, msg), topic
        assert convert.to_ros(typename, back) == ros, topic


def test_time_fields_are_integer_nanoseconds() -> None:
    t_ns = 12 * 1_000_000_000 + 345_678_901
    ros = convert.to_ros("hybrid_msgs/msg/ValveCommand",
                         {"header": {"stamp": t_ns, "frame_id": "x"}, "position": 0.5})
    assert (ros.header.stamp.sec, ros.header.stamp.nanosec) == (12, 345_678_901)
    assert convert.from_ros(ros)["header"] == {"stamp": t_ns, "frame_id": "x"}
    clock = convert.to_ros("rosgraph_msgs/msg/Clock", {"clock": t_ns})
    assert convert.clock_ns(clock) == t_ns


def test_float32_and_arrays_come_back_as_python_values() -> None:
    ros = convert.to_ros("sensor_msgs/msg/Imu", {"linear_acceleration": {"x": 0.1}})
    back = convert.from_ros(ros)
    assert type(back["orientation_covariance"]) is list
    assert all(type(v) is float for v in back["orientation_covariance"])
    assert back["linear_acceleration"]["x"] == 0.1


def test_raw_stamp_reader_little_and_big_endian() -> None:
    t_ns = 271 * 1_000_000_000 + 970_000_000
    ros = convert.to_ros("sensor_msgs/msg/FluidPressure",
                         {"header": {"stamp": t_ns}, "fluid_pressure": 101325.0})
    data = rclpy_serialization.serialize_message(ros)
    assert data[1] == 1   # CDR_LE, as rclpy writes it
    assert lockstep.raw_stamp_ns(data) == t_ns
    big = b"\x00\x00\x00\x00" + struct.pack(">iI", 271, 970_000_000) + b"\x00" * 8
    assert lockstep.raw_stamp_ns(big) == t_ns
    negative = b"\x00\x01\x00\x00" + struct.pack("<iI", -2, 5)
    assert lockstep.raw_stamp_ns(negative) == -2 * 1_000_000_000 + 5
