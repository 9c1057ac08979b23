"""MCAP storage (``<bag>_0.mcap``): the writing sink and the reading of messages.

Writing goes through the Foxglove ``mcap`` writer, profile ``ros2``: one schema per type
(encoding ``ros2msg``), one channel per topic (message encoding ``cdr``, metadata
``offered_qos_profiles`` and ``topic_type_hash`` as rosbag2 writes them), zstd-compressed
chunks with CRCs of the chunk and of the data and summary sections (rosbags' own writer
leaves every CRC at 0). Each finished chunk is pushed to the file at once; the writer
closes the open chunk at the latest every ``chunk_interval_s`` of wall time
(:class:`~hybrid_sitl.io.bags.writer.BagWriter`), so a killed recorder loses at most that.
A ``custom_data`` metadata record written right after the header keeps the run's
parameters even then; the summary, the footer and the ``rosbag2`` metadata record (the
final ``metadata.yaml`` text, as rosbag2's MCAP plugin stores it) come with :meth:`close`.

Reading walks the chunk index in log-time order, checks each chunk's CRC and names the
chunk (number in file order and byte offset) when one fails.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any, BinaryIO

from mcap.data_stream import ReadDataStream
from mcap.reader import make_reader
from mcap.records import Chunk, Message
from mcap.stream_reader import breakup_chunk
from mcap.writer import LIBRARY_IDENTIFIER, CompressionType, Writer

from hybrid_sitl.io.bags.errors import CORRUPT_DATA_ERRORS, BagError

__all__ = ["CUSTOM_DATA_RECORD", "McapSink", "iter_messages", "read_summary", "schemas"]

MCAP_PROFILE = "ros2"
SERIALIZATION = "cdr"
CUSTOM_DATA_RECORD = "custom_data"


class McapSink:
    """The Foxglove MCAP writer on a file, pushing each chunk to disk as it is written."""

    def __init__(self, file_path: Path, chunk_size_bytes: int,
                 library_id: str = f"hybrid_sitl; {LIBRARY_IDENTIFIER}",
                 custom_data: Mapping[str, str] | None = None) -> None:
        self._fh = open(file_path, "xb")  # noqa: SIM115 (closed in close())
        self._writer = Writer(self._fh, chunk_size=chunk_size_bytes,
                              compression=CompressionType.ZSTD, enable_crcs=True,
                              enable_data_crcs=True)
        self._writer.start(profile=MCAP_PROFILE, library=library_id)
        if custom_data:
            self._writer.add_metadata(CUSTOM_DATA_RECORD, dict(custom_data))
        self._fh.flush()
        self._pos = self._fh.tell()
        self._schemas: dict[str, int] = {}
        #: monotonic time of the last chunk pushed to the file
        self.flushed_at = time.monotonic()
        #: messages are waiting in the open chunk
        self.pending = False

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
        """Add one message (log and publish time ``t_ns``); push a finished chunk."""
        self._writer.add_message(channel_id, t_ns, data, t_ns)
        pos = self._fh.tell()
        if pos != self._pos:            # the writer finished a chunk: make it durable
            self._fh.flush()
            self._pos, self.flushed_at = pos, time.monotonic()
        self.pending = True

    def flush(self) -> None:
        """Close the open chunk (if it holds messages) and push it to the file."""
        self._writer.flush()
        self._fh.flush()
        self._pos, self.flushed_at, self.pending = self._fh.tell(), time.monotonic(), False

    def close(self, serialized_metadata: str | None = None) -> None:
        """Write the last chunk, the ``rosbag2`` metadata record (if given), the summary and
        the footer, and close the file."""
        try:
            if serialized_metadata is not None:
                self._writer.add_metadata("rosbag2", {"serialized_metadata": serialized_metadata})
            self._writer.finish()
        finally:
            self._fh.close()


def read_summary(fh: BinaryIO, path: Path) -> Any:
    """The MCAP summary section (schemas, channels, chunk index), or a BagError."""
    try:
        summary = make_reader(fh, validate_crcs=True).get_summary()
    except CORRUPT_DATA_ERRORS as exc:
        summary, why = None, f"{type(exc).__name__}: {exc}"
    else:
        why = "no summary"
    if summary is None:
        raise BagError(f"{path}: unreadable MCAP summary ({why}); the file is truncated "
                       "or damaged: run `hybrid-sitl bag recover` on the bag")
    return summary


def schemas(file: Path) -> dict[str, str]:
    """``{type: ros2msg text}`` of every schema in the file."""
    with open(file, "rb") as fh:
        return {s.name: s.data.decode() for s in read_summary(fh, file).schemas.values()}


def _chunk_messages(fh: BinaryIO, file: Path, number: int, index: Any,
                    wanted: set[int]) -> list[tuple[int, int, bytes]]:
    """(log time, channel id, data) of the wanted messages of one chunk, CRC checked."""
    try:
        fh.seek(index.chunk_start_offset + 1 + 8)
        chunk = Chunk.read(ReadDataStream(fh))
        records = breakup_chunk(chunk, validate_crc=True)
    except CORRUPT_DATA_ERRORS as exc:
        raise BagError(f"{file}: chunk {number} (at byte {index.chunk_start_offset}) is "
                       f"corrupt: {type(exc).__name__}: {exc}") from None
    return [(r.log_time, r.channel_id, r.data) for r in records
            if isinstance(r, Message) and r.channel_id in wanted]


def iter_messages(file: Path, topics: Iterable[str] | None = None
                  ) -> Iterator[tuple[str, str, int, bytes]]:
    """(topic, type, log time, data) of every message, in log-time order (file order among
    equal times), every chunk's CRC checked."""
    with open(file, "rb") as fh:
        summary = read_summary(fh, file)
        wanted_topics = set(topics) if topics is not None else None
        names = {cid: (ch.topic, summary.schemas[ch.schema_id].name
                       if ch.schema_id in summary.schemas else "")
                 for cid, ch in summary.channels.items()
                 if wanted_topics is None or ch.topic in wanted_topics}
        wanted = set(names)
        if not summary.chunk_indexes:       # an MCAP without chunks: read it linearly
            fh.seek(0)
            try:
                for _, channel, message in make_reader(fh, validate_crcs=True).iter_messages(
                        topics=wanted_topics):
                    if channel.id in names:
                        yield names[channel.id][0], names[channel.id][1], message.log_time, \
                            message.data
            except CORRUPT_DATA_ERRORS as exc:
                raise BagError(f"{file}: corrupt data ({type(exc).__name__}: {exc})") from None
            return
        indexes = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)
        numbers = {c.chunk_start_offset: n for n, c in enumerate(indexes, 1)}
        window: list[Any] = []
        window_end = -1

        def drain() -> Iterator[tuple[str, str, int, bytes]]:
            msgs: list[tuple[int, int, bytes]] = []
            for c in sorted(window, key=lambda c: c.chunk_start_offset):
                msgs += _chunk_messages(fh, file, numbers[c.chunk_start_offset], c, wanted)
            msgs.sort(key=lambda m: m[0])          # stable: file order among equal times
            for t_ns, cid, data in msgs:
                topic, typ = names[cid]
                yield topic, typ, t_ns, data

        for index in sorted(indexes, key=lambda c: (c.message_start_time, c.chunk_start_offset)):
            if index.message_index_offsets and not wanted.intersection(
                    index.message_index_offsets):
                continue
            if window and index.message_start_time > window_end:
                yield from drain()
                window = []
            window.append(index)
            window_end = max(window_end, index.message_end_time)
        yield from drain()
