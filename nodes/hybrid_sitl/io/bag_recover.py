"""Check a bag (:func:`verify`) and repair one whose recorder died before
:meth:`~hybrid_sitl.io.bags.BagWriter.close` (SIGKILL, power loss): :func:`recover`.

MCAP: the file then ends somewhere after its last flushed chunk, with no summary, no footer
and no ``metadata.yaml``. :func:`recover` walks the records from the start, keeps every
complete chunk whose CRC checks (and any schema, channel or message record outside chunks),
stops at the first incomplete or unintelligible record, rewrites a clean MCAP (same
schemas, channels with their QoS and type-hash metadata, messages in file order) and writes
``metadata.yaml``. The original file is kept beside it as ``<file>.unrecovered``.

sqlite3: committed rows survive a kill (the writer commits every ``chunk_interval_s``);
:func:`recover` names the file as rosbag2 does and rebuilds ``metadata.yaml`` from the
``topics`` and ``messages`` tables.

:func:`verify` reads an MCAP record by record: every chunk's CRC (a chunk without one is a
problem too), the data-section and summary CRCs, the statistics count, and for both
storages the per-topic counts against ``metadata.yaml``.
"""

from __future__ import annotations

import io
import sqlite3
import struct
import zlib
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Footer, Header, Message, Schema, Statistics
from mcap.stream_reader import StreamReader, breakup_chunk

from hybrid_sitl.io.bags import (
    CORRUPT_DATA_ERRORS,
    METADATA_FILE,
    BagError,
    McapSink,
    TopicInfo,
    bag_info,
    dump_yaml,
    metadata_dict,
    sqlite_store_metadata,
    storage_file_name,
    storage_files,
    write_metadata,
)

__all__ = ["RecoverReport", "VerifyReport", "format_recover_report", "recover", "verify"]

_MAGIC = b"\x89MCAP0\r\n"
BACKUP_SUFFIX = ".unrecovered"
_OPCODES = frozenset(int(op) for op in Opcode)


@dataclass(frozen=True, slots=True)
class RecoverReport:
    """What :func:`recover` did."""

    path: Path
    storage: str
    action: str                  # "none" (bag was complete), "metadata" or "rewritten"
    messages_recovered: int
    chunks_recovered: int
    bytes_dropped: int
    counts: dict[str, int] = field(default_factory=dict)
    problems: tuple[str, ...] = ()


@dataclass(slots=True)
class _Scan:
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    chunks: int = 0
    crcless: int = 0             # chunks written without a CRC (rosbags does that)
    complete: bool = False       # DataEnd seen: the data section was finished
    good_end: int = 0            # offset after the last record taken
    dropped: int = 0
    problems: list[str] = field(default_factory=list)


def _scan_mcap(data: bytes) -> _Scan:
    scan = _Scan()
    if not data.startswith(_MAGIC):
        raise BagError("not an MCAP file (bad magic)")
    pos = scan.good_end = len(_MAGIC)
    while pos + 9 <= len(data):
        opcode = data[pos]
        (length,) = struct.unpack_from("<Q", data, pos + 1)
        end = pos + 9 + length
        if end > len(data):
            scan.problems.append(f"record at byte {pos} is incomplete (file truncated)")
            break
        body = ReadDataStream(io.BytesIO(data[pos + 9:end]))
        try:
            if opcode == Opcode.CHUNK:
                chunk = Chunk.read(body)
                records = breakup_chunk(chunk, validate_crc=True)
                scan.crcless += chunk.uncompressed_crc == 0
                for rec in records:
                    _take(scan, rec)
                scan.chunks += 1
            elif opcode in (Opcode.SCHEMA, Opcode.CHANNEL, Opcode.MESSAGE):
                reader = {Opcode.SCHEMA: Schema.read, Opcode.CHANNEL: Channel.read}.get(opcode)
                _take(scan, reader(body) if reader else Message.read(body, length))
            elif opcode == Opcode.HEADER:
                Header.read(body)
            elif opcode == Opcode.DATA_END:
                scan.complete = True
                scan.good_end = end
                break
            elif opcode not in _OPCODES:
                scan.problems.append(f"unknown record opcode {opcode:#x} at byte {pos}")
                break
        except CORRUPT_DATA_ERRORS as exc:
            scan.problems.append(f"record at byte {pos} dropped: {type(exc).__name__}: {exc}")
            scan.dropped += end - pos
        pos = scan.good_end = end
    if not scan.complete:
        scan.dropped += len(data) - scan.good_end
    return scan


def _take(scan: _Scan, rec: object) -> None:
    if isinstance(rec, Schema):
        scan.schemas[rec.id] = rec
    elif isinstance(rec, Channel):
        scan.channels[rec.id] = rec
    elif isinstance(rec, Message):
        scan.messages.append(rec)


@dataclass(frozen=True, slots=True)
class VerifyReport:
    """Result of :func:`verify`: ``ok`` is True when ``problems`` is empty."""

    path: Path
    chunks: int
    messages: int
    counts: dict[str, int] = field(default_factory=dict)
    problems: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        """No CRC failure and every count matches the metadata."""
        return not self.problems


def mcap_summary_crc_ok(data: bytes) -> bool | None:
    """Check the footer's summary CRC of a whole MCAP file; None if it has none."""
    footer_at = len(data) - 8 - (1 + 8 + 20)
    footer = Footer.read(ReadDataStream(io.BytesIO(data[footer_at + 9:footer_at + 29])))
    if footer.summary_crc == 0:
        return None
    start = footer.summary_start or footer_at
    return zlib.crc32(data[start:footer_at + 1 + 8 + 16]) == footer.summary_crc


def _verify_mcap(file: Path) -> tuple[int, Counter[str], list[str]]:
    problems: list[str] = []
    chunks = 0
    counts: Counter[str] = Counter()
    channels: dict[int, str] = {}
    stats: Statistics | None = None
    data = file.read_bytes()
    try:
        for rec in StreamReader(io.BytesIO(data), emit_chunks=True, validate_crcs=True).records:
            if isinstance(rec, Chunk):
                chunks += 1
                if rec.uncompressed_crc == 0:
                    problems.append(f"{file.name}: chunk {chunks} has no CRC")
                try:
                    inner = breakup_chunk(rec, validate_crc=True)
                except CORRUPT_DATA_ERRORS as exc:
                    problems.append(f"{file.name}: chunk {chunks}: {exc}")
                    continue
                for item in inner:
                    if isinstance(item, Channel):
                        channels[item.id] = item.topic
                    elif isinstance(item, Message):
                        counts[channels.get(item.channel_id, f"#{item.channel_id}")] += 1
            elif isinstance(rec, Channel):
                channels[rec.id] = rec.topic
            elif isinstance(rec, Statistics):
                stats = rec
    except CORRUPT_DATA_ERRORS as exc:
        problems.append(f"{file.name}: {type(exc).__name__}: {exc}")
        return chunks, counts, problems
    if mcap_summary_crc_ok(data) is False:
        problems.append(f"{file.name}: summary CRC mismatch")
    if stats is not None and stats.message_count != sum(counts.values()):
        problems.append(f"{file.name}: statistics say {stats.message_count} messages, "
                        f"chunks hold {sum(counts.values())}")
    return chunks, counts, problems


def verify(path: str | Path) -> VerifyReport:
    """Check every chunk CRC (and the data and summary CRCs) of an MCAP bag, or the
    integrity of a sqlite3 bag, and the per-topic counts against ``metadata.yaml``."""
    bag = Path(path)
    storage, files = storage_files(bag)
    problems: list[str] = []
    chunks = 0
    counts: Counter[str] = Counter()
    if storage == "mcap":
        for file in files:
            n, c, p = _verify_mcap(file)
            chunks, problems = chunks + n, problems + p
            counts.update(c)
    else:
        with sqlite3.connect(f"file:{files[0]}?mode=ro", uri=True) as conn:
            check = conn.execute("PRAGMA integrity_check").fetchone()[0]
            rows = conn.execute("SELECT t.name, COUNT(m.id) FROM topics t LEFT JOIN messages m "
                                "ON m.topic_id = t.id GROUP BY t.id").fetchall()
        conn.close()
        if check != "ok":
            problems.append(f"{files[0].name}: sqlite integrity check: {check}")
        counts.update({str(name): int(n) for name, n in rows if n})
    if bag.is_dir():
        meta_counts = {t.name: t.message_count for t in bag_info(bag).topics}
        for name in sorted(set(meta_counts) | set(counts)):
            if meta_counts.get(name, 0) != counts.get(name, 0):
                problems.append(f"{name}: metadata.yaml says {meta_counts.get(name, 0)} "
                                f"messages, storage holds {counts.get(name, 0)}")
    return VerifyReport(bag, chunks, sum(counts.values()), dict(counts), tuple(problems))


def _find_storage(bag: Path) -> tuple[str, Path]:
    candidates = sorted(bag.glob("*.mcap")) + sorted(bag.glob("*.db3"))
    if not candidates:
        raise BagError(f"{bag}: no .mcap or .db3 file to recover")
    if len(candidates) > 1:
        preferred = [c for c in candidates if c.name.startswith(f"{bag.name}_0.")]
        if len(preferred) != 1:
            names = ", ".join(c.name for c in candidates)
            raise BagError(f"{bag}: several storage files ({names})")
        candidates = preferred
    file = candidates[0]
    return ("mcap" if file.suffix == ".mcap" else "sqlite3"), file


def _qos_list(text: str) -> list:
    try:
        value = yaml.safe_load(text) if text else []
    except yaml.YAMLError:
        return []
    return value if isinstance(value, list) else []


def _recover_mcap(bag: Path, file: Path) -> RecoverReport:
    data = file.read_bytes()
    try:
        scan = _scan_mcap(data)
    except BagError as exc:
        raise BagError(f"{file}: {exc}") from None
    target = bag / storage_file_name(bag, "mcap")
    counts: Counter[str] = Counter()
    orphans = 0
    for msg in scan.messages:
        if msg.channel_id in scan.channels:
            counts[scan.channels[msg.channel_id].topic] += 1
        else:
            orphans += 1
    if orphans:
        scan.problems.append(f"{orphans} messages of unknown channels dropped")
    topics, qos = [], {}
    for c in scan.channels.values():
        schema = scan.schemas.get(c.schema_id)
        topics.append(TopicInfo(c.topic, schema.name if schema else "", counts[c.topic],
                                c.message_encoding, c.metadata.get("topic_type_hash", "")))
        qos[c.topic] = _qos_list(c.metadata.get("offered_qos_profiles", ""))
    times = [m.log_time for m in scan.messages if m.channel_id in scan.channels]
    meta = metadata_dict("mcap", target.name, topics, min(times, default=0),
                         max(times, default=0), qos)
    rewrite = (not scan.complete or bool(scan.problems) or scan.crcless > 0
               or file != target)
    if rewrite:
        tmp = target.with_name(target.name + ".tmp")
        tmp.unlink(missing_ok=True)
        sink = McapSink(tmp, chunk_size_bytes=1 << 20, chunk_interval_s=1e9,
                        library_id="hybrid_sitl recover")
        schema_ids = {sid: sink.schema(s.name, s.data.decode()) for sid, s in
                      scan.schemas.items()}
        channel_ids = {cid: sink.channel(c.topic, schema_ids.get(c.schema_id, 0), c.metadata)
                       for cid, c in scan.channels.items()}
        for msg in scan.messages:
            if msg.channel_id in channel_ids:
                sink.message(channel_ids[msg.channel_id], msg.log_time, msg.data)
        sink.close(dump_yaml(meta["rosbag2_bagfile_information"]).strip())
        file.replace(file.with_name(file.name + BACKUP_SUFFIX))
        tmp.replace(target)
    write_metadata(bag, meta)
    return RecoverReport(bag, "mcap", "rewritten" if rewrite else "metadata",
                         sum(counts.values()), scan.chunks, scan.dropped, dict(counts),
                         tuple(scan.problems))


def _recover_sqlite(bag: Path, file: Path) -> RecoverReport:
    target = bag / storage_file_name(bag, "sqlite3")
    if file != target:
        for suffix in ("-journal", "-wal", "-shm"):
            side = file.with_name(file.name + suffix)
            if side.exists():
                side.replace(target.with_name(target.name + suffix))
        file.replace(target)
    with sqlite3.connect(target) as conn:  # opening rolls back an interrupted transaction
        rows = conn.execute(
            "SELECT t.name, t.type, t.serialization_format, t.offered_qos_profiles, "
            "t.type_description_hash, COUNT(m.id) FROM topics t LEFT JOIN messages m "
            "ON m.topic_id = t.id GROUP BY t.id ORDER BY t.id").fetchall()
        first, last = conn.execute("SELECT MIN(timestamp), MAX(timestamp) FROM messages"
                                   ).fetchone()
    conn.close()
    topics = [TopicInfo(str(n), str(t), int(c), str(f), str(h)) for n, t, f, _, h, c in rows]
    qos = {str(n): _qos_list(str(q)) for n, _, _, q, _, _ in rows}
    meta = metadata_dict("sqlite3", target.name, topics, int(first or 0), int(last or 0), qos)
    sqlite_store_metadata(target, meta)
    write_metadata(bag, meta)
    counts = {t.name: t.message_count for t in topics}
    return RecoverReport(bag, "sqlite3", "metadata", sum(counts.values()), 0, 0, counts)


def recover(path: str | Path) -> RecoverReport:
    """Make the bag at ``path`` complete again (see module docstring).

    A bag that already verifies (:func:`hybrid_sitl.io.bags.verify`) is left untouched
    (action ``"none"``).
    """
    bag = Path(path)
    if not bag.is_dir():
        raise BagError(f"{bag}: not a bag directory")
    if (bag / METADATA_FILE).is_file():
        try:
            report = verify(bag)
        except BagError:
            report = None
        if report is not None and report.ok:
            return RecoverReport(bag, _find_storage(bag)[0], "none", report.messages,
                                 report.chunks, 0, dict(report.counts))
    storage, file = _find_storage(bag)
    return _recover_mcap(bag, file) if storage == "mcap" else _recover_sqlite(bag, file)


def format_recover_report(report: RecoverReport) -> str:
    """A few lines for the ``hybrid-sitl bag recover`` command."""
    what = {"none": "bag was complete; nothing to do",
            "metadata": "rebuilt metadata.yaml",
            "rewritten": "rewrote the storage file and metadata.yaml"}[report.action]
    lines = [f"{report.path}: {what}",
             f"messages recovered: {report.messages_recovered}",
             f"chunks recovered:   {report.chunks_recovered}",
             f"bytes dropped:      {report.bytes_dropped}"]
    lines += [f"  {name}: {n}" for name, n in sorted(report.counts.items())]
    lines += [f"note: {p}" for p in report.problems]
    return "\n".join(lines) + "\n"
