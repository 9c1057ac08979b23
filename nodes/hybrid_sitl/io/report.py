"""The run plot: one PNG after every run (``hybrid-sitl run`` calls :func:`run_plot`).

Flight (the record has ``/vehicle/odom``), four panels:
- altitude above the pad over the whole flight: truth (``/vehicle/odom`` pose z, the CG)
  and the flight computer's estimate (``/fc/state`` ``altitude_m``);
- speed over the whole flight: truth ``|v|`` (odometry twist) and the FC's estimated
  vertical velocity (``vertical_velocity_m_s``);
- thrust (``/motor/state`` ``thrust_n``) and chamber pressure (``chamber_pressure_pa``)
  over the burn (the span where the thrust exceeds 1 % of its peak, with a margin), since
  a burn of seconds would be a spike on a flight of minutes.
Static fire (no ``/vehicle/odom``): thrust, chamber pressure, tank pressure
(``/feed/state`` ``tank_pressure_pa``) and oxidiser mass flow against time.

Every panel that covers an event's time marks the ``/fc/events`` events with a dashed line;
the top panels label them (events closer together than 1.5 % of the plotted span share one
label). Matplotlib's object API with the Agg canvas: no pyplot state, no display needed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from hybrid_sitl import topics
from hybrid_sitl.engine.record import Record
from hybrid_sitl.timebase import ns_to_s

__all__ = ["run_plot", "series", "fc_events", "burn_window_s"]

# Events worth a line on the plot (the FC publishes more, e.g. ARMED, VALVE_OPENED).
FLIGHT_EVENTS = ("IGNITION", "LAUNCH_DETECTED", "BURNOUT", "APOGEE", "DROGUE_DEPLOYED",
                 "MAIN_DEPLOYED", "LANDED", "ABORT")
STATIC_EVENTS = ("VALVE_OPENED", "IGNITION", "BURNOUT", "VALVE_CLOSED", "ABORT")
_PA_PER_BAR = 1.0e5


def _stamp_s(record: Record) -> float:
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
        ts.append(_stamp_s(r))
        ys.append(float(v))
    return np.asarray(ts, float), np.asarray(ys, float)


def _speed(records: Sequence[Record]) -> tuple[np.ndarray, np.ndarray]:
    ts, vs = [], []
    for r in records:
        if r.topic == topics.ODOM:
            lin = r.msg["twist"]["twist"]["linear"]
            ts.append(_stamp_s(r))
            vs.append(math.sqrt(lin["x"] ** 2 + lin["y"] ** 2 + lin["z"] ** 2))
    return np.asarray(ts, float), np.asarray(vs, float)


def fc_events(records: Sequence[Record], names: Sequence[str]) -> list[tuple[float, str]]:
    """(time [s], name) of the ``/fc/events`` whose name is in ``names``, in time order."""
    out = [(_stamp_s(r), str(r.msg["name"])) for r in records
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


def _mark(ax: Any, events: list[tuple[float, str]], lo: float, hi: float,
          label: bool) -> None:
    span = max(hi - lo, 1e-9)
    for t, text in _group([e for e in events if lo <= e[0] <= hi], span):
        ax.axvline(t, color="0.35", linestyle="--", linewidth=0.8, zorder=1)
        if label:
            ax.text(t, 0.98, f" {text}", transform=ax.get_xaxis_transform(), rotation=90,
                    va="top", ha="right", fontsize=7, color="0.2")


def _fmt(value: Any, unit: str, fmt: str = ".0f") -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    return f"{value:{fmt}} {unit}"


def _flight(fig: Figure, records: Sequence[Record], summary: dict[str, Any]) -> None:
    t_z, z = series(records, topics.ODOM, "pose.pose.position.z")
    t_fc, z_fc = series(records, topics.FC_STATE, "altitude_m")
    _, vz_fc = series(records, topics.FC_STATE, "vertical_velocity_m_s")
    t_v, speed = _speed(records)
    t_m, thrust = series(records, topics.MOTOR_STATE, "thrust_n")
    _, pc = series(records, topics.MOTOR_STATE, "chamber_pressure_pa")
    events = fc_events(records, FLIGHT_EVENTS)
    grid = fig.add_gridspec(3, 2, height_ratios=(1.3, 1.0, 1.0), hspace=0.38, wspace=0.22)
    ax_alt = fig.add_subplot(grid[0, :])
    ax_spd = fig.add_subplot(grid[1, :], sharex=ax_alt)
    ax_thr = fig.add_subplot(grid[2, 0])
    ax_pc = fig.add_subplot(grid[2, 1], sharex=ax_thr)
    lo, hi = float(t_z[0]), float(t_z[-1])

    ax_alt.plot(t_z, z, color="tab:blue", linewidth=1.4, label="true (CG above pad)")
    if len(t_fc):
        ax_alt.plot(t_fc, z_fc, color="tab:orange", linewidth=0.9, linestyle="-",
                    alpha=0.85, label="flight computer estimate")
    ax_alt.set_ylabel("altitude above pad [m]")
    ax_alt.legend(loc="upper right", fontsize=8)
    _mark(ax_alt, events, lo, hi, label=True)

    ax_spd.plot(t_v, speed, color="tab:blue", linewidth=1.2, label="true speed |v|")
    if len(t_fc):
        ax_spd.plot(t_fc, vz_fc, color="tab:orange", linewidth=0.9, alpha=0.85,
                    label="FC vertical velocity estimate")
    ax_spd.axhline(0.0, color="0.6", linewidth=0.6)
    ax_spd.set_ylabel("speed [m/s]")
    ax_spd.set_xlabel("sim time [s]")
    ax_spd.legend(loc="upper right", fontsize=8)
    ax_spd.set_xlim(lo, hi)
    _mark(ax_spd, events, lo, hi, label=False)

    window = burn_window_s(t_m, thrust)
    ax_thr.plot(t_m, thrust, color="tab:red", linewidth=1.2)
    ax_thr.set_ylabel("thrust [N]")
    ax_thr.set_xlabel("sim time [s] (burn)")
    ax_pc.plot(t_m, pc / _PA_PER_BAR, color="tab:purple", linewidth=1.2)
    ax_pc.set_ylabel("chamber pressure [bar]")
    ax_pc.set_xlabel("sim time [s] (burn)")
    if window is not None:
        ax_thr.set_xlim(*window)
        for ax in (ax_thr, ax_pc):
            _mark(ax, events, window[0], window[1], label=True)
    for ax in (ax_alt, ax_spd, ax_thr, ax_pc):
        ax.grid(True, alpha=0.3)
    name = summary.get("scenario") or "run"
    fig.suptitle(
        f"{name}: apogee {_fmt(summary.get('apogee_m'), 'm')} (FC estimate "
        f"{_fmt(summary.get('fc_apogee_estimate_m'), 'm')}), max speed "
        f"{_fmt(summary.get('max_speed_m_s'), 'm/s')}, peak thrust "
        f"{_fmt(summary.get('peak_thrust_n'), 'N')}, landing "
        f"{_fmt(summary.get('landing_speed_m_s'), 'm/s', '.1f')}", fontsize=10)


def _static_fire(fig: Figure, records: Sequence[Record], summary: dict[str, Any]) -> None:
    t_m, thrust = series(records, topics.MOTOR_STATE, "thrust_n")
    _, pc = series(records, topics.MOTOR_STATE, "chamber_pressure_pa")
    t_f, pt = series(records, topics.FEED_STATE, "tank_pressure_pa")
    _, flow = series(records, topics.FEED_STATE, "oxidiser_mass_flow_kg_s")
    events = fc_events(records, STATIC_EVENTS)
    axes = fig.subplots(2, 2, sharex=True)
    panels = ((axes[0, 0], t_m, thrust, "thrust [N]", "tab:red"),
              (axes[0, 1], t_m, pc / _PA_PER_BAR, "chamber pressure [bar]", "tab:purple"),
              (axes[1, 0], t_f, pt / _PA_PER_BAR, "tank pressure [bar]", "tab:green"),
              (axes[1, 1], t_f, flow, "oxidiser mass flow [kg/s]", "tab:blue"))
    ts = [t for t in (t_m, t_f) if len(t)]
    lo = min(float(t[0]) for t in ts) if ts else 0.0
    hi = max(float(t[-1]) for t in ts) if ts else 1.0
    for i, (ax, t, y, label, color) in enumerate(panels):
        ax.plot(t, y, color=color, linewidth=1.2)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        _mark(ax, events, lo, hi, label=i < 2)
        if i >= 2:
            ax.set_xlabel("sim time [s]")
    name = summary.get("scenario") or "run"
    pc_bar = (summary.get("peak_chamber_pressure_pa") or 0.0) / _PA_PER_BAR
    fig.suptitle(
        f"{name} (static fire): peak thrust {_fmt(summary.get('peak_thrust_n'), 'N')}, "
        f"peak chamber pressure {_fmt(pc_bar, 'bar', '.1f')}, total impulse "
        f"{_fmt(summary.get('total_impulse_n_s'), 'N s')}", fontsize=10)


def run_plot(records: Sequence[Record], summary: dict[str, Any], out_path: Path) -> None:
    """Save the run's plot as a PNG at ``out_path`` (flight or static fire, see module doc).

    ``records`` are the run's messages (``hybrid_sitl.engine.record.Record``), ``summary``
    the run summary (only used for the title). Parent directories are created.
    """
    out_path = Path(out_path)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    flight = any(r.topic == topics.ODOM for r in records)
    fig = Figure(figsize=(11.0, 8.5), dpi=110, layout="constrained" if not flight else None)
    FigureCanvasAgg(fig)
    if flight:
        _flight(fig, records, summary)
        fig.subplots_adjust(left=0.07, right=0.98, top=0.93, bottom=0.07)
    elif any(r.topic in (topics.MOTOR_STATE, topics.FEED_STATE) for r in records):
        _static_fire(fig, records, summary)
    else:
        ax = fig.add_subplot(1, 1, 1)
        ax.text(0.5, 0.5, "no /vehicle/odom, /motor/state or /feed/state recorded",
                ha="center", va="center")
        ax.set_axis_off()
    fig.savefig(out_path, format="png")
