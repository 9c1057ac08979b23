"""The figures of a run report (:mod:`hybrid_sitl.io.run_report`), one function each; each
returns None when the run has nothing to show for it.

- :func:`propulsion`: thrust; chamber and tank pressure; oxidiser, fuel and nozzle mass
  flows with the O/F ratio, over the burn (a burn of seconds is a spike on a flight of
  minutes) or the whole run for a static fire;
- :func:`trajectory`: altitude above the pad (truth and the flight computer's estimate),
  speed, Mach number and dynamic pressure over the flight;
- :func:`attitude`: tilt from vertical (truth and estimate), the compass direction the nose
  leans to, and the body rates;
- :func:`estimate`: the flight computer's estimate against truth: altitude with its 2-sigma
  band, the altitude error against 1 sigma, vertical velocity, tilt;
- :func:`acs_phase_plane`: rate error against angle error per axis (``/acs/state``).

The flight computer's events are dashed lines on every time axis, named along the top
panel. Matplotlib's object API on the Agg canvas: no pyplot state, no display needed.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from hybrid_sitl import topics
from hybrid_sitl.io.plot_common import (
    FLIGHT_EVENTS,
    PA_PER_BAR,
    STATIC_EVENTS,
    burn_window_s,
    mark_events,
)
from hybrid_sitl.io.report_data import ACS_STATE, RunData

__all__ = ["FIGURES", "acs_phase_plane", "attitude", "estimate", "propulsion", "trajectory"]

TRUTH, FC, THIRD = "tab:blue", "tab:orange", "tab:green"


def _figure(rows: int, title: str, height: float = 2.3) -> tuple[Figure, list[Any]]:
    fig = Figure(figsize=(11.0, 1.2 + height * rows), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    axes = list(fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0])
    fig.suptitle(title, fontsize=11)
    return fig, axes


def _finish(axes: list[Any], data: RunData, lo: float, hi: float, names: tuple[str, ...]
            ) -> None:
    events = data.events(names)
    for i, ax in enumerate(axes):
        ax.grid(True, alpha=0.3)
        ax.set_xlim(lo, hi)
        mark_events(ax, events, lo, hi, label=i == 0)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("sim time [s]")


def propulsion(data: RunData) -> Figure | None:
    """Thrust, pressures, mass flows and O/F (see module docstring)."""
    motor, feed = data.has(topics.MOTOR_STATE), data.has(topics.FEED_STATE)
    if not (motor or feed):
        return None
    flight = data.has(topics.ODOM)
    fig, (ax_f, ax_p, ax_m) = _figure(3, "Propulsion" + (" (burn)" if flight else ""))
    lo, hi = data.span_s()
    if motor:
        t = data.times(topics.MOTOR_STATE)
        thrust = data.col(topics.MOTOR_STATE, "thrust_n")
        window = burn_window_s(t, thrust) if flight else None
        lo, hi = window if window is not None else (lo, hi)
        ax_f.plot(t, thrust, color="tab:red", linewidth=1.2, label="thrust")
        ax_p.plot(t, data.col(topics.MOTOR_STATE, "chamber_pressure_pa") / PA_PER_BAR,
                  color="tab:purple", linewidth=1.2, label="chamber")
        for key, label, color in (("oxidiser_mass_flow_kg_s", "oxidiser", TRUTH),
                                  ("fuel_mass_flow_kg_s", "fuel", "tab:brown"),
                                  ("nozzle_mass_flow_kg_s", "nozzle", "0.4")):
            ax_m.plot(t, data.col(topics.MOTOR_STATE, key), color=color, linewidth=1.1,
                      label=label)
        ax_of = ax_m.twinx()
        ax_of.plot(t, data.col(topics.MOTOR_STATE, "of_ratio"), color=FC, linestyle="--",
                   linewidth=1.0)
        ax_of.set_ylabel("O/F [1] (dashed)", color=FC)
    if feed:
        t = data.times(topics.FEED_STATE)
        ax_p.plot(t, data.col(topics.FEED_STATE, "tank_pressure_pa") / PA_PER_BAR,
                  color=THIRD, linewidth=1.2, label="tank")
        if not motor:
            ax_m.plot(t, data.col(topics.FEED_STATE, "oxidiser_mass_flow_kg_s"), color=TRUTH,
                      linewidth=1.1, label="oxidiser")
    ax_f.set_ylabel("thrust [N]")
    ax_p.set_ylabel("pressure [bar]")
    ax_m.set_ylabel("mass flow [kg/s]")
    _finish([ax_f, ax_p, ax_m], data, lo, hi, FLIGHT_EVENTS if flight else STATIC_EVENTS)
    return fig


def trajectory(data: RunData) -> Figure | None:
    """Altitude, speed, Mach and dynamic pressure over the flight."""
    att = data.attitude()
    if att is None:
        return None
    env = data.has(topics.ENVIRONMENT)
    fig, axes = _figure(4 if env else 2, "Trajectory")
    ax_h, ax_v = axes[0], axes[1]
    ax_h.plot(att.t_s, data.col(topics.ODOM, "pose", "pose", "position", "z"), color=TRUTH,
              linewidth=1.4, label="truth (CG above the pad)")
    if data.has(topics.FC_STATE):
        ax_h.plot(data.times(topics.FC_STATE), data.col(topics.FC_STATE, "altitude_m"),
                  color=FC, linewidth=0.9, label="flight computer estimate")
    ax_h.set_ylabel("altitude [m]")
    ax_v.plot(att.t_s, att.speed_m_s, color=TRUTH, linewidth=1.2, label="speed |v|")
    ax_v.plot(att.t_s, att.vertical_velocity_m_s, color=THIRD, linewidth=0.9,
              label="vertical velocity")
    ax_v.axhline(0.0, color="0.6", linewidth=0.6)
    ax_v.set_ylabel("velocity [m/s]")
    if env:
        t = data.times(topics.ENVIRONMENT)
        axes[2].plot(t, data.col(topics.ENVIRONMENT, "mach"), color="tab:purple",
                     linewidth=1.2)
        axes[2].set_ylabel("Mach [1]")
        axes[3].plot(t, data.col(topics.ENVIRONMENT, "dynamic_pressure_pa") / 1e3,
                     color="tab:red", linewidth=1.2)
        axes[3].set_ylabel("dynamic pressure [kPa]")
    _finish(axes, data, float(att.t_s[0]), float(att.t_s[-1]), FLIGHT_EVENTS)
    return fig


def attitude(data: RunData) -> Figure | None:
    """Tilt, lean direction and body rates."""
    att = data.attitude()
    if att is None:
        return None
    fig, (ax_t, ax_a, ax_r) = _figure(3, "Attitude and rates")
    ax_t.plot(att.t_s, att.tilt_deg, color=TRUTH, linewidth=1.3, label="truth")
    if data.has(topics.FC_STATE):
        ax_t.plot(data.times(topics.FC_STATE), np.degrees(data.col(topics.FC_STATE, "tilt_rad")),
                  color=FC, linewidth=0.9, label="flight computer estimate")
    ax_t.set_ylabel("tilt from vertical [deg]")
    leaning = att.tilt_deg > 0.5
    ax_a.plot(att.t_s[leaning], att.azimuth_deg[leaning], ".", color=TRUTH, markersize=1.5)
    ax_a.set_ylim(0.0, 360.0)
    ax_a.set_yticks([0, 90, 180, 270, 360])
    ax_a.set_ylabel("nose leans to [deg]\n(0 N, 90 E; tilt > 0.5 deg)")
    for i, (name, color) in enumerate((("roll (x)", "tab:red"), ("pitch (y)", THIRD),
                                       ("yaw (z)", TRUTH))):
        ax_r.plot(att.t_s, att.rates_deg_s[:, i], color=color, linewidth=1.0, label=name)
    ax_r.set_ylabel("body rate [deg/s]")
    _finish([ax_t, ax_a, ax_r], data, float(att.t_s[0]), float(att.t_s[-1]), FLIGHT_EVENTS)
    return fig


def estimate(data: RunData) -> Figure | None:
    """The flight computer's estimate against truth."""
    att = data.attitude()
    if att is None or not data.has(topics.FC_STATE):
        return None
    fig, (ax_h, ax_e, ax_v, ax_t) = _figure(4, "Flight computer estimate against truth")
    t = data.times(topics.FC_STATE)
    h = data.col(topics.FC_STATE, "altitude_m")
    sigma = data.col(topics.FC_STATE, "altitude_sigma_m")
    truth_h = np.interp(t, att.t_s, data.col(topics.ODOM, "pose", "pose", "position", "z"))
    ax_h.plot(att.t_s, data.col(topics.ODOM, "pose", "pose", "position", "z"), color=TRUTH,
              linewidth=1.3, label="truth")
    ax_h.plot(t, h, color=FC, linewidth=0.9, label="estimate")
    ax_h.fill_between(t, h - 2 * sigma, h + 2 * sigma, color=FC, alpha=0.2, linewidth=0,
                      label="estimate +- 2 sigma")
    ax_h.set_ylabel("altitude [m]")
    ax_e.plot(t, h - truth_h, color=FC, linewidth=0.9, label="estimate - truth")
    ax_e.fill_between(t, -sigma, sigma, color="0.7", alpha=0.4, linewidth=0,
                      label="+- 1 sigma")
    ax_e.set_ylabel("altitude error [m]")
    ax_v.plot(att.t_s, att.vertical_velocity_m_s, color=TRUTH, linewidth=1.3, label="truth")
    ax_v.plot(t, data.col(topics.FC_STATE, "vertical_velocity_m_s"), color=FC,
              linewidth=0.9, label="estimate")
    ax_v.set_ylabel("vertical velocity [m/s]")
    ax_t.plot(att.t_s, att.tilt_deg, color=TRUTH, linewidth=1.3, label="truth")
    ax_t.plot(t, np.degrees(data.col(topics.FC_STATE, "tilt_rad")), color=FC, linewidth=0.9,
              label="estimate")
    ax_t.set_ylabel("tilt [deg]")
    _finish([ax_h, ax_e, ax_v, ax_t], data, float(att.t_s[0]), float(att.t_s[-1]),
            FLIGHT_EVENTS)
    return fig


def acs_phase_plane(data: RunData) -> Figure | None:
    """Rate error against angle error, one panel per axis, time as colour."""
    plane = data.acs_phase_plane()
    if plane is None:
        return None
    angle, rate = plane
    n = angle.shape[1]
    fig = Figure(figsize=(4.2 * n + 1.0, 4.6), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, n, squeeze=False)[0]
    t = data.times(ACS_STATE)
    for i, ax in enumerate(axes):
        ax.plot(angle[:, i], rate[:, i], color="0.75", linewidth=0.6, zorder=1)
        points = ax.scatter(angle[:, i], rate[:, i], c=t, s=4, cmap="viridis", zorder=2)
        ax.plot(angle[:1, i], rate[:1, i], "o", color="tab:green", label="start")
        ax.plot(angle[-1:, i], rate[-1:, i], "s", color="tab:red", label="end")
        ax.axhline(0.0, color="0.5", linewidth=0.6)
        ax.axvline(0.0, color="0.5", linewidth=0.6)
        ax.set_xlabel(f"angle error, axis {'xyz'[i] if n == 3 else i} [deg]")
        ax.set_ylabel("rate error [deg/s]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    fig.colorbar(points, ax=list(axes), label="sim time [s]")
    fig.suptitle("Attitude control phase plane", fontsize=11)
    return fig


#: (file stem, caption, figure function), in the report's order.
FIGURES = (
    ("propulsion", "Thrust, chamber and tank pressure, mass flows and O/F", propulsion),
    ("trajectory", "Altitude, speed, Mach number and dynamic pressure", trajectory),
    ("attitude", "Tilt, lean direction and body rates", attitude),
    ("estimate", "The flight computer's estimate against truth", estimate),
    ("acs_phase_plane", "Attitude control phase plane (rate error against angle error)",
     acs_phase_plane),
)
