"""Message definitions a bag embeds: the rosbag2 ``ros2msg`` schema text, RIHS01 hashes, the
.msg lookup of the one schema source (``hybrid_sitl.messages``)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from hybrid_sitl import messages
from hybrid_sitl.io.bags.definitions import (
    SEPARATOR,
    definition,
    library_from_schemas,
    msg_dependencies,
    split_schema,
)
from hybrid_sitl.messages import MsgDefError, default_library, hybrid_msg_dir, normalize_type

SHARE = Path(sys.prefix) / "share"


def installed(type_name: str, ext: str) -> Path | None:
    pkg, _, typ = type_name.split("/")
    path = SHARE / pkg / "msg" / f"{typ}.{ext}"
    return path if path.is_file() else None


def headers(text: str) -> list[str]:
    return [line[5:] for line in text.splitlines() if line.startswith("MSG: ")]


def test_dependencies_follow_rosbag2_regex() -> None:
    text = ("# Foo bar is a comment\nHeader header\nfoo_msgs/Bar[3] bars\nuint8 X=1\n"
            "string<=4 s\n  geometry_msgs/Vector3   v # trailing\nfloat64[] values\n")
    assert msg_dependencies(text, "pkg") == {"pkg/Header", "foo_msgs/Bar",
                                             "geometry_msgs/Vector3"}


def test_odometry_schema_is_depth_first_sorted_and_unique(library) -> None:
    """rosbag2 get_full_text: dependencies of each type sorted by name, depth first, each
    once. Expected order worked out by hand from the nav_msgs/geometry_msgs .msg files."""
    text = definition(library, "nav_msgs/msg/Odometry").text
    assert headers(text) == [
        "geometry_msgs/PoseWithCovariance", "geometry_msgs/Pose", "geometry_msgs/Point",
        "geometry_msgs/Quaternion", "geometry_msgs/TwistWithCovariance",
        "geometry_msgs/Twist", "geometry_msgs/Vector3", "std_msgs/Header",
        "builtin_interfaces/Time"]
    assert text.count(SEPARATOR + "\n") == 9
    assert text.count("\n" + SEPARATOR + "\nMSG: ") == 9  # a newline before every delimiter


def test_installed_text_is_embedded_verbatim(library) -> None:
    odom, time_ = installed("nav_msgs/msg/Odometry", "msg"), installed(
        "builtin_interfaces/msg/Time", "msg")
    if odom is None or time_ is None:
        pytest.skip("no installed ROS share/ with .msg files")
    text = definition(library, "nav_msgs/msg/Odometry").text
    assert text.startswith(odom.read_text() + "\n" + SEPARATOR + "\n")
    assert text.endswith("MSG: builtin_interfaces/Time\n" + time_.read_text())


def test_our_type_schema(library, msg_dir: Path) -> None:
    d = definition(library, "hybrid_msgs/msg/RecoveryCommand")
    own = (msg_dir / "RecoveryCommand.msg").read_text()
    assert d.encoding == "ros2msg"
    assert d.text.startswith(own + "\n" + SEPARATOR + "\nMSG: std_msgs/Header\n")
    assert headers(d.text) == ["std_msgs/Header", "builtin_interfaces/Time"]
    assert d.type_hash.startswith("RIHS01_") and len(d.type_hash) == 7 + 64


@pytest.mark.parametrize("type_name", [
    "nav_msgs/msg/Odometry", "sensor_msgs/msg/Imu", "rosgraph_msgs/msg/Clock",
    "sensor_msgs/msg/FluidPressure", "sensor_msgs/msg/NavSatFix", "std_msgs/msg/Header"])
def test_rihs01_matches_rosidl_generated_hash(library, type_name: str) -> None:
    """Cross-check: rosbags' RIHS01 against the hash rosidl wrote into the installed .json."""
    path = installed(type_name, "json")
    if path is None:
        pytest.skip("no installed ROS share/ with type description .json files")
    entries = json.loads(path.read_text())["type_hashes"]
    hashes = {h["type_name"]: h["hash_string"] for h in entries}
    assert definition(library, type_name).type_hash == hashes[type_name]


def test_split_schema_inverts_full_text(library, msg_dir: Path) -> None:
    d = definition(library, "hybrid_msgs/msg/StepDone")
    parts = split_schema(d.type_name, d.text)
    assert list(parts) == ["hybrid_msgs/msg/StepDone", "std_msgs/msg/Header",
                           "builtin_interfaces/msg/Time"]
    assert parts["hybrid_msgs/msg/StepDone"] == (msg_dir / "StepDone.msg").read_text() + "\n"


def test_library_from_embedded_schemas_alone(library) -> None:
    names = ["hybrid_msgs/msg/RecoveryCommand", "nav_msgs/msg/Odometry",
             "hybrid_msgs/msg/AllKinds"]
    embedded = library_from_schemas((n, definition(library, n).text) for n in names)
    for n in names:
        assert embedded.typestore.fielddefs[n] == library.typestore.fielddefs[n]
        assert embedded.typestore.hash_rihs01(n) == definition(library, n).type_hash
    assert not embedded.knows("sensor_msgs/msg/Imu")  # nothing but what was embedded


def test_lookup_order(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(messages.MSG_DIR_ENV, raising=False)
    assert hybrid_msg_dir() == Path(messages.__file__).resolve().parents[2] / "hybrid_msgs" / "msg"
    monkeypatch.setenv(messages.MSG_DIR_ENV, str(tmp_path))
    assert hybrid_msg_dir() == tmp_path
    assert hybrid_msg_dir(tmp_path / "x") == tmp_path / "x"
    empty = default_library()
    assert not empty.knows("hybrid_msgs/msg/StepDone")
    assert empty.knows("nav_msgs/msg/Odometry")


def test_installed_share_lookup(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    share = tmp_path / "share" / "hybrid_msgs" / "msg"
    share.mkdir(parents=True)
    monkeypatch.delenv(messages.MSG_DIR_ENV, raising=False)
    monkeypatch.setattr(messages, "_repo_msg_dir", lambda: tmp_path / "absent")
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path))
    assert hybrid_msg_dir() == share


def test_unknown_type_and_bad_name(library) -> None:
    with pytest.raises(MsgDefError, match="hybrid_msgs/msg/NoSuchType"):
        definition(library, "hybrid_msgs/msg/NoSuchType")
    with pytest.raises(MsgDefError):
        normalize_type("not a type")
    assert normalize_type("std_msgs/Header") == "std_msgs/msg/Header"


def test_every_repo_msg_embeds_and_decodes_from_its_schema() -> None:
    """Each .msg of hybrid_msgs/msg (whatever exists now) parses, resolves all its
    dependencies, and rebuilds from its own embedded schema with the same hash."""
    lib = default_library(Path(messages.__file__).resolve().parents[2] / "hybrid_msgs" / "msg")
    names = sorted(n for n in lib.typestore.fielddefs if n.startswith("hybrid_msgs/"))
    assert {"hybrid_msgs/msg/StepDone", "hybrid_msgs/msg/FlightEvent"} <= set(names)
    for name in names:
        d = definition(lib, name)
        embedded = library_from_schemas([(name, d.text)])
        assert embedded.typestore.hash_rihs01(name) == d.type_hash, name


def _built_hybrid_msgs_dirs() -> list[Path]:
    repo = Path(messages.__file__).resolve().parents[2]
    dirs = [repo / "ros2_ws" / "install" / "hybrid_msgs" / "share" / "hybrid_msgs" / "msg"]
    dirs += [p / "share" / "hybrid_msgs" / "msg" for p in messages._share_prefixes()]
    return [d for d in dirs if d.is_dir()]


def test_our_rihs01_matches_rosidl_build() -> None:
    """Cross-check against rosidl: the .json type descriptions colcon generated for
    hybrid_msgs carry the RIHS01 hash; compared for every type whose built .msg is the
    repository's current text (a stale build is skipped)."""
    repo_dir = Path(messages.__file__).resolve().parents[2] / "hybrid_msgs" / "msg"
    lib = default_library(repo_dir)
    checked = 0
    for built in _built_hybrid_msgs_dirs():
        for js in sorted(built.glob("*.json")):
            src, current = built / f"{js.stem}.msg", repo_dir / f"{js.stem}.msg"
            if not (src.is_file() and current.is_file()
                    and src.read_text() == current.read_text()):
                continue
            name = f"hybrid_msgs/msg/{js.stem}"
            entries = json.loads(js.read_text())["type_hashes"]
            expected = {h["type_name"]: h["hash_string"] for h in entries}[name]
            assert definition(lib, name).type_hash == expected, name
            checked += 1
    if not checked:
        pytest.skip("no colcon build of hybrid_msgs matching the current .msg files")


def test_generated_text_without_installed_share(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without a ROS share/ the text comes from rosbags (no comments), same structure, and a
    library built from it alone still gives the same hash."""
    from rosbags.typesys import Stores, get_typestore

    from hybrid_sitl.messages import TypeLibrary
    monkeypatch.setattr(messages, "_share_prefixes", list)
    lib = TypeLibrary(get_typestore(Stores.ROS2_JAZZY))
    d = definition(lib, "nav_msgs/msg/Odometry")
    assert "#" not in d.text
    assert d.text.startswith("std_msgs/Header header\nstring child_frame_id\n")
    assert headers(d.text)[0] == "geometry_msgs/PoseWithCovariance" and len(headers(d.text)) == 9
    embedded = library_from_schemas([(d.type_name, d.text)])
    assert embedded.typestore.hash_rihs01(d.type_name) == d.type_hash
