"""The ``hybrid-sitl`` command (``./hybrid-sitl`` at the repo root).

    hybrid-sitl run SCENARIO [--engine graph|batch] [--seed N] [--t-end S] [--rtf X]
                    [--record PATH | --no-record] [--storage mcap|sqlite3]
                    [--summary-json FILE] [--without NODE]... [--participant NAME]...
    hybrid-sitl validate [CASE ...]
    hybrid-sitl launch-file SCENARIO [--out FILE]     (for ros2 launch on a full install)
    hybrid-sitl bag info|verify|recover PATH

Exit codes: 0 success, 1 run failure (a node died), 2 bad input, 3 stall,
130/143 interrupted by SIGINT/SIGTERM.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from hybrid_sitl.params import ScenarioError

EXIT_BAD_INPUT = 2
REPO = Path(__file__).resolve().parents[2]


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="hybrid-sitl", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a scenario (ROS graph by default)")
    r.add_argument("scenario", type=Path)
    r.add_argument("--engine", choices=("graph", "batch"), default="graph")
    r.add_argument("--seed", type=int)
    r.add_argument("--t-end", type=float, dest="t_end", metavar="S")
    r.add_argument("--rtf", type=float, metavar="X",
                   help="real-time factor: 0 as fast as possible, 1 wall clock")
    rec = r.add_mutually_exclusive_group()
    rec.add_argument("--record", type=Path, metavar="PATH", help="bag directory to create")
    rec.add_argument("--no-record", action="store_true")
    r.add_argument("--storage", choices=("mcap", "sqlite3"), default="mcap")
    r.add_argument("--summary-json", type=Path, metavar="FILE")
    r.add_argument("--without", action="append", default=[], metavar="NODE",
                   help="leave one of our nodes out (e.g. replace flight_computer)")
    r.add_argument("--participant", action="append", default=[], metavar="NAME",
                   help="a user node that joins the lockstep")
    r.add_argument("--manual", action="store_true",
                   help="no automatic countdown: the flight computer waits for /fc/arm and "
                        "/fc/launch (graph engine)")
    r.add_argument("--no-report", action="store_true", help="skip the plot")
    r.add_argument("--quiet", action="store_true", help="no node log lines")
    v = sub.add_parser("validate", help="run the papers' validation cases and print the table")
    v.add_argument("cases", nargs="*")
    v.add_argument("--out", type=Path, default=REPO / "reports" / "validation")
    lf = sub.add_parser("launch-file", help="write the scenario as a ROS 2 YAML launch file")
    lf.add_argument("scenario", type=Path)
    lf.add_argument("--out", type=Path, help="default: SCENARIO.launch.yaml")
    lf.add_argument("--bag", type=Path, help="bag the recorder creates (default bags/...)")
    b = sub.add_parser("bag", help="bag tools")
    b.add_argument("action", choices=("info", "verify", "recover"))
    b.add_argument("path", type=Path)
    return p


def _default_bag(scenario: Path) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    base = REPO / "bags" / f"{scenario.stem}_{stamp}"
    path, i = base, 1
    while path.exists():
        path, i = Path(f"{base}_{i}"), i + 1
    return path


def cmd_run(args: argparse.Namespace) -> int:
    """``hybrid-sitl run``."""
    from hybrid_sitl import scenario as scenario_mod

    if args.rtf is not None and not 0.0 <= args.rtf <= 1000.0:
        raise ScenarioError(f"--rtf {args.rtf}: must be in [0, 1000]")
    if args.t_end is not None and not 0.0 < args.t_end <= 1e6:
        raise ScenarioError(f"--t-end {args.t_end}: must be in (0, 1e6] s")
    if args.seed is not None and args.seed < 0:
        raise ScenarioError(f"--seed {args.seed}: must be a non-negative integer")
    scen = scenario_mod.load(args.scenario, seed=args.seed, t_end_s=args.t_end,
                             without=tuple(args.without))
    if args.manual and args.engine == "batch":
        raise ScenarioError("--manual: the batch engine has no services to wait for; "
                            "use --engine graph")
    if args.manual and "flight_computer" not in scen.nodes:
        raise ScenarioError(f"{args.scenario}: --manual needs our flight_computer in the run")
    if args.record is not None and args.record.exists():
        raise ScenarioError(f"--record {args.record}: already exists; choose a new path")
    tmp_dir = None
    if args.no_record:
        tmp_dir = Path(tempfile.mkdtemp(prefix="hybrid_sitl_bag_"))
        bag = tmp_dir / "bag"
    else:
        bag = args.record if args.record is not None else _default_bag(args.scenario)
    try:
        if args.engine == "batch":
            summary = _run_batch(scen, args, bag)
            code = 0
        else:
            summary, code = _run_graph(scen, args, bag)
        if summary is not None:
            if not args.no_record:
                summary["bag"] = str(bag)
            if not args.no_report and not args.no_record:
                summary["report"] = str(_report(bag, summary))
            _print_summary(summary)
            if args.summary_json is not None:
                args.summary_json.parent.mkdir(parents=True, exist_ok=True)
                args.summary_json.write_text(json.dumps(summary, indent=2) + "\n")
        return code
    finally:
        if tmp_dir is not None:
            shutil.rmtree(tmp_dir, ignore_errors=True)


def _run_batch(scen: Any, args: argparse.Namespace, bag: Path) -> dict[str, Any]:
    from hybrid_sitl.engine.batch import run_batch
    from hybrid_sitl.engine.graph_plan import plan
    from hybrid_sitl.io.bags import BagWriter

    progress = _progress_printer()
    result = run_batch(scen.data, seed=args.seed, t_end_s=args.t_end, nodes=scen.nodes,
                       scenario_name=scen.name, progress=progress)
    progress(None)
    with BagWriter(bag, storage=args.storage, topics=plan(scen.data, scen.nodes)["topics"]) as w:
        for rec in result.records:
            w.write_msg(rec.topic, rec.t_ns, rec.msg)
    return result.summary


def _run_graph(scen: Any, args: argparse.Namespace, bag: Path) -> tuple[dict | None, int]:
    from hybrid_sitl.engine.launcher import GraphRun, Launcher
    from hybrid_sitl.io.bags import read_bag
    from hybrid_sitl.summary import summarize

    run = GraphRun(scenario_path=scen.path, scenario=scen.data, nodes=scen.nodes, bag_path=bag,
                   storage=args.storage, seed=args.seed, t_end_s=args.t_end, rtf=args.rtf,
                   participants=tuple(args.participant), manual=args.manual)
    # --quiet hides the nodes' INFO lines, never their warnings and errors.
    log = (lambda line: None if "] [INFO]" in line or line.endswith("] [INFO]")
           else print(line, flush=True)) if args.quiet else None
    outcome = Launcher(run, log=log).execute()
    if outcome.exit_code != 0:
        print(f"hybrid-sitl: run failed: {outcome.reason}", file=sys.stderr)
        if bag.exists():
            print(f"hybrid-sitl: data recorded up to the failure is in {bag}", file=sys.stderr)
        return None, outcome.exit_code
    records = list(read_bag(bag))
    summary = summarize(records, scenario=scen.name, engine="graph", seed=scen.run.seed,
                        sim_time_s=outcome.sim_time_s, wall_time_s=outcome.wall_time_s,
                        steps=outcome.steps,
                        real_time_factor=outcome.sim_time_s / max(outcome.wall_time_s, 1e-9),
                        end_reason=outcome.reason)
    return summary, 0


def _progress_printer() -> Any:
    tty = sys.stdout.isatty()
    wall0 = time.perf_counter()

    def show(t_s: float | None) -> None:
        if not tty:
            return
        if t_s is None:
            sys.stdout.write("\r\033[K")
        else:
            rtf = t_s / max(time.perf_counter() - wall0, 1e-9)
            sys.stdout.write(f"\r  sim t = {t_s:8.2f} s   real-time factor {rtf:.1f}x\033[K")
        sys.stdout.flush()
    return show


def _report(bag: Path, summary: dict[str, Any]) -> Path:
    from hybrid_sitl.io.bags import read_bag
    from hybrid_sitl.io.report import run_plot

    out = bag / "report.png" if bag.is_dir() else bag.with_suffix(".png")
    run_plot(list(read_bag(bag)), summary, out)
    return out


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _print_summary(summary: dict[str, Any]) -> None:
    skip = {"events", "parachute_deployments"}
    width = max(len(k) for k in summary)
    print("\n== summary " + "=" * 50)
    for key, value in summary.items():
        if key not in skip:
            print(f"  {key:<{width}}  {_fmt(value)}")
    if summary.get("events"):
        print("  events:")
        for ev in summary["events"]:
            alt = ev.get("altitude_m") or 0.0
            print(f"    {ev['time_s']:9.3f} s  {ev['name']:<18} {alt:9.1f} m")
    for key in ("bag", "report"):
        if key in summary:
            print(f"{key}: {summary[key]}")


def cmd_bag(args: argparse.Namespace) -> int:
    """``hybrid-sitl bag info|verify|recover``."""
    from hybrid_sitl import io

    if not args.path.exists():
        raise ScenarioError(f"{args.path}: no such bag")
    try:
        if args.action == "info":
            print(io.format_info(io.bag_info(args.path)))
            return 0
        if args.action == "verify":
            report = io.verify(args.path)
            print(report)
            return 0 if report.ok else 1
        print(io.format_recover_report(io.recover(args.path)))
        return 0
    except io.BagError as exc:
        raise ScenarioError(str(exc)) from None


def cmd_launch_file(args: argparse.Namespace) -> int:
    """``hybrid-sitl launch-file``."""
    from hybrid_sitl import scenario as scenario_mod
    from hybrid_sitl.engine.launch_file import write_launch_file

    scen = scenario_mod.load(args.scenario)
    out = args.out or args.scenario.with_suffix(".launch.yaml")
    bag = args.bag or _default_bag(args.scenario)
    print(write_launch_file(scen.path, scen.data, scen.nodes, out, bag))
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    """``hybrid-sitl validate``."""
    from hybrid_sitl.validation import run_validation

    return run_validation(args.cases, args.out)


def main(argv: list[str] | None = None) -> int:
    """Entry point: parse, dispatch, turn bad input into one line and exit code 2."""
    args = _parser().parse_args(argv)
    os.environ.setdefault("MPLBACKEND", "Agg")
    try:
        if args.command == "run":
            return cmd_run(args)
        if args.command == "bag":
            return cmd_bag(args)
        if args.command == "launch-file":
            return cmd_launch_file(args)
        return cmd_validate(args)
    except ScenarioError as exc:
        print(f"hybrid-sitl: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("hybrid-sitl: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
