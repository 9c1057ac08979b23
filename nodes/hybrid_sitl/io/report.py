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
from hybrid_sitl.io.plot_common import (
    FLIGHT_EVENTS,
    PA_PER_BAR,
    STATIC_EVENTS,
    burn_window_s,
    fc_events,
    mark_events,
    series,
    stamp_s,
)

__all__ = ["run_plot", "series", "fc_events", "burn_window_s"]

def _speed(records: Sequence[Record]) -> tuple[np.ndarray, np.ndarray]:
    ts, vs = [], []
    for r in records:
        if r.topic == topics.ODOM:
            lin = r.msg["twist"]["twist"]["linear"]
            ts.append(stamp_s(r))
            vs.append(math.sqrt(lin["x"] ** 2 + lin["y"] ** 2 + lin["z"] ** 2))
    return np.asarray(ts, float), np.asarray(vs, float)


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
    mark_events(ax_alt, events, lo, hi, label=True)

    ax_spd.plot(t_v, speed, color="tab:blue", linewidth=1.2, label="true speed |v|")
    if len(t_fc):
        ax_spd.plot(t_fc, vz_fc, color="tab:orange", linewidth=0.9, alpha=0.85,
                    label="FC vertical velocity estimate")
    ax_spd.axhline(0.0, color="0.6", linewidth=0.6)
    ax_spd.set_ylabel("speed [m/s]")
    ax_spd.set_xlabel("sim time [s]")
    ax_spd.legend(loc="upper right", fontsize=8)
    ax_spd.set_xlim(lo, hi)
    mark_events(ax_spd, events, lo, hi, label=False)

    window = burn_window_s(t_m, thrust)
    ax_thr.plot(t_m, thrust, color="tab:red", linewidth=1.2)
    ax_thr.set_ylabel("thrust [N]")
    ax_thr.set_xlabel("sim time [s] (burn)")
    ax_pc.plot(t_m, pc / PA_PER_BAR, color="tab:purple", linewidth=1.2)
    ax_pc.set_ylabel("chamber pressure [bar]")
    ax_pc.set_xlabel("sim time [s] (burn)")
    if window is not None:
        ax_thr.set_xlim(*window)
        for ax in (ax_thr, ax_pc):
            mark_events(ax, events, window[0], window[1], label=True)
    for ax in (ax_alt, ax_spd, ax_thr, ax_pc):
        ax.grid(True, alpha=0.3)
    name = summary.get("scenario") or "run"
    fig.suptitle(
        f"{name}: apogee {_fmt(summary.get('apogee_m'), 'm')} (FC estimate "
        f"{_fmt(summary.get('fc_apogee_estimate_m'), 'm')}), max speed "
        f"{_fmt(summary.get('max_speed_m_s'), 'm/s')}, peak thrust "
        f"{_fmt(summary.get('peak_thrust_n'), 'N')}, touchdown "
        f"{_fmt(summary.get('touchdown_speed_m_s'), 'm/s', '.1f')}", fontsize=10)


def _static_fire(fig: Figure, records: Sequence[Record], summary: dict[str, Any]) -> None:
    t_m, thrust = series(records, topics.MOTOR_STATE, "thrust_n")
    _, pc = series(records, topics.MOTOR_STATE, "chamber_pressure_pa")
    t_f, pt = series(records, topics.FEED_STATE, "tank_pressure_pa")
    _, flow = series(records, topics.FEED_STATE, "oxidiser_mass_flow_kg_s")
    events = fc_events(records, STATIC_EVENTS)
    axes = fig.subplots(2, 2, sharex=True)
    panels = ((axes[0, 0], t_m, thrust, "thrust [N]", "tab:red"),
              (axes[0, 1], t_m, pc / PA_PER_BAR, "chamber pressure [bar]", "tab:purple"),
              (axes[1, 0], t_f, pt / PA_PER_BAR, "tank pressure [bar]", "tab:green"),
              (axes[1, 1], t_f, flow, "oxidiser mass flow [kg/s]", "tab:blue"))
    ts = [t for t in (t_m, t_f) if len(t)]
    lo = min(float(t[0]) for t in ts) if ts else 0.0
    hi = max(float(t[-1]) for t in ts) if ts else 1.0
    for i, (ax, t, y, label, color) in enumerate(panels):
        ax.plot(t, y, color=color, linewidth=1.2)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        mark_events(ax, events, lo, hi, label=i < 2)
        if i >= 2:
            ax.set_xlabel("sim time [s]")
    name = summary.get("scenario") or "run"
    pc_bar = (summary.get("peak_chamber_pressure_pa") or 0.0) / PA_PER_BAR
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
