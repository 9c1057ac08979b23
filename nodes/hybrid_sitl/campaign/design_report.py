"""What ``hybrid-sitl optimise`` leaves in its directory: ``optimise.json`` (the problem, the
nominal and optimal designs with their figures, feasibility, the solver's message, the
flights flown), ``evaluations.csv`` (and ``.parquet``: every flight, with its ``phase``:
optimise, trade space, sensitivity), ``trade_space.png``, ``sensitivity.png`` and an
``index.html`` that shows them."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hybrid_sitl.campaign.design_plots import sensitivity_plot, trade_space_plot
from hybrid_sitl.campaign.optimise import Design, Evaluator, Optimum, figure
from hybrid_sitl.campaign.report import write_index
from hybrid_sitl.campaign.results import columns, write_tables

__all__ = ["write_outputs"]

_SHOWN = ("apogee_m", "max_q_pa", "max_acceleration_m_s2", "max_speed_m_s",
          "rail_exit_speed_m_s", "total_impulse_n_s", "thrust_end_time_s")


def _figures(design: Design, row: Mapping[str, Any]) -> dict[str, float | None]:
    names = dict.fromkeys((design.objective, *(c.figure for c in design.constraints), *_SHOWN))
    return {n: figure(row, n) for n in names}


def write_outputs(design: Design, ev: Evaluator, opt: Optimum, out: Path, *,
                  trade: tuple[Sequence[np.ndarray], Sequence[Mapping]] | None = None,
                  sens: Mapping[str, tuple[np.ndarray, Sequence[Mapping]]] | None = None
                  ) -> list[Path]:
    """Write everything (module docstring); the files written."""
    out.mkdir(parents=True, exist_ok=True)
    written = write_tables(ev.rows, ["phase", *columns(ev.rows, list(design.params))], out,
                           stem="evaluations")
    images = []
    if trade is not None:
        images.append(trade_space_plot(design, trade[0], trade[1], opt, out / "trade_space.png"))
    if sens:
        img = sensitivity_plot(design, sens, out / "sensitivity.png")
        if img is not None:
            images.append(img)
    slopes = {}
    for name, (values, rows) in (sens or {}).items():
        y = np.array([np.nan if figure(r, design.objective) is None
                      else figure(r, design.objective) for r in rows])
        ok = np.isfinite(y)
        if ok.sum() >= 2:
            slopes[name] = float(np.polyfit(values[ok], y[ok], 1)[0])
    sense = ("target" if design.target is not None
             else "minimise" if design.minimise else "maximise")
    constraints = [c.text for c in design.constraints]
    summary = {
        "scenario": str(design.scenario.path), "objective": design.objective,
        "sense": sense, "target": design.target, "constraints": constraints,
        "variables": {n: list(r) for n, r in design.variables.items()},
        "seed": design.seed, "engine": design.engine,
        "nominal": {"design": opt.nominal_design, "figures": _figures(design, opt.nominal_row)},
        "optimum": {"design": opt.design, "figures": _figures(design, opt.row),
                    "feasible": opt.feasible},
        "solver_message": opt.message, "flights": len(ev.rows),
        "sensitivity_slopes": {f"d {design.objective} / d {n}": s for n, s in slopes.items()},
    }
    (out / "optimise.json").write_text(json.dumps(summary, indent=2) + "\n")
    written.append(out / "optimise.json")
    goal = f" = {design.target:g}" if design.target is not None else ""
    facts = {"scenario": design.scenario.path,
             "objective": f"{sense} {design.objective}{goal}",
             "constraints": "; ".join(constraints) or "none",
             "method": "constrained nonlinear least squares (scipy least_squares, trf), "
                       "forward-difference Jacobian flown in parallel on Dask",
             "solver": opt.message, "flights": len(ev.rows),
             "optimum feasible": "yes" if opt.feasible else "NO"}
    header = ("", *design.variables, *_figures(design, opt.row))
    table = [(label, *(f"{d[n]:.6g}" for n in design.variables),
              *("-" if v is None else f"{v:.6g}" for v in _figures(design, row).values()))
             for label, d, row in (("nominal", opt.nominal_design, opt.nominal_row),
                                   ("optimum", opt.design, opt.row))]
    extra = [("Designs", header, table)]
    if slopes:
        extra.append(("Sensitivity at the optimum", ("parameter", "slope"),
                      [(f"d {design.objective} / d {n}", f"{s:.5g}") for n, s in slopes.items()]))
    written.append(write_index(out, title=f"Design optimisation: {design.scenario.name}",
                               facts=facts, stats={}, images=images,
                               failures=[r for r in ev.rows if r["status"] != "ok"],
                               extra=extra))
    return written + images
