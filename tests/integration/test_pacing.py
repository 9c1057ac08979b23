"""Real-time pacing: ``--rtf X`` keeps the sim time on the wall clock (times X), with no
drift, and a run that cannot keep the pace says so once, with how far behind it is.

The ticks are timed as a user's node sees them: a separate rclpy process on the same DDS
domain stamps every /clock message on arrival.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest_graph import DATA, assert_no_orphans, cli

HERE = Path(__file__).resolve().parent
WINDOW_S = 20.0       # wall seconds observed
TOLERANCE_S = 0.020   # |sim - rtf * wall|, sim seconds
WALL_TOLERANCE_S = 0.020   # |sim / rtf - wall|, wall seconds: the bound on every tick


# A wall-clock test on a shared machine: one scheduling hiccup of another process longer
# than the tolerance fails a window the pacing itself kept, so a failed window is flown
# once more (pytest-rerunfailures); two in a row fail the test.
@pytest.mark.slow
@pytest.mark.flaky(reruns=1)
@pytest.mark.parametrize("rtf", [1.0, 5.0])
def test_rtf_keeps_the_wall_clock_without_drift(tmp_path: Path, graph_env: dict,
                                                rtf: float) -> None:
    """Over a 20 s window, 99 % of the ticks are within 20 ms of rtf x the wall time since
    tick 0 and every tick within 20 ms of wall time (at --rtf 1 the same bound), with no
    drift; the summary reports the achieved factor.

    At --rtf 5 a tick is 1 ms of wall time, and this 2-core VM preempts a process for up
    to 5 ms even when it only sleeps (a bare Python loop sleeping to 1 ms targets, next to
    a second one: 0.3 ms late at the 99th percentile, 5 ms at most), so a few ticks in
    20,000 land 25-55 ms of sim time late; the 99th percentile is 3.5-6 ms."""
    out = tmp_path / "ticks.json"
    listener = subprocess.Popen([sys.executable, str(HERE / "clock_listener.py"), str(out),
                                 str(WINDOW_S)], env=graph_env)
    summary = tmp_path / "summary.json"
    scenario = tmp_path / "paced.yaml"   # the long toy run without its per-step sleep
    scenario.write_text((DATA / "toy_long.yaml").read_text().replace("delay_s: 0.002",
                                                                     "delay_s: 0.0"))
    t_end = rtf * (WINDOW_S + 3.0)
    res = cli(["run", str(scenario), "--rtf", str(rtf), "--t-end", str(t_end),
               "--no-record", "--no-report", "--summary-json", str(summary)], graph_env,
              timeout=120)
    listener.wait(timeout=60)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "cannot keep" not in res.stdout
    ticks = json.loads(out.read_text())
    sim0, wall0 = ticks[0]
    window = [(s - sim0, w - wall0) for s, w in ticks if w - wall0 <= WINDOW_S]
    assert window[-1][1] > WINDOW_S - 0.5, "the listener saw less than the window"
    errors = [s - rtf * w for s, w in window]
    size = sorted(abs(e) for e in errors)
    p99 = size[int(0.99 * (len(size) - 1))]
    print(f"--rtf {rtf:g}: {len(errors)} ticks, |sim - rtf x wall| median "
          f"{size[len(size) // 2] * 1e3:.1f} ms, 99th percentile {p99 * 1e3:.1f} ms, "
          f"largest {size[-1] * 1e3:.1f} ms (sim time)")
    assert p99 < TOLERANCE_S, (min(errors), max(errors))
    assert size[-1] / rtf < WALL_TOLERANCE_S, (min(errors), max(errors))
    # no drift: the error at the end of the window is no worse than at its start
    assert abs(errors[-1]) < TOLERANCE_S
    achieved = json.loads(summary.read_text())["real_time_factor"]
    assert achieved == pytest.approx(rtf, rel=0.02)
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])


def test_a_pace_that_cannot_be_kept_is_reported_once(tmp_path: Path, graph_env: dict) -> None:
    """toy_plant sleeps 10 ms in each 5 ms step: at --rtf 1 the run says once that it is
    behind, and by how much, and finishes."""
    scenario = tmp_path / "slow.yaml"
    scenario.write_text((DATA / "toy.yaml").read_text().replace(
        'component_class: "toys:ToyPlant"', 'component_class: "toys:ToyPlant"\n    delay_s: 0.01'))
    res = cli(["run", str(scenario), "--rtf", "1", "--no-record", "--no-report"], graph_env,
              timeout=120)
    assert res.returncode == 0, res.stdout + res.stderr
    lines = [line for line in res.stdout.splitlines() if "cannot keep real-time factor 1" in line]
    assert len(lines) == 1, res.stdout
    assert "s behind at t =" in lines[0] and "achieved" in lines[0]
