"""What every run plot shares: time series out of recorded messages, the flight
computer's events, the burn window, and event lines on a time axis (matplotlib Axes)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from hybrid_sitl import topics
from hybrid_sitl.engine.record import Record
from hybrid_sitl.timebase import ns_to_s

__all__ = ["FLIGHT_EVENTS", "PA_PER_BAR", "STATIC_EVENTS", "burn_window_s", "fc_events",
           "mark_events", "series", "stamp_s"]

# Events worth a line on a plot (the FC publishes more, e.g. ARMED, VALVE_OPENED).
FLIGHT_EVENTS = ("IGNITION", "LAUNCH_DETECTED", "BURNOUT", "APOGEE", "DROGUE_DEPLOYED",
                 "MAIN_DEPLOYED", "LANDED", "ABORT")
STATIC_EVENTS = ("VALVE_OPENED", "IGNITION", "BURNOUT", "VALVE_CLOSED", "ABORT")
PA_PER_BAR = 1.0e5


def stamp_s(record: Record) -> float:
    """The header stamp of a record's message in seconds (its log time if it has none)."""
    hdr = record.msg.get("header")
    if isinstance(hdr, dict) and "stamp" in hdr:
        return ns_to_s(int(hdr["stamp"]))
    return ns_to_s(int(record.t_ns))


def series(records: Sequence[Record], topic: str, field: str) -> tuple[np.ndarray, np.ndarray]:
    """(time [s], value) of a numeric ``field`` on ``topic`` (dotted path for nested)."""
    ts, ys = [], []
    keys = field.split(".")
    for r in records:
        if r.topic != topic:
            continue
        v: Any = r.msg
        for k in keys:
            v = v.get(k) if isinstance(v, dict) else None
        if v is None:
            continue
        ts.append(stamp_s(r))
        ys.append(float(v))
    return np.asarray(ts, float), np.asarray(ys, float)


def fc_events(records: Sequence[Record], names: Sequence[str]) -> list[tuple[float, str]]:
    """(time [s], name) of the ``/fc/events`` whose name is in ``names``, in time order."""
    out = [(stamp_s(r), str(r.msg["name"])) for r in records
           if r.topic == topics.FC_EVENTS and str(r.msg["name"]) in names]
    return sorted(out, key=lambda e: e[0])


def burn_window_s(t_s: np.ndarray, thrust_n: np.ndarray) -> tuple[float, float] | None:
    """The span where thrust exceeds 1 % of its peak, widened by 15 % of it (+0.3 s) each
    side; None without thrust."""
    if len(t_s) == 0 or float(np.max(thrust_n)) <= 0.0:
        return None
    on = np.nonzero(thrust_n > 0.01 * float(np.max(thrust_n)))[0]
    t0, t1 = float(t_s[on[0]]), float(t_s[on[-1]])
    pad = 0.15 * (t1 - t0) + 0.3
    return max(float(t_s[0]), t0 - pad), min(float(t_s[-1]), t1 + pad)


def _group(events: list[tuple[float, str]], span_s: float) -> list[tuple[float, str]]:
    """Merge events closer than 1.5 % of the span into one label at the first's time."""
    groups: list[tuple[float, str]] = []
    for t, name in events:
        if groups and t - groups[-1][0] < 0.015 * span_s:
            groups[-1] = (groups[-1][0], f"{groups[-1][1]} / {name}")
        else:
            groups.append((t, name))
    return groups


def mark_events(ax: Any, events: list[tuple[float, str]], lo: float, hi: float,
                label: bool) -> None:
    """A dashed line per event in [lo, hi]; ``label`` writes the names (grouped when
    closer than 1.5 % of the span) along the top of the axes."""
    span = max(hi - lo, 1e-9)
    for t, text in _group([e for e in events if lo <= e[0] <= hi], span):
        ax.axvline(t, color="0.35", linestyle="--", linewidth=0.8, zorder=1)
        if label:
            ax.text(t, 0.98, f" {text}", transform=ax.get_xaxis_transform(), rotation=90,
                    va="top", ha="right", fontsize=7, color="0.2")
