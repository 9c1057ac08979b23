"""Cost of the propulsion (oxidiser feed + motor) in the batch engine, and of its pieces.

1. The Phoenix-1A flight from the pad to landing (``params/phoenix_1a_flight.yaml`` at its
   own bus step, in memory, no bag): the feed's and the motor's ``step`` time summed over
   the run, and their start-up in a fresh interpreter (importing and building the two
   components: property tables and CEA table from the disk cache; whether CoolProp and
   scipy had to be imported), against issue 15's budget for the two of 1.5 s.
2. The whole command ``./hybrid-sitl run params/phoenix_1a_flight.yaml --engine batch
   --no-record --no-report``, wall time (issue 15: at most 10 s, aim 5 s; the engine and the
   vehicle are other people's share of it).

Wall and CPU (process) time are both printed: on a shared machine the CPU time is the
figure that does not depend on what else runs.
3. One motor step alone (Phoenix-1A grain and nozzle, 1.6 kg/s prescribed, 5 ms bus,
   default error-controlled substeps): burning, idle, and a 10 s static fire at 200 Hz.
4. With ``--tables``: building each CEA table (cold, into a temporary cache) and loading it.

Run: ``PYTHONPATH=nodes python bench/propulsion.py [--tables]`` (after ``make``: the whole
command needs ``ros2_ws``). The timers around the two steps cost about 1 us per call.
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path
from typing import Any

from vs_rocketpy import _patched_steps

from hybrid_sitl import topics
from hybrid_sitl.components.motor import Motor, MotorParams
from hybrid_sitl.engine.batch import run_batch
from hybrid_sitl.models import propellants, thermochem
from hybrid_sitl.params import build, load_yaml

REPO = Path(__file__).resolve().parents[1]
FLIGHT = REPO / "params" / "phoenix_1a_flight.yaml"
BUDGET_S = 1.5
STEP_S = 0.005
PHOENIX = {
    "grain": {"length_m": 0.4, "outer_diameter_m": 0.156, "port_diameter_m": 0.05,
              "density_kg_m3": 930.0, "regression_a": 0.155e-3, "regression_n": 0.5},
    "nozzle": {"throat_diameter_m": 0.0298, "expansion_ratio": 5.99, "divergence_factor": 0.985},
    "chamber": {"free_volume_m3": 0.001, "combustion_efficiency": 0.9},
    "step_s": STEP_S,
}
FEED = {"flow_law": 3, "prescribed_mass_flow_kg_s": 1.6, "valve_position": 1.0,
        "valve_command": 1.0}
STARTUP = """
import json, sys, time
import numpy
from pathlib import Path
from hybrid_sitl.engine.batch import build_run
from hybrid_sitl.params import build, load_yaml, node_params
scenario = load_yaml(Path(sys.argv[1]))
run, _ = build_run(scenario)
t0, c0 = time.perf_counter(), time.process_time()
from hybrid_sitl.components.registry import component_class
for name in ("oxidiser_feed", "motor"):
    mapping = node_params(scenario, name)
    cls = component_class(name, None)
    mapping["step_s"] = run.step_s
    mapping.pop("seed", None)
    cls(build(cls.Params, mapping), seed=run.seed)
print(json.dumps({"startup_s": time.perf_counter() - t0, "startup_cpu_s": time.process_time() - c0,
                  "coolprop": "CoolProp" in sys.modules, "scipy": "scipy" in sys.modules}))
"""


def flight_step_times() -> dict[str, float]:
    """Seconds in each component's ``step`` over the whole flight, and the run's figures."""
    spent: dict[str, float] = {}

    def timed(comp: Any) -> Any:
        def step(t_ns: int, inputs: Any, _step: Any = comp.step, _name: str = comp.name
                 ) -> Any:
            t0, c0 = time.perf_counter(), time.process_time()
            out = _step(t_ns, inputs)
            spent[_name] = spent.get(_name, 0.0) + time.perf_counter() - t0
            spent[_name + " cpu"] = spent.get(_name + " cpu", 0.0) + time.process_time() - c0
            return out
        return step

    scenario = load_yaml(FLIGHT)
    with _patched_steps(timed), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        summary = run_batch(scenario, scenario_name="phoenix_1a_flight").summary
    spent["steps"] = summary["steps"]
    spent["sim_time_s"] = summary["sim_time_s"]
    spent["step_s"] = scenario["/**"]["step_s"]
    spent["step_loop_s"] = summary["wall_time_s"]
    return spent


def startup() -> dict[str, Any]:
    """Import and build the feed and the motor of the flight in a fresh interpreter."""
    out = subprocess.run([sys.executable, "-c", STARTUP, str(FLIGHT)], check=True,
                         capture_output=True, text=True, cwd=REPO)
    return json.loads(out.stdout.strip().splitlines()[-1])


def whole_command() -> tuple[float, float]:
    """Wall and CPU (user + system) time of the whole batch command (best of two)."""
    best = (float("inf"), float("inf"))
    for _ in range(2):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run([str(REPO / "hybrid-sitl"), "run", str(FLIGHT), "--engine", "batch",
                        "--no-record", "--no-report", "--quiet"], check=True, cwd=REPO,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        best = min(best, (wall, cpu))
    return best


def bench_tables(root: Path) -> None:
    print("CEA table build (default grid, equilibrium), seconds")
    for name in propellants.PAIRS:
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            thermochem.build_cea_table(propellants.pair(name), 5.99, directory=root)
        cold = time.perf_counter() - t0
        t0 = time.perf_counter()
        thermochem.build_cea_table(propellants.pair(name), 5.99, directory=root)
        warm = time.perf_counter() - t0
        print(f"  {name:16s} build {cold:6.2f} s   cached load {warm * 1e3:6.2f} ms")


def bench_motor() -> None:
    table = thermochem.build_cea_table(propellants.pair("n2o_paraffin"), 5.99)
    motor = Motor(build(MotorParams, PHOENIX), table=table)
    inputs: dict = {}
    n_steps = round(10.0 / STEP_S)
    t0 = time.perf_counter()
    for k in range(n_steps + 1):
        motor.step(round(k * STEP_S * 1e9), inputs)
        inputs = {topics.FEED_STATE: [FEED],
                  topics.IGNITER_CMD: [{"fire": True}] if k == 0 else []}
    burn = time.perf_counter() - t0
    idle = Motor(build(MotorParams, PHOENIX), table=table)
    t0 = time.perf_counter()
    for k in range(2000):
        idle.step(round(k * STEP_S * 1e9), {})
    idle_us = (time.perf_counter() - t0) / 2000 * 1e6
    print(f"motor alone, {STEP_S * 1e3:g} ms bus, default error-controlled substeps")
    print(f"  burning   {burn / (n_steps + 1) * 1e6:8.1f} us/step")
    print(f"  idle      {idle_us:8.1f} us/step")
    print(f"  10 s static fire at 200 Hz: {burn:.3f} s")


def main() -> None:
    t = flight_step_times()
    s = startup()
    print(f"Phoenix-1A flight, batch, {t['step_s'] * 1e3:g} ms bus, {t['steps']} steps, "
          f"{t['sim_time_s']:.1f} s simulated (step loop {t['step_loop_s']:.2f} s wall)")
    print(f"{'':34s}{'wall s':>9s}{'cpu s':>9s}{'us/step':>9s}")
    for name in ("oxidiser_feed", "motor"):
        print(f"  {name + ' steps':32s}{t[name]:9.3f}{t[name + ' cpu']:9.3f}"
              f"{t[name] / t['steps'] * 1e6:9.1f}")
    print(f"  {'start-up (import + build both)':32s}{s['startup_s']:9.3f}"
          f"{s['startup_cpu_s']:9.3f}   CoolProp imported: {s['coolprop']}, "
          f"scipy: {s['scipy']}")
    wall = t["oxidiser_feed"] + t["motor"] + s["startup_s"]
    cpu = t["oxidiser_feed cpu"] + t["motor cpu"] + s["startup_cpu_s"]
    print(f"  {'feed + motor + start-up':32s}{wall:9.3f}{cpu:9.3f}   "
          f"{cpu / BUDGET_S:.2f} x the {BUDGET_S:g} s budget (cpu)")
    whole, whole_cpu = whole_command()
    print(f"whole command (run --engine batch --no-record --no-report): {whole:.2f} s wall, "
          f"{whole_cpu:.2f} s cpu ({whole_cpu / 10.0:.2f} x the 10 s target, "
          f"{whole_cpu / 5.0:.2f} x the 5 s aim)")
    bench_motor()
    if "--tables" in sys.argv:
        with tempfile.TemporaryDirectory() as tmp:
            bench_tables(Path(tmp))


if __name__ == "__main__":
    main()
