"""A campaign's progress line: runs done of the total, failed, rate and time left.

On a terminal it is one live line rewritten in place (at most every 0.5 s); otherwise
(a log, CI) a full line every ``interval_s`` and at the end. The rate counts only the runs
finished in this session (a resumed campaign's earlier runs are in ``done`` but not in the
rate).
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress", "clock"]


def clock(seconds: float) -> str:
    """``h:mm:ss`` (or ``m:ss``)."""
    s = int(round(max(seconds, 0.0)))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """Counts finished runs and shows them (module docstring)."""

    def __init__(self, total: int, done: int = 0, failed: int = 0, *, label: str = "runs",
                 stream: TextIO | None = None, interval_s: float = 10.0) -> None:
        self.total, self.done, self.failed = total, done, failed
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.interval_s = interval_s
        self._start_done = done
        self._t0 = time.monotonic()
        self._shown = -1e9

    def line(self) -> str:
        """The status as one line."""
        elapsed = time.monotonic() - self._t0
        new = self.done - self._start_done
        rate = new / elapsed if elapsed > 0 and new else 0.0
        left = (self.total - self.done) / rate if rate > 0 else None
        width = 24
        filled = int(width * self.done / self.total) if self.total else width
        bar = "#" * filled + "." * (width - filled)
        eta = clock(left) if left is not None else "?"
        speed = f"{rate:.2f}/s" if rate >= 1.0 else f"{rate * 60:.1f}/min"
        return (f"  [{bar}] {self.label} {self.done}/{self.total} done, {self.failed} failed,"
                f" {speed}, elapsed {clock(elapsed)}, left {eta}")

    def update(self, ok: bool | None = None) -> None:
        """Count one finished run (``ok`` False: failed; None: nothing finished) and show."""
        if ok is not None:
            self.done += 1
            self.failed += 0 if ok else 1
        now = time.monotonic()
        if self.tty:
            if ok is not None or now - self._shown >= 0.5:
                self.stream.write("\r" + self.line() + "\033[K")
                self.stream.flush()
                self._shown = now
        elif now - self._shown >= self.interval_s:
            self.stream.write(self.line() + "\n")
            self.stream.flush()
            self._shown = now

    def message(self, text: str) -> None:
        """A line of its own (a failed run), above the live line."""
        if self.tty:
            self.stream.write("\r\033[K")
        self.stream.write(text + "\n")
        self.stream.flush()
        self._shown = -1e9 if self.tty else self._shown

    def close(self) -> None:
        """The final status line."""
        if self.tty:
            self.stream.write("\r\033[K")
        self.stream.write(self.line() + "\n")
        self.stream.flush()
