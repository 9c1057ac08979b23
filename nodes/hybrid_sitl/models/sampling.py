"""One sample schedule for every sensor and transducer, in integer nanoseconds.

A sensor sampling at ``rate_hz`` takes sample k at ``k * period_ns`` of sim time, with
``period_ns = round(1e9 / rate_hz)``: the same schedule whatever the bus step, the same
meaning of ``rate_hz`` for the IMU, the barometer, the GPS and the pressure transducers.
Each sample is stamped with its own time and published on the bus step it falls in
(``(t_{k-1}, t_k]``), so a fast sensor on a slow bus gives several samples a step.
"""

from __future__ import annotations

from hybrid_sitl.models.errors import require_positive
from hybrid_sitl.timebase import NS_PER_S

__all__ = ["SampleClock"]


class SampleClock:
    """The schedule of one sensor: which samples are due by a time, and when each is."""

    def __init__(self, rate_hz: float) -> None:
        require_positive("rate_hz", rate_hz)
        self.period_ns = max(round(NS_PER_S / rate_hz), 1)
        self.next_ns = 0

    def due(self, t_ns: int) -> bool:
        """True if a sample is due at or before ``t_ns``."""
        return self.next_ns <= t_ns

    def take(self, t_ns: int) -> int | None:
        """The time of the next sample due by ``t_ns`` (and move past it), or None."""
        if self.next_ns > t_ns:
            return None
        stamp = self.next_ns
        self.next_ns += self.period_ns
        return stamp

    def stamps(self, t_ns: int) -> list[int]:
        """The times of every sample due by ``t_ns`` (and move past them)."""
        out = []
        while self.next_ns <= t_ns:
            out.append(self.next_ns)
            self.next_ns += self.period_ns
        return out
