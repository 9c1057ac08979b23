"""``hybrid-sitl replay BAG``: a recorded flight back on the sim clock, or avionics re-run on it.

    replay BAG [--rate R] [--topics T ...] [--start S] [--end S] [--loop]
               [--participant NAME]... [--wait-for NAME]...
               [--mavlink URL [--mavlink-key FILE | --mavlink-passphrase TEXT]]
        publish /clock and every recorded message at its recorded time, as
        ``ros2 bag play --clock`` (nodes/bag_player.py); --rate 0: as fast as the
        subscribers take it, in lockstep with the --participant nodes; --mavlink: the
        MAVLink bridge on the replayed flight (tlog BAG.replay.tlog; docs/mavlink.md)
    replay BAG --into NODE [--component module:Class] [--scenario FILE]
               [--set NODE.PARAM=VALUE]... [--participant NAME] [--tolerance S]
               [--end S] [--record PATH] [--json FILE]
        open-loop regression: a fresh NODE (ours, --component, or a user's node given with
        --participant, in lockstep over DDS) gets the recorded inputs; its outputs are
        compared with the recorded ones (engine/replay_compare.py). Exit 1 when an event
        appears, disappears or moves by more than --tolerance (default one step).

A missing, truncated or corrupt bag (a CRC failure names the chunk), an unknown topic, a
bag without the topics a replay-into needs, a bad --set: one line, exit 2.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from hybrid_sitl import exit_codes
from hybrid_sitl.cli.common import add_mavlink_signing, mavlink_key, progress_printer
from hybrid_sitl.params import ScenarioError

_INTO_ONLY = ("component", "scenario", "set", "tolerance", "record", "json")


def register(sub: Any) -> None:
    """Add the ``replay`` parser."""
    r = sub.add_parser("replay", help="replay a bag on the sim clock, or re-run a component "
                                      "on it and compare (--into)")
    r.add_argument("path", type=Path, metavar="BAG")
    r.add_argument("--rate", type=float, metavar="R",
                   help="1 as recorded (default), 2 twice as fast, 0 as fast as the "
                        "subscribers take it (lockstep)")
    r.add_argument("--topics", nargs="+", metavar="T", help="only these topics (and /clock)")
    r.add_argument("--start", type=float, metavar="S", help="bag time to start at [s]")
    r.add_argument("--end", type=float, metavar="S", help="bag time to stop at [s]")
    r.add_argument("--loop", action="store_true", help="start again at the end")
    r.add_argument("--participant", action="append", default=[], metavar="NAME",
                   help="a node that joins the replay in lockstep (StepDone per tick)")
    r.add_argument("--wait-for", action="append", default=[], metavar="NAME",
                   help="start once this node is up and hears /clock (no lockstep)")
    r.add_argument("--mavlink", metavar="URL",
                   help="also serve the replayed flight to a ground station over MAVLink 2 "
                        "(tlog: BAG.replay.tlog)")
    add_mavlink_signing(r)
    r.add_argument("--into", metavar="NODE",
                   help="re-run NODE (flight_computer, ...) on the recorded inputs and "
                        "compare its outputs with the recorded ones")
    r.add_argument("--component", metavar="MODULE:CLASS",
                   help="--into with this component class instead of ours")
    r.add_argument("--scenario", type=Path, metavar="FILE",
                   help="--into: the run's parameters (default: the scenario in the bag)")
    r.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE",
                   help="--into: change one parameter of NODE (repeatable)")
    r.add_argument("--tolerance", type=float, metavar="S",
                   help="--into: an event may move this much [s] (default one step)")
    r.add_argument("--record", type=Path, metavar="PATH",
                   help="--into: write the new outputs as a bag")
    r.add_argument("--json", type=Path, metavar="FILE",
                   help="--into: write the comparison as JSON")
    r.set_defaults(func=cmd_replay)


def _check_args(args: argparse.Namespace) -> None:
    for name in ("rate", "start", "end", "tolerance"):
        value = getattr(args, name)
        if value is not None and not (math.isfinite(value) and value >= 0.0):
            raise ScenarioError(f"--{name} {value}: must be a finite number >= 0")
    if args.rate is not None and args.rate > 1000.0:
        raise ScenarioError(f"--rate {args.rate}: must be in [0, 1000]")
    if args.start is not None and args.end is not None and args.start > args.end:
        raise ScenarioError(f"--start {args.start} is after --end {args.end}")
    args.participant = [n if n.startswith("/") else f"/{n}" for n in args.participant]
    args.wait_for = [n if n.startswith("/") else f"/{n}" for n in args.wait_for]
    if args.into is None:
        given = [f"--{n}" for n in _INTO_ONLY if getattr(args, n) not in (None, [])]
        if given:
            raise ScenarioError(f"{', '.join(given)}: only with --into NODE")
        if args.loop and args.participant:
            raise ScenarioError("--loop: not in lockstep with --participant (time would run "
                                "backwards for them)")
        return
    for flag, bad in (("--topics", args.topics), ("--start", args.start),
                      ("--loop", args.loop), ("--wait-for", args.wait_for)):
        if bad:
            raise ScenarioError(f"{flag}: not with --into (the component gets its own "
                                "inputs, from t = 0, once)")
    if args.participant:
        if len(args.participant) > 1:
            raise ScenarioError("--into: one --participant stands in for the component")
        if args.set or args.component or args.scenario:
            raise ScenarioError("--set/--component/--scenario: with --participant the node's "
                                "parameters are its own")
    elif args.rate is not None or args.mavlink:
        raise ScenarioError("--rate/--mavlink: the in-process replay runs without ROS as "
                            "fast as it can; replay into a node over DDS with --participant")
    if args.record is not None and args.record.exists():
        raise ScenarioError(f"--record {args.record}: already exists; choose a new path")


def cmd_replay(args: argparse.Namespace) -> int:
    """``hybrid-sitl replay``; a BagError becomes one line and exit 2."""
    from hybrid_sitl.io.bags import BagError

    _check_args(args)
    args.mavlink_signing_key = mavlink_key(args)   # URL, port and key: before anything starts
    try:
        if args.into is not None:
            return _replay_into(args)
        return _replay(args)
    except BagError as exc:
        raise ScenarioError(" ".join(str(exc).split())) from None


# -- publishing the bag --------------------------------------------------------------------
def mavlink_command(args: argparse.Namespace, tmp: Path) -> list[str]:
    """The MAVLink bridge's command line next to the player: it works from the player's
    /clock and topics; its pad site comes from the scenario recorded in the bag, its tlog is
    ``BAG.replay.tlog`` (the run's own BAG.tlog stays as it was). URL, port and key were
    checked by :func:`cmd_replay` (one line, exit 2) before anything starts."""
    from hybrid_sitl.io import mavlink_launch
    from hybrid_sitl.io.bags.metadata import SCENARIO_YAML, bag_info

    key = args.mavlink_signing_key
    text = bag_info(args.path).custom_data.get(SCENARIO_YAML, "")
    scenario = yaml.safe_load(text) if text else None
    key_file = mavlink_launch.write_key(key, tmp) if key else ""
    return mavlink_launch.bridge_command(args.mavlink, tlog=f"{args.path}.replay",
                                         scenario=scenario if isinstance(scenario, dict)
                                         else None, key_file=key_file)


def _player_params(values: dict[str, Any]) -> Any:
    """The player's parameters, validated here (one line) before any process starts."""
    from hybrid_sitl.engine.replay import PlayerParams, plan_replay
    from hybrid_sitl.io.bags.reader import bag_definitions
    from hybrid_sitl.models.errors import ParameterError
    from hybrid_sitl.params import build

    try:
        params = build(PlayerParams, values)
    except ParameterError as exc:
        raise ScenarioError(f"replay: {exc}") from None
    plan_replay(params)
    bag_definitions(params.bag)   # an unreadable MCAP summary or database: now, not later
    return params


def sidecars(args: argparse.Namespace, tmp: Path) -> dict[str, list[str]]:
    """The processes started next to the player (name -> command line): the hook for tools
    that work on the replayed flight, on its /clock."""
    return {"mavlink_bridge": mavlink_command(args, tmp)} if args.mavlink else {}


def play(values: dict[str, Any],
         extra: Callable[[Path], dict[str, list[str]]] = lambda tmp: {}) -> int:
    """Run the player (``values``: its parameters) and the processes ``extra(tmp)`` names
    (``tmp``: a directory for their files, removed after the replay) to the end of the
    replay; the outcome's exit code (one line on stderr when it is not 0)."""
    from hybrid_sitl.engine.launcher import PLAYER, ReplayLauncher, ReplayRun

    _player_params(values)
    tmp = Path(tempfile.mkdtemp(prefix="hybrid_sitl_replay_"))
    try:
        processes = extra(tmp)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    errors: list[str] = []

    def log(line: str) -> None:
        if line.startswith(f"[{PLAYER}] [ERROR] "):
            errors.append(line.split("] ", 2)[2])
        print(line, flush=True)

    try:
        params_file = tmp / "player.yaml"
        clean = {k: (list(v) if isinstance(v, tuple) else v) for k, v in values.items()
                 if v not in ((), [], None)}
        params_file.write_text(yaml.safe_dump({PLAYER: {"ros__parameters": clean}}))
        outcome = ReplayLauncher(ReplayRun(params_file, processes), log=log).execute()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if outcome.exit_code in (exit_codes.SIGINT, exit_codes.SIGTERM):
        print(f"hybrid-sitl: replay {outcome.reason}", file=sys.stderr)   # --loop ends so
    elif outcome.exit_code != 0:
        why = errors[-1] if errors else outcome.reason
        print(f"hybrid-sitl: replay failed: {why}", file=sys.stderr)
    return outcome.exit_code


def _replay(args: argparse.Namespace) -> int:
    from hybrid_sitl.engine.replay import MAX_TIME_S

    values: dict[str, Any] = {
        "bag": str(args.path), "rate": 1.0 if args.rate is None else args.rate,
        "topics": tuple(args.topics or ()), "start_s": args.start or 0.0,
        "end_s": MAX_TIME_S if args.end is None else args.end, "loop": args.loop,
        "participants": tuple(args.participant), "wait_for": tuple(args.wait_for)}
    return play(values, lambda tmp: sidecars(args, tmp))


# -- replay into a component ---------------------------------------------------------------
def _replay_into(args: argparse.Namespace) -> int:
    from hybrid_sitl import topics
    from hybrid_sitl.engine import replay_into
    from hybrid_sitl.io.bags import read_bag

    plan = replay_into.plan_into(args.path, args.into, component=args.component,
                                 sets=args.set, scenario=args.scenario, end_s=args.end,
                                 build=not args.participant)
    keep = [*plan.outputs, topics.ODOM] if _has_messages(plan.info, topics.ODOM) \
        else list(plan.outputs)
    if args.participant:
        code, new = _collect_from_participant(args, plan)
        if code != 0:
            return code
        kept = [r for r in read_bag(plan.bag, keep) if r.t_ns <= plan.end_ns]
    else:
        progress = progress_printer()
        new, kept = replay_into.run_open_loop(plan, progress, keep)
        progress(None)
        if args.record is not None:
            _write(args.record, plan, new)
    return _report(args, plan, new, kept)


def _has_messages(info: Any, topic: str) -> bool:
    return any(t.name == topic and t.message_count for t in info.topics)


def _collect_from_participant(args: argparse.Namespace, plan: Any) -> tuple[int, list[Any]]:
    """Replay the inputs in lockstep with the participant: the player's exit code and the
    participant's outputs as records."""
    from hybrid_sitl.engine.replay import MAX_TIME_S
    from hybrid_sitl.io.bags import read_bag

    tmp = Path(tempfile.mkdtemp(prefix="hybrid_sitl_into_"))
    out = args.record if args.record is not None else tmp / "outputs"
    try:
        code = play({"bag": str(args.path), "rate": args.rate or 0.0, "topics": plan.inputs,
                     "start_s": 0.0, "end_s": MAX_TIME_S if args.end is None else args.end,
                     "participants": tuple(args.participant), "collect_topics": plan.outputs,
                     "collect_bag": str(out)}, lambda tmp: sidecars(args, tmp))
        return code, (list(read_bag(out)) if code == 0 else [])
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _write(path: Path, plan: Any, records: list[Any]) -> None:
    from hybrid_sitl.io.bags import BagWriter

    with BagWriter(path, topics={t: plan.types[t] for t in plan.outputs},
                   custom_data={"hybrid_sitl/replay_of": str(plan.bag),
                                "hybrid_sitl/replay_changes": "; ".join(plan.changes)}) as w:
        for rec in records:
            w.write_msg(rec.topic, rec.t_ns, rec.msg)


def _report(args: argparse.Namespace, plan: Any, new: list[Any], kept: list[Any]) -> int:
    """Print the table of differences of ``new`` against the recorded outputs (in ``kept``,
    with /vehicle/odom for the true altitudes); exit 0, or 1 when an event differs."""
    from hybrid_sitl import topics
    from hybrid_sitl.engine.replay_compare import compare, format_table
    from hybrid_sitl.summary.flight import true_altitude_m
    from hybrid_sitl.timebase import ns_to_s, s_to_ns

    tolerance_ns = plan.step_ns if args.tolerance is None else s_to_ns(args.tolerance)
    outputs = set(plan.outputs)
    cmp = compare([r for r in kept if r.topic in outputs], new,
                  {t: plan.types[t] for t in plan.outputs}, tolerance_ns)
    altitude = None
    odom = [r for r in kept if r.topic == topics.ODOM]
    if odom and cmp.events:
        altitude = lambda times: true_altitude_m(odom, times)  # noqa: E731
    who = args.participant[0] if args.participant else \
        f"{plan.cls.__module__}:{plan.cls.__name__}"
    print(f"replay of {plan.bag} into {plan.node} ({who}): t = 0 .. "
          f"{ns_to_s(plan.end_ns):.3f} s, step {ns_to_s(plan.step_ns):g} s")
    for change in plan.changes:
        print(f"changed: {change}")
    print(format_table(cmp, altitude))
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"bag": str(plan.bag), "node": plan.node,
                                         "component": who, "changes": list(plan.changes),
                                         **cmp.to_dict()}, indent=2) + "\n")
    return exit_codes.OK if cmp.ok else exit_codes.DIFFERENT

