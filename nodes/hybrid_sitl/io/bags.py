"""rosbag2 bags of a run: write, read, describe and verify, ROS-free.

A bag is a directory ``<bag>/`` holding ``metadata.yaml`` (rosbag2 version 9, what
``ros2 bag info`` reads) and one storage file:

- ``mcap`` (default): ``<bag>/<bag>_0.mcap`` written with the Foxglove ``mcap`` writer,
  profile ``ros2``, one schema per type (encoding ``ros2msg``, the rosbag2 definition text
  of :mod:`hybrid_sitl.io.msgdefs`), one channel per topic (message encoding ``cdr``,
  metadata ``offered_qos_profiles`` and ``topic_type_hash`` as rosbag2 writes them),
  zstd-compressed chunks with CRCs (rosbags' own writer leaves every CRC at 0). Each
  finished chunk is flushed to the file at once, and a chunk is closed at the latest every
  ``chunk_interval_s`` of wall time, so a killed recorder loses at most that much; the
  summary and footer are written on :meth:`BagWriter.close`, and
  :func:`hybrid_sitl.io.bag_recover.recover` repairs a bag left without them.
- ``sqlite3``: ``<bag>/<bag>_0.db3`` through ``rosbags.rosbag2.Writer`` (version 9), with
  the same definitions and type hashes; committed every ``chunk_interval_s``.

Message time is sim time: ``log_time = publish_time = t_ns`` of the message.
:func:`read_bag` decodes with the definitions embedded in the bag (never our .msg files).
"""

from __future__ import annotations

import operator
import signal
import sqlite3
import struct
import threading
import time
from collections import Counter
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from types import TracebackType
from typing import Any, Literal, NamedTuple, Self

import yaml
import zstandard
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.writer import LIBRARY_IDENTIFIER, CompressionType, Writer
from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)

from hybrid_sitl.engine.record import Record
from hybrid_sitl.io import cdr
from hybrid_sitl.io.msgdefs import TypeLibrary, default_library, library_from_schemas
from hybrid_sitl.models.errors import require, require_positive
from hybrid_sitl.timebase import NS_PER_S

__all__ = [
    "BAG_VERSION", "STORAGES", "BagError", "BagInfo", "BagWriter", "QosProfile", "RawRecord",
    "TopicInfo", "bag_definitions", "bag_info", "contract_topics",
    "exit_on_sigterm", "format_info", "per_step_problems", "read_bag", "read_raw", "recover",
    "verify",
]

Storage = Literal["mcap", "sqlite3"]
STORAGES: tuple[str, ...] = ("mcap", "sqlite3")
BAG_VERSION = 9
ROS_DISTRO = "jazzy"
METADATA_FILE = "metadata.yaml"
MCAP_PROFILE = "ros2"
SERIALIZATION = "cdr"


# What a damaged MCAP makes the mcap library, zstd and struct raise.
CORRUPT_DATA_ERRORS = (McapError, ValueError, EOFError, struct.error, zstandard.ZstdError)


class BagError(Exception):
    """A bag cannot be written, read or repaired. The message names the bag and the fix."""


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
    """One topic of a bag."""

    name: str
    type: str
    message_count: int
    serialization_format: str = SERIALIZATION
    type_description_hash: str = ""


@dataclass(frozen=True, slots=True)
class BagInfo:
    """What ``ros2 bag info`` shows about a bag."""

    path: Path
    files: tuple[str, ...]
    bag_size_bytes: int
    storage_id: str
    ros_distro: str
    start_ns: int
    duration_ns: int
    message_count: int
    topics: tuple[TopicInfo, ...]

    @property
    def end_ns(self) -> int:
        """Stamp of the last message."""
        return self.start_ns + self.duration_ns

    def topic(self, name: str) -> TopicInfo:
        """The entry of topic ``name``."""
        for t in self.topics:
            if t.name == name:
                return t
        raise KeyError(f"{self.path}: no topic {name!r}")


class RawRecord(NamedTuple):
    """One stored message, still serialised."""

    topic: str
    type: str
    t_ns: int
    data: bytes


def contract_topics() -> dict[str, str]:
    """Every topic of ``hybrid_sitl.topics`` (including ``/clock``) with its type."""
    from hybrid_sitl.topics import TOPICS
    return {t.name: t.type for t in TOPICS.values()}


def exit_on_sigterm() -> None:
    """Make SIGTERM raise SystemExit in the main thread, so ``with BagWriter(...)`` blocks
    (and ``finally`` clauses) finalise the bag as they do on Ctrl-C."""
    def _raise(signum: int, frame: Any) -> None:
        raise SystemExit(128 + signum)
    signal.signal(signal.SIGTERM, _raise)


def storage_file_name(bag: Path, storage: str) -> str:
    """``<bag>_0.mcap`` or ``<bag>_0.db3``, as rosbag2 names its first file."""
    return f"{bag.name}_0.{'mcap' if storage == 'mcap' else 'db3'}"


def qos_yaml(profiles: Iterable[QosProfile]) -> str:
    """The YAML text rosbag2 stores in a channel's ``offered_qos_profiles`` metadata."""
    return dump_yaml([p.to_dict() for p in profiles]).strip()


@dataclass(slots=True)
class _TopicState:
    name: str
    type: str
    type_hash: str
    qos: tuple[QosProfile, ...]
    channel: Any = None
    count: int = 0


def metadata_dict(storage: str, file_name: str, topics: Iterable[_TopicState | TopicInfo],
                  start_ns: int, end_ns: int, qos: Mapping[str, Any] | None = None
                  ) -> dict[str, Any]:
    """The ``metadata.yaml`` content of a one-file bag."""
    topics = list(topics)
    count = sum(t.count if isinstance(t, _TopicState) else t.message_count for t in topics)
    start = start_ns if count else 0
    duration = max(0, end_ns - start_ns) if count else 0
    entries = []
    for t in topics:
        if isinstance(t, _TopicState):
            profiles = [p.to_dict() for p in t.qos]
            n, hash_, fmt = t.count, t.type_hash, SERIALIZATION
        else:
            profiles = list((qos or {}).get(t.name, []))
            n, hash_, fmt = t.message_count, t.type_description_hash, t.serialization_format
        entries.append({"topic_metadata": {
            "name": t.name, "type": t.type, "serialization_format": fmt,
            "offered_qos_profiles": profiles, "type_description_hash": hash_},
            "message_count": n})
    return {"rosbag2_bagfile_information": {
        "version": BAG_VERSION, "storage_identifier": storage,
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": count, "topics_with_message_count": entries,
        "compression_format": "", "compression_mode": "",
        "relative_file_paths": [file_name],
        "files": [{"path": file_name, "starting_time": {"nanoseconds_since_epoch": start},
                   "duration": {"nanoseconds": duration}, "message_count": count}],
        "custom_data": None, "ros_distro": ROS_DISTRO}}


class _Dumper(yaml.SafeDumper):
    """Writes null as ``~``, as rosbag2 (yaml-cpp) does."""


_Dumper.add_representer(type(None), lambda d, _: d.represent_scalar("tag:yaml.org,2002:null", "~"))


def dump_yaml(data: Any) -> str:
    """YAML text in rosbag2's style (block style, key order kept, null as ``~``)."""
    return yaml.dump(data, Dumper=_Dumper, sort_keys=False, allow_unicode=True)


def write_metadata(bag: Path, metadata: Mapping[str, Any]) -> None:
    """Write ``metadata.yaml`` atomically (temporary file, then rename)."""
    tmp = bag / (METADATA_FILE + ".tmp")
    tmp.write_text(dump_yaml(dict(metadata)))
    tmp.replace(bag / METADATA_FILE)


class McapSink:
    """The Foxglove MCAP writer on a file, flushing each chunk to disk as it is written."""

    def __init__(self, file_path: Path, chunk_size_bytes: int, chunk_interval_s: float,
                 library_id: str = f"hybrid_sitl; {LIBRARY_IDENTIFIER}") -> None:
        self._fh = open(file_path, "xb")  # noqa: SIM115 (closed in close())
        self._writer = Writer(self._fh, chunk_size=chunk_size_bytes,
                              compression=CompressionType.ZSTD, enable_crcs=True,
                              enable_data_crcs=True)
        self._writer.start(profile=MCAP_PROFILE, library=library_id)
        self._fh.flush()
        self._interval_s = chunk_interval_s
        self._last_pos = self._fh.tell()
        self._last_chunk = time.monotonic()
        self._schemas: dict[str, int] = {}

    def schema(self, type_name: str, text: str) -> int:
        """The schema id of ``type_name``, registering it on first use."""
        if type_name not in self._schemas:
            self._schemas[type_name] = self._writer.register_schema(
                type_name, "ros2msg", text.encode())
        return self._schemas[type_name]

    def channel(self, topic: str, schema_id: int, metadata: Mapping[str, str]) -> int:
        """Register a ``cdr`` channel; returns its id."""
        return self._writer.register_channel(topic, SERIALIZATION, schema_id, dict(metadata))

    def message(self, channel_id: int, t_ns: int, data: bytes) -> None:
        """Add one message; flush the file when a chunk was finished."""
        self._writer.add_message(channel_id, t_ns, data, t_ns)
        pos = self._fh.tell()
        now = time.monotonic()
        if pos != self._last_pos:
            self._fh.flush()
        elif now - self._last_chunk >= self._interval_s:
            self._writer.flush()  # closes the open chunk and flushes the file
            pos = self._fh.tell()
        else:
            return
        self._last_pos, self._last_chunk = pos, now

    def flush(self) -> None:
        """Close the open chunk (if it holds messages) and flush the file."""
        self._writer.flush()
        self._last_pos, self._last_chunk = self._fh.tell(), time.monotonic()

    def close(self, serialized_metadata: str | None = None) -> None:
        """Write the last chunk, the ``rosbag2`` metadata record (if given), the summary and
        the footer, and close the file."""
        try:
            if serialized_metadata is not None:
                self._writer.add_metadata("rosbag2", {"serialized_metadata": serialized_metadata})
            self._writer.finish()
        finally:
            self._fh.close()


class BagWriter:
    """Write a rosbag2 bag. Use as a context manager; :meth:`close` finalises the bag.

    ``topics`` maps topic names to 'pkg/msg/Type'; :meth:`add_topic` adds more later.
    ``library`` (default :func:`~hybrid_sitl.io.msgdefs.default_library`) supplies the
    definitions; ``qos`` overrides the offered QoS per topic (default reliable, keep last
    10, volatile). An exception inside the ``with`` block (KeyboardInterrupt too) still
    finalises the bag.
    """

    def __init__(self, path: str | Path, storage: Storage = "mcap",
                 topics: Mapping[str, str] | None = None, *,
                 library: TypeLibrary | None = None,
                 qos: Mapping[str, QosProfile] | None = None,
                 chunk_size_bytes: int = 1 << 20, chunk_interval_s: float = 1.0) -> None:
        require(storage in STORAGES, "storage", storage, "must be 'mcap' or 'sqlite3'")
        require_positive("chunk_size_bytes", chunk_size_bytes)
        require_positive("chunk_interval_s", chunk_interval_s)
        self.path = Path(path)
        if self.path.exists():
            raise BagError(f"{self.path}: already exists; choose a new bag path")
        self.storage = storage
        self.library = library if library is not None else default_library()
        self._qos = dict(qos or {})
        self._topics: dict[str, _TopicState] = {}
        self._start_ns: int | None = None
        self._end_ns = 0
        self._closed = False
        self._lock = threading.Lock()
        self._interval_s = chunk_interval_s
        self.file_name = storage_file_name(self.path, storage)
        if storage == "mcap":
            self.path.mkdir(parents=True)
            self._mcap: McapSink | None = McapSink(self.path / self.file_name,
                                                   chunk_size_bytes, chunk_interval_s)
            self._rb = None
        else:
            from rosbags.rosbag2 import StoragePlugin
            from rosbags.rosbag2 import Writer as RosbagsWriter
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._mcap = None
            self._rb = RosbagsWriter(self.path, version=BAG_VERSION,
                                     storage_plugin=StoragePlugin.SQLITE3)
            self._rb.open()
            self._last_commit = time.monotonic()
        for name, type_name in (topics or {}).items():
            self.add_topic(name, type_name)

    # ---- topics and messages ----------------------------------------------------------
    def add_topic(self, name: str, type_name: str, qos: QosProfile | None = None) -> None:
        """Declare a topic (once) so messages can be written to it."""
        with self._lock:
            self._add_topic(name, type_name, qos)

    def _add_topic(self, name: str, type_name: str, qos: QosProfile | None) -> None:
        if name in self._topics:
            if self._topics[name].type != type_name:
                raise BagError(f"{self.path}: topic {name} already has type "
                               f"{self._topics[name].type}, not {type_name}")
            return
        mdef = self.library.definition(type_name)
        profile = qos or self._qos.get(name) or QosProfile()
        state = _TopicState(name, mdef.type_name, mdef.type_hash, (profile,))
        if self._mcap is not None:
            schema_id = self._mcap.schema(mdef.type_name, mdef.text)
            state.channel = self._mcap.channel(name, schema_id, {
                "offered_qos_profiles": qos_yaml(state.qos), "topic_type_hash": mdef.type_hash})
        else:
            zero = QosTime(0, 0)
            rb_qos = Qos(QosHistory[profile.history.upper()], profile.depth,
                         QosReliability[profile.reliability.upper()],
                         QosDurability[profile.durability.upper()], zero, zero,
                         QosLiveliness.AUTOMATIC, zero, False)
            state.channel = self._rb.add_connection(
                name, mdef.type_name, msgdef=mdef.text, rihs01=mdef.type_hash,
                offered_qos_profiles=[rb_qos])
        self._topics[name] = state

    @property
    def topics(self) -> dict[str, str]:
        """Declared topics and their types."""
        return {n: t.type for n, t in self._topics.items()}

    @property
    def counts(self) -> dict[str, int]:
        """Messages written so far, per topic."""
        return {n: t.count for n, t in self._topics.items()}

    def write(self, topic: str, t_ns: int, data: bytes | memoryview) -> None:
        """Store CDR bytes (with encapsulation header) of ``topic`` stamped ``t_ns``.

        Thread-safe for mcap (one lock); rosbags' sqlite3 connection must stay in the thread
        that created the writer.
        """
        with self._lock:
            self._write(topic, t_ns, data)

    def _write(self, topic: str, t_ns: int, data: bytes | memoryview) -> None:
        if self._closed:
            raise BagError(f"{self.path}: bag is closed")
        state = self._topics.get(topic)
        if state is None:
            raise BagError(f"{self.path}: topic {topic} was not declared (add_topic)")
        try:
            t_ns = operator.index(t_ns)
        except TypeError:
            raise BagError(f"{self.path}: {topic}: time must be integer ns, got {t_ns!r}"
                           ) from None
        if t_ns < 0:
            raise BagError(f"{self.path}: {topic}: negative time {t_ns} ns")
        data = bytes(data)
        if self._mcap is not None:
            self._mcap.message(state.channel, t_ns, data)
        else:
            self._rb.write(state.channel, t_ns, data)
            now = time.monotonic()
            conn = getattr(self._rb.storage, "conn", None)
            if conn is not None and now - self._last_commit >= self._interval_s:
                conn.commit()  # rosbags' sqlite3 storage commits only on close otherwise
                self._last_commit = now
        state.count += 1
        self._start_ns = t_ns if self._start_ns is None else min(self._start_ns, t_ns)
        self._end_ns = max(self._end_ns, t_ns)

    def write_msg(self, topic: str, t_ns: int, msg: Mapping[str, Any]) -> None:
        """Serialise a core dict of ``topic``'s type and store it."""
        state = self._topics.get(topic)
        if state is None:
            raise BagError(f"{self.path}: topic {topic} was not declared (add_topic)")
        self.write(topic, t_ns, cdr.encode(state.type, msg, self.library))

    # ---- closing ----------------------------------------------------------------------
    def flush(self) -> None:
        """Make everything written so far survive a kill: close the MCAP chunk and flush the
        file, or commit the sqlite3 transaction."""
        with self._lock:
            self._flush()

    def _flush(self) -> None:
        if self._closed:
            return
        if self._mcap is not None:
            self._mcap.flush()
        else:
            conn = getattr(self._rb.storage, "conn", None)
            if conn is not None:
                conn.commit()
            self._last_commit = time.monotonic()

    def close(self) -> None:
        """Finish the storage file and write ``metadata.yaml``. Idempotent."""
        with self._lock:
            self._close()

    def _close(self) -> None:
        if self._closed:
            return
        self._closed = True
        meta = metadata_dict(self.storage, self.file_name, self._topics.values(),
                             self._start_ns or 0, self._end_ns)
        if self._mcap is not None:
            self._mcap.close(dump_yaml(meta["rosbag2_bagfile_information"]).strip())
        else:
            self._rb.close()
            rb_file = self.path / f"{self.path.name}.db3"
            rb_file.replace(self.path / self.file_name)
        if self._rb is not None:
            sqlite_store_metadata(self.path / self.file_name, meta)
        write_metadata(self.path, meta)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()


def sqlite_store_metadata(db: Path, meta: Mapping[str, Any]) -> None:
    """Keep the copy of the metadata inside the .db3 equal to ``metadata.yaml``."""
    text = dump_yaml(dict(meta["rosbag2_bagfile_information"])).strip()
    with sqlite3.connect(db) as conn:
        conn.execute("DELETE FROM metadata")
        conn.execute("INSERT INTO metadata(metadata_version, metadata) VALUES(?, ?)",
                     (BAG_VERSION, text))
        conn.execute("UPDATE schema SET ros_distro = ?", (ROS_DISTRO,))
    conn.close()


# ---- reading ------------------------------------------------------------------------------
def load_metadata(bag: Path) -> dict[str, Any]:
    """The ``rosbag2_bagfile_information`` mapping of ``metadata.yaml``."""
    meta_path = bag / METADATA_FILE
    if not meta_path.is_file():
        raise BagError(f"{bag}: no {METADATA_FILE} (recording not finalised?); "
                       f"run `hybrid-sitl bag recover {bag}`")
    try:
        data = yaml.safe_load(meta_path.read_text())
        return dict(data["rosbag2_bagfile_information"])
    except (yaml.YAMLError, KeyError, TypeError) as exc:
        raise BagError(f"{meta_path}: not a rosbag2 metadata file ({exc})") from None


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


def _mcap_summary(fh: Any, path: Path) -> Any:
    try:
        summary = make_reader(fh, validate_crcs=True).get_summary()
    except CORRUPT_DATA_ERRORS as exc:
        summary, why = None, str(exc)
    else:
        why = "no summary"
    if summary is None:
        raise BagError(f"{path}: unreadable MCAP summary ({why}); "
                       "run `hybrid-sitl bag recover` on the bag")
    return summary


def bag_definitions(path: str | Path) -> dict[str, str]:
    """``{type: embedded ros2msg text}`` of every type stored in the bag."""
    bag = Path(path)
    storage, files = storage_files(bag)
    out: dict[str, str] = {}
    if storage == "mcap":
        for file in files:
            with open(file, "rb") as fh:
                for schema in _mcap_summary(fh, file).schemas.values():
                    out[schema.name] = schema.data.decode()
        return out
    with sqlite3.connect(f"file:{files[0]}?mode=ro", uri=True) as conn:
        rows = conn.execute("SELECT topic_type, encoded_message_definition "
                            "FROM message_definitions").fetchall()
    conn.close()
    return {str(t): str(text) for t, text in rows}


def read_raw(path: str | Path, topics: Iterable[str] | None = None) -> Iterator[RawRecord]:
    """Every stored message in log-time order, CRCs checked (MCAP)."""
    bag = Path(path)
    storage, files = storage_files(bag)
    wanted = set(topics) if topics is not None else None
    if storage == "mcap":
        for file in files:
            with open(file, "rb") as fh:
                _mcap_summary(fh, file)
                fh.seek(0)
                reader = make_reader(fh, validate_crcs=True)
                try:
                    for schema, channel, message in reader.iter_messages(topics=wanted):
                        yield RawRecord(channel.topic, schema.name if schema else "",
                                        message.log_time, bytes(message.data))
                except CORRUPT_DATA_ERRORS as exc:
                    raise BagError(f"{file}: corrupt data ({exc})") from None
        return
    from rosbags.rosbag2 import Reader
    with Reader(bag) as reader:
        conns = [c for c in reader.connections if wanted is None or c.topic in wanted]
        for conn, t_ns, data in reader.messages(connections=conns):
            yield RawRecord(conn.topic, conn.msgtype, t_ns, bytes(data))


def read_bag(path: str | Path, topics: Iterable[str] | None = None) -> Iterator[Record]:
    """Every message as a :class:`~hybrid_sitl.engine.record.Record` with a core dict,
    decoded with the definitions embedded in the bag."""
    library = library_from_schemas(bag_definitions(path).items())
    for raw in read_raw(path, topics):
        yield Record(raw.topic, raw.t_ns, cdr.decode(raw.type, raw.data, library))


def per_step_problems(records: Iterable[Record | RawRecord], topics: Iterable[str],
                      step_ns: int, n_steps: int | None = None) -> list[str]:
    """What breaks the lockstep guarantee "a per-step topic holds exactly one message per
    step" (``hybrid_sitl.topics.PER_STEP``): for each of ``topics``, messages off the step
    grid, steps with more than one message, and steps without one, for k = 0 ..
    ``n_steps`` - 1 (default: up to the last step any of the topics reached)."""
    require_positive("step_ns", step_ns)
    wanted = list(topics)
    seen: dict[str, Counter[int]] = {t: Counter() for t in wanted}
    off_grid: Counter[str] = Counter()
    for rec in records:
        if rec.topic in seen:
            if rec.t_ns % step_ns:
                off_grid[rec.topic] += 1
            else:
                seen[rec.topic][rec.t_ns // step_ns] += 1
    if n_steps is None:
        n_steps = 1 + max((max(c) for c in seen.values() if c), default=-1)
    problems = []
    for topic in wanted:
        counts = seen[topic]
        if off_grid[topic]:
            problems.append(f"{topic}: {off_grid[topic]} messages off the {step_ns} ns grid")
        doubled = sorted(k for k, n in counts.items() if n > 1)
        missing = [k for k in range(n_steps) if k not in counts]
        extra = sorted(k for k in counts if k >= n_steps)
        for what, ks in (("more than one message", doubled), ("no message", missing),
                         ("message after the last step", extra)):
            if ks:
                shown = ", ".join(map(str, ks[:10])) + (", ..." if len(ks) > 10 else "")
                problems.append(f"{topic}: {len(ks)} steps with {what} (k = {shown})")
    return problems


def bag_info(path: str | Path) -> BagInfo:
    """Files, size, storage, times and per-topic counts from ``metadata.yaml``."""
    bag = Path(path)
    meta = load_metadata(bag)
    files = tuple(str(p) for p in meta.get("relative_file_paths", []))
    size = sum((bag / f).stat().st_size for f in files if (bag / f).is_file())
    topics = tuple(
        TopicInfo(str(t["topic_metadata"]["name"]), str(t["topic_metadata"]["type"]),
                  int(t["message_count"]),
                  str(t["topic_metadata"].get("serialization_format", SERIALIZATION)),
                  str(t["topic_metadata"].get("type_description_hash", "")))
        for t in meta.get("topics_with_message_count", []))
    return BagInfo(bag, files, size, str(meta.get("storage_identifier", "")),
                   str(meta.get("ros_distro") or "unknown"),
                   int(meta["starting_time"]["nanoseconds_since_epoch"]),
                   int(meta["duration"]["nanoseconds"]), int(meta["message_count"]), topics)


def _format_size(n: int) -> str:
    size, units, i = float(n), ("B", "KiB", "MiB", "GiB", "TiB"), 0
    while size >= 1024 and i < 4:
        size, i = size / 1024, i + 1
    return f"{size:.0f} {units[i]}" if i == 0 else f"{size:.1f} {units[i]}"


def _format_seconds(t_ns: int) -> str:
    return f"{t_ns // NS_PER_S}.{t_ns % NS_PER_S:09d}"


def _format_time(t_ns: int) -> str:
    stamp = datetime.fromtimestamp(t_ns // NS_PER_S, UTC)
    return (f"{stamp.strftime('%b %e %Y %H:%M:%S')}.{t_ns % NS_PER_S:09d} "
            f"({_format_seconds(t_ns)})")


def format_info(info: BagInfo) -> str:
    """``ros2 bag info`` layout (times in UTC; sim time starts at the epoch)."""
    pad = " " * 19
    lines = ["", "Files:             " + (f"\n{pad}".join(info.files)),
             f"Bag size:          {_format_size(info.bag_size_bytes)}",
             f"Storage id:        {info.storage_id}",
             f"ROS Distro:        {info.ros_distro}",
             f"Duration:          {_format_seconds(info.duration_ns)}s",
             f"Start:             {_format_time(info.start_ns)}",
             f"End:               {_format_time(info.end_ns)}",
             f"Messages:          {info.message_count}"]
    topic_lines = [f"Topic: {t.name} | Type: {t.type} | Count: {t.message_count} | "
                   f"Serialization Format: {t.serialization_format}" for t in info.topics]
    lines.append("Topic information: " + (f"\n{pad}".join(topic_lines)))
    lines += ["Services:          0", "Service information: "]
    return "\n".join(lines) + "\n"


def verify(path: str | Path) -> Any:
    """See :func:`hybrid_sitl.io.bag_recover.verify` (CRCs and counts of a bag)."""
    from hybrid_sitl.io.bag_recover import verify as _verify
    return _verify(path)


def recover(path: str | Path) -> Any:
    """See :func:`hybrid_sitl.io.bag_recover.recover` (repair a killed recording)."""
    from hybrid_sitl.io.bag_recover import recover as _recover
    return _recover(path)
