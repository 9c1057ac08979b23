"""Check a bag: :func:`verify`.

MCAP: the file is read record by record: every chunk's CRC (a chunk without one, as
rosbags writes them, is a problem too), the data-section and summary CRCs, the statistics
count. sqlite3: ``PRAGMA integrity_check``. Both: the per-topic counts against
``metadata.yaml``.
"""

from __future__ import annotations

import io
import sqlite3
import zlib
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Footer, Message, Statistics
from mcap.stream_reader import StreamReader, breakup_chunk

from hybrid_sitl.io.bags.errors import CORRUPT_DATA_ERRORS, BagError
from hybrid_sitl.io.bags.metadata import bag_info, storage_files

__all__ = ["VerifyReport", "verify"]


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

    def __str__(self) -> str:
        head = f"{self.path}: {'ok' if self.ok else 'PROBLEMS'}: {self.messages} messages" + (
            f" in {self.chunks} chunks" if self.chunks else "")
        return "\n".join([head, *(f"  {p}" for p in self.problems)])


def mcap_summary_crc_ok(data: bytes) -> bool | None:
    """Check the footer's summary CRC of a whole MCAP file; None if it has none."""
    footer_at = len(data) - 8 - (1 + 8 + 20)
    footer = Footer.read(ReadDataStream(io.BytesIO(data[footer_at + 9:footer_at + 29])))
    if footer.summary_crc == 0:
        return None
    start = footer.summary_start or footer_at
    return zlib.crc32(data[start:footer_at + 1 + 8 + 16]) == footer.summary_crc


def chunk_offsets(data: bytes) -> list[int]:
    """Byte offsets of the Chunk records of an MCAP file, in file order (walking record
    lengths from the magic; stops at the first record that does not fit)."""
    out, pos = [], 8
    while pos + 9 <= len(data):
        opcode, length = data[pos], int.from_bytes(data[pos + 1:pos + 9], "little")
        if opcode == Opcode.CHUNK:
            out.append(pos)
        if opcode == Opcode.DATA_END:
            break
        pos += 9 + length
    return out


def _verify_mcap(file: Path) -> tuple[int, Counter[str], list[str]]:
    problems: list[str] = []
    chunks = 0
    counts: Counter[str] = Counter()
    channels: dict[int, str] = {}
    stats: Statistics | None = None
    data = file.read_bytes()
    offsets = chunk_offsets(data)
    try:
        for rec in StreamReader(io.BytesIO(data), emit_chunks=True, validate_crcs=True).records:
            if isinstance(rec, Chunk):
                chunks += 1
                at = f" (at byte {offsets[chunks - 1]})" if chunks <= len(offsets) else ""
                where = f"{file.name}: chunk {chunks}{at}"
                if rec.uncompressed_crc == 0:
                    problems.append(f"{where} has no CRC")
                try:
                    inner = breakup_chunk(rec, validate_crc=True)
                except CORRUPT_DATA_ERRORS as exc:
                    problems.append(f"{where}: {type(exc).__name__}: {exc}")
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


def _verify_sqlite(file: Path) -> tuple[Counter[str], list[str]]:
    try:
        with sqlite3.connect(f"file:{file}?mode=ro", uri=True) as conn:
            check = conn.execute("PRAGMA integrity_check").fetchone()[0]
            rows = conn.execute("SELECT t.name, COUNT(m.id) FROM topics t LEFT JOIN messages m "
                                "ON m.topic_id = t.id GROUP BY t.id").fetchall()
        conn.close()
    except sqlite3.DatabaseError as exc:
        raise BagError(f"{file}: not a rosbag2 sqlite3 database ({exc})") from None
    problems = [] if check == "ok" else [f"{file.name}: sqlite integrity check: {check}"]
    return Counter({str(name): int(n) for name, n in rows if n}), problems


def verify(path: str | Path) -> VerifyReport:
    """Check every chunk CRC (and the data and summary CRCs) of an MCAP bag, or the
    integrity of a sqlite3 bag, and the per-topic counts against ``metadata.yaml``."""
    bag = Path(path)
    storage, files = storage_files(bag)
    problems: list[str] = []
    chunks = 0
    counts: Counter[str] = Counter()
    for file in files:
        if storage == "mcap":
            n, c, p = _verify_mcap(file)
            chunks += n
        else:
            c, p = _verify_sqlite(file)
        counts.update(c)
        problems += p
    if bag.is_dir():
        meta_counts = {t.name: t.message_count for t in bag_info(bag).topics}
        for name in sorted(set(meta_counts) | set(counts)):
            if meta_counts.get(name, 0) != counts.get(name, 0):
                problems.append(f"{name}: metadata.yaml says {meta_counts.get(name, 0)} "
                                f"messages, storage holds {counts.get(name, 0)}")
    return VerifyReport(bag, chunks, sum(counts.values()), dict(counts), tuple(problems))
