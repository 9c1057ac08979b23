"""Flight phases and the detectors' building blocks of the flight computer.

Phase values are the ``phase`` constants of ``hybrid_msgs/FlightState`` (PAD=0 ... ABORT=9).

Nominal sequence (flight):
    PAD --arm--> ARMED --launch--> IGNITION --liftoff--> POWERED --burnout--> COAST
        --v <= 0--> APOGEE --drogue fired--> DROGUE --h <= h_main--> MAIN --at rest--> LANDED
Static fire: PAD -> ARMED -> IGNITION (burn on the stand) -> PAD (valve closed, disarmed).
ABORT is entered from ARMED, IGNITION, POWERED or COAST. An abort on the ground ends there.
An abort in flight keeps ``phase`` = ABORT but the recovery logic runs on the *track* phase
(COAST -> APOGEE -> DROGUE -> MAIN -> LANDED), so the drogue still opens at apogee (the
lowest dynamic pressure: the safe moment) and the main at its altitude.

The event names are in ``components.flight_events``, the service interlocks in
``components.flight_services``, the phase logic in ``components.flight_sequence``.
"""

from __future__ import annotations

from collections import deque
from enum import IntEnum


class Phase(IntEnum):
    """hybrid_msgs/FlightState phase constants."""

    PAD = 0
    ARMED = 1
    IGNITION = 2
    POWERED = 3
    COAST = 4
    APOGEE = 5
    DROGUE = 6
    MAIN = 7
    LANDED = 8
    ABORT = 9


GROUND_PHASES = frozenset({Phase.PAD, Phase.ARMED, Phase.IGNITION})
ABORTABLE = frozenset({Phase.ARMED, Phase.IGNITION, Phase.POWERED, Phase.COAST})
UNDER_CANOPY = frozenset({Phase.DROGUE, Phase.MAIN})

class Debounce:
    """True once a condition has held continuously for ``hold_s`` (sim time, seconds)."""

    __slots__ = ("hold_s", "_since")

    def __init__(self, hold_s: float) -> None:
        self.hold_s = float(hold_s)
        self._since: float | None = None

    def reset(self) -> None:
        """Forget the running interval."""
        self._since = None

    def update(self, condition: bool, t_s: float) -> bool:
        """Feed one observation at ``t_s``; True while the condition has held >= hold_s."""
        if not condition:
            self._since = None
            return False
        if self._since is None:
            self._since = t_s
        return t_s - self._since >= self.hold_s - 1e-12


class WindowSlope:
    """Least-squares slope of samples z(t) over the last ``window_s`` (running sums).

    Landing detection uses it on the raw barometric altitude: it does not depend on the
    accelerometer-driven filter, which keeps its descent velocity for a while when a
    touchdown is too short for the IMU to record (a velocity step with no sampled impulse).
    """

    __slots__ = ("window_s", "_samples", "_t0", "_n", "_st", "_sz", "_stt", "_stz")

    def __init__(self, window_s: float) -> None:
        self.window_s = float(window_s)
        self.reset()

    def reset(self) -> None:
        """Drop all samples."""
        self._samples: deque[tuple[float, float]] = deque()
        self._t0: float | None = None
        self._n = 0
        self._st = self._sz = self._stt = self._stz = 0.0

    def _acc(self, t: float, z: float, sign: float) -> None:
        self._n += int(sign)
        self._st += sign * t
        self._sz += sign * z
        self._stt += sign * t * t
        self._stz += sign * t * z

    def add(self, t_s: float, z: float) -> None:
        """Add one sample and drop those older than the window."""
        if self._t0 is None:
            self._t0 = t_s
        t = t_s - self._t0
        self._samples.append((t, z))
        self._acc(t, z, 1.0)
        while self._samples and self._samples[0][0] < t - self.window_s - 1e-9:
            self._acc(*self._samples.popleft(), -1.0)

    def slope(self) -> float | None:
        """dz/dt over a full window, or None while the samples span less than the window."""
        if self._n < 3 or self._samples[-1][0] - self._samples[0][0] < self.window_s - 1e-6:
            return None
        den = self._n * self._stt - self._st * self._st
        if den <= 0.0:
            return None
        return (self._n * self._stz - self._st * self._sz) / den
