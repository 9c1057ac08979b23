"""The flight computer's services and their interlocks (``components.flight_computer``).

Four std_srvs/Trigger services, served by the nodes generically from
``FlightComputer.services`` (service name -> method ``method(t_ns) -> (success, message)``):

- ``/fc/arm``: only on the pad, disarmed, never after an abort or a completed static fire;
- ``/fc/disarm``: only when armed and the sequence has not started;
- ``/fc/launch``: only when armed (starts the ignition sequence);
- ``/fc/abort``: from ARMED through COAST (nothing to abort otherwise).

The effect of an accepted request (``components.flight_sequence``) is published at the
next step; a refusal says why, in the response's ``message``.
"""

from __future__ import annotations

from hybrid_sitl.components.flight_phases import ABORTABLE, Phase

__all__ = ["SERVICES", "check_abort", "check_arm", "check_disarm", "check_launch"]

#: service name -> FlightComputer method
SERVICES: dict[str, str] = {f"/fc/{n}": n for n in ("arm", "disarm", "launch", "abort")}


def check_arm(phase: Phase, aborted: bool) -> tuple[bool, str]:
    """Interlock of /fc/arm: only on the pad, disarmed, never after an abort."""
    if aborted:
        return False, "refused: the flight computer has aborted; reset the run to re-arm"
    if phase != Phase.PAD:
        return False, f"refused: arm only on the pad (phase is {phase.name})"
    return True, "armed"


def check_disarm(phase: Phase, aborted: bool) -> tuple[bool, str]:
    """Interlock of /fc/disarm: only when armed and the sequence has not started."""
    if aborted:
        return False, "refused: already aborted and safe"
    if phase != Phase.ARMED:
        hint = "; use /fc/abort" if phase in ABORTABLE else ""
        return False, f"refused: disarm only when armed (phase is {phase.name}){hint}"
    return True, "disarmed"


def check_launch(phase: Phase, aborted: bool) -> tuple[bool, str]:
    """Interlock of /fc/launch: only when armed."""
    if aborted:
        return False, "refused: the flight computer has aborted"
    if phase != Phase.ARMED:
        return False, f"refused: launch only when armed (phase is {phase.name})"
    return True, "launch sequence started"


def check_abort(phase: Phase, aborted: bool) -> tuple[bool, str]:
    """Interlock of /fc/abort: from ARMED through COAST (nothing to abort otherwise)."""
    if aborted:
        return False, "refused: already aborted"
    if phase not in ABORTABLE:
        why = {Phase.PAD: "disarmed on the pad, nothing to abort",
               Phase.LANDED: "already landed"}.get(phase, "recovery in progress, valve closed")
        return False, f"refused: {why} (phase is {phase.name})"
    return True, "abort commanded"
