"""Cost of the motor: one motor step (microseconds) and building the CEA tables (seconds).

- Table build: each propellant pair, equilibrium, default grid (O/F 0.5-15 step 0.25 x Pc
  0.05-100 bar, 15 levels), into a temporary cache directory (cold), then the cached load.
- Motor step: Phoenix-1A grain and nozzle, constant 1.6 kg/s oxidiser flow, 5 ms bus step,
  default error-controlled substeps (max 5 ms, tolerance 2e-4); also the cost of a 10 s
  static fire at 200 Hz (the batch-engine budget is well under a second per 10 s burn) and
  of an idle (unlit) step.

Run: ``PYTHONPATH=nodes python bench/propulsion.py``
"""

from __future__ import annotations

import tempfile
import time
import warnings
from pathlib import Path

from hybrid_sitl import topics
from hybrid_sitl.components.motor import Motor, MotorParams
from hybrid_sitl.models import propellants, thermochem
from hybrid_sitl.params import build

STEP_S = 0.005
PHOENIX = {
    "grain": {"length_m": 0.4, "outer_diameter_m": 0.156, "port_diameter_m": 0.05,
              "density_kg_m3": 930.0, "regression_a": 0.155e-3, "regression_n": 0.5},
    "nozzle": {"throat_diameter_m": 0.0298, "expansion_ratio": 5.99, "divergence_factor": 0.985},
    "chamber": {"free_volume_m3": 0.001, "combustion_efficiency": 0.9},
    "step_s": STEP_S,
}


def bench_tables(root: Path) -> thermochem.CeaTable:
    print("CEA table build (default grid, equilibrium), seconds")
    table = None
    for name in propellants.PAIRS:
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            tab = thermochem.build_cea_table(propellants.pair(name), 5.99, directory=root)
        cold = time.perf_counter() - t0
        t0 = time.perf_counter()
        thermochem.build_cea_table(propellants.pair(name), 5.99, directory=root)
        warm = time.perf_counter() - t0
        print(f"  {name:16s} build {cold:6.2f} s   cached load {warm * 1e3:6.2f} ms")
        if name == "n2o_paraffin":
            table = tab
    assert table is not None
    return table


def bench_motor(table: thermochem.CeaTable) -> None:
    motor = Motor(build(MotorParams, PHOENIX), table=table)
    inputs: dict = {}
    n_steps = round(10.0 / STEP_S)
    t0 = time.perf_counter()
    for k in range(n_steps + 1):
        motor.step(round(k * STEP_S * 1e9), inputs)
        inputs = {topics.FEED_STATE: [{"oxidiser_mass_flow_kg_s": 1.6}],
                  topics.IGNITER_CMD: [{"fire": True}] if k == 0 else []}
    burn = time.perf_counter() - t0
    idle = Motor(build(MotorParams, PHOENIX), table=table)
    t0 = time.perf_counter()
    for k in range(2000):
        idle.step(round(k * STEP_S * 1e9), {})
    idle_us = (time.perf_counter() - t0) / 2000 * 1e6
    print(f"motor step, {STEP_S * 1e3:g} ms bus, default error-controlled substeps")
    print(f"  burning   {burn / (n_steps + 1) * 1e6:8.1f} us/step")
    print(f"  idle      {idle_us:8.1f} us/step")
    print(f"  10 s static fire at 200 Hz: {burn:.3f} s")


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        table = bench_tables(Path(tmp))
        bench_motor(table)


if __name__ == "__main__":
    main()
