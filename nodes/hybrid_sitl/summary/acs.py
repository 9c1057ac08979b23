"""Attitude-control figures from the recorded ACS thrusters (/acs/thruster_state), the
controller's state (/acs/state) and the vehicle's truth (/vehicle/odom).

Definitions (USU thesis chapter 6; angles in degrees):
- ``max_attitude_deviation_deg``: the largest deviation of the true nose elevation or
  azimuth from the target's over the run (the thesis' "elevation and heading angles were
  displaced by as much as 82 degrees"; Euler angles of ``models.frames``, the azimuth
  difference wrapped to +/-180). The target is the controller's (``/acs/state``, the latest
  one at each odometry stamp); without ``/acs/state``, the initial attitude.
- ``final_window_max_error_deg``: the largest true body-axis angle error (eq. 3.5 from the
  odometry, against the same target) on the controlled axes (``/acs/state``
  ``axis_enabled``; pitch and yaw without it) over the last ``WINDOW_S`` = 20 s of the run:
  the target envelope is held when it is within the envelope's half-width.
- ``acs_burns``: thruster firings (each off -> on edge of ``on``, every thruster).
- ``min_impulse_bit_n_s``: the minimum impulse bit J (eq. 6.4, J = F t_min, as the thesis
  calculates it per run) measured on the run's burns: for each complete burn, its impulse
  over the first ``min_activation_time_s`` of the controller (``/acs/state``; a shorter
  burn: all of it; without ``/acs/state``: all of it) plus its whole tail after the switch
  off (until the thruster fires again or the run ends), the thrust held over each step as
  the vehicle holds it (sum of F_k (t_{k+1} - t_k)); the smallest of them. A burn still on,
  or whose tail is above 1 % of its peak, at the end of the run does not count. None
  without a complete burn.
- ``acs_propellant_used_kg``: the thrusters' mass flow integrated the same way.
Without thrusters every figure is None.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hybrid_sitl import topics
from hybrid_sitl.engine.record import Record
from hybrid_sitl.models import phase_plane as pp
from hybrid_sitl.models.frames import euler_angles
from hybrid_sitl.summary import column, float_column, messages, topic_records

__all__ = ["REQUIRES", "WINDOW_S", "summarize"]

REQUIRES = (topics.THRUSTER_STATE, topics.ACS_STATE)
WINDOW_S = 20.0
TAIL_FRACTION = 0.01
KEYS = ("max_attitude_deviation_deg", "final_window_max_error_deg", "acs_burns",
        "min_impulse_bit_n_s", "acs_propellant_used_kg")


def _stamps_s(msgs: Sequence[Mapping[str, Any]]) -> np.ndarray:
    return np.asarray(float_column(msgs, "header", "stamp"), float) * 1e-9


def _thruster_figures(msgs: Sequence[Mapping[str, Any]], t_min_s: float) -> dict[str, Any]:
    """Burns, minimum impulse bit and propellant from /acs/thruster_state."""
    on_rows = column(msgs, "on")
    width = len(on_rows[0]) if on_rows else 0
    if width == 0:
        return {}
    t = _stamps_s(msgs)
    dt = np.append(np.diff(t), 0.0)                  # each sample held to the next one
    on = np.array(on_rows, dtype=bool)
    thrust = np.array(column(msgs, "thrust_n"), dtype=float)
    flow = np.array(column(msgs, "mass_flow_kg_s"), dtype=float)
    starts = on & ~np.vstack([np.zeros((1, width), bool), on[:-1]])
    impulse = np.vstack([np.zeros((1, width)), np.cumsum(thrust * dt[:, None], axis=0)])
    bits = []
    half = 0.5 * float(np.median(dt[:-1])) if len(t) > 1 else 0.0
    for j in range(width):
        edges = np.flatnonzero(starts[:, j])
        for b, s in enumerate(edges):
            end = int(edges[b + 1]) if b + 1 < len(edges) else len(t)
            offs = np.flatnonzero(~on[s:end, j])
            if len(offs) == 0 or (end == len(t)
                                  and thrust[-1, j] > TAIL_FRACTION * thrust[s:, j].max()):
                continue           # still on, or its tail not over, when the run ended
            off = s + int(offs[0])
            first = s + int(np.searchsorted(t[s:off] - t[s], t_min_s - half))
            bits.append(float(impulse[min(first, off), j] - impulse[s, j]
                              + impulse[end, j] - impulse[off, j]))
    return {"acs_burns": int(starts.sum()),
            "min_impulse_bit_n_s": min(bits) if bits else None,
            "acs_propellant_used_kg": float((flow * dt[:, None]).sum())}


def _targets(states: Sequence[Mapping[str, Any]], t_odom: np.ndarray,
             first: tuple[float, float, float]) -> tuple[list[np.ndarray], list[bool]]:
    """Target bank, elevation and azimuth [rad] at each odometry stamp, controlled axes."""
    if not states:
        return [np.full(len(t_odom), x) for x in first], [False, True, True]
    t_state = _stamps_s(states)
    idx = np.clip(np.searchsorted(t_state, t_odom, side="right") - 1, 0, len(states) - 1)
    target = [np.asarray(float_column(states, key), float)[idx]
              for key in ("target_bank_rad", "target_elevation_rad", "target_azimuth_rad")]
    return target, [bool(x) for x in states[-1]["axis_enabled"]]


def _attitude_figures(odom: Sequence[Mapping[str, Any]],
                      states: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The deviation and final-window figures from the truth (columns: flat float lists,
    so that tens of thousands of samples create no containers for the collector)."""
    t = _stamps_s(odom)
    orientation = column(odom, "pose", "pose", "orientation")    # the dicts, once
    w, x, y, z = (np.asarray(float_column(orientation, k), float) for k in "wxyz")
    euler = euler_angles(w, x, y, z)
    target, enabled = _targets(states, t, (float(euler[0][0]), float(euler[1][0]),
                                           float(euler[2][0])))
    d_elev = np.abs(euler[1] - target[1])
    d_azim = np.abs(pp.wrap_pi(euler[2] - target[2]))
    out: dict[str, Any] = {
        "max_attitude_deviation_deg": math.degrees(float(max(d_elev.max(), d_azim.max())))}
    axes = [i for i in range(3) if enabled[i]] or [1, 2]
    window = t >= t[-1] - WINDOW_S
    err = pp.errors_euler(*(a[window] for a in euler), *(a[window] for a in target))
    out["final_window_max_error_deg"] = math.degrees(
        float(max(np.abs(err[i]).max() for i in axes)))
    return out


def summarize(records: Sequence[Record],
              by_topic: Mapping[str, Sequence[Record]] | None = None) -> dict[str, Any]:
    """The ACS figures of a run (module docstring)."""
    thr = messages(topic_records(records, by_topic, topics.THRUSTER_STATE))
    states = messages(topic_records(records, by_topic, topics.ACS_STATE))
    odom = messages(topic_records(records, by_topic, topics.ODOM))
    out: dict[str, Any] = dict.fromkeys(KEYS)
    if thr:
        t_min = float(states[-1]["min_activation_time_s"]) if states else math.inf
        out.update(_thruster_figures(thr, t_min))
    if odom and (states or out["acs_burns"] is not None):
        out.update(_attitude_figures(odom, states))
    return out
