"""Ctrl-C on a running campaign, as a terminal sends it (SIGINT to the whole process group):
exit 130, the finished runs kept with their tables written, no process left behind, and
``--resume`` flies only the rest. Slow: two CLI invocations, each starting its cluster
(about 20 s on an idle machine, a minute under load)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from hybrid_sitl.campaign.results import read_rows

REPO = Path(__file__).resolve().parents[3]
# enough runs that the campaign is still flying when the test's SIGINT lands, however
# loaded the machine (a toy run takes about 2 s of a worker)
RUNS = 12
DISPERSIONS = """
dispersions:
  vehicle.mass.dry_mass_kg: {distribution: normal, std: 1.0, bounds: [12, 18]}
  vehicle.rail.elevation_deg: {distribution: uniform, low: 80.0, high: 90.0}
"""


def _sigint_default() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _cli(args: list[str]) -> list[str]:
    return [sys.executable, "-m", "hybrid_sitl.cli", "montecarlo", *args]


@pytest.mark.slow
def test_ctrl_c_keeps_finished_runs_and_resume_completes(tmp_path: Path, toy_path) -> None:
    disp = tmp_path / "disp.yaml"
    disp.write_text(DISPERSIONS)
    out = tmp_path / "out"
    args = [str(toy_path), "--dispersions", str(disp), "--runs", str(RUNS), "--workers", "2",
            "--out", str(out)]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        p for p in (str(REPO / "nodes"), os.environ.get("PYTHONPATH")) if p)}
    # as from a terminal: SIGINT at its default (a test runner started in the background,
    # as CI may start it, passes SIGINT down ignored, and Python then keeps ignoring it)
    proc = subprocess.Popen(_cli(args), env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=_sigint_default)
    try:
        log = out / "runs.jsonl"
        deadline = time.monotonic() + 90.0
        while time.monotonic() < deadline and proc.poll() is None:
            if log.exists() and log.read_text().count("\n") >= 1:
                break
            time.sleep(0.1)
        assert proc.poll() is None, "the campaign ended before it could be interrupted"
        children = psutil.Process(proc.pid).children(recursive=True)
        assert len(children) >= 2            # the two worker processes (and mp's tracker)
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
    assert proc.returncode == 130
    assert "continue with --resume" in err
    assert "Traceback" not in err                # the workers do not die with tracebacks
    _, alive = psutil.wait_procs(children, timeout=15)
    assert alive == []
    done = read_rows(out / "runs.jsonl")
    assert 1 <= len(done) < RUNS
    assert (out / "results.csv").read_text().count("\n") == len(done) + 1
    first = (out / "runs.jsonl").read_text()

    again = subprocess.run(_cli([*args, "--resume"]), env=env, capture_output=True,
                           text=True, timeout=180)
    assert again.returncode == 0, again.stderr
    assert (out / "runs.jsonl").read_text().startswith(first)
    rows = read_rows(out / "runs.jsonl")
    assert sorted(rows) == list(range(RUNS)) and all(r["status"] == "ok" for r in rows.values())
    assert (out / "runs.jsonl").read_text().count("\n") == RUNS   # nothing flown twice
    assert "results:" in again.stdout
