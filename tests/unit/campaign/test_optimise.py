"""The design optimiser: the constrained NLSQ on analytic objectives (a stand-in evaluator,
no flights), then on real toy flights on a LocalCluster through the CLI (optimum, outputs,
plots)."""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import pytest

from hybrid_sitl.campaign.constraints import parse_constraint
from hybrid_sitl.campaign.design_report import write_outputs
from hybrid_sitl.campaign.optimise import (
    Design,
    Evaluator,
    optimise,
    sensitivity,
    trade_space,
)
from hybrid_sitl.campaign.paths import resolve
from hybrid_sitl.cli import main

X, Y = "vehicle.mass.dry_mass_kg", "vehicle.rail.elevation_deg"


class AnalyticEvaluator(Evaluator):
    """Rows from a formula instead of flights (same caching and bookkeeping)."""

    def __init__(self, design: Design, f: Callable[[Mapping[str, float]], dict[str, float]]):
        super().__init__(design, client=None, log=lambda line: None)
        self.f = f

    def many(self, points: Sequence[Mapping[str, float]], phase: str,
             progress: Any = None) -> list[dict[str, Any]]:
        out = []
        for p in points:
            key = self._key(p)
            if key not in self._cache:
                row = {"run": len(self.rows), "seed": 0, "status": "ok", "error": "",
                       "phase": phase, **p, **self.f(p)}
                self.rows.append(row)
                self._cache[key] = row
            out.append(self._cache[key])
        return out


def _design(toy, ranges: dict, **kw) -> Design:
    return Design(toy, ranges, resolve(toy.data, [*ranges, "vehicle.aero.drag_multiplier"]),
                  "apogee_m", **kw)


def _bowl(p: Mapping[str, float]) -> dict[str, float]:
    """A concave 'apogee' with its top at (13, 86), and a 'load' rising as x falls."""
    x, y = p[X], p.get(Y, 86.0)
    return {"apogee_m": 1000.0 - 20.0 * (x - 13.0) ** 2 - 5.0 * (y - 86.0) ** 2,
            "max_acceleration_m_s2": 600.0 / x}


def test_maximise_finds_the_interior_top(toy) -> None:
    d = _design(toy, {X: (10.0, 18.0), Y: (80.0, 90.0)})
    opt = optimise(d, AnalyticEvaluator(d, _bowl))
    assert opt.design[X] == pytest.approx(13.0, abs=0.1)
    assert opt.design[Y] == pytest.approx(86.0, abs=0.2)
    assert opt.feasible and opt.row["apogee_m"] > 999.8


def test_an_active_constraint_holds_at_the_optimum(toy) -> None:
    """max_acceleration = 600 / x < 40 needs x > 15: the optimum is on the constraint."""
    d = _design(toy, {X: (10.0, 18.0), Y: (80.0, 90.0)},
                constraints=(parse_constraint("max_acceleration_m_s2<40"),))
    opt = optimise(d, AnalyticEvaluator(d, _bowl))
    assert opt.design[X] == pytest.approx(15.0, rel=0.01)
    assert opt.design[Y] == pytest.approx(86.0, abs=0.3)
    assert opt.row["max_acceleration_m_s2"] == pytest.approx(40.0, rel=0.01)
    assert opt.feasible


def test_target_and_bounds(toy) -> None:
    """A target is reached (f = 100 x - x^2 / 2 = 1200 at x = 100 - sqrt(7600)); an optimum
    outside the range stops at its bound."""
    d = _design(toy, {X: (10.0, 18.0)}, target=1200.0)
    opt = optimise(d, AnalyticEvaluator(d, lambda p: {"apogee_m": 100.0 * p[X]
                                                      - 0.5 * p[X] ** 2}))
    assert opt.row["apogee_m"] == pytest.approx(1200.0, abs=0.5)
    assert opt.design[X] == pytest.approx(100.0 - math.sqrt(7600.0), abs=0.01)
    d = _design(toy, {X: (14.0, 18.0)})
    opt = optimise(d, AnalyticEvaluator(d, _bowl))
    assert opt.design[X] == pytest.approx(14.0, abs=1e-3)


def test_failed_flights_are_walls(toy) -> None:
    """Flights beyond x = 16 fail: the optimiser stays where the flights succeed."""
    def f(p: Mapping[str, float]) -> dict[str, Any]:
        return {"status": "failed"} if p[X] > 16.0 else {"apogee_m": 100.0 * p[X]}
    d = _design(toy, {X: (10.0, 18.0)})
    opt = optimise(d, AnalyticEvaluator(d, f))
    assert opt.feasible and 15.0 < opt.design[X] <= 16.0


def test_outputs_trade_space_and_sensitivity(tmp_path: Path, toy) -> None:
    d = _design(toy, {X: (10.0, 18.0), Y: (80.0, 90.0)})
    ev = AnalyticEvaluator(d, lambda p: {**_bowl(p), "apogee_m": _bowl(p)["apogee_m"]
                                         * (1.0 - 0.1 * (p.get("vehicle.aero.drag_multiplier",
                                                                1.0) - 1.0))})
    opt = optimise(d, ev)
    axes, rows = trade_space(d, ev, opt.design, 5)
    assert [len(a) for a in axes] == [5, 5] and len(rows) == 25
    assert rows[0][X] == 10.0 and rows[0][Y] == 80.0 and rows[-1][X] == 18.0
    sens = sensitivity(d, ev, opt.design, {k: d.params[k] for k in
                                            ("vehicle.aero.drag_multiplier",)})
    values, srows = sens["vehicle.aero.drag_multiplier"]
    assert list(values) == pytest.approx([0.8, 0.9, 1.0, 1.1, 1.2])
    written = write_outputs(d, ev, opt, tmp_path, trade=(axes, rows), sens=sens)
    names = {p.name for p in written}
    assert {"optimise.json", "evaluations.csv", "trade_space.png", "sensitivity.png",
            "index.html"} <= names
    summary = json.loads((tmp_path / "optimise.json").read_text())
    slope = summary["sensitivity_slopes"]["d apogee_m / d vehicle.aero.drag_multiplier"]
    assert slope == pytest.approx(-0.1 * opt.row["apogee_m"], rel=1e-6)
    assert summary["optimum"]["feasible"] is True
    phases = {r["phase"] for r in ev.rows}
    assert phases == {"optimise", "trade space", "sensitivity"}


def test_cli_optimises_real_flights(tmp_path: Path, toy_path: Path, capsys) -> None:
    """Lightest dry mass for the highest apogee, held back by a limit on the peak
    acceleration: the optimum sits on the constraint (within 3 %) and beats the nominal
    design's apogee; every output is written."""
    out = tmp_path / "opt"
    code = main(["optimise", str(toy_path), "--vary", f"{X}=9:16", "--objective", "apogee_m",
                 "--constraint", "max_acceleration_m_s2<=40", "--end-on", "APOGEE",
                 "--grid", "0", "--no-sensitivity", "--max-flights", "24", "--workers", "2",
                 "--out", str(out)])
    printed = capsys.readouterr()
    assert code == 0, printed.err
    summary = json.loads((out / "optimise.json").read_text())
    best = summary["optimum"]["figures"]
    assert summary["optimum"]["feasible"]
    assert best["max_acceleration_m_s2"] == pytest.approx(40.0, rel=0.03)
    assert best["apogee_m"] > summary["nominal"]["figures"]["apogee_m"]
    assert summary["optimum"]["design"][X] < 15.0
    assert "feasible: yes" in printed.out
    assert (out / "trade_space.png").exists() is False and (out / "index.html").exists()
