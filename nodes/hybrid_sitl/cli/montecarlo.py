"""``hybrid-sitl montecarlo``: fly a scenario N times with dispersed parameters on Dask.

    hybrid-sitl montecarlo SCENARIO --dispersions FILE --runs N [--seed S]
                           [--workers W | --scheduler ADDR] [--engine batch|graph]
                           [--t-end S] [--end-on EVENT ...] --out DIR [--resume]

Writes ``DIR/results.csv`` (and ``.parquet``), the plots and ``DIR/index.html``
(``hybrid_sitl.campaign.montecarlo``). Bad input (scenario, dispersion file, options) is
one line and exit 2 before anything runs; Ctrl-C keeps the finished runs (exit 130) and
``--resume`` continues.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from hybrid_sitl.params import ScenarioError


def add_cluster_options(p: argparse.ArgumentParser) -> None:
    """``--workers`` / ``--scheduler`` / ``--engine`` / ``--t-end`` / ``--end-on``, shared
    with ``optimise``."""
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=2, metavar="W",
                       help="worker processes of the local Dask cluster (default 2)")
    where.add_argument("--scheduler", metavar="ADDR",
                       help="address of a running Dask scheduler (e.g. tcp://host:8786)")
    p.add_argument("--engine", choices=("batch", "graph"), default="batch")
    p.add_argument("--t-end", type=float, dest="t_end", metavar="S",
                   help="end every run at this sim time (default: the scenario's)")
    p.add_argument("--end-on", nargs="+", metavar="EVENT", dest="end_on",
                   help="end every run 1 s after the first of these events instead of "
                        "the scenario's (e.g. APOGEE: figures after it are then missing)")


def local_workers(n: int) -> str:
    """``N local worker(s)``."""
    return f"{n} local worker{'' if n == 1 else 's'}"


def check_cluster_options(args: argparse.Namespace) -> None:
    """One-line refusals of the shared options."""
    if args.scheduler is None and not 1 <= args.workers <= 512:
        raise ScenarioError(f"--workers {args.workers}: must be in [1, 512]")
    if args.t_end is not None and not 0.0 < args.t_end <= 1e6:
        raise ScenarioError(f"--t-end {args.t_end}: must be in (0, 1e6] s")
    for event in args.end_on or ():
        if not event.replace("_", "").isalnum() or event.upper() != event:
            raise ScenarioError(f"--end-on {event}: event names are upper case "
                                "(APOGEE, LANDED, ...)")


def register(sub: Any) -> None:
    """Add the ``montecarlo`` parser."""
    p = sub.add_parser("montecarlo", help="Monte Carlo campaign of a scenario on Dask")
    p.add_argument("scenario", type=Path)
    p.add_argument("--dispersions", type=Path, required=True, metavar="FILE")
    p.add_argument("--runs", type=int, required=True, metavar="N")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="campaign seed")
    add_cluster_options(p)
    p.add_argument("--out", type=Path, required=True, metavar="DIR")
    p.add_argument("--resume", action="store_true",
                   help="continue the campaign in DIR (keeps its finished runs)")
    p.set_defaults(func=cmd_montecarlo)


def cmd_montecarlo(args: argparse.Namespace) -> int:
    """``hybrid-sitl montecarlo``."""
    from hybrid_sitl import scenario as scenario_mod
    from hybrid_sitl.campaign import dispersions, montecarlo

    if not 1 <= args.runs <= 1_000_000:
        raise ScenarioError(f"--runs {args.runs}: must be in [1, 1000000]")
    if not 0 <= args.seed < 2 ** 63:
        raise ScenarioError(f"--seed {args.seed}: must be a non-negative integer")
    check_cluster_options(args)
    scen = scenario_mod.load(args.scenario, t_end_s=args.t_end)
    disp = dispersions.load(args.dispersions, scen.data, scen.nodes)
    campaign = montecarlo.Campaign(scen, disp, args.runs, args.seed, args.engine, args.t_end,
                                   tuple(args.end_on) if args.end_on else None)
    montecarlo.prepare(campaign, args.out, args.resume)
    where = args.scheduler or local_workers(args.workers)
    print(f"montecarlo: {scen.name}, {args.runs} runs, {len(disp.columns)} dispersed inputs, "
          f"{args.engine} engine on {where} -> {args.out}", file=sys.stderr)
    try:
        rows = montecarlo.run(campaign, args.out, workers=args.workers,
                              scheduler=args.scheduler, resume=args.resume)
    except KeyboardInterrupt:
        print(f"hybrid-sitl: interrupted; the finished runs are in {args.out}; "
              "continue with --resume", file=sys.stderr)
        raise
    for line in montecarlo.summary_lines(rows, args.out):
        print(line)
    return 0
