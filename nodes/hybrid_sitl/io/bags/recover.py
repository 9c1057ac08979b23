"""Repair a bag whose recorder died before :meth:`~hybrid_sitl.io.bags.writer.BagWriter.close`
(SIGKILL, power loss): :func:`recover`.

MCAP: the file then ends somewhere after its last flushed chunk, with no summary, no footer
and no ``metadata.yaml``. :func:`recover` walks the records from the start, keeps every
complete chunk whose CRC checks (and any schema, channel, message or ``custom_data``
metadata record outside chunks), stops at the first incomplete or unintelligible record,
rewrites a clean MCAP (same schemas, channels with their QoS and type-hash metadata,
messages in file order, the custom data) and writes ``metadata.yaml``. The original file is
kept beside it as ``<file>.unrecovered``.

sqlite3: committed rows survive a kill (the writer commits every ``chunk_interval_s``);
:func:`recover` names the file as rosbag2 does (bags written by rosbags' writer are called
``<bag>.db3``), lets sqlite roll back an interrupted transaction and rebuilds
``metadata.yaml`` from the ``topics`` and ``messages`` tables and the stored metadata's
custom data.
"""

from __future__ import annotations

import io
import sqlite3
import struct
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Header, Message, Metadata, Schema
from mcap.stream_reader import breakup_chunk

from hybrid_sitl.io.bags.errors import CORRUPT_DATA_ERRORS, BagError
from hybrid_sitl.io.bags.metadata import (
    METADATA_FILE,
    TopicInfo,
    dump_yaml,
    metadata_dict,
    storage_file_name,
    write_metadata,
)
from hybrid_sitl.io.bags.storage_mcap import CUSTOM_DATA_RECORD, McapSink
from hybrid_sitl.io.bags.storage_sqlite3 import stored_metadata
from hybrid_sitl.io.bags.verify import verify

__all__ = ["RecoverReport", "format_recover_report", "recover"]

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
    custom: dict[str, str] = field(default_factory=dict)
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
    # keyed by the record's opcode byte (Opcode is an IntEnum: its members hash as ints)
    readers: dict[int, Callable[[ReadDataStream], Any]] = {
        Opcode.SCHEMA: Schema.read, Opcode.CHANNEL: Channel.read, Opcode.METADATA: Metadata.read}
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
            elif opcode in readers:
                _take(scan, readers[opcode](body))
            elif opcode == Opcode.MESSAGE:
                _take(scan, Message.read(body, length))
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
    elif isinstance(rec, Metadata) and rec.name == CUSTOM_DATA_RECORD:
        scan.custom.update(rec.metadata)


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


def _yaml(text: str) -> Any:
    try:
        return yaml.safe_load(text) if text else None
    except yaml.YAMLError:
        return None


def _qos(text: str) -> tuple[dict[str, Any], ...]:
    value = _yaml(text)
    return tuple(q for q in value if isinstance(q, dict)) if isinstance(value, list) else ()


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
    topics = []
    for c in scan.channels.values():
        schema = scan.schemas.get(c.schema_id)
        topics.append(TopicInfo(c.topic, schema.name if schema else "", counts[c.topic],
                                c.message_encoding, c.metadata.get("topic_type_hash", ""),
                                _qos(c.metadata.get("offered_qos_profiles", ""))))
    times = [m.log_time for m in scan.messages if m.channel_id in scan.channels]
    meta = metadata_dict("mcap", target.name, topics, min(times, default=0),
                         max(times, default=0), scan.custom)
    rewrite = (not scan.complete or bool(scan.problems) or scan.crcless > 0
               or file != target)
    if rewrite:
        tmp = target.with_name(target.name + ".tmp")
        tmp.unlink(missing_ok=True)
        sink = McapSink(tmp, chunk_size_bytes=1 << 20, library_id="hybrid_sitl recover",
                        custom_data=scan.custom)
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
    try:
        with sqlite3.connect(target) as conn:  # opening rolls back an interrupted transaction
            rows = conn.execute(
                "SELECT t.name, t.type, t.serialization_format, t.offered_qos_profiles, "
                "t.type_description_hash, COUNT(m.id) FROM topics t LEFT JOIN messages m "
                "ON m.topic_id = t.id GROUP BY t.id ORDER BY t.id").fetchall()
            first, last = conn.execute("SELECT MIN(timestamp), MAX(timestamp) FROM messages"
                                       ).fetchone()
        conn.close()
    except sqlite3.DatabaseError as exc:
        raise BagError(f"{target}: not a rosbag2 sqlite3 database ({exc})") from None
    topics = [TopicInfo(str(n), str(t), int(c), str(f), str(h), _qos(str(q)))
              for n, t, f, q, h, c in rows]
    stored = _yaml(stored_metadata(target))
    custom = stored.get("custom_data") if isinstance(stored, dict) else None
    meta = metadata_dict("sqlite3", target.name, topics, int(first or 0), int(last or 0),
                         custom if isinstance(custom, dict) else None)
    text = dump_yaml(dict(meta["rosbag2_bagfile_information"])).strip()
    with sqlite3.connect(target) as conn:
        conn.execute("DELETE FROM metadata")
        conn.execute("INSERT INTO metadata(metadata_version, metadata) VALUES(?, ?)",
                     (meta["rosbag2_bagfile_information"]["version"], text))
    conn.close()
    write_metadata(bag, meta)
    counts = {t.name: t.message_count for t in topics}
    return RecoverReport(bag, "sqlite3", "metadata", sum(counts.values()), 0, 0, counts)


def recover(path: str | Path) -> RecoverReport:
    """Make the bag at ``path`` complete again (see module docstring).

    A bag that already verifies (:func:`hybrid_sitl.io.bags.verify.verify`) is left
    untouched (action ``"none"``).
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
