"""The USU upper stage under its hybrid ACS (S. R. Bennett, MSc thesis, Utah State
University, 2019, chapter 6) against docs/validation.md: the five cases of
``params/usu_acs_*.yaml`` in the batch engine (3-DOF attitude mode, 450 km, slosh on).

Measured on this machine (batch engine, seed 0); paper, ours, difference, tolerance:

| case | quantity | paper | ours | difference | tolerance |
|---|---|---|---|---|---|
| 1 (30.12 N) | max elevation/azimuth deviation | 82 deg | 82.3 deg | +0.4 % | x/ 1.5 |
| 1 | last 20 s | not stabilised | 79.7 deg | | > 3 deg |
| 1 | minimum impulse bit | 39 N s | 32.8 N s | -16 % | +/-10 % (fails: xfail) |
| 2 (15.06 N) | max deviation | 42 deg | 35.6 deg | -15 % | x/ 1.5 |
| 2 | minimum impulse bit | 15.44 N s | 14.85 N s | -3.9 % | +/-10 % |
| 3 (7.53 N) | max deviation | 19 deg | 19.5 deg | +2.7 % | x/ 1.5 |
| 3 | minimum impulse bit | 7.50 N s | 7.42 N s | -1.0 % | +/-10 % |
| 4 (1.51 N) | max deviation | 9 deg | 7.65 deg | -15 % | x/ 1.5 |
| 4 | last 20 s within the envelope | +/-3 deg | 6.3 deg | | <= 3 deg (fails: xfail) |
| 4 | minimum impulse bit | 1.57 N s | 1.49 N s | -5.2 % | +/-10 % |
| sub-1 N (0.75 N) | minimum impulse bit | 0.752 N s | 0.739 N s | -1.7 % | +/-10 % |

The ordering holds (82 > 36 > 20 > 8 deg, case 1 unstable). Two targets are missed, and the
tests say so with strict xfails (they fail the day the numbers change):
- case 4 does not stay inside +/-3 deg over its last 20 s: after its first burn (3.1 s,
  7.6 deg) it coasts back at 0.22 deg/s, crosses the envelope between about 25 and 48 s and
  leaves it on the other side. With switching lines through the envelope's corners
  (eq. 3.10) a coast slower than the envelope height meets the upper line beyond theta_TE,
  at theta_TE + tau (omega_TE - omega), so no coasting limit cycle stays inside: the
  thesis' "held" must have been a slow drift inside at the end of its 60 s (a two-sided
  limit cycle of minimum pulses Delta spans 2 theta_TE + tau (2 omega_TE - Delta), about
  10 deg; the other readings of chapter 3 checked in docs/acs.md break cases 1-3 or the
  text);
- case 1's J: the thesis' 39 N s is 1.295 F t_min; its own burn profile (eq. 4.5 with
  Table 4.1) gives F (t_min + 2 zeta / w_n) = 1.109 F t_min, which we reproduce.
The five runs take about 60 s of CPU together on this shared 2-core machine (slow-marked).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from hybrid_sitl.engine.batch import run_batch
from hybrid_sitl.scenario import load_data

REPO = Path(__file__).resolve().parents[2]
CASES = ("case1", "case2", "case3", "case4", "sub1n")
DEVIATION_DEG = {"case1": 82.0, "case2": 42.0, "case3": 19.0, "case4": 9.0}
IMPULSE_BIT_N_S = {"case1": 39.0, "case2": 15.44, "case3": 7.50, "case4": 1.57,
                   "sub1n": 0.752}
ENVELOPE_DEG = 3.0

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def summaries() -> dict[str, dict]:
    """Each case's summary, run once for the module (``load_data`` resolves the scenario's
    thrust-curve path against the scenario file, as the CLI does)."""
    out = {}
    for case in CASES:
        name = f"usu_acs_{case}"
        out[case] = run_batch(load_data(REPO / "params" / f"{name}.yaml"),
                              scenario_name=name).summary
    return out


@pytest.mark.parametrize("case", sorted(DEVIATION_DEG))
def test_max_deviation_within_a_factor_of_1_5(summaries: dict, case: str) -> None:
    """Largest elevation or azimuth deviation within a factor 1.5 of the thesis' (82, 42,
    19, 9 deg; sections 6.1-6.4)."""
    ours, paper = summaries[case]["max_attitude_deviation_deg"], DEVIATION_DEG[case]
    assert paper / 1.5 <= ours <= paper * 1.5, (case, ours)


def test_ordering_and_case1_unstable(summaries: dict) -> None:
    """The deviation falls with the thrust (section 6.3: "a reduction of 56 percent from
    Case 2 and 77 percent from Case 1"), and case 1 never stabilises: its last 20 s stay far
    outside the envelope (6.1: "little stabilization occurred")."""
    dev = [summaries[c]["max_attitude_deviation_deg"] for c in ("case1", "case2", "case3",
                                                                  "case4")]
    assert dev == sorted(dev, reverse=True)
    assert summaries["case1"]["final_window_max_error_deg"] > 10 * ENVELOPE_DEG


@pytest.mark.xfail(strict=True, reason="case 4 drifts through the envelope: 6.3 deg in its "
                   "last 20 s (module docstring)")
def test_case4_holds_the_envelope_over_its_last_20_s(summaries: dict) -> None:
    """Section 6.4: "the ACS was successful at achieving the target envelope and was capable
    of stabilizing about it"; docs/validation.md: within +/-3 deg for the last 20 s."""
    assert summaries["case4"]["final_window_max_error_deg"] <= ENVELOPE_DEG


@pytest.mark.parametrize("case", [
    pytest.param(c, marks=pytest.mark.xfail(strict=True, reason="the thesis' 39 N s exceeds "
                                            "its own burn profile's 33 N s"))
    if c == "case1" else c for c in CASES])
def test_minimum_impulse_bit(summaries: dict, case: str) -> None:
    """J within 10 % of the thesis' (39, 15.44, 7.50, 1.57, 0.752 N s; 6.1.1-6.5): the
    per-burn draws of Table 4.1/4.2 spread it by about +/-2 %, and the thesis rounds the
    thrusts ("approximately 1.51 N")."""
    ours, paper = summaries[case]["min_impulse_bit_n_s"], IMPULSE_BIT_N_S[case]
    assert ours == pytest.approx(paper, rel=0.10), (case, ours)


def test_case4_burns_and_propellant(summaries: dict) -> None:
    """Case 4 burns pitch and yaw at once (6.4) and uses grams of propellant: at most the
    thrusters' flow (11.0 g/s at 31.9 N, times 1.51 / 31.9) over its burns' on-time."""
    s = summaries["case4"]
    assert s["acs_burns"] >= 2
    assert 0.0 < s["acs_propellant_used_kg"] < 0.0110 * 1.51 / 31.89 * 10.0
