"""The graph launcher: the container process and any isolated node, logs, clean teardown.

The scenario was validated before (nothing starts on bad input). The launcher writes the
graph file (``graph_plan.plan``: who talks to whom, which nodes run in the container and
which are isolated) and the run's overrides, starts every isolated node (and the recorder,
when isolated) in its own process and then the container (``nodes/container.py``: the
conductor ``sim_clock``, the hosted nodes and the recorder), all with ``--ros-args
--params-file SCENARIO --params-file OVERRIDES``, and with ``GraphRun.mavlink`` the MAVLink
bridge (:meth:`Launcher._start_bridge`). It shows each process's log lines with the node's
name, the progress on a terminal, and on the end of the run, Ctrl-C, SIGTERM or
the death of any process stops every process it started (SIGINT, then SIGKILL after a grace
period), recorder last so the bag is finalised. :class:`ReplayLauncher` does the same for
``hybrid-sitl replay``: the bag player and the processes started next to it.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from hybrid_sitl import exit_codes
from hybrid_sitl.engine.graph_plan import CLOCK_NODE, CONTAINER, RECORDER, plan

PROFILE = Path(__file__).resolve().parents[1] / "data" / "fastdds_loopback.xml"
GRACE_S = 5.0


@dataclass
class GraphRun:
    """What the launcher needs to start a run."""

    scenario_path: Path
    scenario: dict
    nodes: tuple[str, ...]
    bag_path: Path
    storage: str = "mcap"
    seed: int | None = None
    t_end_s: float | None = None
    rtf: float | None = None
    participants: tuple[str, ...] = ()
    manual: bool = False     # flight computer waits for its services instead of a countdown
    isolate: tuple[str, ...] = ()   # nodes in processes of their own ("all": every node)
    strict_lockstep: bool = False   # a late message halts the run (exit 3)
    record: bool = True             # False: the recorder keeps the run in memory only
    summary_path: Path | None = None   # where the container writes the run's summary
    report_dir: Path | None = None     # where the container writes the run's report
    scenario_name: str = ""
    custom_data: dict[str, str] = field(default_factory=dict)   # into the bag's metadata
    extra_args: dict[str, list[str]] = field(default_factory=dict)
    mavlink: MavlinkOptions | None = None   # a MAVLink bridge next to the graph (--mavlink)


@dataclass(frozen=True)
class MavlinkOptions:
    """The MAVLink bridge of a run (``hybrid-sitl run --mavlink``), already checked."""

    url: str
    tlog: Path                  # base of the .tlog files (the bag path)
    key: bytes | None = None    # signing key (file or passphrase, resolved)


@dataclass
class GraphOutcome:
    """How a graph run ended."""

    exit_code: int
    reason: str
    steps: int = 0
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    late_messages: dict[str, dict[str, int]] = field(default_factory=dict)


def ros_environment(container: bool = False) -> dict[str, str]:
    """The environment every node gets: loopback DDS profile, Fast DDS, unbuffered output;
    the container's log lines carry the node name (it holds several nodes)."""
    env = dict(os.environ)
    env.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(PROFILE))
    env.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    env["PYTHONUNBUFFERED"] = "1"
    # Children import the very hybrid_sitl the launcher runs (not an older installed copy).
    here = str(Path(__file__).resolve().parents[2])
    env["PYTHONPATH"] = os.pathsep.join([here, *[p for p in env.get("PYTHONPATH", "").split(
        os.pathsep) if p and p != here]])
    env.setdefault("RCUTILS_CONSOLE_OUTPUT_FORMAT",
                   "[{name}] [{severity}] {message}" if container else "[{severity}] {message}")
    env.setdefault("RCUTILS_COLORIZED_OUTPUT", "0")
    return env


class Launcher:
    """Owns the child processes of one run."""

    STATUS = CONTAINER   # the process whose PROGRESS, END and LATE lines are read

    def __init__(self, run: GraphRun, log: Callable[[str], None] | None = None) -> None:
        self.run = run
        self._init_processes(log)

    def _init_processes(self, log: Callable[[str], None] | None) -> None:
        self.log = log if log is not None else (lambda text: print(text, flush=True))
        self.procs: dict[str, subprocess.Popen] = {}
        self.threads: dict[str, threading.Thread] = {}
        self.interrupted: int | None = None
        self.end_line = ""
        self.late_line = ""
        self.tty = sys.stdout.isatty()
        self._lock = threading.Lock()
        self._status = ""

    # -- processes ----------------------------------------------------------------------------
    def command(self, name: str, module: str, overrides: Path) -> list[str]:
        """The command line of one process: the scenario, then the run's overrides file.

        Overrides go in a second parameter file, not ``-p``: a ``-p`` value does not beat a
        node-specific value of the same name in the scenario file, a later file does. The
        container holds several nodes, so it gets no ``__node`` remapping.
        """
        cmd = [sys.executable, "-m", f"hybrid_sitl.nodes.{module}", "--ros-args"]
        if name != CONTAINER:
            cmd += ["-r", f"__node:={name}"]
        cmd += ["--params-file", str(self.run.scenario_path), "--params-file", str(overrides)]
        return cmd + self.run.extra_args.get(name, [])

    def overrides(self, graph_file: Path) -> dict:
        """The run's parameter overrides, per node section (ROS 2 parameter YAML)."""
        run = self.run
        every: dict = {"use_sim_time": True, "lockstep_graph": str(graph_file)}
        if run.seed is not None:
            every["seed"] = int(run.seed)
        clock: dict = {"scenario_name": run.scenario_name}
        if run.summary_path is not None:
            clock["summary_path"] = str(run.summary_path)
        if run.report_dir is not None:
            clock["report_dir"] = str(run.report_dir)
        if run.strict_lockstep:
            clock["strict_lockstep"] = True
        if run.t_end_s is not None:
            clock["t_end_s"] = float(run.t_end_s)
        if run.rtf is not None:
            clock["real_time_factor"] = float(run.rtf)
        if run.participants:
            clock["participants"] = list(run.participants)
        out = {"/**": {"ros__parameters": every},
               RECORDER: {"ros__parameters": {"bag_path": str(run.bag_path) if run.record
                                              else "", "storage": run.storage,
                                              "custom_data": json.dumps(run.custom_data)}},
               CLOCK_NODE: {"ros__parameters": clock}}
        if run.manual:
            out["flight_computer"] = {"ros__parameters": {"countdown": {"manual": True}}}
        from hybrid_sitl.scenario import path_overrides

        for name, params in path_overrides(run.scenario, run.nodes).items():
            out.setdefault(name, {"ros__parameters": {}})["ros__parameters"].update(params)
        if run.seed is not None:   # beat a node-specific seed in the scenario too
            for name in run.nodes:
                out.setdefault(name, {"ros__parameters": {}})["ros__parameters"]["seed"] = \
                    int(run.seed)
        return out

    def start(self, name: str, cmd: list[str]) -> None:
        """Start one process in its own session (our signals reach it only through us)."""
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL,
                                env=ros_environment(container=name == self.STATUS),
                                start_new_session=True, text=True, bufsize=1)
        self.procs[name] = proc
        thread = threading.Thread(target=self._pump, args=(name, proc), daemon=True)
        thread.start()
        self.threads[name] = thread

    def _pump(self, name: str, proc: subprocess.Popen) -> None:
        assert proc.stdout is not None
        for line in proc.stdout:
            line = line.rstrip("\n")
            if name == self.STATUS:
                if line.startswith("PROGRESS "):
                    self._progress(line)
                    continue
                if line.startswith("END "):
                    self.end_line = line
                    continue
                if line.startswith("LATE "):
                    self.late_line = line
                    continue
                if line.startswith("["):   # already "[node] [SEVERITY] message"
                    self._print(line)
                    continue
            self._print(f"[{name}] {line}")

    def _progress(self, line: str) -> None:
        fields = dict(kv.split("=", 1) for kv in line.split()[1:])
        t_s = float(fields["sim_time_s"])
        status = f"  sim t = {t_s:8.2f} s   real-time factor {fields['rtf']}x"
        with self._lock:
            self._status = status
            if self.tty:
                sys.stdout.write("\r" + status + "\033[K")
                sys.stdout.flush()

    def _print(self, text: str) -> None:
        with self._lock:
            if self.tty and self._status:
                sys.stdout.write("\r\033[K")
            self.log(text)
            if self.tty and self._status:
                sys.stdout.write(self._status)
                sys.stdout.flush()

    def stop(self, names: list[str]) -> None:
        """SIGINT the named processes, SIGKILL whatever is left after the grace period."""
        alive = [n for n in names if n in self.procs and self.procs[n].poll() is None]
        for n in alive:
            try:
                os.killpg(self.procs[n].pid, signal.SIGINT)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + GRACE_S
        for n in alive:
            try:
                self.procs[n].wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                self._print(f"[launcher] {n} did not stop within {GRACE_S:g} s: killing it")
                try:
                    os.killpg(self.procs[n].pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                self.procs[n].wait()

    def stop_all(self) -> None:
        """Isolated nodes, the container, then an isolated recorder (which finalises its bag
        once the others are gone)."""
        others = [n for n in self.procs if n not in (RECORDER, CONTAINER)]
        self.stop(others + [CONTAINER])
        self.stop([RECORDER])
        for thread in self.threads.values():
            thread.join(timeout=1.0)
        if self.tty and self._status:
            sys.stdout.write("\r\033[K")
            sys.stdout.flush()

    # -- the run ------------------------------------------------------------------------------
    def execute(self) -> GraphOutcome:
        """Start everything, wait for the end, tear down. Never leaves a process behind."""
        old = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

        def on_signal(signum: int, frame: object) -> None:
            self.interrupted = signum

        for s in old:
            signal.signal(s, on_signal)
        wall0 = time.monotonic()
        try:
            return self._execute(wall0)
        finally:
            self.stop_all()
            for s, handler in old.items():
                signal.signal(s, handler)

    def _execute(self, wall0: float) -> GraphOutcome:
        run = self.run
        graph = plan(run.scenario, run.nodes, isolate=run.isolate)
        tmp = Path(tempfile.mkdtemp(prefix="hybrid_sitl_run_"))
        graph_file = tmp / "graph.json"
        if run.mavlink is not None:
            self._start_bridge(run.mavlink, graph, tmp)
        graph_file.write_text(json.dumps(graph, indent=1))
        overrides = tmp / "overrides.yaml"
        overrides.write_text(yaml.safe_dump(self.overrides(graph_file), sort_keys=False))
        for name in graph["isolated"]:
            module = name if name in _NODE_MODULES else "component_node"
            self.start(name, self.command(name, module, overrides))
        self.start(CONTAINER, self.command(CONTAINER, "container", overrides))
        return self._wait(CONTAINER, wall0)

    def _wait(self, main: str, wall0: float) -> GraphOutcome:
        """Until the ``main`` process ends (its outcome), a signal, or another one dies."""
        while True:
            time.sleep(0.05)
            if self.interrupted is not None:
                name = signal.Signals(self.interrupted).name
                self._print(f"[launcher] {name}: stopping every node")
                return GraphOutcome(exit_codes.interrupted(self.interrupted),
                                    f"interrupted by {name}",
                                    wall_time_s=time.monotonic() - wall0)
            clock = self.procs[main].poll()
            if clock is not None:
                self.threads[main].join(timeout=2.0)   # its END line
                return self._outcome(clock, wall0)
            for name, proc in self.procs.items():
                code = proc.poll()
                if code is not None and name != main:
                    self._print(f"[launcher] node {name} exited with code {code}: "
                                "stopping the run")
                    failed = exit_codes.BAD_INPUT if code == exit_codes.BAD_INPUT \
                        else exit_codes.RUN_FAILED
                    return GraphOutcome(failed,
                                        f"node {name} exited with code {code}",
                                        wall_time_s=time.monotonic() - wall0)

    def _start_bridge(self, options: MavlinkOptions, graph: dict, tmp: Path) -> None:
        """The MAVLink bridge as one more process (``io/mavlink_launch.py``); the container
        waits for its readers before tick 0."""
        from hybrid_sitl.io import mavlink_launch

        mavlink_launch.add_bridge_readers(graph)
        key_file = mavlink_launch.write_key(options.key, tmp) if options.key else ""
        self.start(mavlink_launch.NODE, mavlink_launch.bridge_command(
            options.url, tlog=options.tlog, scenario=self.run.scenario, key_file=key_file))

    def _outcome(self, code: int, wall0: float) -> GraphOutcome:
        head, _, reason = self.end_line.partition(" reason=")
        end = dict(kv.split("=", 1) for kv in head.split()[1:]) if self.end_line else {}
        late = json.loads(self.late_line[len("LATE "):]) if self.late_line else {}
        if code == 0 and end:
            return GraphOutcome(0, reason or "end",
                                steps=int(end["step"]) + 1,
                                sim_time_s=float(end["sim_time_s"]),
                                wall_time_s=float(end["wall_time_s"]), late_messages=late)
        return GraphOutcome(code if code else exit_codes.RUN_FAILED,
                            exit_codes.REASONS.get(code, f"sim_clock exit {code}"),
                            wall_time_s=time.monotonic() - wall0)


# Node names that have a node module of their own; any other runs through component_node.
_NODE_MODULES = frozenset({"oxidiser_feed", "motor", "vehicle", "flight_computer",
                           "acs_controller", RECORDER})


# -- replay ------------------------------------------------------------------------------------
PLAYER = "bag_player"


@dataclass
class ReplayRun:
    """What ``hybrid-sitl replay`` starts: the bag player with its parameter file and, next
    to it, any process that works on the replayed flight (``extra``: name -> command line;
    the MAVLink bridge of ``--mavlink``). They run free on the player's ``/clock``."""

    params_file: Path
    extra: dict[str, list[str]] = field(default_factory=dict)


class ReplayLauncher(Launcher):
    """Starts the player (``nodes/bag_player.py``) and the ``extra`` processes, shows their
    log lines and the player's progress; the end of the player, Ctrl-C, SIGTERM or the death
    of any process stops them all (the graph run's command and overrides are not used)."""

    STATUS = PLAYER

    def __init__(self, replay: ReplayRun, log: Callable[[str], None] | None = None) -> None:
        self.replay = replay
        self._init_processes(log)

    def _execute(self, wall0: float) -> GraphOutcome:
        for name, cmd in self.replay.extra.items():
            self.start(name, cmd)
        self.start(PLAYER, [sys.executable, "-m", f"hybrid_sitl.nodes.{PLAYER}", "--ros-args",
                            "--params-file", str(self.replay.params_file)])
        return self._wait(PLAYER, wall0)
