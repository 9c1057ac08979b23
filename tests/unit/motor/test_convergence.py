"""Stiffness: the chamber result converges with the substep and hardly depends on the bus.

Motor alone, prescribed oxidiser flow (a 2 s plateau at 1.8 kg/s, then a linear ramp to
0.6 kg/s over 1 s as a stand-in for the vapour tail-off, then shut-off), Phoenix-1A grain
and nozzle with a 0.5 l free volume (chamber time constant ~1-2 ms).
"""

from __future__ import annotations

import itertools
from functools import lru_cache

import pytest

from hybrid_sitl.components.motor import Motor, MotorParams
from hybrid_sitl.params import build

from .conftest import PHOENIX, static_fire


def _flow(t: float) -> float:
    if t < 2.0:
        return 1.8
    if t < 3.0:
        return 1.8 - 1.2 * (t - 2.0)
    return 0.0


def _run(table, step_s: float, **extra) -> tuple[float, float]:
    m = Motor(build(MotorParams, {**PHOENIX, "step_s": step_s, **extra}), table=table)
    states = static_fire(m, _flow, 3.5, step_s)
    return states[-1]["total_impulse_n_s"], max(s["chamber_pressure_pa"] for s in states)


@pytest.fixture(scope="module")
def fine(n2o_table) -> tuple[float, float]:
    """Reference: fixed 0.15625 ms substeps, 200 Hz bus."""
    return _run(n2o_table, 0.005, substep_tolerance=0.0, max_substep_s=1.5625e-4)


@pytest.mark.slow
def test_fixed_substeps_converge(n2o_table):
    """Fixed substeps 2, 1, 0.5, 0.25 ms (tolerance 0) at a 200 Hz bus. Measured impulse
    11221.1, 11220.0, 11219.3, 11219.0 N s: differences 1.12, 0.68, 0.28 N s shrink by
    1.6-2.4x per halving; peak Pc equal to 1e-6 from 1.25 ms down."""
    results = [_run(n2o_table, 0.005, substep_tolerance=0.0, max_substep_s=h)
               for h in (2e-3, 1e-3, 5e-4, 2.5e-4)]
    imp = [r[0] for r in results]
    diffs = [abs(a - b) for a, b in itertools.pairwise(imp)]
    assert diffs[1] < 0.8 * diffs[0] and diffs[2] < 0.8 * diffs[1]
    assert abs(imp[1] - imp[-1]) / imp[-1] < 2e-4
    peaks = [r[1] for r in results]
    assert abs(peaks[0] - peaks[-1]) / peaks[-1] < 1e-3


@pytest.mark.slow
def test_adaptive_substeps_converge_with_the_tolerance(n2o_table, fine):
    """Error-controlled substeps: impulse at tolerance 1e-3, 2e-4 (default), 5e-5, 1e-5 is
    11221.5, 11221.0, 11219.6, 11219.3 N s against 11218.96 N s (fixed 0.156 ms): every one
    within 0.03 %, the smallest tolerance within 0.005 %; peak Pc within 0.01 %."""
    ref_imp, ref_peak = fine
    errs = []
    for tol in (1e-3, 2e-4, 5e-5, 1e-5):
        imp, peak = _run(n2o_table, 0.005, substep_tolerance=tol)
        errs.append(abs(imp - ref_imp) / ref_imp)
        assert abs(peak - ref_peak) / ref_peak < 1e-4
    assert max(errs) < 3e-4 and errs[-1] < 5e-5


@pytest.mark.parametrize("step_s", [0.01, 0.005, 0.002, 0.001])
def test_bus_rate_changes_impulse_by_under_half_a_percent(n2o_table, step_s):
    """Bus 100-1000 Hz against 1000 Hz, default settings: |dI|/I < 0.5 %. Measured
    11229.1 (100 Hz), 11221.0, 11214.5, 11212.5 N s (1000 Hz): 0.15 % at most; the spread is
    the zero-order hold and one-step delay of the prescribed flow on the bus (the fixed
    0.156 ms-substep result at 200 Hz is 11218.96 N s)."""
    ref = _bus_1khz(n2o_table)
    imp = _run(n2o_table, step_s)[0]
    assert abs(imp - ref) / ref < 5e-3


@lru_cache(maxsize=1)
def _bus_1khz(table) -> float:
    return _run(table, 0.001)[0]
