"""Design optimisation with inequality constraints, the Stanford paper's method (section
II.C: "a Gauss-Newton Nonlinear Least Squares (NLSQ) algorithm, with inequality
constraints", over the initial port diameter and the nozzle area ratio for the highest
apogee, eq. 11 h = f(L, D_i, D_f, ...)), with every flight evaluated on Dask.

The design variables are scaled to u in [0, 1]^n over their ``--vary`` ranges (the
problem's bounds). The objective is

- with ``--target T``: the least-squares residual ``1/2 (100 (f - T) / |T|)^2`` (the miss in
  per cent, so that SLSQP's ``ftol`` of 1e-6 stops within about 0.001 % of the target);
- to maximise f (default): ``-f / |f(nominal)|``; ``--minimise``: ``f / |f(nominal)|``;

and each constraint ``g op limit`` is the inequality ``margin / |limit| >= 0`` (``margin``:
how far g is inside its limit). ``scipy.optimize.minimize(method="SLSQP")`` solves it:
sequential least squares programming (Kraft 1988), each step a linearly constrained
least-squares subproblem on the gradients, so a target is met by constrained nonlinear least
squares and a maximum by the same steps on the objective's gradient. (The unconstrained
NLSQ form of a maximisation, the residual ``1 - f / G`` towards an unreachable goal G,
stalls against an active constraint: its linear model promises a gain the constraint does
not allow, and the trust region shrinks to nothing; tested.)

Gradients are forward differences of ``FD_STEP`` (2 % of each range, backward at the upper
bound): every new point is flown together with its n finite-difference neighbours as one
batch of n + 1 runs on the cluster, so with n + 1 workers an iteration costs one flight's
time; the objective and every constraint come from the same flights. A flight that fails
counts as ``FAILED_OBJECTIVE`` and violates every constraint by 1 (a wall the optimiser
turns from). All flights use the same seed, so their differences are the design's alone.

Then the trade space (the paper's Fig. 3 analogue): the objective on a ``grid x grid``
lattice of the first two variables (the others at the optimum), and the objective's
sensitivity to dry mass and drag (its Fig. 4) at the optimum, each a batch on Dask.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import minimize

from hybrid_sitl.campaign.cluster import evaluate
from hybrid_sitl.campaign.constraints import Constraint
from hybrid_sitl.campaign.paths import ParamPath
from hybrid_sitl.campaign.progress import Progress
from hybrid_sitl.campaign.runner import RunSpec
from hybrid_sitl.scenario import Scenario

__all__ = ["Design", "Evaluator", "Optimum", "SENSITIVITY_PATHS", "optimise", "sensitivity",
           "trade_space"]

FD_STEP = 0.02
FAILED_OBJECTIVE = 10.0
SENSITIVITY_PATHS = ("vehicle.mass.dry_mass_kg", "vehicle.aero.drag_multiplier")
SENSITIVITY_FACTORS = (0.8, 0.9, 1.0, 1.1, 1.2)


@dataclass(frozen=True)
class Design:
    """The problem: scenario, variables with their ranges, objective and constraints."""

    scenario: Scenario
    variables: dict[str, tuple[float, float]]
    params: dict[str, ParamPath]
    objective: str
    target: float | None = None
    minimise: bool = False
    constraints: tuple[Constraint, ...] = ()
    seed: int = 0
    engine: str = "batch"
    t_end_s: float | None = None
    end_on: tuple[str, ...] | None = None

    def physical(self, u: Sequence[float] | np.ndarray) -> dict[str, float]:
        """The design of unit coordinates ``u``."""
        return {name: lo + float(x) * (hi - lo)
                for (name, (lo, hi)), x in zip(self.variables.items(), u, strict=True)}

    def unit(self, values: Mapping[str, float]) -> np.ndarray:
        """The unit coordinates of a design."""
        return np.array([(values[n] - lo) / (hi - lo) for n, (lo, hi) in self.variables.items()])

    def start(self) -> np.ndarray:
        """The nominal design (each variable's scenario value, or its range's middle when the
        scenario's value lies outside the range)."""
        u = self.unit({n: self.params[n].nominal for n in self.variables})
        return np.where((u >= 0.0) & (u <= 1.0), u, 0.5)


def figure(row: Mapping[str, Any], name: str) -> float | None:
    """A finite figure of a successful run, else None."""
    v = row.get(name) if row.get("status") == "ok" else None
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        return None
    return float(v)


@dataclass
class Evaluator:
    """Flies designs on the cluster, each distinct design once; keeps every row."""

    design: Design
    client: Any
    log: Callable[[str], None] = print
    rows: list[dict[str, Any]] = field(default_factory=list)
    _cache: dict[tuple[tuple[str, float], ...], dict[str, Any]] = field(default_factory=dict)

    @staticmethod
    def _key(point: Mapping[str, float]) -> tuple[tuple[str, float], ...]:
        return tuple(sorted((k, round(float(v), 12)) for k, v in point.items()))

    def many(self, points: Sequence[Mapping[str, float]], phase: str,
             progress: Progress | None = None) -> list[dict[str, Any]]:
        """The rows of ``points`` (dicts path -> value), flying those not flown yet."""
        todo: dict[tuple[tuple[str, float], ...], Mapping[str, float]] = {}
        for p in points:
            if self._key(p) not in self._cache:
                todo.setdefault(self._key(p), p)
        specs = []
        for i, p in enumerate(todo.values()):
            run = len(self.rows) + i
            specs.append(RunSpec(run=run, seed=self.design.seed,
                                 scenario=self.design.scenario.data,
                                 nodes=self.design.scenario.nodes, params=self.design.params,
                                 overrides=dict(p), inputs=dict(p), engine=self.design.engine,
                                 t_end_s=self.design.t_end_s, end_on=self.design.end_on,
                                 name=self.design.scenario.name))
        keys = list(todo)
        if specs:
            for row in sorted(evaluate(self.client, specs, progress=progress),
                              key=lambda r: r["run"]):
                row["phase"] = phase
                self.rows.append(row)
                self._cache[keys[row["run"] - specs[0].run]] = row
        return [self._cache[self._key(p)] for p in points]


def _scale(x: float | None) -> float:
    return abs(x) if x is not None and x != 0.0 else 1.0


def objective(design: Design, row: Mapping[str, Any], nominal: float | None) -> float:
    """The scalar the optimiser minimises for one flight (module docstring)."""
    value = figure(row, design.objective)
    if value is None:
        return FAILED_OBJECTIVE
    if design.target is not None:
        return 0.5 * (100.0 * (value - design.target) / _scale(design.target)) ** 2
    return (1.0 if design.minimise else -1.0) * value / _scale(nominal)


def margins(design: Design, row: Mapping[str, Any]) -> np.ndarray:
    """Each constraint's margin over its limit's size (>= 0 where it holds; -1 when the
    figure is missing)."""
    out = []
    for c in design.constraints:
        v = figure(row, c.figure)
        out.append(-1.0 if v is None else c.margin(v) / _scale(c.limit))
    return np.asarray(out)


@dataclass(frozen=True)
class Optimum:
    """What the optimiser found."""

    design: dict[str, float]
    row: dict[str, Any]
    nominal_design: dict[str, float]
    nominal_row: dict[str, Any]
    feasible: bool
    message: str
    flights: int
    path: list[dict[str, float]]


def _stencil(u: np.ndarray) -> list[np.ndarray]:
    out = []
    for i in range(u.size):
        v = u.copy()
        v[i] += FD_STEP if u[i] + FD_STEP <= 1.0 else -FD_STEP
        out.append(v)
    return out


def _describe(design: Design, point: Mapping[str, float], row: Mapping[str, Any]) -> str:
    xs = " ".join(f"{n.rsplit('.', 1)[-1]}={v:.5g}" for n, v in point.items())
    value = figure(row, design.objective)
    text = f"{design.objective} {value:.6g}" if value is not None else f"failed: {row['error']}"
    for c in design.constraints:
        v = figure(row, c.figure)
        text += f", {c.text} {'ok' if c.satisfied(v) else 'VIOLATED'}"
    return f"  {xs} -> {text}"


def optimise(design: Design, ev: Evaluator, max_flights: int = 200) -> Optimum:
    """Run SLSQP from the nominal design (module docstring)."""
    u0 = design.start()
    nominal_point = design.physical(u0)
    nominal_row = ev.many([nominal_point, *map(design.physical, _stencil(u0))], "optimise")[0]
    nominal = figure(nominal_row, design.objective)
    ev.log("start:" + _describe(design, nominal_point, nominal_row)[1:])
    path: list[dict[str, float]] = []

    def rows_at(u: np.ndarray) -> list[dict[str, Any]]:
        u = np.clip(u, 0.0, 1.0)
        rows = ev.many([design.physical(v) for v in (u, *_stencil(u))], "optimise")
        point = design.physical(u)
        if not path or path[-1] != point:
            path.append(point)
            ev.log(f"flight {len(ev.rows):3d}:" + _describe(design, point, rows[0])[1:])
        return rows

    def gradient(u: np.ndarray, f: Callable[[Mapping[str, Any]], Any]) -> np.ndarray:
        u = np.clip(u, 0.0, 1.0)
        rows = rows_at(u)
        base = np.asarray(f(rows[0]), dtype=float)
        cols = [(np.asarray(f(row), dtype=float) - base)
                / (FD_STEP if u[i] + FD_STEP <= 1.0 else -FD_STEP)
                for i, row in enumerate(rows[1:])]
        return np.stack(cols, axis=-1)

    def obj(row: Mapping[str, Any]) -> float:
        return objective(design, row, nominal)

    def cons(row: Mapping[str, Any]) -> np.ndarray:
        return margins(design, row)

    constraints = [{"type": "ineq", "fun": lambda u: cons(rows_at(u)[0]),
                    "jac": lambda u: gradient(u, cons)}] if design.constraints else []
    result = minimize(lambda u: obj(rows_at(u)[0]), u0, jac=lambda u: gradient(u, obj),
                      method="SLSQP", bounds=[(0.0, 1.0)] * u0.size, constraints=constraints,
                      options={"maxiter": max(2, max_flights // (u0.size + 1)),
                               "ftol": 1e-6})
    best = design.physical(np.clip(result.x, 0.0, 1.0))
    row = ev.many([best], "optimise")[0]
    feasible = figure(row, design.objective) is not None and all(
        c.satisfied(figure(row, c.figure)) for c in design.constraints)
    return Optimum(best, row, nominal_point, nominal_row, feasible, str(result.message),
                   len(ev.rows), path)


def trade_space(design: Design, ev: Evaluator, at: Mapping[str, float], grid: int,
                progress: Progress | None = None
                ) -> tuple[list[np.ndarray], list[dict[str, Any]]]:
    """The objective on a lattice of the first two variables (one if there is one), the
    others at ``at``: (the axes' values, the rows in C order over the lattice)."""
    names = list(design.variables)[:2]
    axes = [np.linspace(*design.variables[n], grid) for n in names]
    mesh = np.meshgrid(*axes, indexing="ij")
    points = []
    for idx in np.ndindex(*mesh[0].shape):
        p = dict(at)
        p.update({n: float(m[idx]) for n, m in zip(names, mesh, strict=True)})
        points.append(p)
    return axes, ev.many(points, "trade space", progress)


def sensitivity(design: Design, ev: Evaluator, at: Mapping[str, float],
                paths: Mapping[str, ParamPath], progress: Progress | None = None
                ) -> dict[str, tuple[np.ndarray, list[dict[str, Any]]]]:
    """The objective at ``at`` with each of ``paths`` (dry mass, drag multiplier) scaled by
    ``SENSITIVITY_FACTORS``: {path: (values, rows)}."""
    points: list[dict[str, float]] = []
    spans: dict[str, tuple[int, np.ndarray]] = {}
    for name, p in paths.items():
        values = np.array([p.nominal * f for f in SENSITIVITY_FACTORS])
        spans[name] = (len(points), values)
        for v in values:
            points.append({**at, name: float(v)})
    rows = ev.many(points, "sensitivity", progress)
    return {name: (values, rows[i:i + len(values)]) for name, (i, values) in spans.items()}
