"""Fixtures of the bag tests: a message directory of our fixed types plus test types (every
field kind; the attitude controller's state as the report reads it), the library built from
it, and a recorded batch run of Phoenix-1A (first 20 s) made with the command line."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from bag_recording import record_flight

from hybrid_sitl.messages import TypeLibrary, default_library

REPO_MSGS = Path(__file__).resolve().parents[3] / "hybrid_msgs" / "msg"
FIXED = ("StepDone", "ValveCommand", "IgniterCommand", "RecoveryCommand", "FlightEvent")

# Every field kind the CDR layer handles; no unit comments needed for a test type.
ALL_KINDS_MSG = """\
# AllKinds: test type of the bag unit tests.
std_msgs/Header header
bool flag
byte raw
char letter
int8 i8
uint8 u8
int16 i16
uint16 u16
int32 i32
uint32 u32
int64 i64
uint64 u64
float32 f32
float64 f64
string text
string<=8 short_text
builtin_interfaces/Duration span
float64[3] fixed_f64
bool[2] fixed_bool
uint8[] bytes_seq
float32[<=4] bounded_f32
string[] words
string[2] pair
geometry_msgs/Vector3[] vectors
geometry_msgs/Vector3[2] vector_pair
builtin_interfaces/Time[] stamps
uint8 MODE_A=1
uint8 MODE_B=2
uint8 mode
float64 scale 2.5
string motto "a # b"  # default with a hash; this comment's apostrophe is no quote
int32[] seq [1, 2, 3]
bool on true
"""


# The fields the report's phase plane reads from /acs/state (per axis, radians).
ACS_STATE_MSG = """\
# AcsState: test stand-in for the attitude controller's state.
std_msgs/Header header
float64[] angle_error_rad      # [rad] attitude error per axis
float64[] rate_error_rad_s     # [rad/s] rate error per axis
"""

@pytest.fixture(scope="session")
def flight_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    bag = tmp_path_factory.mktemp("flight") / "phoenix"
    assert record_flight(bag) == 0
    return bag


@pytest.fixture(scope="session")
def msg_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("msgs")
    for name in FIXED:
        shutil.copy(REPO_MSGS / f"{name}.msg", out / f"{name}.msg")
    (out / "AllKinds.msg").write_text(ALL_KINDS_MSG)
    (out / "AcsState.msg").write_text(ACS_STATE_MSG)
    return out


@pytest.fixture(scope="session")
def library(msg_dir: Path) -> TypeLibrary:
    return default_library(msg_dir)
