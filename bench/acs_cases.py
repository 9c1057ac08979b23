"""Cost of the USU attitude-control cases in the batch engine, and where it goes.

The five ``params/usu_acs_*.yaml`` (60 s each; case 1 on a 5 ms bus, the others on 1 ms:
252 000 steps together) with every component's step timed: the budget is about a minute for
all five (the suite's validation runs them), so the ratio printed is their CPU time over
60 s. Per case: wall and CPU time, steps per CPU second, and the share of the vehicle (its
RK4 with the ten slosh modes per axis), the motor (the thruster bank), the controller, the
summary and the engine (stepping, records, messages). Also the vehicle without slosh, to
show what the slosh costs.

Run (from the repository root): ``PYTHONPATH=nodes python bench/acs_cases.py [CASE ...]``
"""

from __future__ import annotations

import copy
import sys
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

from hybrid_sitl.engine import batch
from hybrid_sitl.scenario import load_data

REPO = Path(__file__).resolve().parents[1]
CASES = ("case1", "case2", "case3", "case4", "sub1n")
BUDGET_S = 60.0


def timed_run(scenario: dict[str, Any]) -> tuple[float, float, dict[str, float], int]:
    """(wall, CPU, CPU per component and for the summary, steps) of one batch run."""
    acc: dict[str, float] = defaultdict(float)
    build, summarize = batch.build_components, batch.summarize

    def timed_build(*args: Any, **kw: Any) -> list:
        comps = build(*args, **kw)
        for comp in comps:
            step = comp.step

            def wrapped(t_ns: int, inputs: Any, _step: Any = step, _name: str = comp.name
                        ) -> Any:
                c0 = time.process_time()
                out = _step(t_ns, inputs)
                acc[_name] += time.process_time() - c0
                return out
            comp.step = wrapped      # type: ignore[method-assign]
        return comps

    def timed_summary(*args: Any, **kw: Any) -> dict:
        c0 = time.process_time()
        out = summarize(*args, **kw)
        acc["summary"] += time.process_time() - c0
        return out

    batch.build_components, batch.summarize = timed_build, timed_summary
    try:
        w0, c0 = time.perf_counter(), time.process_time()
        res = batch.run_batch(scenario)
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    finally:
        batch.build_components, batch.summarize = build, summarize
    return wall, cpu, dict(acc), int(res.summary["steps"])


def report(label: str, wall: float, cpu: float, parts: dict[str, float], steps: int) -> None:
    engine = cpu - sum(parts.values())
    shares = "  ".join(f"{k} {v / cpu * 100:4.1f} %" for k, v in sorted(parts.items()))
    print(f"  {label:18s} wall {wall:6.2f} s  cpu {cpu:6.2f} s  {steps / cpu:7.0f} steps/cpu-s"
          f"  {shares}  engine {engine / cpu * 100:4.1f} %", flush=True)


def main(names: list[str]) -> None:
    print(f"USU attitude cases, batch engine (budget: all five in about {BUDGET_S:g} s)")
    total = 0.0
    for name in names or CASES:
        sc = load_data(REPO / "params" / f"usu_acs_{name}.yaml")   # paths: the file's
        wall, cpu, parts, steps = timed_run(sc)
        total += cpu
        report(name, wall, cpu, parts, steps)
        if name == "case4":
            dry = copy.deepcopy(sc)
            dry["vehicle"].pop("slosh")
            report("case4, no slosh", *timed_run(dry))
    print(f"  total cpu {total:.1f} s: ratio to the {BUDGET_S:g} s budget "
          f"{total / BUDGET_S:.2f}")


if __name__ == "__main__":
    main(sys.argv[1:])
