"""A participant outside the container, in plain rclpy, that publishes its commands AFTER its
StepDone (``data/late_fc.py``): with the messages counted in its StepDone (version 2) the
run waits for them and is deterministic; without, every command is late, which the run
reports once with the fix, counts per participant and topic, and, with
``--strict-lockstep``, halts on (exit 3)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from hybrid_sitl import topics
from hybrid_sitl.io import read_bag

from conftest_graph import DATA, assert_no_orphans, cli, stop_user_node

ARGS = ["--without", "toy_fc", "--participant", "/late_fc", "--no-report"]


def fly(tmp_path: Path, env: dict, mode: str, name: str, *extra: str
        ) -> tuple[subprocess.CompletedProcess, Path, Path]:
    fc = subprocess.Popen([sys.executable, str(DATA / "late_fc.py"), mode], env=env,
                          stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    bag, summary = tmp_path / f"{name}_bag", tmp_path / f"{name}.json"
    try:
        res = cli(["run", str(DATA / "toy.yaml"), *ARGS, "--record", str(bag),
                   "--summary-json", str(summary), *extra], env, timeout=120)
    finally:
        stop_user_node(fc)
    assert_no_orphans(env["HYBRID_SITL_TEST_TAG"])
    return res, bag, summary


def data(bag: Path, topic: str) -> list:
    return [(r.t_ns, r.msg) for r in read_bag(bag) if r.topic == topic]


def test_counted_messages_are_waited_for(tmp_path: Path, graph_env: dict) -> None:
    """Two runs with the counting participant: identical trajectories, nothing late."""
    runs = []
    for name in ("a", "b"):
        res, bag, summary = fly(tmp_path, graph_env, "counted", name)
        assert res.returncode == 0, res.stdout + res.stderr
        assert json.loads(summary.read_text())["late_messages"] == {}
        assert "late message" not in res.stdout
        runs.append(bag)
    for topic in (topics.ODOM, topics.VALVE_CMD):
        assert data(runs[0], topic) == data(runs[1], topic), topic
    assert len(data(runs[0], topics.VALVE_CMD)) >= 3   # the valve really toggled


def test_uncounted_late_messages_are_reported(tmp_path: Path, graph_env: dict) -> None:
    """Without counts every command is late: one warning naming the topic and the fix, and
    the summary's count per participant and topic."""
    res, _, summary = fly(tmp_path, graph_env, "uncounted", "late")
    assert res.returncode == 0, res.stdout + res.stderr
    warnings = [line for line in res.stdout.splitlines() if "late message" in line]
    assert len(warnings) == 1, res.stdout
    assert "/fc/valve_cmd" in warnings[0] and "/late_fc" in warnings[0]
    assert "StepDone.topics/counts" in warnings[0]
    late = json.loads(summary.read_text())["late_messages"]
    assert list(late) == ["/late_fc"] and late["/late_fc"]["/fc/valve_cmd"] >= 2


def test_strict_lockstep_halts_on_a_late_message(tmp_path: Path, graph_env: dict) -> None:
    res, _, _ = fly(tmp_path, graph_env, "uncounted", "strict", "--strict-lockstep")
    assert res.returncode == 3, res.stdout + res.stderr
    assert "strict lockstep" in res.stdout and "/fc/valve_cmd" in res.stdout
