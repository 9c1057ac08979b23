"""The optimiser's plots (PNG, matplotlib's object API on the Agg canvas).

- ``trade_space.png`` (the Stanford paper's Fig. 3 analogue): the objective over the first
  two design variables (filled contours of the lattice flights), lattice points where a
  constraint is violated or the flight failed crossed out, the optimiser's trial points
  joined in order from the nominal design (circle) to the optimum (star). With one design
  variable: the objective along it.
- ``sensitivity.png`` (its Fig. 4): the objective against the dry mass and against the drag
  multiplier around the optimum, with the slope of a straight-line fit.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from hybrid_sitl.campaign.optimise import Design, Optimum, figure

__all__ = ["sensitivity_plot", "trade_space_plot"]

_DPI = 110


def _short(path: str) -> str:
    return path.rsplit(".", 1)[-1]


def _values(design: Design, rows: Sequence[Mapping[str, Any]]) -> np.ndarray:
    out = [figure(r, design.objective) for r in rows]
    return np.array([np.nan if v is None else v for v in out], dtype=float)


def _feasible(design: Design, row: Mapping[str, Any]) -> bool:
    return figure(row, design.objective) is not None and all(
        c.satisfied(figure(row, c.figure)) for c in design.constraints)


def trade_space_plot(design: Design, axes: Sequence[np.ndarray], rows: Sequence[Mapping],
                     opt: Optimum, path: Path) -> Path:
    """The trade-space figure (module docstring)."""
    names = list(design.variables)[:2]
    values = _values(design, rows)
    ok = np.array([_feasible(design, r) for r in rows])
    fig = Figure(figsize=(8, 6.2), layout="constrained")
    ax = fig.subplots()
    trail = [[p[n] for n in names] for p in opt.path]
    if len(names) == 2:
        z = values.reshape(len(axes[0]), len(axes[1]))
        xx, yy = np.meshgrid(axes[0], axes[1], indexing="ij")
        if np.isfinite(z).sum() >= 4:
            filled = ax.contourf(xx, yy, np.ma.masked_invalid(z), levels=14, cmap="viridis")
            lines = ax.contour(xx, yy, np.ma.masked_invalid(z), levels=7, colors="k",
                               linewidths=0.5)
            ax.clabel(lines, fontsize=7, fmt="%.4g")
            fig.colorbar(filled, ax=ax, label=design.objective)
        bad = ~ok.reshape(z.shape)
        if bad.any():
            ax.plot(xx[bad], yy[bad], "x", color="tab:red", ms=7,
                    label="constraint violated or flight failed")
        ax.plot(xx.ravel(), yy.ravel(), ".", color="w", ms=3)
        if trail:
            t = np.array(trail)
            ax.plot(t[:, 0], t[:, 1], "-o", color="tab:orange", ms=3, lw=1.2,
                    label="optimiser's trial points")
        ax.plot([opt.nominal_design[names[0]]], [opt.nominal_design[names[1]]], "o",
                mfc="none", mec="w", ms=11, mew=2, label="nominal design")
        ax.plot([opt.design[names[0]]], [opt.design[names[1]]], "*", color="tab:red", ms=16,
                mec="k", label="optimum")
        ax.set_ylabel(names[1])
    else:
        x = axes[0]
        ax.plot(x, values, "-o", color="tab:blue", label=design.objective)
        if (~ok).any():
            ax.plot(x[~ok], values[~ok], "x", color="tab:red", ms=9,
                    label="constraint violated or flight failed")
        best = figure(opt.row, design.objective)
        if best is not None:
            ax.plot([opt.design[names[0]]], [best], "*", color="tab:red", ms=16, mec="k",
                    label="optimum")
        ax.set_ylabel(design.objective)
    ax.set_xlabel(names[0])
    cons = "; ".join(c.text for c in design.constraints) or "no constraints"
    ax.set_title(f"{design.scenario.name}: {design.objective} over the design space "
                 f"({cons})", fontsize=10)
    ax.legend(fontsize=8, loc="best")
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=_DPI)
    return path


def sensitivity_plot(design: Design, sens: Mapping[str, tuple[np.ndarray, Sequence[Mapping]]],
                     path: Path) -> Path | None:
    """The sensitivity figure (module docstring); None without any successful flight."""
    panels = [(name, values, _values(design, rows)) for name, (values, rows) in sens.items()]
    panels = [p for p in panels if np.isfinite(p[2]).sum() >= 2]
    if not panels:
        return None
    fig = Figure(figsize=(5.5 * len(panels), 4.3), layout="constrained")
    axs = np.atleast_1d(fig.subplots(1, len(panels)))
    for ax, (name, x, y) in zip(axs, panels, strict=True):
        ok = np.isfinite(y)
        slope, icpt = np.polyfit(x[ok], y[ok], 1)
        ax.plot(x, y, "o", color="tab:blue")
        unit = "kg" if name.endswith("_kg") else "unit"
        ax.plot(x, slope * x + icpt, "-", color="tab:gray", lw=1,
                label=f"slope {slope:.4g} per {unit}\n({slope * 0.1 * x[len(x) // 2]:+.4g} "
                      "per +10 %)")
        ax.set_xlabel(_short(name) + (" [kg]" if name.endswith("_kg") else ""))
        ax.set_ylabel(design.objective)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{design.scenario.name}: sensitivity of {design.objective} at the optimum")
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=_DPI)
    return path
