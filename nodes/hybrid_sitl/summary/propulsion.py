"""Propulsion summary of a run from the recorded /motor/state and /feed/state messages.

Definitions:
- ``peak_thrust_n`` / ``peak_thrust_time_s``: the largest ``thrust_n`` on /motor/state and
  the first time it occurs.
- ``peak_chamber_pressure_pa``: the largest ``chamber_pressure_pa``.
- ``total_impulse_n_s``: trapezoidal integral of ``thrust_n`` over the recorded times.
- ``burn_time_s``: the span from the first to the last sample whose thrust exceeds 5 % of
  the peak thrust (0 when there is no thrust).
- ``liquid_depletion_time_s``: the first /feed/state time at which its ``phase`` field
  differs from the phase it had when oxidiser first flowed (the liquid-to-vapour change);
  NaN when the phase never changes or there is no /feed/state.
- ``oxidiser_expelled_kg``: ``n2o_expelled_kg`` of the last /feed/state (FeedState phase
  PHASE_LIQUID=1, PHASE_VAPOUR=2, PHASE_EMPTY=3); without that field, the integral of
  ``oxidiser_mass_flow_kg_s`` (the feed publishes step averages, so the sum over steps).
- ``fuel_burned_kg``: ``fuel_burned_kg`` of the last /motor/state.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hybrid_sitl import topics
from hybrid_sitl.engine.record import Record
from hybrid_sitl.summary import float_column, messages, times_s, topic_records
from hybrid_sitl.timebase import ns_to_s

__all__ = ["summarize"]

BURN_THRESHOLD = 0.05


def _series(records: Sequence[Record], key: str) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] and values of ``key`` of the records (of one topic) whose message has it."""
    rows = [r for r in records if key in r.msg]
    if not rows:
        return np.zeros(0), np.zeros(0)
    return (np.asarray(times_s(rows), np.float64),
            np.asarray(float_column(messages(rows), key), np.float64))


def _depletion_time(feed: Sequence[Record]) -> float:
    start: Any = None
    for r in feed:
        if "phase" not in r.msg:
            continue
        if start is None:
            if float(r.msg.get("oxidiser_mass_flow_kg_s", 0.0)) > 0.0:
                start = r.msg["phase"]
            continue
        if r.msg["phase"] != start:
            return ns_to_s(r.t_ns)
    return math.nan


def summarize(records: Sequence[Record],
              by_topic: Mapping[str, Sequence[Record]] | None = None) -> dict[str, float]:
    """The propulsion figures of a run (see the module docstring for the definitions).

    ``by_topic``: the records grouped by topic (``hybrid_sitl.summary.group_by_topic``),
    when the caller has them.
    """
    motor = topic_records(records, by_topic, topics.MOTOR_STATE)
    feed = topic_records(records, by_topic, topics.FEED_STATE)
    t, thrust = _series(motor, "thrust_n")
    _, pc = _series(motor, "chamber_pressure_pa")
    out: dict[str, float] = {"peak_thrust_n": 0.0, "peak_thrust_time_s": math.nan,
                             "peak_chamber_pressure_pa": float(pc.max()) if len(pc) else 0.0,
                             "total_impulse_n_s": 0.0, "burn_time_s": 0.0}
    if len(t):
        i = int(np.argmax(thrust))
        peak = float(thrust[i])
        out["peak_thrust_n"] = peak
        out["peak_thrust_time_s"] = float(t[i]) if peak > 0.0 else math.nan
        out["total_impulse_n_s"] = float(np.trapezoid(thrust, t)) if len(t) > 1 else 0.0
        if peak > 0.0:
            above = np.nonzero(thrust > BURN_THRESHOLD * peak)[0]
            out["burn_time_s"] = float(t[above[-1]] - t[above[0]])
    if feed and "n2o_expelled_kg" in feed[-1].msg:
        out["oxidiser_expelled_kg"] = float(feed[-1].msg["n2o_expelled_kg"])
    else:
        tf, flow = _series(feed, "oxidiser_mass_flow_kg_s")
        # Step-average flows: flow[k] is the mean over (t[k-1], t[k]].
        out["oxidiser_expelled_kg"] = float(np.sum(flow[1:] * np.diff(tf))) if len(tf) > 1 \
            else 0.0
    out["liquid_depletion_time_s"] = _depletion_time(feed)
    out["fuel_burned_kg"] = float(motor[-1].msg.get("fuel_burned_kg", 0.0)) if motor else 0.0
    return out
