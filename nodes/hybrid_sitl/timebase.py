"""The one time base: integer nanoseconds of simulated time. Conversions live only here."""

from __future__ import annotations

NS_PER_S = 1_000_000_000


def s_to_ns(t_s: float) -> int:
    """Seconds (float) to integer nanoseconds, rounded to the nearest ns."""
    return int(round(t_s * NS_PER_S))


def ns_to_s(t_ns: int) -> float:
    """Integer nanoseconds to seconds."""
    return t_ns / NS_PER_S


def ns_to_stamp(t_ns: int) -> tuple[int, int]:
    """Integer nanoseconds to the (sec, nanosec) pair of builtin_interfaces/Time."""
    return t_ns // NS_PER_S, t_ns % NS_PER_S


def stamp_to_ns(sec: int, nanosec: int) -> int:
    """(sec, nanosec) of builtin_interfaces/Time to integer nanoseconds."""
    return sec * NS_PER_S + nanosec
