"""Main oxidiser valve: position 0 (closed) .. 1 (open) slewing at a finite rate.

A full stroke takes ``opening_time_s`` (closed -> open) or ``closing_time_s`` (open ->
closed); partial moves take the proportional time (constant slew rate). The Stanford 3-inch
rocket's pneumatically actuated 3/8" ball valve opened in about 0.15 s (Stanford paper,
"Externally Actuated Oxidizer Flow Valve"). The position is used as the open-area fraction
of the feed (a linear flow characteristic; a real ball valve is not linear, a shaped
characteristic would go here).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hybrid_sitl.models.errors import require_non_negative, require_range

__all__ = ["ValveParams", "command_position", "mean_position", "slew", "time_to_reach"]


@dataclass(frozen=True, slots=True)
class ValveParams:
    """Stroke times and the position at t = 0."""

    opening_time_s: float = 0.15
    closing_time_s: float = 0.15
    initial_position: float = 0.0

    def __post_init__(self) -> None:
        require_non_negative("opening_time_s", self.opening_time_s)
        require_non_negative("closing_time_s", self.closing_time_s)
        require_range("initial_position", self.initial_position, 0.0, 1.0)


def slew(position: float, command: float, dt_s: float, p: ValveParams) -> float:
    """Position after ``dt_s`` moving toward ``command`` (clamped to [0, 1])."""
    target = min(max(command, 0.0), 1.0)
    if target > position:
        if p.opening_time_s == 0.0:
            return target
        return min(target, position + dt_s / p.opening_time_s)
    if target < position:
        if p.closing_time_s == 0.0:
            return target
        return max(target, position - dt_s / p.closing_time_s)
    return position


def mean_position(position: float, command: float, dt_s: float, p: ValveParams) -> float:
    """Exact time average of the position over the next ``dt_s`` (piecewise-linear path)."""
    end = slew(position, command, dt_s, p)
    if end == position or dt_s <= 0.0:
        return position
    stroke = p.opening_time_s if end > position else p.closing_time_s
    t_move = abs(end - position) * stroke   # time spent moving, <= dt_s
    moving = 0.5 * (position + end) * t_move
    return (moving + end * (dt_s - t_move)) / dt_s


def command_position(raw: float, held: float) -> float:
    """The set-point a /fc/valve_cmd ``position`` gives: clamped to [0, 1]; a non-finite
    value is ignored (``held`` stays). The feed and the motor apply commands through this
    one function, so both see the same valve."""
    pos = float(raw)
    if not math.isfinite(pos):
        return held
    return min(max(pos, 0.0), 1.0)


def time_to_reach(position: float, command: float, target: float, p: ValveParams) -> float:
    """Time [s] until the position, moving toward ``command``, first reaches ``target``
    (0 if it is already there or beyond in the direction of motion; inf if it never does)."""
    end = min(max(command, 0.0), 1.0)
    if end > position:
        if target <= position:
            return 0.0
        if target > end:
            return math.inf
        return (target - position) * p.opening_time_s
    if end < position:
        if target >= position:
            return 0.0
        if target < end:
            return math.inf
        return (position - target) * p.closing_time_s
    return 0.0 if target == position else math.inf
