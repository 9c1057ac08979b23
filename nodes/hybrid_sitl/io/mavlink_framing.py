"""Cutting MAVLink frames out of bytes that may hold anything.

A frame starts with 0xFD (MAVLink 2: 10-byte header, payload, CRC, 13-byte signature when
incompat flag 0x01 is set) or 0xFE (MAVLink 1: 6-byte header). A candidate is decoded by
pymavlink with every dialect it ships (length, and CRC with the message's CRC_EXTRA; a
message id none of them knows cannot be checked and is rejected); when it fails, the search goes on
from the byte after its start marker, so garbage costs at most the bytes it occupies and
never the valid frame behind it (pymavlink's own robust parser skips the whole claimed
length instead). Each rejected candidate and each run of bytes before a start marker
counts as one malformed input.
"""

from __future__ import annotations

from typing import Any

from pymavlink.dialects.v20 import all as dialect

STX_V1, STX_V2 = 0xFE, 0xFD
MAX_BUFFER = 4096      # a stream that never completes a frame is cut back to this


class Framer:
    """Frames of one connection; ``stream`` keeps a partial frame for the next bytes."""

    def __init__(self, stream: bool) -> None:
        self.stream = stream
        self.buf = bytearray()
        self.decoder = dialect.MAVLink(None, 0, 0)

    def feed(self, data: bytes) -> tuple[list[tuple[Any, bytes]], int]:
        """(message, frame bytes) of every good frame in ``data``, and the malformed count."""
        buf = self.buf + data if self.stream else bytearray(data)
        out: list[tuple[Any, bytes]] = []
        bad = 0
        i = 0
        n = len(buf)
        while i < n:
            start = _next_stx(buf, i)
            if start < 0:
                bad += 1
                i = n
                break
            if start > i:
                bad += 1            # junk before the marker
            if start + 3 > n:                   # not even the length yet
                if not self.stream:
                    bad += 1
                i = start if self.stream else n
                break
            length = _frame_length(buf, start)
            if length is None:                  # impossible flags: not a frame start
                bad += 1
                i = start + 1
                continue
            if start + length > n:
                if self.stream:
                    i = start                   # wait for the rest
                    break
                bad += 1
                i = start + 1
                continue
            frame = bytes(buf[start:start + length])
            try:
                msg = self.decoder.decode(bytearray(frame))
            except Exception:  # noqa: BLE001 - any failure to decode is a malformed frame
                bad += 1
                i = start + 1
                continue
            if isinstance(msg, dialect.MAVLink_unknown):   # no CRC_EXTRA: cannot be checked
                bad += 1
                i = start + 1
                continue
            out.append((msg, frame))
            i = start + length
        rest = buf[i:] if self.stream else bytearray()
        self.buf = rest[-MAX_BUFFER:]
        return out, bad


def _next_stx(buf: bytearray, i: int) -> int:
    a, b = buf.find(STX_V2, i), buf.find(STX_V1, i)
    if a < 0:
        return b
    return a if b < 0 else min(a, b)


def _frame_length(buf: bytearray, start: int) -> int | None:
    """The whole frame's length from its first three bytes; None for a MAVLink 2 header
    with unknown incompatibility flags (not a frame)."""
    payload = buf[start + 1]
    if buf[start] == STX_V1:
        return 6 + payload + 2
    flags = buf[start + 2]
    if flags & ~0x01:
        return None
    return 10 + payload + 2 + (13 if flags & 0x01 else 0)
