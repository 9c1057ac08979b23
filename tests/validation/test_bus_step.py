"""Physics independent of the bus step (issue 10): the same run at 1, 5, 10 and 20 ms buses.

The motor integrates the injector flow against its own chamber pressure inside its substeps
(``components/motor.py``, ``models/chamber.py``) from the outlet the feed publishes, and the
feed removes what the motor drew (``components/feed_link.py``), so the stiff injector-
chamber loop never crosses the bus. Before, with the flow and the chamber pressure each one
bus step late, PV-1's peak thrust was 2955 / 2972 / 3301 / 3853 N at 1 / 5 / 10 / 20 ms
(+30 %) and the SSRP static fire aborted at 10 and 20 ms.

Batch engine, seed 0, each scenario as written but for ``/**: step_s``; the flight to 45 s
(past its apogee at 42.6 s). Figures against the 1 ms run, tolerance 1 % (issue 10).
Measured (5 / 10 / 20 ms):

- PV-1 static fire: peak thrust 2953.8 N at 1 ms, +0.02 / +0.02 / +0.04 %; peak chamber
  pressure 29.77 bar, +0.02 / +0.02 / +0.04 %; total impulse 36715 N s, +0.04 / +0.05 /
  +0.09 %; liquid depletion 13.673 s after valve opening, +0.05 / +0.05 / +0.20 % (the
  summary reads the phase change at the bus step: 13.68, 13.68, 13.70 s).
- SSRP static fire: 4692.4 N, +0.02 / +0.05 / +0.11 %; 29.03 bar, +0.02 / +0.04 /
  +0.09 %; 48156 N s, +0.02 / +0.04 / +0.13 %; 12.594 s, +0.05 / +0.05 / +0.21 %.
- Phoenix-1A flight: 2955.3 N, +0.03 / +0.05 / +0.04 %; 29.77 bar, +0.02 / +0.04 /
  +0.04 %; impulse to 45 s 39250 N s, +0.02 / +0.03 / +0.08 %; depletion +0.05 / +0.05 /
  +0.20 %; apogee 5164.0 m, +0.06 / +0.08 / +0.21 % (the vehicle holds the thrust over a
  bus step).

Each run also conserves the oxidiser between tank and chamber: the N2O (and helium) the
feed has expelled at step k + 1 is what the motor reported drawing at step k, to 1e-9 of
the load (measured below 1e-15), so at the end the motor's total leads the tank's by the
last step's draw only.
"""

from __future__ import annotations

import copy
import functools

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.batch import BatchResult, run_batch
from hybrid_sitl.params import load_yaml
from hybrid_sitl.validation import PARAMS, measures

pytestmark = pytest.mark.slow

CASES = {"phoenix_1a_static_fire": None, "ssrp_phase2_static_fire": None,
         "phoenix_1a_flight": 45.0}
REFERENCE_S = 0.001
STEPS_S = (0.005, 0.01, 0.02)
FIGURES = ("peak_thrust_n", "peak_chamber_pressure_pa", "total_impulse_n_s",
           "liquid_depletion_from_t0_s")


@functools.cache
def _run(case: str, step_s: float) -> BatchResult:
    scenario = copy.deepcopy(load_yaml(PARAMS / f"{case}.yaml"))
    scenario["/**"]["step_s"] = step_s
    return run_batch(scenario, scenario_name=case, t_end_s=CASES[case])


def _figures(case: str, step_s: float) -> dict[str, float]:
    return measures(_run(case, step_s).summary, "VALVE_OPENED")


@pytest.mark.parametrize("step_s", STEPS_S)
@pytest.mark.parametrize("case", CASES)
def test_figures_within_1_percent_of_the_1_ms_bus(case: str, step_s: float) -> None:
    """Peak thrust, peak chamber pressure, total impulse, liquid depletion (from the valve
    opening) and, for the flight, apogee: within 1 % of the 1 ms run (see the docstring)."""
    ref, got = _figures(case, REFERENCE_S), _figures(case, step_s)
    keys = FIGURES + (("apogee_m",) if CASES[case] is not None else ())
    for key in keys:
        assert got[key] == pytest.approx(ref[key], rel=0.01), key
    assert got["peak_thrust_n"] > 2000.0 and got["liquid_depletion_from_t0_s"] > 10.0


@pytest.mark.parametrize("step_s", (REFERENCE_S,) + STEPS_S)
@pytest.mark.parametrize("case", CASES)
def test_oxidiser_conserved_between_tank_and_chamber(case: str, step_s: float) -> None:
    """At every step the feed has expelled exactly what the motor had reported drawing one
    step before (N2O and helium), to 1e-9 of the load; the motor burns no more than it drew
    and the tank plus what it expelled is the load."""
    res = _run(case, step_s)
    feed = [r.msg for r in res.records if r.topic == topics.FEED_STATE]
    motor = [r.msg for r in res.records if r.topic == topics.MOTOR_STATE]
    loaded = feed[0]["n2o_loaded_kg"] + feed[0]["helium_loaded_kg"]
    assert len(feed) == len(motor) > 100
    worst = max(max(abs(f["n2o_expelled_kg"] - m["oxidiser_drawn_kg"]),
                    abs(f["helium_expelled_kg"] - m["helium_drawn_kg"]))
                for f, m in zip(feed[1:], motor[:-1], strict=True))
    assert worst <= 1e-9 * loaded
    assert all(m["feed_coupled"] for m in motor)
    end = motor[-1]
    assert end["oxidiser_burned_kg"] <= end["oxidiser_drawn_kg"]
    assert end["oxidiser_drawn_kg"] > 0.8 * feed[0]["n2o_loaded_kg"]
    tank = max(abs(f["liquid_mass_kg"] + f["vapour_mass_kg"] + f["helium_mass_kg"]
                   + f["n2o_expelled_kg"] + f["helium_expelled_kg"] - loaded) for f in feed)
    assert tank <= 1e-9 * loaded
