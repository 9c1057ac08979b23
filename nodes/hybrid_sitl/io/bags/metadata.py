"""``metadata.yaml`` of a rosbag2 bag (version 9) and what ``ros2 bag info`` prints of it.

A bag is a directory ``<bag>/`` holding ``metadata.yaml`` and one storage file
``<bag>_0.mcap`` or ``<bag>_0.db3``. The YAML is written in rosbag2's style (block style,
key order as rosbag2 writes it, null as ``~``) and atomically (temporary file, rename).
``custom_data`` (rosbag2's ``ros2 bag record --custom-data KEY=VALUE``) carries the run's
parameters: see :data:`RUN_KEYS`.

:func:`format_info` follows rosbag2 Jazzy's ``format_bag_meta_data``
(rosbag2_py/src/rosbag2_py/format_bag_metadata.cpp): field labels padded to 19 columns,
sizes in B/KiB/MiB with one decimal, times as local date and time plus seconds since the
epoch (a bag's time is sim time, so a run starts at ``Jan  1 1970``), the bag size as the
size of every file in the bag directory (``rcutils_calculate_directory_size``).
"""

from __future__ import annotations

import shlex
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, cast

import yaml

from hybrid_sitl.io.bags.errors import BagError
from hybrid_sitl.models.errors import require
from hybrid_sitl.timebase import NS_PER_S

__all__ = ["BAG_VERSION", "METADATA_FILE", "RUN_KEYS", "STORAGES", "BagInfo", "QosProfile",
           "TopicInfo", "bag_info", "dump_yaml", "format_info", "load_metadata",
           "metadata_dict", "run_custom_data", "storage_file_name", "storage_files",
           "write_metadata"]

STORAGES: tuple[str, ...] = ("mcap", "sqlite3")
BAG_VERSION = 9
ROS_DISTRO = "jazzy"
METADATA_FILE = "metadata.yaml"
SERIALIZATION = "cdr"
#: custom_data keys of a run's bag: the scenario file's path and its text, the command
#: line, the engine and the seed (:func:`run_custom_data`).
RUN_KEYS = ("hybrid_sitl/scenario_file", "hybrid_sitl/scenario_yaml",
            "hybrid_sitl/command_line", "hybrid_sitl/engine", "hybrid_sitl/seed")
SCENARIO_FILE, SCENARIO_YAML, COMMAND_LINE, ENGINE, SEED = RUN_KEYS


def run_custom_data(scenario: str | Path, engine: str, seed: int,
                    argv: Sequence[str]) -> dict[str, str]:
    """The ``custom_data`` of a run's bag: the scenario file (path and full text), the
    command line (``argv`` quoted for a shell), the engine and the seed. Pass it to
    :class:`~hybrid_sitl.io.bags.writer.BagWriter` (``custom_data=``)."""
    path = Path(scenario)
    return {SCENARIO_FILE: str(path), SCENARIO_YAML: path.read_text(),
            COMMAND_LINE: shlex.join(list(argv)), ENGINE: engine, SEED: str(int(seed))}


@dataclass(frozen=True, slots=True)
class QosProfile:
    """The offered QoS recorded for a topic (rosbag2 v9 ``offered_qos_profiles`` entry).

    Deadline, lifespan and lease duration are recorded as 0 s (RMW "unspecified").
    """

    reliability: Literal["reliable", "best_effort"] = "reliable"
    durability: Literal["volatile", "transient_local"] = "volatile"
    history: Literal["keep_last", "keep_all"] = "keep_last"
    depth: int = 10

    def __post_init__(self) -> None:
        require(self.reliability in ("reliable", "best_effort"), "reliability",
                self.reliability, "must be 'reliable' or 'best_effort'")
        require(self.durability in ("volatile", "transient_local"), "durability",
                self.durability, "must be 'volatile' or 'transient_local'")
        require(self.history in ("keep_last", "keep_all"), "history", self.history,
                "must be 'keep_last' or 'keep_all'")
        require(isinstance(self.depth, int) and self.depth >= 0, "depth", self.depth,
                "must be an integer >= 0")

    @classmethod
    def from_offer(cls, offer: Mapping[str, Any]) -> QosProfile:
        """The profile of one recorded offer (a rosbag2 v9 mapping; a missing entry is the
        default); ``ParameterError`` (a ``ValueError``) on a value outside the allowed ones."""
        # the casts only tell the type checker what __post_init__ checks at run time
        return cls(cast(Any, str(offer.get("reliability", "reliable"))),
                   cast(Any, str(offer.get("durability", "volatile"))),
                   cast(Any, str(offer.get("history", "keep_last"))),
                   int(offer.get("depth", 10)))

    def to_dict(self) -> dict[str, Any]:
        """The rosbag2 v9 mapping of this profile."""
        zero = {"sec": 0, "nsec": 0}
        return {"history": self.history, "depth": self.depth,
                "reliability": self.reliability, "durability": self.durability,
                "deadline": dict(zero), "lifespan": dict(zero), "liveliness": "automatic",
                "liveliness_lease_duration": dict(zero),
                "avoid_ros_namespace_conventions": False}


@dataclass(frozen=True, slots=True)
class TopicInfo:
    """One topic of a bag: name, type, count, format, hash and offered QoS (rosbag2 maps)."""

    name: str
    type: str
    message_count: int
    serialization_format: str = SERIALIZATION
    type_description_hash: str = ""
    qos: tuple[dict[str, Any], ...] = ()


@dataclass(frozen=True, slots=True)
class BagInfo:
    """What ``ros2 bag info`` shows about a bag, plus its ``custom_data``."""

    path: Path
    files: tuple[str, ...]
    bag_size_bytes: int
    storage_id: str
    ros_distro: str
    start_ns: int
    duration_ns: int
    message_count: int
    topics: tuple[TopicInfo, ...]
    custom_data: dict[str, str] = field(default_factory=dict)

    @property
    def end_ns(self) -> int:
        """Stamp of the last message."""
        return self.start_ns + self.duration_ns

    def topic(self, name: str) -> TopicInfo:
        """The entry of topic ``name`` (BagError naming the bag's topics if there is none)."""
        for t in self.topics:
            if t.name == name:
                return t
        raise BagError(f"{self.path}: no topic {name} (topics: "
                       f"{', '.join(t.name for t in self.topics) or 'none'})")


def storage_file_name(bag: Path, storage: str) -> str:
    """``<bag>_0.mcap`` or ``<bag>_0.db3``, as rosbag2 names its first file."""
    return f"{bag.name}_0.{'mcap' if storage == 'mcap' else 'db3'}"


def metadata_dict(storage: str, file_name: str, topics: Iterable[TopicInfo],
                  start_ns: int, end_ns: int,
                  custom_data: Mapping[str, str] | None = None) -> dict[str, Any]:
    """The ``metadata.yaml`` content of a one-file bag."""
    topics = list(topics)
    count = sum(t.message_count for t in topics)
    start = start_ns if count else 0
    duration = max(0, end_ns - start_ns) if count else 0
    entries = [{"topic_metadata": {
        "name": t.name, "type": t.type, "serialization_format": t.serialization_format,
        "offered_qos_profiles": [dict(q) for q in t.qos],
        "type_description_hash": t.type_description_hash},
        "message_count": t.message_count} for t in topics]
    return {"rosbag2_bagfile_information": {
        "version": BAG_VERSION, "storage_identifier": storage,
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": count, "topics_with_message_count": entries,
        "compression_format": "", "compression_mode": "",
        "relative_file_paths": [file_name],
        "files": [{"path": file_name, "starting_time": {"nanoseconds_since_epoch": start},
                   "duration": {"nanoseconds": duration}, "message_count": count}],
        "custom_data": dict(custom_data) if custom_data else None,
        "ros_distro": ROS_DISTRO}}


class _Dumper(yaml.SafeDumper):
    """Writes null as ``~`` (as rosbag2's yaml-cpp does) and multi-line text as a block."""


def _str(dumper: yaml.SafeDumper, text: str) -> yaml.ScalarNode:
    return dumper.represent_scalar("tag:yaml.org,2002:str", text,
                                   style="|" if "\n" in text else None)


_Dumper.add_representer(type(None), lambda d, _: d.represent_scalar("tag:yaml.org,2002:null", "~"))
_Dumper.add_representer(str, _str)


def dump_yaml(data: Any) -> str:
    """YAML text in rosbag2's style (block style, key order kept, null as ``~``)."""
    return yaml.dump(data, Dumper=_Dumper, sort_keys=False, allow_unicode=True)


def write_metadata(bag: Path, metadata: Mapping[str, Any]) -> None:
    """Write ``metadata.yaml`` atomically (temporary file, then rename)."""
    tmp = bag / (METADATA_FILE + ".tmp")
    tmp.write_text(dump_yaml(dict(metadata)))
    tmp.replace(bag / METADATA_FILE)


def load_metadata(bag: Path) -> dict[str, Any]:
    """The ``rosbag2_bagfile_information`` mapping of ``metadata.yaml``."""
    if not bag.exists():
        raise BagError(f"{bag}: no such bag")
    meta_path = bag / METADATA_FILE
    if not meta_path.is_file():
        raise BagError(f"{bag}: no {METADATA_FILE} (recording not finalised?); "
                       f"run `hybrid-sitl bag recover {bag}`")
    try:
        data = yaml.safe_load(meta_path.read_text())
        info = dict(data["rosbag2_bagfile_information"])
    except yaml.MarkedYAMLError as exc:
        where = f"line {exc.problem_mark.line + 1}: " if exc.problem_mark else ""
        raise BagError(f"{meta_path}: not a rosbag2 metadata file (YAML error at {where}"
                       f"{exc.problem})") from None
    except (yaml.YAMLError, KeyError, TypeError, ValueError, UnicodeDecodeError) as exc:
        raise BagError(f"{meta_path}: not a rosbag2 metadata file ({type(exc).__name__}: "
                       f"{exc})") from None
    return info


def storage_files(bag: Path) -> tuple[str, list[Path]]:
    """Storage id and storage files of a bag directory (or of a bare .mcap file)."""
    if bag.is_file() and bag.suffix == ".mcap":
        return "mcap", [bag]
    meta = load_metadata(bag)
    storage = str(meta.get("storage_identifier", ""))
    if storage not in STORAGES:
        raise BagError(f"{bag}: unsupported storage {storage!r} (supported: mcap, sqlite3)")
    files = [bag / p for p in meta.get("relative_file_paths", [])]
    missing = [str(p) for p in files if not p.is_file()]
    if missing:
        raise BagError(f"{bag}: storage file missing: {', '.join(missing)}")
    return storage, files


def _topic_info(entry: Mapping[str, Any]) -> TopicInfo:
    tm = entry["topic_metadata"]
    qos = tm.get("offered_qos_profiles") or []
    return TopicInfo(str(tm["name"]), str(tm["type"]), int(entry["message_count"]),
                     str(tm.get("serialization_format", SERIALIZATION)),
                     str(tm.get("type_description_hash", "")),
                     tuple(dict(q) for q in qos if isinstance(q, Mapping)))


def bag_info(path: str | Path) -> BagInfo:
    """Files, size, storage, times, per-topic counts and custom data of a bag."""
    bag = Path(path)
    meta = load_metadata(bag)
    files = tuple(str(p) for p in meta.get("relative_file_paths", []))
    size = sum(p.stat().st_size for p in bag.iterdir() if p.is_file())
    try:
        topics = tuple(_topic_info(t) for t in meta.get("topics_with_message_count") or [])
        custom = {str(k): str(v) for k, v in (meta.get("custom_data") or {}).items()}
        return BagInfo(bag, files, size, str(meta.get("storage_identifier", "")),
                       str(meta.get("ros_distro") or "unknown"),
                       int(meta["starting_time"]["nanoseconds_since_epoch"]),
                       int(meta["duration"]["nanoseconds"]), int(meta["message_count"]),
                       topics, custom)
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise BagError(f"{bag / METADATA_FILE}: not a rosbag2 metadata file "
                       f"({type(exc).__name__}: {exc})") from None


def _format_size(n: int) -> str:
    size, units, i = float(n), ("B", "KiB", "MiB", "GiB", "TiB"), 0
    while size >= 1024 and i < 4:
        size, i = size / 1024, i + 1
    return f"{size:.0f} {units[i]}" if i == 0 else f"{size:.1f} {units[i]}"


def _format_seconds(t_ns: int) -> str:
    return f"{t_ns // NS_PER_S}.{t_ns % NS_PER_S:09d}"


def _format_time(t_ns: int) -> str:
    local = time.localtime(t_ns // NS_PER_S)
    return (f"{time.strftime('%b %e %Y', local)} {time.strftime('%H:%M:%S', local)}."
            f"{t_ns % NS_PER_S:09d} ({_format_seconds(t_ns)})")


def format_info(info: BagInfo) -> str:
    """What ``ros2 bag info`` (Jazzy) prints for the bag (see module docstring)."""
    pad = "\n" + " " * 19
    topic_lines = [f"Topic: {t.name} | Type: {t.type} | Count: {t.message_count} | "
                   f"Serialization Format: {t.serialization_format}" for t in info.topics]
    lines = ["", "Files:             " + pad.join(info.files),
             f"Bag size:          {_format_size(info.bag_size_bytes)}",
             f"Storage id:        {info.storage_id}",
             f"ROS Distro:        {info.ros_distro}",
             f"Duration:          {_format_seconds(info.duration_ns)}s",
             f"Start:             {_format_time(info.start_ns)}",
             f"End:               {_format_time(info.end_ns)}",
             f"Messages:          {info.message_count}",
             "Topic information: " + pad.join(topic_lines),
             "Service:           0",
             "Service information: "]
    return "\n".join(lines)
