"""Validation plots: thrust, chamber pressure and tank pressure against time, runs overlaid.

One PNG per validation case (``hybrid-sitl validate``): three stacked panels sharing the
time axis, one line per run (e.g. the ideal-gas and the real-fluid tank), the paper's
reported points marked, optional reference times (vertical lines, e.g. a reported liquid
depletion) and target bands (horizontal, e.g. an allowed peak-thrust range). Plain data in,
a file out: nothing here knows about scenarios, the batch engine or ROS. Matplotlib runs
on the Agg backend (no display needed).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (backend first)
import numpy as np  # noqa: E402

__all__ = ["PANELS", "PaperPoint", "PlotMarks", "ReferenceTime", "RunSeries", "TargetBand",
           "plot_static_fire"]

# Panel key -> (axis label, scale from SI to the plotted unit).
PANELS: dict[str, tuple[str, float]] = {
    "thrust": ("thrust [N]", 1.0),
    "chamber_pressure": ("chamber pressure [bar]", 1e-5),
    "tank_pressure": ("tank pressure [bar]", 1e-5),
}
_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple")


@dataclass(frozen=True, slots=True)
class RunSeries:
    """One run's time series in SI units (time in s, thrust in N, pressures in Pa)."""

    label: str
    time_s: np.ndarray
    thrust_n: np.ndarray
    chamber_pressure_pa: np.ndarray
    tank_pressure_pa: np.ndarray

    def panel(self, key: str) -> np.ndarray:
        """The series plotted in panel ``key`` (SI)."""
        return {"thrust": self.thrust_n, "chamber_pressure": self.chamber_pressure_pa,
                "tank_pressure": self.tank_pressure_pa}[key]


@dataclass(frozen=True, slots=True)
class PaperPoint:
    """A value the paper reports at a time, in SI (``panel`` is a ``PANELS`` key)."""

    panel: str
    time_s: float
    value: float
    label: str


@dataclass(frozen=True, slots=True)
class ReferenceTime:
    """A reported instant drawn as a vertical line on every panel (e.g. liquid depletion)."""

    time_s: float
    label: str


@dataclass(frozen=True, slots=True)
class TargetBand:
    """An allowed range of a panel's quantity, in SI, drawn as a shaded horizontal band."""

    panel: str
    low: float
    high: float
    label: str


@dataclass(frozen=True, slots=True)
class PlotMarks:
    """Everything from the paper drawn on top of the runs."""

    points: tuple[PaperPoint, ...] = ()
    times: tuple[ReferenceTime, ...] = ()
    bands: tuple[TargetBand, ...] = ()
    time_label: str = "time since main-valve opening [s]"


def plot_static_fire(path: Path, title: str, runs: Sequence[RunSeries],
                     marks: PlotMarks = PlotMarks(), t_max_s: float | None = None) -> Path:
    """Write the three-panel figure of ``runs`` to ``path`` (PNG) and return ``path``.

    ``t_max_s`` limits the time axis (default: the longest run).
    """
    fig, axes = plt.subplots(len(PANELS), 1, sharex=True, figsize=(8.0, 9.0),
                             constrained_layout=True)
    t_hi = t_max_s if t_max_s is not None else max(
        (float(r.time_s[-1]) for r in runs if len(r.time_s)), default=1.0)
    for ax, (key, (ylabel, scale)) in zip(axes, PANELS.items(), strict=True):
        for i, run in enumerate(runs):
            ax.plot(run.time_s, run.panel(key) * scale, color=_COLOURS[i % len(_COLOURS)],
                    lw=1.4, label=run.label)
        for band in (b for b in marks.bands if b.panel == key):
            ax.axhspan(band.low * scale, band.high * scale, color="0.5", alpha=0.15,
                       lw=0, label=band.label)
        for pt in (p for p in marks.points if p.panel == key):
            ax.plot([pt.time_s], [pt.value * scale], marker="o", ms=8, mfc="none", mew=2,
                    color="black", ls="none", label=pt.label)
        for j, ref in enumerate(marks.times):
            ax.axvline(ref.time_s, color="0.3", ls=("--", ":", "-.")[j % 3], lw=1.0,
                       label=ref.label if key == "thrust" else None)
        ax.set_ylabel(ylabel)
        ax.set_xlim(0.0, t_hi)
        ax.set_ylim(bottom=0.0)
        ax.grid(True, alpha=0.4)
        ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    axes[-1].set_xlabel(marks.time_label)
    fig.suptitle(title)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
