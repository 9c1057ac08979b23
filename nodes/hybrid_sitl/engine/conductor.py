"""What ``sim_clock`` decides, as plain code shared by the ROS node and the batch engine.

The conductor owns time (integer nanoseconds), knows the run's parameters and decides when
the run ends: at ``t_end_s``; after the step in which one of ``end_on_events`` was published
on ``/fc/events`` or ``/sim/events`` (plus ``end_delay_s``); or, whatever the flight computer
says, ``touchdown_grace_s`` after the plant's own ``TOUCHDOWN`` (the vehicle at rest on the
ground, from the truth state, on ``/sim/events``), so a flight computer that never reports
``LANDED`` cannot keep a finished flight running to the backstop. The graph's conductor
(``nodes/sim_clock.py``, ``nodes/container.py``) and the batch engine call the same
:class:`Conductor`, so both stop at the same step.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from hybrid_sitl.models.errors import require, require_non_negative, require_range
from hybrid_sitl.timebase import s_to_ns


@dataclass(frozen=True, slots=True)
class RunParams:
    """Parameters every node shares (the ``/**`` section)."""

    step_s: float = 0.005        # [s] lockstep exchange period (bus rate 1/step_s)
    seed: int = 0                # [1] run seed; every component derives its own generator

    def __post_init__(self) -> None:
        require_range("step_s", self.step_s, 1e-4, 0.1)
        require(self.seed >= 0, "seed", self.seed, "must be a non-negative integer")

    @property
    def step_ns(self) -> int:
        """The step in integer nanoseconds."""
        return s_to_ns(self.step_s)


@dataclass(frozen=True, slots=True)
class SimClockParams:
    """The ``sim_clock`` node's parameters."""

    t_end_s: float = 600.0                 # [s] hard end of the run in sim time
    end_on_events: tuple[str, ...] = ("LANDED",)  # event names that end the run
    end_delay_s: float = 0.0               # [s] keep running this long after an end event
    touchdown_grace_s: float = 5.0         # [s] after the vehicle's TOUCHDOWN the run ends this
    #                                        long later at the latest (LANDED may come first)
    strict_lockstep: bool = False          # a late message halts the run (exit 3) instead of a
    #                                        warning (graph engine; CI)
    real_time_factor: float = 0.0          # [1] 0 = as fast as possible, 1 = wall clock
    stall_timeout_s: float = 10.0          # [s] wall time a participant may take for a step
    startup_timeout_s: float = 60.0        # [s] wall time to wait for all participants
    participants: tuple[str, ...] = field(default=())  # extra participants (user nodes)
    isolate: tuple[str, ...] = ()          # nodes in processes of their own ("all": every one)
    scenario_name: str = ""                # for the run's summary (set by the launcher)
    summary_path: str = ""                 # where the graph writes the summary JSON
    report_dir: str = ""                   # where the graph writes the run report ("": none)

    def __post_init__(self) -> None:
        require(0.0 < self.t_end_s <= 1e6, "t_end_s", self.t_end_s, "must be in (0, 1e6] s")
        require_non_negative("end_delay_s", self.end_delay_s)
        require_range("touchdown_grace_s", self.touchdown_grace_s, 0.0, 600.0)
        require_range("real_time_factor", self.real_time_factor, 0.0, 1000.0)
        require(self.stall_timeout_s > 0.0, "stall_timeout_s", self.stall_timeout_s,
                "must be > 0 s")
        require(self.startup_timeout_s > 0.0, "startup_timeout_s", self.startup_timeout_s,
                "must be > 0 s")
        for name in self.end_on_events:
            require(name == name.upper() and name != "", "end_on_events", name,
                    "event names are upper case")


TOUCHDOWN = "TOUCHDOWN"   # the vehicle's ground contact (/sim/events, truth)


class Conductor:
    """Step counter and end conditions."""

    def __init__(self, run: RunParams, clock: SimClockParams) -> None:
        self.step_ns = run.step_ns
        self.last_step = clock.t_end_s and int(s_to_ns(clock.t_end_s) // self.step_ns)
        self.end_events = frozenset(clock.end_on_events)
        self.end_delay_steps = int(round(s_to_ns(clock.end_delay_s) / self.step_ns))
        self.grace_steps = int(round(s_to_ns(clock.touchdown_grace_s) / self.step_ns))
        self.end_reason = "t_end"
        self._end_at: int | None = None
        self._touchdown_end: int | None = None

    def time_ns(self, step: int) -> int:
        """Sim time of step ``step``."""
        return step * self.step_ns

    def observe_events(self, step: int, names: Iterable[str]) -> None:
        """Feed the event names published during ``step``."""
        if self._end_at is not None:
            return
        for name in names:
            if name in self.end_events:
                self._end_at = step + self.end_delay_steps
                self.end_reason = f"event {name}"
                return
            if name == TOUCHDOWN and self._touchdown_end is None:
                self._touchdown_end = step + self.grace_steps

    def observe(self, step: int, events: Sequence[dict[str, Any]]) -> None:
        """Feed the hybrid_msgs/FlightEvent dicts published during ``step``."""
        self.observe_events(step, [m["name"] for m in events])

    def is_last(self, step: int) -> bool:
        """True when ``step`` is the final step of the run."""
        if self._end_at is not None and step >= self._end_at:
            return True
        if self._touchdown_end is not None and step >= self._touchdown_end:
            self.end_reason = "touchdown"
            return True
        return step >= self.last_step
