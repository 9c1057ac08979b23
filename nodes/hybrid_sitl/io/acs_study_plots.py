"""Figures of ``hybrid-sitl acs-study`` (``hybrid_sitl.acs_study``): the maximum limit-cycle
angle against the minimum impulse bit (the USU thesis' Fig. 6.17) and pitch-axis phase-plane
trajectories with the switching lines and the target envelope (a Fig. 6.3 analogue). Plain
data in, a PNG out (matplotlib, Agg backend)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (backend first)
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

if TYPE_CHECKING:
    from hybrid_sitl.acs_study import PhaseTrack, StudyResult

__all__ = ["draw_phase_plane", "plot_impulse_bit", "plot_phase_planes"]

SWEEPS = {"thrust": ("tab:blue", "o", "thrust swept, t_min = 1 s"),
          "mtat": ("tab:orange", "s", "t_min swept, F = 30.12 N")}


def plot_impulse_bit(path: Path, result: StudyResult) -> Path:
    """Limit-cycle angle against J, both sweeps, linear and log-log (as the thesis), with
    the least-squares line."""
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.6), layout="constrained")
    # (sweep, J [N s], limit-cycle angle [deg]) of the points that have both
    pts = [(p.sweep, p.min_impulse_bit_n_s, p.limit_cycle_angle_deg) for p in result.points
           if p.min_impulse_bit_n_s is not None and p.limit_cycle_angle_deg is not None]
    j_max = max((j for _, j, _ in pts), default=1.0)
    for ax in axes:
        for sweep, (colour, marker, label) in SWEEPS.items():
            sel = [(j, angle) for s, j, angle in pts if s == sweep]
            ax.plot([j for j, _ in sel], [angle for _, angle in sel], marker, color=colour,
                    label=label, markersize=7, linestyle="none")
        j = np.linspace(0.5, 1.05 * j_max, 100)
        if np.isfinite(result.slope_deg_per_n_s):
            ax.plot(j, result.intercept_deg + result.slope_deg_per_n_s * j, color="0.3",
                    linewidth=1.0, label=f"fit: {result.intercept_deg:.2g} deg + "
                                         f"{result.slope_deg_per_n_s:.3g} deg/(N s) J")
        ax.plot(j, result.envelope_deg + result.predicted_slope_deg_per_n_s * j, ":",
                color="0.5", linewidth=1.0,
                label=f"phase plane: {result.envelope_deg:g} deg + "
                      f"{result.predicted_slope_deg_per_n_s:.3g} deg/(N s) J")
        ax.set_xlabel("minimum impulse bit J [N s]")
        ax.set_ylabel("maximum limit-cycle angle [deg] (last 20 s)")
        ax.grid(True, which="both", alpha=0.3)
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    for axis in (axes[1].xaxis, axes[1].yaxis):
        axis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    axes[0].set_title("linear axes")
    axes[1].set_title("logarithmic axes (thesis Fig. 6.17)")
    axes[0].legend(fontsize=8, loc="upper left")
    fig.suptitle("USU upper stage: limit-cycle angle against the minimum impulse bit "
                 "(envelope +/-3 deg, tau 2.5 s)", fontsize=11)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def draw_phase_plane(ax: plt.Axes, track: PhaseTrack, colour: str, label: str) -> None:
    """One trajectory, its switching lines (eq. 3.10) and target envelope (eq. 3.11)."""
    ax.plot(track.angle_deg, track.rate_deg_s, color=colour, linewidth=1.0, label=label)
    ax.plot(track.angle_deg[:1], track.rate_deg_s[:1], "o", color=colour, markersize=5)
    lim = max(max(abs(a) for a in track.angle_deg), 1.5 * track.envelope_angle_deg)
    x = np.linspace(-lim, lim, 2)
    b = track.envelope_rate_deg_s + track.envelope_angle_deg / track.time_constant_s
    ax.plot(x, -x / track.time_constant_s + b, "--", color=colour, linewidth=0.8)
    ax.plot(x, -x / track.time_constant_s - b, "--", color=colour, linewidth=0.8)
    a, w = track.envelope_angle_deg, track.envelope_rate_deg_s
    ax.add_patch(plt.Rectangle((-a, -w), 2 * a, 2 * w, fill=False, edgecolor=colour,
                               linewidth=0.8, linestyle=":"))


def plot_phase_planes(path: Path, result: StudyResult) -> Path:
    """Pitch-axis phase planes of the thrust sweep, one panel per thrust, with each run's
    switching lines (dashed) and envelope (dotted)."""
    runs = [p for p in result.points if p.sweep == "thrust" and p.track is not None]
    n = max(len(runs), 1)
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.9 * rows),
                             layout="constrained", squeeze=False)
    colours = plt.get_cmap("viridis")(np.linspace(0.05, 0.85, n))
    for ax, p, c in zip(axes.flat, runs, colours, strict=False):
        assert p.track is not None
        draw_phase_plane(ax, p.track, c, f"F = {p.thrust_n:g} N, J = {p.nominal_bit_n_s:.3g} "
                                         "N s")
        ax.axhline(0.0, color="0.6", linewidth=0.5)
        ax.axvline(0.0, color="0.6", linewidth=0.5)
        ax.set_xlabel("pitch angle error (FLU y) [deg]")
        ax.set_ylabel("pitch rate error [deg/s]")
        ax.legend(fontsize=8, loc="upper right")
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(runs):]:
        ax.set_visible(False)
    fig.suptitle("Pitch phase planes from 5 deg/s (eq. 6.1): switching lines (dashed, slope "
                 "-1/tau) and target envelope (dotted)", fontsize=11)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
