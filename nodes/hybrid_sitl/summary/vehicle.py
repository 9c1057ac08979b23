"""Flight figures from the recorded vehicle truth (/vehicle/environment, /vehicle/odom,
/sim/events).

Definitions (heights are the CG's, above the pad unless named ``..._asl``):
- ``apogee_m``, ``apogee_time_s``: from the vehicle's APOGEE event (located inside the
  integration substep); without it, the parabola through the three highest samples.
- ``launch_altitude_m``: the pad above mean sea level.
- ``max_q_pa``, ``max_q_time_s``, ``max_q_altitude_m``: the largest dynamic pressure of the
  ascent (samples up to apogee; the VT paper's "Max q": a ballistic re-entry can exceed it
  on the way down), located between samples by the parabola through the largest sample
  and its two neighbours (its vertex if it lies between them); the altitude is the
  parabola through the same three altitude samples at that time. A run that ends still
  climbing has no apogee (None) and its whole record counts as ascent; nor has a vehicle
  that never moved (the 3-DOF attitude mode holds it in place).
- ``max_speed_m_s`` (odometry), ``max_mach``, ``max_acceleration_m_s2`` (magnitude of the
  CG acceleration): sample maxima over the flight (these peak at burnout, a kink, where a
  parabola would overshoot).
- ``rail_exit_speed_m_s``: the CG speed when the vehicle left the rail (RAIL_EXIT).
- ``thrust_end_time_s``, ``thrust_end_altitude_m``, ``thrust_end_speed_m_s``: when the
  main-motor thrust fell to the vehicle's ``burnout_thrust_fraction`` of its peak (the
  vehicle's truth BURNOUT event; the state is the one at that motor message's time). Not
  the flight computer's BURNOUT, which is what its sensors showed (a chamber pressure fall
  or a low axial acceleration: with N2O the end of the liquid phase, seconds earlier):
  see its event's ``detail``.
- ``touchdown_time_s``, ``touchdown_speed_m_s``, ``touchdown_distance_m`` (horizontal, from
  the pad): the vehicle's ground contact (its truth TOUCHDOWN event); the flight computer's
  LANDED, when it saw itself at rest, is ``fc_landed_time_s`` (``summary.flight``);
  ``touchdown_east_m`` and ``touchdown_north_m`` are the touchdown point in the world frame
  (ENU, from the pad).
- ``min_static_margin_cal``: the smallest static margin between rail exit and apogee.
- ``parachute_deployments``: ``{stage, time_s, altitude_m}`` per deployed canopy (stage 1
  drogue, 2 main, as hybrid_msgs/RecoveryCommand), at the command's time.
Figures from the vehicle's truth events read their ``key=value`` details
(:func:`parse_detail`).
Figures that a run did not reach are None.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from itertools import repeat
from operator import add
from typing import Any

from hybrid_sitl import topics
from hybrid_sitl.components.recovery_stages import STAGE_OF_EVENT
from hybrid_sitl.engine.record import Record
from hybrid_sitl.summary import column, float_column, json_safe, messages, times_s, topic_records

__all__ = ["REQUIRES", "parse_detail", "summarize"]

REQUIRES = (topics.ENVIRONMENT,)


def parse_detail(detail: str) -> dict[str, float]:
    """The ``key=value`` pairs of a vehicle FlightEvent's detail as floats."""
    out = {}
    for item in detail.split():
        key, sep, value = item.partition("=")
        if sep:
            try:
                out[key] = float(value)
            except ValueError:
                continue
    return out


def _parabola_peak(ts: Sequence[float], ys: Sequence[float], i: int
                   ) -> tuple[float, float, tuple[float, float, float] | None]:
    """(t, y) of the vertex of the parabola through samples i-1, i, i+1 (or sample i)."""
    if i <= 0 or i >= len(ys) - 1:
        return ts[i], ys[i], None
    t0, t1, t2 = ts[i - 1], ts[i], ts[i + 1]
    y0, y1, y2 = ys[i - 1], ys[i], ys[i + 1]
    d = (t0 - t1) * (t0 - t2) * (t1 - t2)
    a = (t2 * (y1 - y0) + t1 * (y0 - y2) + t0 * (y2 - y1)) / d
    b = (t2 * t2 * (y0 - y1) + t1 * t1 * (y2 - y0) + t0 * t0 * (y1 - y2)) / d
    if a >= 0.0:
        return t1, y1, None
    tv = -b / (2.0 * a)
    if not t0 <= tv <= t2:
        return t1, y1, None
    return tv, _lagrange((t0, t1, t2), (y0, y1, y2), tv), (t0, t1, t2)


def _lagrange(ts: Sequence[float], ys: Sequence[float], t: float) -> float:
    t0, t1, t2 = ts
    y0, y1, y2 = ys
    return (y0 * (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2))
            + y1 * (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2))
            + y2 * (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1)))


def _norms(x: Iterable[float], y: Iterable[float], z: Iterable[float]) -> list[float]:
    """``math.sqrt(x ** 2 + y ** 2 + z ** 2)`` element by element."""
    return list(map(math.sqrt, map(add, map(add, map(pow, x, repeat(2)),
                                           map(pow, y, repeat(2))), map(pow, z, repeat(2)))))


def summarize(records: Sequence[Record],
              by_topic: Mapping[str, Sequence[Record]] | None = None) -> dict[str, Any]:
    """The vehicle figures of a run (module docstring for the definitions).

    ``by_topic``: the records grouped by topic (``hybrid_sitl.summary.group_by_topic``),
    when the caller has them.
    """
    env = topic_records(records, by_topic, topics.ENVIRONMENT)
    odom = topic_records(records, by_topic, topics.ODOM)
    events: dict[str, dict[str, float]] = {}
    deployments = []
    for r in topic_records(records, by_topic, topics.SIM_EVENTS):
        kv = parse_detail(r.msg.get("detail", ""))
        name = r.msg.get("name", "")
        events.setdefault(name, kv)
        if name in STAGE_OF_EVENT:
            deployments.append({"stage": STAGE_OF_EVENT[name], "time_s": kv.get("t_s"),
                                "altitude_m": kv.get("altitude_m")})
    out: dict[str, Any] = {"parachute_deployments": deployments}
    if not env:
        return out
    msgs = messages(env)
    ts = times_s(env)
    alt = float_column(msgs, "altitude_agl_m")
    first = env[0].msg
    out["launch_altitude_m"] = float(first["altitude_asl_m"]) - float(first["altitude_agl_m"])

    if "APOGEE" in events:
        out["apogee_m"] = events["APOGEE"].get("altitude_m")
        out["apogee_time_s"] = events["APOGEE"].get("t_s")
    else:
        i = max(range(len(alt)), key=alt.__getitem__)
        if i == len(alt) - 1 and len(alt) > 1:   # still climbing when the run ended
            out["apogee_m"], out["apogee_time_s"] = None, None
        elif min(alt) == max(alt):   # never moved (3-DOF attitude: held in place)
            out["apogee_m"], out["apogee_time_s"] = None, None
        else:
            t_top, z_top, _ = _parabola_peak(ts, alt, i)
            out["apogee_m"], out["apogee_time_s"] = z_top, t_top

    t_apogee = out["apogee_time_s"]
    n_asc = sum(1 for t in ts if t <= t_apogee) if t_apogee is not None else len(ts)
    q = float_column(msgs, "dynamic_pressure_pa")
    i = max(range(max(n_asc, 1)), key=q.__getitem__)
    t_q, q_max, around = _parabola_peak(ts, q, i)
    out["max_q_pa"] = q_max
    out["max_q_time_s"] = t_q
    out["max_q_altitude_m"] = (_lagrange(around, tuple(alt[i - 1:i + 2]), t_q)
                               if around is not None else alt[i])

    velocity = column(messages(odom), "twist", "twist", "linear")
    speeds = _norms(column(velocity, "x"), column(velocity, "y"), column(velocity, "z"))
    out["max_speed_m_s"] = max(speeds) if speeds else None
    out["max_mach"] = max(float_column(msgs, "mach"))
    out["max_acceleration_m_s2"] = max(_norms(
        float_column(msgs, "acceleration_east_m_s2"),
        float_column(msgs, "acceleration_north_m_s2"),
        float_column(msgs, "acceleration_up_m_s2")))

    rail_exit = events.get("RAIL_EXIT", {})
    out["rail_exit_speed_m_s"] = rail_exit.get("speed_m_s")
    thrust_end = events.get("BURNOUT", {})
    out["thrust_end_time_s"] = thrust_end.get("t_s")
    out["thrust_end_altitude_m"] = thrust_end.get("altitude_m")
    out["thrust_end_speed_m_s"] = thrust_end.get("speed_m_s")

    t_exit = rail_exit.get("t_s", math.inf)
    t_end = t_apogee if t_apogee is not None else math.inf
    ascent = [m for m, t in zip(msgs, ts, strict=True) if t_exit <= t <= t_end]
    margins = [sm for sm in float_column(ascent, "static_margin_cal") if math.isfinite(sm)]
    out["min_static_margin_cal"] = min(margins) if margins else None

    touchdown = events.get("TOUCHDOWN", {})
    out["touchdown_time_s"] = touchdown.get("t_s")
    out["touchdown_speed_m_s"] = touchdown.get("speed_m_s")
    out["touchdown_distance_m"] = touchdown.get("distance_m")
    out["touchdown_east_m"] = touchdown.get("east_m")
    out["touchdown_north_m"] = touchdown.get("north_m")
    return json_safe(out)
