"""Campaign throughput: flights per second on 1 and 2 Dask workers and their ratio (target
at least 1.8x on this 2-core machine), the cost of one Phoenix-1A and one Stanford flight
from pad to landing in the batch engine (unrecorded, as a campaign run is), and the
vs_rocketpy ratio (bench/vs_rocketpy.py's measurement: our batch run with the flight
computer at 200 Hz against RocketPy's Flight on the same vehicle).

The throughput campaign is the Stanford flight with its shipped dispersions
(params/dispersions/stanford_3in.yaml), each run ending at apogee (``end_on`` APOGEE, so
the bench takes minutes, not hours); the same ``--runs`` samples on 1 and on 2 workers, on
a loopback LocalCluster, timed from submission to the last row, after every worker has
flown one short warm-up run (imports, CoolProp, the CEA table): start-up is not
throughput; 16 runs (8 a worker) keep the last round's imbalance small. The machine's load
average is printed with the figures: other work on the two cores lowers the ratio.

Run: ``PYTHONPATH=nodes python bench/campaign.py [--runs 16] [--no-full-flights]
[--no-rocketpy]``.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from hybrid_sitl import scenario as scenario_mod
from hybrid_sitl.campaign import dispersions
from hybrid_sitl.campaign.cluster import evaluate, open_client
from hybrid_sitl.campaign.montecarlo import Campaign
from hybrid_sitl.campaign.runner import RunSpec, fly
from hybrid_sitl.engine.batch import run_batch

REPO = Path(__file__).resolve().parents[1]
STANFORD = REPO / "params" / "stanford_3in_flight.yaml"
PHOENIX = REPO / "params" / "phoenix_1a_flight.yaml"


def _warm(spec: RunSpec) -> float:
    """On a worker: fly 0.05 s of the scenario (imports, property tables, CEA)."""
    t0 = time.perf_counter()
    fly(RunSpec(run=-1, seed=0, scenario=spec.scenario, nodes=spec.nodes, t_end_s=0.05))
    return time.perf_counter() - t0


def throughput(specs: list[RunSpec], workers: int) -> tuple[float, float, int]:
    """(flights per second, wall seconds, failed runs) of ``specs`` on ``workers``."""
    with open_client(workers) as client:
        client.run(_warm, specs[0])
        t0 = time.perf_counter()
        rows = evaluate(client, specs)
        wall = time.perf_counter() - t0
    return len(specs) / wall, wall, sum(r["status"] != "ok" for r in rows)


def full_flight(path: Path) -> tuple[float, float, str]:
    """(wall seconds, sim seconds, end reason) of one unrecorded batch flight, pad to
    landing, after a warm-up build (as a campaign worker's second run)."""
    scen = scenario_mod.load(path)
    run_batch(scen.data, t_end_s=0.05, nodes=scen.nodes)
    t0 = time.perf_counter()
    result = run_batch(scen.data, nodes=scen.nodes, scenario_name=scen.name)
    return time.perf_counter() - t0, result.summary["sim_time_s"], result.summary["end_reason"]


def rocketpy_ratio() -> tuple[float, float]:
    """(our wall, RocketPy's wall), best of three each (bench/vs_rocketpy.py)."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import vs_rocketpy

    rp = min(vs_rocketpy.run_rocketpy().wall_s for _ in range(3))
    ours = min(vs_rocketpy.run_ours().wall_s for _ in range(3))
    return ours, rp


def main() -> None:
    """Measure and print (module docstring)."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=16)
    p.add_argument("--no-full-flights", action="store_true")
    p.add_argument("--no-rocketpy", action="store_true")
    args = p.parse_args()
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}, "
          f"{os.cpu_count()} cores")
    scen = scenario_mod.load(STANFORD)
    disp = dispersions.load(REPO / "params" / "dispersions" / "stanford_3in.yaml", scen.data,
                            scen.nodes)
    campaign = Campaign(scen, disp, args.runs, seed=0, end_on=("APOGEE",))
    specs = [campaign.spec(i) for i in range(args.runs)]
    rates = {}
    for workers in (1, 2):
        rate, wall, failed = throughput(specs, workers)
        rates[workers] = rate
        print(f"campaign, {workers} worker{'s' if workers > 1 else ''}: {args.runs} Stanford "
              f"flights to apogee in {wall:.1f} s = {rate:.3f} flights/s"
              + (f" ({failed} failed)" if failed else ""))
    print(f"2 workers / 1 worker: {rates[2] / rates[1]:.2f}x (target >= 1.8x)")
    if not args.no_full_flights:
        for name, path in (("Phoenix-1A", PHOENIX), ("Stanford", STANFORD)):
            wall, sim, reason = full_flight(path)
            print(f"{name} pad to landing, batch, unrecorded: {wall:.1f} s wall for "
                  f"{sim:.1f} s of flight ({reason}; real-time factor {sim / wall:.1f})")
    if not args.no_rocketpy:
        ours, rp = rocketpy_ratio()
        print(f"vs_rocketpy: ours {ours:.3f} s, RocketPy {rp:.3f} s, ratio ours/RocketPy "
              f"{ours / rp:.2f} (target <= 1)")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
