"""The compiled CDR encoder against two independent serialisers, for every type of the
topic contract (``hybrid_sitl.topics``) and a test type with every field kind:

- rclpy's ``serialize_message`` of the same message built with
  ``hybrid_sitl.nodes.convert.to_ros`` (needs the built workspace: ``source
  ros2_ws/install/setup.bash``). Fast CDR leaves padding bytes uninitialised and rmw sizes
  the buffer by an estimate that can exceed the data (an empty float64 sequence costs the
  estimate its alignment), so rclpy's bytes are compared where they are defined: each
  message is serialised twice with the freed heap filled with 0xAA and then 0x55 first,
  and a byte that differs between the two was never written. Our bytes must equal every
  defined byte, hold 0 in every undefined one and end where rclpy's data ends;
- rosbags' ``serialize_cdr`` of the same message built from rosbags' own classes, byte for
  byte (rosbags zero-pads, as we do).

Values are random per field (lengths of strings and sequences too, so every alignment
case occurs), and rclpy's ``deserialize_message`` of our bytes gives the message back.
"""

from __future__ import annotations

import os
import pickle
import random
import string
import struct
import subprocess
import sys

import numpy as np
import pytest

from hybrid_sitl.io.cdr import _INT_RANGE, decode, encode
from hybrid_sitl.io.cdr_reference import rosbags_serialize
from hybrid_sitl.messages import (
    Field,
    TypeLibrary,
    canonical,
    constants,
    default_library,
    template,
)
from hybrid_sitl.topics import TOPICS

CONTRACT_TYPES = sorted({t.type for t in TOPICS.values()})
_INT_CHAR = {"byte": "B", "char": "B", "int8": "b", "uint8": "B", "int16": "h",
             "uint16": "H", "int32": "i", "uint32": "I", "int64": "q", "uint64": "Q"}


def random_value(lib: TypeLibrary, f: Field, rng: random.Random, element: bool = False) -> object:
    if f.container and not element:
        n = f.size if f.container == "array" else rng.randint(0, min(f.size or 4, 4))
        return [random_value(lib, f, rng, element=True) for _ in range(n)]
    if f.is_time:
        return rng.randrange(0, 2**31 * 10**9)
    if f.is_message:
        return random_msg(lib, f.element, rng)
    if f.element == "string":
        n = rng.randint(0, f.string_bound or 9)
        text = "".join(rng.choice(string.ascii_letters) for _ in range(n))
        return text + ("é" if n and rng.random() < 0.3 and not f.string_bound else "")
    if f.element == "bool":
        return rng.random() < 0.5
    if f.element == "float64":
        return rng.uniform(-1e6, 1e6)
    if f.element == "float32":
        return float(np.float32(rng.uniform(-1e3, 1e3)))
    lo, hi = _INT_RANGE[_INT_CHAR[f.element]]
    return rng.randint(lo, hi)


def random_msg(lib: TypeLibrary, typ: str, rng: random.Random) -> dict:
    return {f.name: random_value(lib, f, rng) for f in lib.fields(typ)}


@pytest.mark.parametrize("typ", CONTRACT_TYPES)
def test_contract_types_match_rosbags_serializer(typ: str) -> None:
    lib = default_library()
    rng = random.Random(typ)
    for _ in range(25):
        msg = random_msg(lib, typ, rng)
        ours = encode(typ, msg, lib)
        theirs = rosbags_serialize(lib, typ, msg)
        assert ours == theirs
        assert decode(typ, ours, lib) == canonical(typ, msg)


def test_all_kinds_match_rosbags_serializer(library: TypeLibrary) -> None:
    rng = random.Random(11)
    typ = "hybrid_msgs/msg/AllKinds"
    for _ in range(200):
        msg = random_msg(library, typ, rng)
        ours = encode(typ, msg, library)
        assert ours == rosbags_serialize(library, typ, msg)
        assert decode(typ, ours, library) == msg


CHILD = """
import pickle, sys
from rclpy.serialization import serialize_message
from hybrid_sitl.nodes.convert import to_ros
cases = pickle.loads(sys.stdin.buffer.read())
sys.stdout.buffer.write(pickle.dumps([serialize_message(to_ros(t, m)) for t, m in cases]))
"""


def rclpy_serialized(cases: list[tuple[str, dict]], fill: int) -> list[bytes]:
    """rclpy's bytes of each (type, dict), in a process whose malloc hands out memory
    filled with ``fill ^ 0xFF`` (glibc MALLOC_PERTURB_, thread cache off so that every
    allocation goes through the filling path)."""
    env = dict(os.environ, MALLOC_PERTURB_=str(fill),
               GLIBC_TUNABLES="glibc.malloc.tcache_count=0")
    proc = subprocess.run([sys.executable, "-c", CHILD], input=pickle.dumps(cases),
                          capture_output=True, env=env, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr.decode()
    return pickle.loads(proc.stdout)


@pytest.fixture(scope="module")
def rclpy_cases() -> list[tuple[str, dict, bytes, list[bool]]]:
    """(type, dict, rclpy bytes, defined per byte): bytes that differ between two
    perturbed runs were never written by Fast CDR."""
    pytest.importorskip("rclpy", reason="rclpy is not installed")
    convert = pytest.importorskip("hybrid_sitl.nodes.convert")
    try:
        for typ in CONTRACT_TYPES:
            convert.message_class(typ)
    except ImportError as exc:
        pytest.skip(f"message package not built/sourced ({exc}): source "
                    "ros2_ws/install/setup.bash")
    lib = default_library()
    cases = []
    for typ in CONTRACT_TYPES:
        rng = random.Random(f"rclpy {typ}")
        cases += [(typ, random_msg(lib, typ, rng)) for _ in range(15)]
    a, b = rclpy_serialized(cases, 0x55), rclpy_serialized(cases, 0xAA)
    out = []
    for (typ, msg), x, y in zip(cases, a, b, strict=True):
        assert len(x) == len(y)
        out.append((typ, msg, x, [p == q for p, q in zip(x, y, strict=True)]))
    return out


@pytest.mark.parametrize("typ", CONTRACT_TYPES)
def test_contract_types_match_rclpy(typ: str, rclpy_cases: list) -> None:
    from rclpy.serialization import deserialize_message

    from hybrid_sitl.nodes.convert import from_ros, message_class
    undefined_seen = 0
    for case_typ, msg, theirs, defined in rclpy_cases:
        if case_typ != typ:
            continue
        ours = encode(typ, msg)
        assert len(theirs) >= len(ours)
        assert not any(defined[len(ours):]), "rclpy wrote data beyond our end"
        for i, byte in enumerate(ours):
            if defined[i]:
                assert byte == theirs[i], f"byte {i} of {len(ours)}"
            else:
                assert byte == 0, f"padding byte {i} not zero"
                undefined_seen += 1
        assert from_ros(deserialize_message(ours, message_class(typ))) == canonical(typ, msg)
    if typ.endswith(("/Odometry", "/StepDone", "/ThrusterState")):
        assert undefined_seen > 0  # the perturbed heap did reveal padding: the check has teeth


def test_clock_layout_by_hand() -> None:
    """builtin_interfaces/Time is int32 sec + uint32 nanosec after the 4-byte header."""
    assert encode("rosgraph_msgs/msg/Clock", {"clock": 3_000_000_007}) == \
        b"\x00\x01\x00\x00" + struct.pack("<iI", 3, 7)


@pytest.mark.parametrize("typ", CONTRACT_TYPES)
def test_schema_defaults_and_constants_match_rclpy(typ: str) -> None:
    """The one schema source against rosidl's generated classes: a default-constructed
    rclpy message is ``canonical(typ, {})`` (the written defaults: Quaternion w = 1,
    NavSatStatus status = -2), and every constant has rclpy's value."""
    pytest.importorskip("rclpy", reason="rclpy is not installed")
    convert = pytest.importorskip("hybrid_sitl.nodes.convert")
    try:
        cls = convert.message_class(typ)
    except ImportError as exc:
        pytest.skip(f"message package not built/sourced ({exc})")
    assert convert.from_ros(cls()) == canonical(typ, {}) == template(typ)
    for name, value in constants(typ).items():
        assert getattr(cls, name) == value and type(getattr(cls, name)) is type(value), name


def test_recovery_stages_come_from_the_schema() -> None:
    assert constants("hybrid_msgs/msg/RecoveryCommand") == {"DROGUE": 1, "MAIN": 2}
    assert template("sensor_msgs/msg/Imu")["orientation"]["w"] == 1.0
