"""Flight-computer summary: its events with the true altitude then, and its apogee estimate.

Keys:
- ``events``: one ``{name, time_s, altitude_m, detail}`` per ``/fc/events`` message, in
  order: what the flight computer detected or did (the names and their meanings are in
  hybrid_msgs/FlightEvent.msg), ``time_s`` the event's stamp, ``altitude_m`` the TRUE height
  above the pad at that time, linearly interpolated in the recorded ``/vehicle/odom`` pose z
  (clamped to the first/last sample; 0 when no odometry was recorded, e.g. a static fire),
  ``detail`` the event's own text (what was detected, then ``key=value`` figures). The
  vehicle's truth events are the figures of ``summary.vehicle`` (``thrust_end_time_s``,
  ``touchdown_time_s``, ...): the flight computer's BURNOUT is a chamber pressure fall or a
  low axial acceleration (with N2O the end of the liquid phase), not the end of thrust.
- ``fc_apogee_estimate_m``: the FC's apogee estimate (``apogee_altitude_m`` of the last
  ``/fc/state``) once it has reported APOGEE, else None.
- ``fc_final_phase``: name of the last published phase; ``fc_abort_reason``: the reason of
  the first ABORT event, else None.
- ``fc_landed_time_s``: when the flight computer reported ``LANDED`` (the stamp of its first
  LANDED event), None if it never did (the run then ended on the plant's touchdown plus
  ``touchdown_grace_s``, or at ``t_end_s``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hybrid_sitl.components.flight_events import ABORT, APOGEE, LANDED
from hybrid_sitl.components.flight_phases import Phase
from hybrid_sitl.engine.record import Record
from hybrid_sitl.summary import float_column, messages, topic_records
from hybrid_sitl.timebase import ns_to_s
from hybrid_sitl.topics import FC_EVENTS, FC_STATE, ODOM, SIM_EVENTS

REQUIRES = (FC_EVENTS, FC_STATE, SIM_EVENTS)


def _stamp_ns(record: Record) -> int:
    hdr = record.msg.get("header")
    if isinstance(hdr, dict) and "stamp" in hdr:
        return int(hdr["stamp"])
    return int(record.t_ns)


def true_altitude_m(records: Sequence[Record], times_s: Sequence[float]) -> list[float]:
    """True height above the pad at ``times_s`` from recorded /vehicle/odom (0 if none)."""
    if not len(times_s):
        return []
    odom = [r for r in records if r.topic == ODOM]
    if not odom:
        return [0.0 for _ in times_s]
    t_odom = np.asarray(list(map(ns_to_s, map(_stamp_ns, odom))), np.float64)
    z_odom = np.asarray(float_column(messages(odom), "pose", "pose", "position", "z"),
                        np.float64)
    order = np.argsort(t_odom, kind="stable")
    t_arr, z_arr = t_odom[order], z_odom[order]
    return [float(v) for v in np.interp(np.asarray(times_s, dtype=float), t_arr, z_arr)]


def summarize(records: Sequence[Record],
              by_topic: Mapping[str, Sequence[Record]] | None = None) -> dict[str, Any]:
    """The flight-computer figures of a run (see the module docstring).

    ``by_topic``: the records grouped by topic (``hybrid_sitl.summary.group_by_topic``),
    when the caller has them.
    """
    fc_events = topic_records(records, by_topic, FC_EVENTS)
    times = [ns_to_s(_stamp_ns(r)) for r in fc_events]
    alts = true_altitude_m(topic_records(records, by_topic, ODOM), times)
    events = [{"name": str(r.msg["name"]), "time_s": t, "altitude_m": z,
               "detail": str(r.msg.get("detail", ""))}
              for r, t, z in zip(fc_events, times, alts, strict=True)]
    states = topic_records(records, by_topic, FC_STATE)
    last = states[-1].msg if states else None
    apogee = None
    if last is not None and any(e["name"] == APOGEE for e in events):
        apogee = float(last["apogee_altitude_m"])
    abort_reason = next((e["detail"] for e in events if e["name"] == ABORT), None)
    landed = next((e["time_s"] for e in events if e["name"] == LANDED), None)
    return {
        "events": events,
        "fc_landed_time_s": landed,
        "fc_apogee_estimate_m": apogee,
        "fc_final_phase": Phase(int(last["phase"])).name if last is not None else None,
        "fc_abort_reason": abort_reason,
    }
