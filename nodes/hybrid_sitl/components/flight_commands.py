"""What the flight computer commands and announces, and the messages that carry it.

Part of ``components.flight_computer``. One :class:`Commands` per run holds the main valve
position, the igniter command, the recovery stages to deploy and the events to announce;
:meth:`Commands.messages` turns them into the step's messages:

- ``/fc/valve_cmd`` (hybrid_msgs/ValveCommand ``position`` [1]) and ``/fc/igniter_cmd``
  (hybrid_msgs/IgniterCommand ``fire``): at the first step and whenever they change;
- ``/fc/recovery_cmd`` (hybrid_msgs/RecoveryCommand ``stage``): once per deployment;
- ``/fc/events`` (hybrid_msgs/FlightEvent ``name``, ``detail``): each event once.

Every message is canonical as built (every field, Python scalars, a header dict of its own:
``FlightComputer.canonical_outputs``).
"""

from __future__ import annotations

from hybrid_sitl.components import flight_events as ev
from hybrid_sitl.components.base import Msg, header
from hybrid_sitl.topics import FC_EVENTS, IGNITER_CMD, RECOVERY_CMD, VALVE_CMD

__all__ = ["Commands"]


class Commands:
    """The valve, igniter and recovery commands and the event queue (see the module doc)."""

    __slots__ = ("valve_position", "igniter_fire", "_events", "_stages", "_first",
                 "_sent_valve", "_sent_igniter")

    def __init__(self) -> None:
        self.valve_position = 0.0          # [1] commanded main valve position, 0 closed
        self.igniter_fire = False
        self._events: list[tuple[str, str]] = []
        self._stages: list[int] = []
        self._first = True
        self._sent_valve: float | None = None
        self._sent_igniter: bool | None = None

    def emit(self, name: str, detail: str = "") -> None:
        """Announce an event (``components.flight_events``) at this step."""
        self._events.append((name, detail))

    def set_valve(self, position: float, why: str) -> None:
        """Command the main valve; a change announces VALVE_OPENED or VALVE_CLOSED, saying
        ``why``."""
        if position != self.valve_position:
            self.valve_position = position
            self.emit(ev.VALVE_OPENED if position > 0.0 else ev.VALVE_CLOSED,
                      ev.valve(position, why))

    def deploy(self, stage: int) -> None:
        """Command a recovery stage (``components.recovery_stages``) at this step."""
        self._stages.append(stage)

    def messages(self, t_ns: int) -> dict[str, list[Msg]]:
        """The step's command and event messages, stamped ``t_ns``; empties the queues."""
        valve: list[Msg] = []
        igniter: list[Msg] = []
        recovery: list[Msg] = []
        events: list[Msg] = []
        if self._first or self._sent_valve != self.valve_position:
            valve.append({"header": header(t_ns), "position": float(self.valve_position)})
            self._sent_valve = self.valve_position
        if self._first or self._sent_igniter != self.igniter_fire:
            igniter.append({"header": header(t_ns), "fire": bool(self.igniter_fire)})
            self._sent_igniter = self.igniter_fire
        self._first = False
        if self._stages:
            recovery = [{"header": header(t_ns), "stage": s} for s in self._stages]
            self._stages = []
        if self._events:
            events = [{"header": header(t_ns), "name": n, "detail": d} for n, d in self._events]
            self._events = []
        return {VALVE_CMD: valve, IGNITER_CMD: igniter, RECOVERY_CMD: recovery,
                FC_EVENTS: events}
