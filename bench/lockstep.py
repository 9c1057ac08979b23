"""Lockstep throughput: the raw rclpy floor against our lockstep, same participant count.

Both sides run on this machine with the shipped loopback Fast DDS profile, in their own
ROS domains. The floor is a conductor plus N trivial participants, each its own process,
answering each tick from a callback (``_lockstep_floor.py``). Ours runs N-1 trivial
components (``bench_null.py``) plus the recorder with ``hybrid-sitl run --no-record``,
twice: in the container process (the default: intra-process delivery, no DDS round trip)
and with ``--isolate all`` (every node its own process over DDS, as the floor). Prints
steps/s and the ratios floor/ours (target for the isolated graph: at most 1.5).

    python bench/lockstep.py [--participants N] [--steps STEPS]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
PROFILE = REPO / "nodes/hybrid_sitl/data/fastdds_loopback.xml"


def env(domain: int) -> dict[str, str]:
    e = dict(os.environ)
    e["ROS_DOMAIN_ID"] = str(domain)
    e.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(PROFILE))
    e["PYTHONPATH"] = os.pathsep.join([str(REPO / "nodes"), str(HERE), e.get("PYTHONPATH", "")])
    return e


def floor(n: int, steps: int) -> float:
    e = env(201)
    parts = [subprocess.Popen([sys.executable, str(HERE / "_lockstep_floor.py"), "participant",
                               f"p{i}"], env=e) for i in range(n)]
    try:
        out = subprocess.run([sys.executable, str(HERE / "_lockstep_floor.py"), "conductor",
                              str(n), str(steps)], env=e, capture_output=True, text=True,
                             timeout=600, check=True).stdout
    finally:
        for p in parts:
            p.terminate()
            p.wait()
    return float(out.split("FLOOR")[1])


def ours(n_null: int, steps: int, extra: tuple[str, ...] = (), step_s: float = 0.005
         ) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        scen = Path(tmp) / "bench.yaml"
        lines = ["/**:", "  ros__parameters:", f"    step_s: {step_s}",
                 "sim_clock:", "  ros__parameters:", f"    t_end_s: {steps * step_s}"]
        for i in range(n_null):
            lines += [f"null{i}:", "  ros__parameters:", '    component_class: "bench_null:Null"']
        scen.write_text("\n".join(lines) + "\n")
        summary = Path(tmp) / "summary.json"
        subprocess.run([sys.executable, "-m", "hybrid_sitl.cli", "run", str(scen), "--no-record",
                        "--quiet", "--summary-json", str(summary), *extra], env=env(202),
                       check=True,
                       timeout=900, capture_output=True)
        data = json.loads(summary.read_text())
    return data["steps"] / data["wall_time_s"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--participants", type=int, default=5,
                    help="lockstep participants besides the conductor (ours: N-1 + recorder)")
    ap.add_argument("--steps", type=int, default=3000)
    args = ap.parse_args()
    f = floor(args.participants, args.steps)
    c = ours(args.participants - 1, args.steps)
    i = ours(args.participants - 1, args.steps, ("--isolate", "all"))
    print(f"participants: {args.participants} (+ conductor), steps: {args.steps}")
    print(f"raw rclpy floor (processes)  : {f:9.1f} steps/s")
    print(f"hybrid-sitl container        : {c:9.1f} steps/s   floor/ours {f / c:6.3f}")
    print(f"hybrid-sitl --isolate all    : {i:9.1f} steps/s   floor/ours {f / i:6.3f}  "
          "(target <= 1.5)")


if __name__ == "__main__":
    main()
