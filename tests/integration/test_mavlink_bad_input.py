"""``--mavlink`` bad input: one line, exit 2, no process started."""

from __future__ import annotations

import socket
import subprocess
import sys
from pathlib import Path

import pytest

from conftest_graph import REPO, assert_no_orphans, cli

STATIC = str(REPO / "params" / "phoenix_1a_static_fire.yaml")


def one_line_exit_2(proc: subprocess.CompletedProcess, *needles: str) -> None:
    assert proc.returncode == 2, proc.stdout + proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    for needle in needles:
        assert needle in lines[0], lines[0]


def test_bad_options(tmp_path: Path, graph_env: dict) -> None:
    short = tmp_path / "short.key"
    short.write_bytes(b"k" * 31)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        port = taken.getsockname()[1]
        cases = [
            (["--engine", "batch", "--mavlink"], ("--mavlink", "batch engine")),
            (["--mavlink", "bogus:1:2"], ("MAVLink URL 'bogus:1:2'", "unknown scheme")),
            (["--mavlink", "udpout:127.0.0.1:99999"], ("port '99999'",)),
            ([f"--mavlink=udpin:{port}"], (f"127.0.0.1:{port}", "port in use")),
            (["--mavlink", "--mavlink-key", str(tmp_path / "none.key")], ("cannot read it",)),
            (["--mavlink", "--mavlink-key", str(short)], ("holds 31 bytes", "exactly 32")),
            (["--mavlink-key", str(short)], ("need --mavlink",)),
        ]
        for extra, needles in cases:
            one_line_exit_2(cli(["run", STATIC, "--no-record", *extra], graph_env), *needles)
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])


@pytest.mark.parametrize(("param", "needle"), [
    ("url:=nope", "bad parameter url = 'nope': unknown scheme 'nope'"),
    ("signing_key_file:=/nonexistent.key", "signing_key_file = '/nonexistent.key'"),
])
def test_the_node_alone(graph_env: dict, param: str, needle: str) -> None:
    proc = subprocess.run([sys.executable, "-m", "hybrid_sitl.nodes.mavlink_bridge",
                           "--ros-args", "-p", param], env=graph_env, capture_output=True,
                          text=True, timeout=60)
    one_line_exit_2(proc, needle)
