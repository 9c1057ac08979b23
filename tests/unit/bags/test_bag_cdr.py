"""Core dict <-> CDR: exact round trips, defaults, the Header/Time convention, errors."""

from __future__ import annotations

import struct
import sys
from pathlib import Path

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from hybrid_sitl.io.cdr import CdrError, decode, default_msg, encode

LE_HEADER = b"\x00\x01\x00\x00"  # CDR little-endian encapsulation


def full_all_kinds() -> dict:
    return {
        "header": {"stamp": 12_345_678_901, "frame_id": "base_link"},
        "flag": True, "raw": 255, "letter": 65, "i8": -128, "u8": 255,
        "i16": -32768, "u16": 65535, "i32": -2**31, "u32": 2**32 - 1,
        "i64": -2**63, "u64": 2**64 - 1, "f32": 0.15625, "f64": -1.0e-300,
        "text": "Überschall ✓", "short_text": "8 chars!", "span": -1_500_000_000,
        "fixed_f64": [1.0, -2.5, 3.0e8], "fixed_bool": [True, False],
        "bytes_seq": [0, 1, 254, 255], "bounded_f32": [0.5, -0.25],
        "words": ["a", "", "ccc"], "pair": ["x", "y"],
        "vectors": [{"x": 1.0, "y": 2.0, "z": 3.0}],
        "vector_pair": [{"x": 0.0, "y": 0.0, "z": 1.0}, {"x": 4.0, "y": 5.0, "z": 6.0}],
        "stamps": [0, 999_999_999, 1_000_000_000], "mode": 2, "scale": 7.0,
        "motto": "", "seq": [-5], "on": False,
    }


def test_clock_bytes_are_sec_nanosec() -> None:
    """builtin_interfaces/Time is int32 sec + uint32 nanosec after the 4-byte header."""
    data = encode("rosgraph_msgs/msg/Clock", {"clock": 1_500_000_001})
    assert data == LE_HEADER + struct.pack("<iI", 1, 500_000_001)
    assert decode("rosgraph_msgs/msg/Clock", data) == {"clock": 1_500_000_001}


def test_all_kinds_round_trip_is_exact(library) -> None:
    msg = full_all_kinds()
    data = encode("hybrid_msgs/msg/AllKinds", msg, library)
    back = decode("hybrid_msgs/msg/AllKinds", data, library)
    assert back == msg
    assert encode("hybrid_msgs/msg/AllKinds", back, library) == data
    assert type(back["f64"]) is float and type(back["u64"]) is int
    assert type(back["fixed_bool"][0]) is bool


def test_negative_duration_uses_floor_division(library) -> None:
    """-1.5 s is {sec: -2, nanosec: 5e8} (builtin_interfaces/Time comment)."""
    msg = {"span": -1_500_000_000}
    back = decode("hybrid_msgs/msg/AllKinds", encode("hybrid_msgs/msg/AllKinds", msg, library),
                  library)
    assert back["span"] == -1_500_000_000
    store = library.typestore
    obj = store.deserialize_cdr(encode("hybrid_msgs/msg/AllKinds", msg, library),
                                "hybrid_msgs/msg/AllKinds")
    assert (obj.span.sec, obj.span.nanosec) == (-2, 500_000_000)


def test_sparse_dict_gets_defaults(library) -> None:
    d = default_msg("hybrid_msgs/msg/AllKinds", library)
    assert d["header"] == {"stamp": 0, "frame_id": ""}
    assert d["fixed_f64"] == [0.0, 0.0, 0.0] and d["fixed_bool"] == [False, False]
    assert d["pair"] == ["", ""] and d["words"] == [] and d["vectors"] == []
    assert d["vector_pair"] == [{"x": 0.0, "y": 0.0, "z": 0.0}] * 2
    assert d["scale"] == 2.5          # defaults written in the .msg
    assert (d["motto"], d["seq"], d["on"]) == ("a # b", [1, 2, 3], True)
    assert d["mode"] == 0 and d["text"] == "" and d["flag"] is False
    assert decode("hybrid_msgs/msg/AllKinds", encode("hybrid_msgs/msg/AllKinds", {}, library),
                  library) == d


def test_quaternion_default_is_identity() -> None:
    """geometry_msgs/Quaternion.msg writes ``float64 w 1``."""
    if not (Path(sys.prefix) / "share/geometry_msgs/msg/Quaternion.msg").is_file():
        pytest.skip("no installed .msg text: rosbags' generated text has no defaults")
    assert default_msg("sensor_msgs/msg/Imu")["orientation"] == {
        "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}


def test_matches_rosbags_built_message() -> None:
    """Independent construction with rosbags' own classes gives the same bytes."""
    store = get_typestore(Stores.ROS2_JAZZY)
    T = store.types
    odom = T["nav_msgs/msg/Odometry"](
        header=T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](3, 250_000_000),
                                        frame_id="world"),
        child_frame_id="base_link",
        pose=T["geometry_msgs/msg/PoseWithCovariance"](
            pose=T["geometry_msgs/msg/Pose"](
                position=T["geometry_msgs/msg/Point"](1.0, 2.0, 3.0),
                orientation=T["geometry_msgs/msg/Quaternion"](0.0, 0.0, 0.0, 1.0)),
            covariance=np.arange(36, dtype=np.float64)),
        twist=T["geometry_msgs/msg/TwistWithCovariance"](
            twist=T["geometry_msgs/msg/Twist"](
                linear=T["geometry_msgs/msg/Vector3"](0.0, 0.0, 9.5),
                angular=T["geometry_msgs/msg/Vector3"](0.0, 0.0, 0.0)),
            covariance=np.zeros(36)))
    expected = bytes(store.serialize_cdr(odom, "nav_msgs/msg/Odometry"))
    ours = encode("nav_msgs/msg/Odometry", {
        "header": {"stamp": 3_250_000_000, "frame_id": "world"},
        "child_frame_id": "base_link",
        "pose": {"pose": {"position": {"x": 1.0, "y": 2.0, "z": 3.0},
                          "orientation": {"w": 1.0}},
                 "covariance": [float(i) for i in range(36)]},
        "twist": {"twist": {"linear": {"z": 9.5}}}})
    assert ours == expected


@pytest.mark.parametrize(("msg", "match"), [
    ({"no_such_field": 1}, "no field no_such_field"),
    ({"fixed_f64": [1.0, 2.0]}, "fixed array of 3"),
    ({"bounded_f32": [0.0] * 5}, "at most 4"),
    ({"header": {"stamp": 1.5}}, "integer of nanoseconds"),
    ({"header": 3}, "must be a mapping"),
    ({"bytes_seq": [256]}, "bytes_seq"),
    ({"u32": -1}, r"AllKinds.u32: uint32 must be an integer in \[0, 4294967295\], got -1"),
    ({"i8": 1.5}, r"AllKinds.i8: int8 must be an integer"),
    ({"f32": 1e39}, "cannot serialise"),
    ({"short_text": "nine char"}, "short_text: string of at most 8"),
    ({"vectors": [{"x": 1.0, "w": 2.0}]}, r"vectors\[0\]: geometry_msgs/msg/Vector3 has no fi"),
    ({"words": "abc"}, "words: expected a list"),
])
def test_bad_dicts_are_rejected(library, msg: dict, match: str) -> None:
    with pytest.raises(CdrError, match=match):
        encode("hybrid_msgs/msg/AllKinds", msg, library)


def test_bad_bytes_and_unknown_type(library) -> None:
    data = encode("hybrid_msgs/msg/AllKinds", full_all_kinds(), library)
    with pytest.raises(CdrError, match="cannot deserialise"):
        decode("hybrid_msgs/msg/AllKinds", data[:40], library)
    with pytest.raises(CdrError, match="unknown message type"):
        encode("hybrid_msgs/msg/Nope", {}, library)
