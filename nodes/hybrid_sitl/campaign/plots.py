"""A Monte Carlo campaign's plots (PNG, matplotlib's object API on the Agg canvas).

- ``apogee.png``: histogram of the apogee with its mean and +-1 sigma.
- ``landing.png``: landing points east/north of the pad (metres, equal axes, the pad
  marked) with the 1, 2 and 3 sigma ellipses of their covariance (for a 2-D normal they
  hold 39.3 %, 86.5 % and 98.9 % of the points: 1 - exp(-k^2 / 2)).
- ``loads.png``: distributions of the maximum dynamic pressure and maximum acceleration.
- ``sensitivity.png``: Spearman rank correlation of each sampled input with the apogee and
  with the landing distance (which inputs drive them, and in which direction).

Each function returns the file it wrote, or None when the runs have nothing to plot.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Ellipse
from matplotlib.ticker import MaxNLocator

from hybrid_sitl.campaign.results import ellipse_axes, numeric

__all__ = ["apogee_histogram", "landing_scatter", "loads_histograms", "sensitivity_chart"]

_DPI = 110


def _save(fig: Figure, path: Path) -> Path:
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=_DPI)
    return path


def _hist(ax: Any, x: np.ndarray, label: str, colour: str) -> None:
    bins = max(5, min(40, int(math.sqrt(x.size)) * 2))
    ax.hist(x, bins=bins, color=colour, alpha=0.8, edgecolor="white")
    mean, std = float(x.mean()), float(x.std(ddof=1)) if x.size > 1 else 0.0
    ax.axvline(mean, color="k", lw=1.2, label=f"mean {mean:.4g}")
    for s in (-1.0, 1.0):
        ax.axvline(mean + s * std, color="k", lw=0.8, ls="--",
                   label=f"+-1 sigma ({std:.3g})" if s > 0 else None)
    ax.set_xlabel(label)
    ax.set_ylabel("runs")
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)


def _finite(rows: Sequence[Mapping[str, Any]], name: str) -> np.ndarray:
    x = numeric(rows, name)
    return x[np.isfinite(x)]


def apogee_histogram(rows: Sequence[Mapping[str, Any]], path: Path, title: str) -> Path | None:
    """Histogram of ``apogee_m``."""
    x = _finite(rows, "apogee_m")
    if x.size == 0:
        return None
    fig = Figure(figsize=(7, 4.2), layout="constrained")
    ax = fig.subplots()
    _hist(ax, x, "apogee above the pad [m]", "tab:blue")
    ax.set_title(f"{title}: apogee over {x.size} runs")
    return _save(fig, path)


def landing_scatter(rows: Sequence[Mapping[str, Any]], path: Path, title: str) -> Path | None:
    """Landing points with the 1-2-3 sigma ellipses."""
    east, north = numeric(rows, "touchdown_east_m"), numeric(rows, "touchdown_north_m")
    ok = np.isfinite(east) & np.isfinite(north)
    if not ok.any():
        return None
    fig = Figure(figsize=(7, 6.5), layout="constrained")
    ax = fig.subplots()
    ax.scatter(east[ok], north[ok], s=12, color="tab:blue", alpha=0.7,
               label=f"landing points ({int(ok.sum())})")
    ax.plot([0.0], [0.0], marker="^", ms=11, color="tab:red", ls="none", label="pad")
    axes = ellipse_axes(east, north)
    if axes is not None:
        centre, semi, vectors = axes
        angle = math.degrees(math.atan2(vectors[1, 1], vectors[0, 1]))
        for k, share in ((1, 39.3), (2, 86.5), (3, 98.9)):
            ax.add_patch(Ellipse(tuple(centre), 2 * k * semi[1], 2 * k * semi[0], angle=angle,
                                 fill=False, lw=1.3, ls=("-", "--", ":")[k - 1],
                                 color="tab:orange", label=f"{k} sigma ({share} %)"))
        ax.plot([centre[0]], [centre[1]], marker="+", ms=12, color="tab:orange", ls="none",
                label=f"mean ({centre[0]:.0f}, {centre[1]:.0f}) m")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east of the pad [m]")
    ax.set_ylabel("north of the pad [m]")
    ax.set_title(f"{title}: landing dispersion")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    return _save(fig, path)


def loads_histograms(rows: Sequence[Mapping[str, Any]], path: Path, title: str) -> Path | None:
    """Histograms of ``max_q_pa`` (in kPa) and ``max_acceleration_m_s2``."""
    q, acc = _finite(rows, "max_q_pa"), _finite(rows, "max_acceleration_m_s2")
    if q.size == 0 and acc.size == 0:
        return None
    fig = Figure(figsize=(11, 4.2), layout="constrained")
    ax_q, ax_a = fig.subplots(1, 2)
    if q.size:
        _hist(ax_q, q / 1e3, "maximum dynamic pressure [kPa]", "tab:green")
    if acc.size:
        _hist(ax_a, acc, "maximum acceleration [m/s^2]", "tab:purple")
    fig.suptitle(f"{title}: structural loads")
    return _save(fig, path)


def sensitivity_chart(rho: Mapping[str, Mapping[str, float]], path: Path, title: str
                      ) -> Path | None:
    """Horizontal bars: each input's rank correlation with each output."""
    names = [n for n in rho if any(math.isfinite(v) for v in rho[n].values())]
    if not names:
        return None
    outputs = list(next(iter(rho.values())))
    key = outputs[0]
    names.sort(key=lambda n: abs(rho[n][key]) if math.isfinite(rho[n][key]) else 0.0)
    fig = Figure(figsize=(8.5, 1.2 + 0.42 * len(names) * len(outputs) / 1.6),
                 layout="constrained")
    ax = fig.subplots()
    y = np.arange(len(names))
    height = 0.8 / len(outputs)
    for j, out in enumerate(outputs):
        values = [rho[n][out] if math.isfinite(rho[n][out]) else 0.0 for n in names]
        ax.barh(y + (j - (len(outputs) - 1) / 2) * height, values, height=height,
                label=out, color=("tab:blue", "tab:orange", "tab:green")[j % 3])
    ax.set_yticks(y, names, fontsize=8)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlim(-1.0, 1.0)
    ax.set_xlabel("Spearman rank correlation with the output")
    ax.set_title(f"{title}: what drives the outcome")
    ax.grid(axis="x", alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)
