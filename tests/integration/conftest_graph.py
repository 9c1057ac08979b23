"""Fixtures for tests that start ROS 2 processes: own DDS domain, loopback profile, tags."""

from __future__ import annotations

import itertools
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data"
_counter = itertools.count()


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if "integration" in str(item.fspath):
            item.add_marker(pytest.mark.graph)


@pytest.fixture
def graph_env(tmp_path: Path) -> dict[str, str]:
    """Environment for one graph run: its own ROS_DOMAIN_ID and a tag to find its processes."""
    return make_graph_env(tmp_path)


def make_graph_env(tmp_path: Path) -> dict[str, str]:
    """The environment of :func:`graph_env` for ``tmp_path`` (for wider-scoped fixtures)."""
    env = dict(os.environ)
    domain = 110 + (os.getpid() * 7 + next(_counter)) % 100
    env["ROS_DOMAIN_ID"] = str(domain)
    env["HYBRID_SITL_TEST_TAG"] = f"{os.getpid()}-{tmp_path.name}"
    env["PYTHONPATH"] = os.pathsep.join([str(REPO / "nodes"), str(DATA.parent),
                                         env.get("PYTHONPATH", "")])
    env.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE",
                   str(REPO / "nodes/hybrid_sitl/data/fastdds_loopback.xml"))
    env["ROS_LOG_DIR"] = str(tmp_path / "ros_log")
    return env


def tagged_processes(tag: str) -> list[tuple[int, str]]:
    """(pid, cmdline) of every live process whose environment carries ``tag``."""
    found = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit() or int(proc.name) == os.getpid():
            continue
        try:
            environ = (proc / "environ").read_bytes()
            if f"HYBRID_SITL_TEST_TAG={tag}".encode() not in environ.split(b"\0"):
                continue
            stat = (proc / "stat").read_text()
            if stat.split(") ", 1)[1].startswith("Z"):
                continue
            cmd = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode()
        except (FileNotFoundError, ProcessLookupError, PermissionError):
            continue
        found.append((int(proc.name), cmd))
    return found


def wait_for_node(tag: str, node: str, timeout_s: float = 30.0) -> int:
    """PID of the run's process started as ``__node:=node`` (an isolated node), or of the
    container process for ``node="container"``."""
    deadline = time.monotonic() + timeout_s
    marker = "hybrid_sitl.nodes.container " if node == "container" else f"__node:={node} "
    while time.monotonic() < deadline:
        for pid, cmd in tagged_processes(tag):
            if marker in cmd + " ":
                return pid
        time.sleep(0.1)
    raise AssertionError(f"no process for node {node}")


def cli(args: list[str], env: dict[str, str], timeout: float = 300.0
        ) -> subprocess.CompletedProcess:
    """Run ``python -m hybrid_sitl.cli ARGS`` to completion."""
    return subprocess.run([sys.executable, "-m", "hybrid_sitl.cli", *args], env=env,
                          capture_output=True, text=True, timeout=timeout)


def cli_popen(args: list[str], env: dict[str, str]) -> subprocess.Popen:
    """Start the CLI in the background."""
    return subprocess.Popen([sys.executable, "-m", "hybrid_sitl.cli", *args], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def stop_user_node(proc: subprocess.Popen, grace_s: float = 10.0) -> int:
    """Stop a user's rclpy node as a launcher does: SIGINT, then SIGTERM, then SIGKILL,
    ``grace_s`` apart; its exit code. rclpy (Jazzy) can lose the first signal that lands
    while its executor rebuilds a wait set: the node then sleeps in rcl_wait and a second
    signal ends it (seen once in about ten suite runs)."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        if proc.poll() is None:
            proc.send_signal(sig)
        try:
            return proc.wait(timeout=grace_s)
        except subprocess.TimeoutExpired:
            continue
    proc.kill()
    return proc.wait(timeout=grace_s)


def assert_no_orphans(tag: str, timeout_s: float = 10.0) -> None:
    """Every process of the run has gone (waits a little for exits in flight)."""
    deadline = time.monotonic() + timeout_s
    left = tagged_processes(tag)
    while left and time.monotonic() < deadline:
        time.sleep(0.2)
        left = tagged_processes(tag)
    for pid, _ in left:
        os.kill(pid, signal.SIGKILL)
    assert not left, f"processes left behind: {left}"
