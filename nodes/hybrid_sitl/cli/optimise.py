"""``hybrid-sitl optimise``: design optimisation by constrained nonlinear least squares on
Dask (the Stanford paper's method; ``hybrid_sitl.campaign.optimise``).

    hybrid-sitl optimise SCENARIO --vary NAME=LO:HI [--vary ...] --objective FIGURE
                         [--target V | --minimise] [--constraint EXPR ...] [--seed S]
                         [--workers W | --scheduler ADDR] [--engine batch|graph]
                         [--t-end S] [--end-on EVENT ...] [--grid N] [--no-sensitivity]
                         [--max-flights N] [--out DIR]

e.g. ``--vary motor.grain.port_diameter_m=0.03:0.045 --vary
motor.nozzle.expansion_ratio=3:8 --objective apogee_m --constraint
"max_acceleration_m_s2<200" --end-on APOGEE``. Bad ``--vary`` names or ranges, an unknown
figure or a malformed constraint: one line, exit 2, before any flight.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from hybrid_sitl.cli.common import REPO
from hybrid_sitl.cli.montecarlo import add_cluster_options, check_cluster_options, local_workers
from hybrid_sitl.params import ScenarioError

# Summary keys that are not numeric figures of the flight.
_NOT_FIGURES = frozenset({"scenario", "engine", "seed", "end_reason", "events",
                          "parachute_deployments", "fc_final_phase", "fc_abort_reason",
                          "wall_time_s", "real_time_factor"})


def register(sub: Any) -> None:
    """Add the ``optimise`` parser."""
    p = sub.add_parser("optimise", help="design optimisation (constrained NLSQ) on Dask")
    p.add_argument("scenario", type=Path)
    p.add_argument("--vary", action="append", required=True, metavar="NAME=LO:HI",
                   help="a design parameter by dotted path and its range (repeat)")
    p.add_argument("--objective", required=True, metavar="FIGURE",
                   help="summary figure to maximise (e.g. apogee_m)")
    goal = p.add_mutually_exclusive_group()
    goal.add_argument("--target", type=float, metavar="V", help="reach this value instead")
    goal.add_argument("--minimise", action="store_true",
                      help="drive a non-negative figure toward 0 instead")
    p.add_argument("--constraint", action="append", default=[], metavar="EXPR",
                   help="FIGURE<V, FIGURE<=V, FIGURE>V or FIGURE>=V (repeat)")
    p.add_argument("--seed", type=int, metavar="S", help="every flight's seed "
                   "(default: the scenario's)")
    add_cluster_options(p)
    p.add_argument("--grid", type=int, default=7, metavar="N",
                   help="trade-space lattice N x N over the first two variables (0: none)")
    p.add_argument("--no-sensitivity", action="store_true",
                   help="skip the dry-mass and drag sensitivity flights")
    p.add_argument("--max-flights", type=int, default=120, metavar="N",
                   help="flights the optimiser may use (default 120)")
    p.add_argument("--out", type=Path, metavar="DIR",
                   help="default: reports/optimise_<scenario>")
    p.set_defaults(func=cmd_optimise)


def _figure_names(scen: Any) -> set[str]:
    """The summary's figure names, from a two-step batch run of the scenario."""
    from hybrid_sitl.engine.batch import run_batch

    probe = run_batch(scen.data, t_end_s=2 * scen.run.step_s, nodes=scen.nodes)
    return set(probe.summary) - _NOT_FIGURES


def cmd_optimise(args: argparse.Namespace) -> int:
    """``hybrid-sitl optimise``."""
    from hybrid_sitl import scenario as scenario_mod
    from hybrid_sitl.campaign import optimise as opt_mod
    from hybrid_sitl.campaign.cluster import open_client
    from hybrid_sitl.campaign.constraints import parse_constraint, parse_vary
    from hybrid_sitl.campaign.design_report import write_outputs
    from hybrid_sitl.campaign.paths import resolve
    from hybrid_sitl.campaign.progress import Progress

    variables: dict[str, tuple[float, float]] = {}
    for text in args.vary:
        name, lo, hi = parse_vary(text)
        if name in variables:
            raise ScenarioError(f"--vary {name}: given twice")
        variables[name] = (lo, hi)
    constraints = tuple(parse_constraint(c) for c in args.constraint)
    check_cluster_options(args)
    if not 0 <= args.grid <= 50 or args.grid == 1:
        raise ScenarioError(f"--grid {args.grid}: must be 0 (none) or in [2, 50]")
    if not 4 <= args.max_flights <= 100_000:
        raise ScenarioError(f"--max-flights {args.max_flights}: must be in [4, 100000]")
    scen = scenario_mod.load(args.scenario, seed=args.seed, t_end_s=args.t_end)
    try:
        params = resolve(scen.data, variables, scen.nodes)
    except ScenarioError as exc:
        raise ScenarioError(f"--vary {exc}") from None
    sens_paths = {}
    if not args.no_sensitivity:
        for path in opt_mod.SENSITIVITY_PATHS:
            try:
                sens_paths.update(resolve(scen.data, [path], scen.nodes))
            except ScenarioError:
                print(f"optimise: no sensitivity to {path} (not in this scenario)",
                      file=sys.stderr)
    names = _figure_names(scen)
    for fig in (args.objective, *(c.figure for c in constraints)):
        if fig not in names:
            raise ScenarioError(f"{fig}: not a figure of this scenario's summary (known: "
                                f"{', '.join(sorted(names))})")
    design = opt_mod.Design(scen, variables, {**sens_paths, **params}, args.objective,
                            args.target, args.minimise, constraints, scen.run.seed,
                            args.engine, args.t_end, tuple(args.end_on) if args.end_on else None)
    out = args.out if args.out is not None else REPO / "reports" / f"optimise_{scen.name}"

    def log(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    where = args.scheduler or local_workers(args.workers)
    log(f"optimise: {scen.name}, {len(variables)} variables, {args.engine} engine on {where}")
    with open_client(args.workers, args.scheduler, engine=args.engine) as client:
        ev = opt_mod.Evaluator(design, client, log)
        opt = opt_mod.optimise(design, ev, args.max_flights)
        log(f"optimiser: {opt.message}")
        trade = None
        if args.grid:
            n = args.grid ** min(2, len(variables))
            log(f"trade space: {n} flights")
            progress = Progress(n, label="flights")
            trade = opt_mod.trade_space(design, ev, opt.design, args.grid, progress)
            progress.close()
        sens = None
        if sens_paths:
            n = len(sens_paths) * len(opt_mod.SENSITIVITY_FACTORS)
            log(f"sensitivity: {n} flights")
            progress = Progress(n, label="flights")
            sens = opt_mod.sensitivity(design, ev, opt.design, sens_paths, progress)
            progress.close()
    write_outputs(design, ev, opt, out, trade=trade, sens=sens)
    best = opt_mod.figure(opt.row, design.objective)
    start = opt_mod.figure(opt.nominal_row, design.objective)
    print("== optimum " + "=" * 50)
    for name, value in opt.design.items():
        print(f"  {name:<40} {value:.6g}   (nominal {opt.nominal_design[name]:.6g})")
    print(f"  {design.objective:<40} {best if best is None else f'{best:.6g}'}   "
          f"(nominal {start if start is None else f'{start:.6g}'})")
    for c in constraints:
        v = opt_mod.figure(opt.row, c.figure)
        print(f"  {c.text:<40} {'ok' if c.satisfied(v) else 'VIOLATED'} ({v})")
    print(f"  feasible: {'yes' if opt.feasible else 'NO'}; {len(ev.rows)} flights")
    print(f"report: {out / 'index.html'}")
    return 0
