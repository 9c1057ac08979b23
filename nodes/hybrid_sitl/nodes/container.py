"""container: sim_clock, the recorder and our component nodes in one process, in lockstep.

The default process layout of a graph run (``hybrid-sitl run``): the launcher starts one
container holding ``sim_clock`` (the conductor), ``bag_recorder`` and every component node
of the scenario, each an rclpy node of its own (name, parameters, publishers, services),
as a ROS 2 component container does. Messages between nodes of the container go through
the process (the same :class:`~hybrid_sitl.engine.stepper.Stepper` the batch engine runs:
same messages, number for number); they reach DDS only where a reader outside the
container has matched (a user's flight computer, ``ros2 topic echo``, the MAVLink bridge, a
node isolated with ``--isolate``). Participants outside the container (user nodes given
with ``--participant``, isolated nodes) join the lockstep over DDS exactly as before.

Step k:
1. pacing (``real_time_factor``), then tick k: every hosted node's clock moves to t_k;
   ``/clock`` goes out on DDS when someone outside listens;
2. every hosted component steps on the previous step's bus plus the messages from
   outside stamped up to t_{k-1};
3. what outside readers have matched is published; sporadic topics are fenced
   (``wait_for_all_acked``), so an outside consumer has them before tick k+1;
4. the recorder writes the step;
5. the container waits for the StepDone k of every outside participant and for every
   message counted in it (StepDone v2 ``topics``/``counts``), then drains what else came;
6. the conductor (``engine/conductor.py``) decides whether k was the last step.

A message from outside that arrives stamped in a step already consumed is late: the first
one is reported with its topic and the fix; with ``strict_lockstep`` the run halts (exit
3); the END line reports the count per participant and topic (the run's summary shows
it). A participant outside that does not report within ``stall_timeout_s`` halts the run
naming it (exit 3); a hosted component that does not return from its step within
``stall_timeout_s`` is named by a watchdog, which finalises the bag and exits 3. A
component that raises finalises the bag and exits 1. SIGINT/SIGTERM finalise the bag.

Started by the launcher as ``python -m hybrid_sitl.nodes.container --ros-args
--params-file SCENARIO --params-file OVERRIDES``; ``lockstep_graph`` (``/**``) names the
graph file, whose ``container`` entry lists the hosted nodes. Prints ``PROGRESS``,
``LATE`` and ``END`` lines for the launcher (see ``engine/launcher.py``).
"""

from __future__ import annotations

import json
import os
import sys
import threading
import time
from collections import defaultdict
from functools import partial
from typing import Any

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.signals import SignalHandlerOptions

from hybrid_sitl import exit_codes, notices, topics
from hybrid_sitl.engine.batch import gc_paused
from hybrid_sitl.engine.record import Record
from hybrid_sitl.engine.stepper import Stepper
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.nodes import qos
from hybrid_sitl.nodes.convert import from_ros
from hybrid_sitl.nodes.hosted import HostedNode
from hybrid_sitl.nodes.hosted_recorder import HostedRecorder
from hybrid_sitl.nodes.lockstep import stamp_ns, take_all, wait_acked
from hybrid_sitl.nodes.runtime import (
    ignore_signals,
    install_stop_handlers,
    raise_if_stopped,
    stop_requested,
)
from hybrid_sitl.nodes.sim_clock import SimClock
from hybrid_sitl.timebase import ns_to_s

EVENT_TOPICS = (topics.FC_EVENTS, topics.SIM_EVENTS)
SERVICE_PERIOD_S = 0.02     # how often services and parameters are served between steps
READERS_PERIOD_S = 0.25     # how often the outside readers of our topics are counted
PROGRESS_PERIOD_S = 0.5
LATE_HINT = ("publish every message of a step before its StepDone, and list it in "
             "StepDone.topics/counts (hybrid_msgs/StepDone version 2) or wait for "
             "publisher.wait_for_all_acked() before StepDone")


class Stall(Exception):
    """An outside participant did not report a step in time (exit 3)."""


class Container:
    """The nodes of one process and their lockstep loop; see the module docstring."""

    def __init__(self) -> None:
        self.clock = SimClock()
        graph = self.clock.graph
        spec = graph.get("container", {})
        hosted = tuple(spec.get("nodes", ()))
        self.step_ns = self.clock.run_params.step_ns
        internal = self._internal_topics(hosted)
        inbox_topics = set(EVENT_TOPICS)
        self.inbox: dict[str, list[tuple[int, dict[str, Any]]]] = defaultdict(list)
        self.received: dict[str, int] = defaultdict(int)
        self.expected: dict[str, int] = defaultdict(int)
        self.late: dict[tuple[str, str], int] = defaultdict(int)
        self.last_step = -1
        self.hosts: list[HostedNode] = []
        claimed: set[str] = set()
        for name in hosted:
            notices.attribute(name)
            host = HostedNode(name, internal, self._on_outside, claimed)
            self.hosts.append(host)
            inbox_topics.update(t for t in type(host.component).subscribes if t not in internal)
        # the conductor hears the events of outside participants too
        self.event_subs = [
            self.clock.create_subscription(self.clock.event_cls, t,
                                           partial(self._on_outside, t),
                                           qos.for_topic(t))
            for t in EVENT_TOPICS if t not in internal and t not in claimed]
        self.inbox_topics = frozenset(t for t in inbox_topics if t not in internal)
        self.summary_path = self.clock.params.summary_path
        self.recorder = HostedRecorder(dict(graph.get("topics", {})), internal,
                                       keep=bool(self.summary_path)) \
            if spec.get("recorder") else None
        # after a StepDone, what a participant published without counting it is taken at
        # once (the container's inbox and the recorder's raw readers)
        self.drains = [(sub, sub.callback) for node in self.nodes for sub in node.subscriptions
                       if sub.topic_name in self.inbox_topics or node is self.recorder]
        ours = {f"/{n}" for n in hosted} | ({"/bag_recorder"} if self.recorder else set())
        self.clock.participants = self.clock.participants - ours
        self.clock.announcing = self.clock.announcing - ours
        self.clock.on_done_counts = self._on_counts
        self.outside_readers: dict[str, int] = spec.get("outside_readers", {})
        self.stepper = Stepper([h.component for h in self.hosts])
        self.publisher_of: dict[str, HostedNode] = {}
        for host in self.hosts:
            for t in host.pubs:
                self.publisher_of.setdefault(t, host)
        self.executor = EventsExecutor()
        for node in self.nodes:
            self.executor.add_node(node)
        self.strict = self.clock.params.strict_lockstep
        self.current: tuple[str, int, float] | None = None   # component in its step (watchdog)
        self.exit_code = exit_codes.OK
        self._lock = threading.Lock()
        self._closed = False

    # -- set-up -------------------------------------------------------------------------------
    @property
    def nodes(self) -> list[Any]:
        """Every rclpy node of the process."""
        return [self.clock, *self.hosts, *([self.recorder] if self.recorder else [])]

    def _internal_topics(self, hosted: tuple[str, ...]) -> frozenset[str]:
        """The topics the hosted nodes publish (the graph file's lists)."""
        nodes = self.clock.graph.get("nodes", {})
        return frozenset(t for name in hosted for t in nodes[name]["publishes"])

    # -- callbacks ------------------------------------------------------------------------
    def _on_outside(self, topic: str, msg: Any) -> None:
        t_ns = stamp_ns(msg)
        self.received[topic] += 1
        if self.last_step >= 0 and t_ns <= (self.last_step - 1) * self.step_ns:
            self._late(topic, t_ns)
        self.inbox[topic].append((t_ns, from_ros(msg)))

    def _on_counts(self, node: str, step: int, counted: list[tuple[str, int]]) -> None:
        for topic, n in counted:
            if topic in self.inbox_topics:
                self.expected[topic] += n

    def _late(self, topic: str, t_ns: int) -> None:
        writers = sorted(f"{i.node_namespace.rstrip('/')}/{i.node_name}" for i in
                         self.clock.get_publishers_info_by_topic(topic))
        who = ", ".join(w for w in writers if w.lstrip("/") not in
                        {h.get_name() for h in self.hosts}) or "?"
        key = (who, topic)
        first = not self.late
        self.late[key] += 1
        log = self.clock.get_logger()
        text = (f"late message on {topic} from {who}, stamped {ns_to_s(t_ns):.6f} s, "
                f"arrived after step {self.last_step} was computed: this run is not "
                f"deterministic. Fix: {LATE_HINT}")
        if self.strict:
            log.error(text + " (strict lockstep: halting)")
            raise Stall(text)
        if first:
            log.warning(text + " (further late messages are counted, not logged)")

    # -- the loop -----------------------------------------------------------------------------
    def run(self) -> None:
        """Start-up barrier, then the steps until the conductor ends the run."""
        if not self._startup():
            return
        conductor, clock = self.clock.conductor, self.clock
        rtf = clock.params.real_time_factor
        outside = bool(clock.participants)
        wall0 = time.monotonic()
        next_service = next_readers = next_progress = wall0
        behind_warned = False
        records: list[Record] = []
        step = 0
        while True:
            raise_if_stopped()
            t_ns = conductor.time_ns(step)
            now = time.monotonic()
            if rtf > 0.0:
                target = wall0 + ns_to_s(t_ns) / rtf
                behind = now - target
                if behind > max(0.05, 2.0 * ns_to_s(self.step_ns) / rtf) and not behind_warned:
                    behind_warned = True
                    clock.get_logger().warning(
                        f"cannot keep real-time factor {rtf:g}: {behind:.2f} s behind at "
                        f"t = {ns_to_s(t_ns):.2f} s (achieved "
                        f"{ns_to_s(t_ns) / max(now - wall0, 1e-9):.2f}x so far)")
                while now < target:
                    self.executor.spin_once(timeout_sec=min(0.01, target - now))
                    raise_if_stopped()
                    now = time.monotonic()
            if now >= next_readers:
                next_readers = now + READERS_PERIOD_S
                for host in self.hosts:
                    host.refresh_readers()
            clock_msg = clock.tick(step)
            for host in self.hosts:
                host.set_ros_time(clock_msg)
                host.step_now_ns = t_ns
            external = self._take(t_ns - self.step_ns) if step > 0 else None
            self.last_step = step
            self.current = ("", step, time.monotonic())
            bus = self.stepper.step(step, t_ns, records, external, self._stepping)
            self.current = None
            self._publish(bus)
            if self.recorder is not None:
                with self._lock:
                    self.recorder.record(records)
            records.clear()
            if outside:
                self._wait_outside(step)
            events = [m for t in EVENT_TOPICS for m in bus.get(t, ())]
            events += self._outside_events(t_ns)
            if events:
                conductor.observe(step, events)
            now = time.monotonic()
            if now >= next_service and not outside:
                next_service = now + SERVICE_PERIOD_S
                self.executor.spin_once(timeout_sec=0.0)
            if now >= next_progress:
                next_progress = now + PROGRESS_PERIOD_S
                print(f"PROGRESS sim_time_s={ns_to_s(t_ns):.3f} "
                      f"rtf={ns_to_s(t_ns) / max(now - wall0, 1e-9):.2f}", flush=True)
            if conductor.is_last(step):
                wall = time.monotonic() - wall0
                self._finish(step, wall)
                return
            step += 1

    def _stepping(self, node: str) -> None:
        """The stepper names the component it is about to step (for the watchdog)."""
        current = self.current
        self.current = (node, current[1] if current else 0, time.monotonic())
        notices.attribute(node)

    def _startup(self) -> bool:
        clock = self.clock
        log = clock.get_logger()
        deadline = time.monotonic() + clock.params.startup_timeout_s
        next_note = time.monotonic() + 5.0
        while not (clock.all_up() and self._readers_matched()):
            self.executor.spin_once(timeout_sec=0.05)
            raise_if_stopped()
            now = time.monotonic()
            if now > next_note:
                next_note += 5.0
                log.info("waiting for participants: "
                         f"{', '.join(sorted(clock.participants - clock.ready)) or '(readers)'}")
            if now > deadline:
                absent = sorted(clock.announcing - clock.ready) or sorted(clock.participants)
                log.error(f"participants never came up: {', '.join(absent)}")
                self.exit_code = exit_codes.STARTUP
                return False
        if clock.participants - clock.announcing:
            settle = time.monotonic() + 0.5   # let user nodes finish matching their endpoints
            while time.monotonic() < settle:
                self.executor.spin_once(timeout_sec=0.05)
        for host in self.hosts:
            host.refresh_readers()
        for _ in range(500):   # serve what start-up queued (discovery, parameter events)
            t0 = time.monotonic()
            self.executor.spin_once(timeout_sec=0.0)
            if time.monotonic() - t0 < 0.002:
                break
        return True

    def _readers_matched(self) -> bool:
        """Every reader the graph file expects outside the container has matched our writer."""
        for topic, count in self.outside_readers.items():
            host = self.publisher_of.get(topic)
            if host is not None and host.pubs[topic].get_subscription_count() < count:
                return False
        return True

    def _take(self, limit_ns: int) -> dict[str, list[dict[str, Any]]] | None:
        """Messages from outside stamped up to ``limit_ns`` (the previous step)."""
        out: dict[str, list[dict[str, Any]]] = {}
        for topic in self.inbox_topics:
            buf = self.inbox.get(topic)
            if not buf:
                continue
            take = [m for t, m in buf if t <= limit_ns]
            if take:
                buf[:] = [(t, m) for t, m in buf if t > limit_ns]
                out[topic] = take
        return out or None

    def _outside_events(self, t_ns: int) -> list[dict[str, Any]]:
        out = []
        for topic in EVENT_TOPICS:
            out += [m for t, m in self.inbox.get(topic, ()) if t_ns - self.step_ns < t <= t_ns]
        return out

    def _publish(self, bus: dict[str, list[dict[str, Any]]]) -> None:
        fence = []
        for host in self.hosts:
            fence += host.publish_external({t: m for t, m in bus.items()
                                            if self.publisher_of.get(t) is host})
        for pub in fence:
            if not wait_acked(pub):
                self.clock.get_logger().warning(f"{pub.topic_name}: readers did not acknowledge")

    def _wait_outside(self, step: int) -> None:
        """Until every outside participant reported ``step`` and its counted messages came."""
        clock = self.clock
        deadline = time.monotonic() + clock.params.stall_timeout_s
        while True:
            missing = clock.missing(step)
            short = [t for t, n in self.expected.items() if self.received[t] < n]
            if not missing and not short:
                break
            if time.monotonic() > deadline:
                t_s = ns_to_s(clock.conductor.time_ns(step))
                what = ", ".join(missing) if missing else \
                    "counted messages on " + ", ".join(sorted(short))
                clock.get_logger().error(
                    f"stall: no StepDone for step {step} (t = {t_s:.3f} s) within "
                    f"{clock.params.stall_timeout_s:g} s from: {what}")
                raise Stall(what)
            self.executor.spin_once(timeout_sec=0.01)
            raise_if_stopped()
        clock.done.pop(step, None)
        for sub, callback in self.drains:   # what a participant published without counting
            take_all(sub, callback)

    def _finish(self, step: int, wall_s: float) -> None:
        """The last step: what came late, the bag, the summary, the END line."""
        if self.clock.participants:   # the last step's messages still in flight
            for _ in range(5):
                self.executor.spin_once(timeout_sec=0.01)
        table: dict[str, dict[str, int]] = {}
        for (who, topic), n in sorted(self.late.items()):
            table.setdefault(who, {})[topic] = n
        if table:
            print("LATE " + json.dumps(table), flush=True)
        self.close()
        conductor = self.clock.conductor
        sim_s = ns_to_s(conductor.time_ns(step))
        if self.summary_path and self.recorder is not None and self.recorder.memory is not None:
            from hybrid_sitl.summary import summarize

            summary = summarize(self.recorder.memory, scenario=self.clock.params.scenario_name,
                                engine="graph", seed=self.clock.run_params.seed,
                                sim_time_s=sim_s, wall_time_s=wall_s, steps=step + 1,
                                real_time_factor=sim_s / max(wall_s, 1e-9),
                                end_reason=conductor.end_reason, late_messages=table)
            with open(self.summary_path, "w") as fh:
                json.dump(summary, fh, indent=2)
            report_dir = self.clock.params.report_dir
            if report_dir and self.recorder.writer is not None:   # from memory, not the bag
                from hybrid_sitl.io.run_report import write_report

                write_report(self.recorder.writer.path, report_dir,
                             records=self.recorder.memory)
        print(f"END step={step} sim_time_s={sim_s:.6f} wall_time_s={wall_s:.3f}"
              f" reason={conductor.end_reason}", flush=True)

    # -- watchdog and shutdown ------------------------------------------------------------
    def watchdog(self) -> None:
        """Name a hosted component stuck in its step, finalise the bag, exit 3."""
        timeout = self.clock.params.stall_timeout_s
        stop_seen: float | None = None
        while not self._closed:
            time.sleep(0.2)
            if stop_requested():   # the main thread stops at its next safe point ...
                stop_seen = stop_seen or time.monotonic()
                if time.monotonic() - stop_seen > 1.0:   # ... unless a component holds it
                    self.close()
                    os._exit(exit_codes.OK)
            current = self.current
            if current is None or time.monotonic() - current[2] < timeout:
                continue
            node, step, _ = current
            t_s = ns_to_s(step * self.step_ns)
            print(f"[sim_clock] [ERROR] stall: {node or 'a hosted component'} did not return "
                  f"from step {step} (t = {t_s:.3f} s) within {timeout:g} s", flush=True)
            self.close()
            os._exit(exit_codes.STALL)

    def close(self) -> None:
        """Finalise the bag (idempotent; the watchdog may call it from its thread)."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            if self.recorder is not None:
                self.recorder.close()


def main() -> None:
    """Entry point ``container``."""
    install_stop_handlers()
    notices.install("container")
    rclpy.init(args=sys.argv, signal_handler_options=SignalHandlerOptions.NO)
    container: Container | None = None
    code = exit_codes.OK
    try:
        container = Container()
        raise_if_stopped()
        threading.Thread(target=container.watchdog, daemon=True).start()
        with gc_paused():   # the records held for the summary (engine/batch.py: why)
            container.run()
        code = container.exit_code
    except ParameterError as exc:
        print(f"[container] [ERROR] bad parameter {exc}", file=sys.stderr, flush=True)
        code = exit_codes.BAD_INPUT
    except Stall:
        code = exit_codes.STALL
    except (KeyboardInterrupt, ExternalShutdownException):
        code = exit_codes.OK
    except Exception as exc:  # noqa: BLE001 - a component failed: name it, keep the bag
        where = container.current[0] if container is not None and container.current else ""
        print(f"[{where.lstrip('/') or 'container'}] [ERROR] {type(exc).__name__}: {exc}",
              flush=True)
        code = exit_codes.RUN_FAILED
    finally:
        ignore_signals()
        if container is not None:
            container.close()
            for node in container.nodes:
                node.destroy_node()
        rclpy.try_shutdown()
    sys.exit(code)


if __name__ == "__main__":
    main()
