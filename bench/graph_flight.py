"""The default flight (``make run``) in the ROS graph and in the batch engine, same invocation.

Runs ``hybrid-sitl run params/phoenix_1a_flight.yaml`` as ``make run`` does (every node its
own rclpy node in the container process, the bag recorded, no plot) and the same scenario
in the batch engine unrecorded (what a campaign run is) and recorded, each ``--repeat``
times, in their own ROS domain with the shipped loopback DDS profile. Prints the run wall
time of each (the step loop, as the summary reports it), the whole command's time, the
graph's real-time factor, the graph/batch ratio and the batch engine's recorded/unrecorded
ratio.

Targets (issue 10 / 15): graph at 5x real time or better (at most 55 s of run wall time for
the 271 s flight); the unrecorded batch command at most 10 s, the recorded one at most
twice that.

    python bench/graph_flight.py [--scenario FILE] [--repeat N] [--isolate]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PROFILE = REPO / "nodes/hybrid_sitl/data/fastdds_loopback.xml"


def run(scenario: Path, engine: str, extra: list[str], domain: int,
        recorded: bool) -> tuple[dict, float]:
    """(summary, whole command wall time [s]) of one run."""
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(domain)
    env.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(PROFILE))
    env["PYTHONPATH"] = os.pathsep.join([str(REPO / "nodes"), env.get("PYTHONPATH", "")])
    with tempfile.TemporaryDirectory() as tmp:
        summary = Path(tmp) / "summary.json"
        record = ["--record", str(Path(tmp) / "bag")] if recorded else ["--no-record"]
        cmd = [sys.executable, "-m", "hybrid_sitl.cli", "run", str(scenario), "--engine",
               engine, *record, "--no-report", "--quiet", "--summary-json", str(summary),
               *extra]
        t0 = time.perf_counter()
        res = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=3600)
        whole = time.perf_counter() - t0
        if res.returncode != 0:
            sys.exit(f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stdout}{res.stderr}")
        return json.loads(summary.read_text()), whole


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", type=Path, default=REPO / "params/phoenix_1a_flight.yaml")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--isolate", action="store_true",
                    help="also run the graph with every node in its own process")
    args = ap.parse_args()
    layouts = [("graph", [])] + ([("graph --isolate all", ["--isolate", "all"])]
                                 if args.isolate else [])
    rows: dict[str, list[tuple[float, float, float]]] = {}
    for i in range(args.repeat):
        for label, extra in [*layouts, ("batch", []), ("batch recorded", [])]:
            engine = "batch" if label.startswith("batch") else "graph"
            summary, whole = run(args.scenario, engine, extra, 210 + i,
                                 recorded=label != "batch")
            rows.setdefault(label, []).append(
                (summary["wall_time_s"], whole, summary["real_time_factor"]))
            sim = summary["sim_time_s"]
            print(f"  run {i + 1} {label:20s} loop {summary['wall_time_s']:7.2f} s   whole "
                  f"{whole:7.2f} s   real-time x{summary['real_time_factor']:6.2f}", flush=True)
    print(f"\n{args.scenario.name}: {sim:.2f} s of flight, {summary['steps']} steps")
    for label, vals in rows.items():
        loops = [v[0] for v in vals]
        wholes = [v[1] for v in vals]
        rtfs = [v[2] for v in vals]
        print(f"{label:20s} run wall {min(loops):7.2f}-{max(loops):7.2f} s   whole command "
              f"{min(wholes):7.2f}-{max(wholes):7.2f} s   real-time factor "
              f"{min(rtfs):6.2f}-{max(rtfs):6.2f}")
    batch = min(v[0] for v in rows["batch"])
    batch_whole = min(v[1] for v in rows["batch"])
    recorded_whole = min(v[1] for v in rows["batch recorded"])
    print(f"batch recorded/unrecorded whole command ratio: {recorded_whole / batch_whole:6.2f}"
          f"   (target: at most 2; unrecorded target: at most 10 s)")
    for label, _ in layouts:
        graph = min(v[0] for v in rows[label])
        print(f"{label}/batch run wall ratio: {graph / batch:6.2f}   "
              f"(graph target: at most 55 s, i.e. 5x real time)")


if __name__ == "__main__":
    main()
