"""Telemetry logs (.tlog): every MAVLink frame of a connection, in and out, as MAVProxy and
QGroundControl write them.

Format: for each frame, an 8-byte big-endian unsigned timestamp in microseconds since the
Unix epoch (wall time), then the frame's bytes. pymavlink reads it back
(``mavutil.mavlink_connection("x.tlog")``, ``mavlogdump.py``).

Naming: the bridge writes one file per connection next to the run's bag: connection 1 of
bag ``bags/run`` is ``bags/run.tlog``, connection n > 1 is ``bags/run.n.tlog``
(:func:`tlog_path`).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import BinaryIO

FLUSH_PERIOD_S = 1.0


def tlog_path(base: str | Path, connection: int) -> Path:
    """The .tlog of connection ``connection`` (from 1) for the base path ``base``."""
    base = Path(base)
    name = base.name[:-5] if base.name.endswith(".tlog") else base.name
    suffix = ".tlog" if connection == 1 else f".{connection}.tlog"
    return base.with_name(name + suffix)


class TlogWriter:
    """Appends timestamped frames to one .tlog; flushed at least every second."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._fh: BinaryIO | None = open(self.path, "ab")  # noqa: SIM115 - closed in close()
        self._next_flush = time.monotonic() + FLUSH_PERIOD_S
        self.frames = 0

    def write(self, frame: bytes, unix_s: float | None = None) -> None:
        """One frame stamped with ``unix_s`` (now by default)."""
        if self._fh is None:
            return
        t = time.time() if unix_s is None else unix_s
        self._fh.write(int(t * 1e6).to_bytes(8, "big") + frame)
        self.frames += 1
        now = time.monotonic()
        if now >= self._next_flush:
            self._next_flush = now + FLUSH_PERIOD_S
            self._fh.flush()

    def close(self) -> None:
        """Flush and close (idempotent)."""
        if self._fh is not None:
            self._fh.close()
            self._fh = None
