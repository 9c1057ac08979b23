"""``hybrid-sitl run``: fly a scenario in the ROS graph (default) or the batch engine."""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any

from hybrid_sitl.cli.common import (
    add_mavlink_signing,
    default_bag,
    mavlink_key,
    print_summary,
    progress_printer,
)
from hybrid_sitl.params import ScenarioError


def register(sub: Any) -> None:
    """Add the ``run`` parser."""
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
                        "/fc/launch (graph engine; paced at the wall clock unless --rtf)")
    r.add_argument("--isolate", action="append", default=[], metavar="NODE",
                   help="run NODE in its own process (repeatable; 'all': every node and the "
                        "recorder), instead of the one container process (graph engine)")
    r.add_argument("--strict-lockstep", action="store_true",
                   help="a late message from a participant halts the run (exit 3)")
    _register_mavlink(r)
    r.add_argument("--no-report", action="store_true", help="skip the plot")
    r.add_argument("--quiet", action="store_true", help="no node log lines")
    r.set_defaults(func=cmd_run)


def cmd_run(args: argparse.Namespace) -> int:
    """``hybrid-sitl run``."""
    from hybrid_sitl import scenario as scenario_mod

    if args.rtf is not None and not 0.0 <= args.rtf <= 1000.0:
        raise ScenarioError(f"--rtf {args.rtf}: must be in [0, 1000]")
    if args.t_end is not None and not 0.0 < args.t_end <= 1e6:
        raise ScenarioError(f"--t-end {args.t_end}: must be in (0, 1e6] s")
    if args.seed is not None and args.seed < 0:
        raise ScenarioError(f"--seed {args.seed}: must be a non-negative integer")
    mavlink = _mavlink_options(args)   # before the scenario: nothing is loaded on bad input
    scen = scenario_mod.load(args.scenario, seed=args.seed, t_end_s=args.t_end,
                             without=tuple(args.without))
    if args.manual and args.engine == "batch":
        raise ScenarioError("--manual: the batch engine has no services to wait for; "
                            "use --engine graph")
    if args.manual and "flight_computer" not in scen.nodes:
        raise ScenarioError(f"{args.scenario}: --manual needs our flight_computer in the run")
    if args.engine == "batch" and (args.isolate or args.strict_lockstep):
        raise ScenarioError("--isolate/--strict-lockstep: the batch engine runs in one process "
                            "without DDS; use --engine graph")
    from hybrid_sitl.engine.graph_plan import ALL, RECORDER

    for name in args.isolate:
        if name not in (*scen.nodes, ALL, RECORDER):
            raise ScenarioError(f"--isolate {name}: the run has no such node (it runs: "
                                f"{', '.join((*scen.nodes, RECORDER))}, or 'all')")
    if args.record is not None and args.record.exists():
        raise ScenarioError(f"--record {args.record}: already exists; choose a new path")
    tmp_dir = None
    if args.no_record:
        tmp_dir = Path(tempfile.mkdtemp(prefix="hybrid_sitl_bag_"))
        bag = tmp_dir / "bag"
    else:
        bag = args.record if args.record is not None else default_bag(args.scenario)
    try:
        summary: dict[str, Any] | None
        if args.engine == "batch":
            summary = _run_batch(scen, args, bag)
            code = 0
        else:
            summary, code = _run_graph(scen, args, bag, mavlink)
        if summary is not None:
            if not args.no_record:
                summary["bag"] = str(bag)
            if not args.no_report and not args.no_record:
                page = bag / "report" / "index.html"   # the graph's container wrote it
                summary["report"] = str(page if page.exists() else _report(bag, summary))
            print_summary(summary)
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
    from hybrid_sitl.io.bags.metadata import run_custom_data

    progress = progress_printer()
    result = run_batch(scen.data, seed=args.seed, t_end_s=args.t_end, nodes=scen.nodes,
                       scenario_name=scen.name, progress=progress)
    progress(None)
    if not args.no_record:   # the bag carries the scenario text and the command line
        custom = run_custom_data(scen.path, "batch", scen.run.seed, args.command_line)
        with BagWriter(bag, storage=args.storage, topics=plan(scen.data, scen.nodes)["topics"],
                       custom_data=custom) as w:
            for rec in result.records:
                w.write_msg(rec.topic, rec.t_ns, rec.msg)
    return result.summary


def _run_graph(scen: Any, args: argparse.Namespace, bag: Path,
               mavlink: Any = None) -> tuple[dict | None, int]:
    from hybrid_sitl.engine.graph_plan import RECORDER, isolated_set
    from hybrid_sitl.engine.launcher import GraphRun, Launcher
    from hybrid_sitl.io.bags import read_bag
    from hybrid_sitl.io.bags.metadata import run_custom_data
    from hybrid_sitl.summary import summarize

    isolate = (*scen.clock.isolate, *args.isolate)
    rtf = args.rtf if args.rtf is not None or not args.manual else 1.0   # a person operates
    # An isolated recorder is the summary's only source: it always writes a bag (a temporary
    # one with --no-record); the container's recorder keeps the run in memory for it.
    record = not args.no_record or RECORDER in isolated_set(scen.nodes, isolate, True)
    summary_file = Path(tempfile.mkdtemp(prefix="hybrid_sitl_summary_")) / "summary.json"
    run = GraphRun(scenario_path=scen.path, scenario=scen.data, nodes=scen.nodes, bag_path=bag,
                   storage=args.storage, seed=args.seed, t_end_s=args.t_end, rtf=rtf,
                   participants=tuple(args.participant), manual=args.manual,
                   isolate=isolate, strict_lockstep=args.strict_lockstep, record=record,
                   summary_path=summary_file, scenario_name=scen.name,
                   report_dir=None if args.no_report or args.no_record else bag / "report",
                   mavlink=mavlink(bag) if mavlink else None,
                   custom_data=run_custom_data(scen.path, "graph", scen.run.seed,
                                               args.command_line))
    # --quiet hides the nodes' INFO lines, never their warnings and errors.
    log = (lambda line: None if "] [INFO]" in line or line.endswith("] [INFO]")
           else print(line, flush=True)) if args.quiet else None
    try:
        outcome = Launcher(run, log=log).execute()
        if outcome.exit_code != 0:
            print(f"hybrid-sitl: run failed: {outcome.reason}", file=sys.stderr)
            if bag.exists() and not args.no_record:
                print(f"hybrid-sitl: data recorded up to the failure is in {bag}",
                      file=sys.stderr)
            return None, outcome.exit_code
        if summary_file.exists():   # the container's, from the records it kept
            return json.loads(summary_file.read_text()), 0
        records = list(read_bag(bag))
        real_time = outcome.sim_time_s / max(outcome.wall_time_s, 1e-9)
        return summarize(records, scenario=scen.name, engine="graph", seed=scen.run.seed,
                         sim_time_s=outcome.sim_time_s, wall_time_s=outcome.wall_time_s,
                         steps=outcome.steps, real_time_factor=real_time,
                         end_reason=outcome.reason, late_messages=outcome.late_messages), 0
    finally:
        shutil.rmtree(summary_file.parent, ignore_errors=True)


def _register_mavlink(r: Any) -> None:
    """``--mavlink [URL]`` and its signing options (``nodes/mavlink_bridge.py``)."""
    from hybrid_sitl.io.mavlink_link import DEFAULT_URL, URL_FORMS

    r.add_argument("--mavlink", nargs="?", const=DEFAULT_URL, metavar="URL",
                   help=f"serve the run to a ground station over MAVLink 2 (default URL "
                        f"{DEFAULT_URL}; {', '.join(URL_FORMS)}); a .tlog per connection "
                        "next to the bag (graph engine)")
    add_mavlink_signing(r)


def _mavlink_options(args: argparse.Namespace) -> Any:
    """The bridge's options, checked now (bad URL, port in use, bad key: exit 2); a
    function of the bag path, or None without ``--mavlink``."""
    if args.mavlink is not None and args.engine == "batch":
        raise ScenarioError("--mavlink: the batch engine has no ROS graph to serve; "
                            "use --engine graph")
    key = mavlink_key(args)
    if args.mavlink is None:
        return None
    from hybrid_sitl.engine.launcher import MavlinkOptions

    # With --no-record the bag is temporary: the .tlog goes where the bag would have gone.
    fixed = None if not args.no_record else default_bag(args.scenario)
    return lambda bag: MavlinkOptions(args.mavlink, fixed or bag, key)


def _report(bag: Path, summary: dict[str, Any]) -> Path:
    """The run's report (figures and index.html) in ``BAG/report``."""
    from hybrid_sitl.io.run_report import write_report

    return write_report(bag, bag / "report")
