"""Stalls, crashes and signals: the run halts with a clear message, leaves no process behind
and keeps (or lets us recover) everything recorded. Each case runs with our nodes in the one
container process (the default) and isolated in processes of their own (``--isolate``)."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import pytest

from hybrid_sitl import topics
from hybrid_sitl.io import read_bag, verify

from conftest_graph import DATA, assert_no_orphans, cli, cli_popen, wait_for_node

LAYOUTS = {"container": [], "isolated": ["--isolate", "all"]}


def odom_steps(bag: Path) -> list[int]:
    return [r.t_ns // 5_000_000 for r in read_bag(bag) if r.topic == topics.ODOM]


@pytest.mark.parametrize("layout", LAYOUTS)
def test_stall_names_participant(tmp_path: Path, graph_env: dict, layout: str) -> None:
    """toy_plant never finishes step 100: exit 3 within stall_timeout_s, naming it."""
    bag = tmp_path / "bag"
    t0 = time.monotonic()
    res = cli(["run", str(DATA / "toy_stall.yaml"), "--record", str(bag), "--no-report",
               *LAYOUTS[layout]], graph_env, timeout=120)
    assert res.returncode == 3, res.stdout + res.stderr
    assert "stall" in res.stdout and "/toy_plant" in res.stdout
    assert time.monotonic() - t0 < 60
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
    steps = odom_steps(bag)   # finalised bag: everything up to the stall is there
    assert steps == list(range(100))


def _start_long(tmp_path: Path, env: dict, *extra: str) -> tuple:
    bag = tmp_path / "bag"
    proc = cli_popen(["run", str(DATA / "toy_long.yaml"), "--record", str(bag),
                      "--no-report", *extra], env)
    wait_for_node(env["HYBRID_SITL_TEST_TAG"], "container")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:   # until steps are flowing
        time.sleep(0.5)
        files = list(bag.glob("*.mcap"))
        if files and files[0].stat().st_size > 20_000:
            break
    return proc, bag


@pytest.mark.parametrize("layout", LAYOUTS)
@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signal_tears_down_and_finalises(tmp_path: Path, graph_env: dict, sig: int,
                                         code: int, layout: str) -> None:
    """Ctrl-C / SIGTERM of the run: every process ends, the bag is complete and valid."""
    proc, bag = _start_long(tmp_path, graph_env, *LAYOUTS[layout])
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == code, out + err
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
    assert (bag / "metadata.yaml").exists()
    assert verify(bag).ok
    steps = odom_steps(bag)
    assert len(steps) > 50 and steps == list(range(len(steps)))


def test_crashed_node_halts_run(tmp_path: Path, graph_env: dict) -> None:
    """SIGKILL of an isolated participant: the run stops naming it, exits non-zero, and the
    container's recorder finalises the bag."""
    proc, bag = _start_long(tmp_path, graph_env, "--isolate", "toy_fc")
    os.kill(wait_for_node(graph_env["HYBRID_SITL_TEST_TAG"], "toy_fc"), signal.SIGKILL)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode != 0
    assert "toy_fc" in out + err
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
    assert verify(bag).ok and len(odom_steps(bag)) > 50


def test_raising_component_halts_run(tmp_path: Path, graph_env: dict) -> None:
    """A hosted component that raises: exit 1 naming it and the error, bag finalised."""
    scenario = tmp_path / "raise.yaml"
    scenario.write_text((DATA / "toy_long.yaml").read_text() + (
        "toy_raise:\n  ros__parameters:\n    component_class: \"toys:ToyRaise\"\n"
        "    raise_at_step: 60\n"))
    bag = tmp_path / "bag"
    res = cli(["run", str(scenario), "--record", str(bag), "--no-report"], graph_env,
              timeout=120)
    assert res.returncode == 1, res.stdout + res.stderr
    assert "[toy_raise] [ERROR] RuntimeError: toy failure at step 60" in res.stdout
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
    assert verify(bag).ok and odom_steps(bag) == list(range(60))


@pytest.mark.parametrize("victim", ["bag_recorder", "container"])
def test_recorder_sigkill_then_recover(tmp_path: Path, graph_env: dict, victim: str) -> None:
    """SIGKILL of the recorder (isolated, or the container it runs in): `bag recover`
    restores everything up to the last chunk."""
    extra = ["--isolate", "bag_recorder"] if victim == "bag_recorder" else []
    proc, bag = _start_long(tmp_path, graph_env, *extra)
    time.sleep(2.5)   # a few more chunks
    os.kill(wait_for_node(graph_env["HYBRID_SITL_TEST_TAG"], victim), signal.SIGKILL)
    proc.communicate(timeout=60)
    assert proc.returncode != 0
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
    assert not (bag / "metadata.yaml").exists()
    res = cli(["bag", "recover", str(bag)], graph_env)
    assert res.returncode == 0, res.stderr
    assert verify(bag).ok
    steps = odom_steps(bag)
    assert len(steps) > 100 and steps == list(range(len(steps)))
