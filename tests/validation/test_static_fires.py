"""Coupled static fires: feed + motor + flight computer in the batch engine (docs/validation.md).

Both scenarios (``params/phoenix_1a_static_fire.yaml``, ``params/ssrp_phase2_static_fire.yaml``)
run the full ignition sequence on a test stand (igniter at 2.0 s, main valve 0.3 s later,
valve closed by the flight computer when the chamber pressure falls below 10 % of its
peak), once with each tank model. Times are measured from the valve-opening event (the
papers' time zero). Paper value / ours (ideal tank, real tank) / difference / tolerance,
5 ms bus, seed 0. The motor integrates the injector against its own chamber pressure
(issue 10); the figures do not depend on the bus step (tests/validation/test_bus_step.py).

PV-1 (HRPC section 4, hot-fire test). Injector sized as designed (Cd 0.8, 6.5 bar feed
loss, 1.556 kg/s into 36.8 bar: HRPC's "designed/calculated" values) and run as tested
(Cd 0.6, 10 bar: HRPC's inputs v and vi); see the scenario header. It delivers about
1.25 kg/s at full tank.
- peak thrust 3156.9 N / 2955 N, 2954 N / -6.4 %, -6.4 % / +/-10 %: pass (at the start of
  the burn, 0.17 s after valve opening, where the tank pressure is highest).
- peak chamber pressure 36.8 bar / 29.8 bar, 29.8 bar / -19.1 % / +/-15 %: FAIL (xfail,
  strict). The test's own figures disagree with our nozzle: F / (Pc A_t) = 3156.9 N /
  (36.8 bar x 6.975e-4 m2) = 1.23, our CEA CF (eps 5.99, lambda 0.985, 1 atm) is 1.42-1.47,
  so thrust and chamber pressure can be met together only if Pc lands in 31.3-33.6 bar.
  Sized to reproduce 36.8 bar instead (Cd 0.6 / 10 bar, 1.556 kg/s, 18.2 bar drop, the feed
  engineer's scratch, 8.0 mm instead of our 6.6 mm orifice), the tanks give a 36.7 bar
  peak and 3757 N (+19 %) at the start of the burn, 34.7 bar and 3522 N 2.2 s after valve
  opening (real tank), depletion at 11.3 s (real) / 12.8 s (ideal): pressure and liquid
  phase right, thrust 12-19 % high. HRPC's own model also under-predicted the chamber
  pressure (docs/validation.md).
- liquid depletion ~10 s / 15.5 s, 13.7 s / +5.5 s, +3.7 s / 9-14 s: the real-fluid tank
  passes, the ideal-gas tank fails (xfail, strict): its Perry-property ullage holds 2.2 kg
  less vapour (1.77 vs 3.95 kg), so 2.2 kg more liquid at the same flow, HRPC's "prolonged
  liquid-phase" limitation of the ideal-gas blowdown. The real tank is the closer one.

SSRP phase 2 (HRPC section 3.3; injector fully given, load assumed 20 kg at 293.15 K):
- peak thrust > 5000 N (Karabeyoglu 5000 N) / 4774 N, 4693 N / -4.5 %, -6.1 % /
  4500-6500 N: pass. Below the paper's "above 5000 N": the 5725 / 5667 N we had before were
  the feed-motor coupling ringing after ignition (flow and chamber pressure one bus step
  late each way); the peak is now the start of the burn.
- liquid depletion 11.2 s (Karabeyoglu) / 12.4 s, 12.6 s / +1.2 s, +1.4 s / 10-15 s: pass
  (HRPC 13.8 s).

Conservation on every coupled run: N2O + helium loaded = in the tank + expelled, at every
/feed/state message, to 1e-6 relative (max error measured: 1e-14 relative), and the tank
has expelled at step k + 1 exactly what the motor reported drawing at step k, to 1e-9 of
the load (measured below 1e-15).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.batch import BatchResult, run_batch
from hybrid_sitl.io.validation_plots import PaperPoint, PlotMarks, RunSeries, plot_static_fire
from hybrid_sitl.params import ScenarioError
from hybrid_sitl.validation import (
    CASES,
    Check,
    case_scenario,
    evaluate,
    format_table,
    measures,
    run_validation,
)

PV1 = "phoenix_1a_static_fire"
SSRP = "ssrp_phase2_static_fire"
MODES = ("ideal", "real")


@functools.cache
def _batch(case: str, mode: str) -> BatchResult:
    return run_batch(case_scenario(CASES[case], mode), scenario_name=case)


def _m(case: str, mode: str) -> dict[str, float]:
    return measures(_batch(case, mode).summary, "VALVE_OPENED")


# ------------------------------------------------------------------ fast: runner logic
def test_measures_shift_times_to_the_valve_opening() -> None:
    """``_from_t0_s`` = summary time - time of the named event; burn time is a duration."""
    summary = {"peak_thrust_time_s": 4.5, "liquid_depletion_time_s": 14.0,
               "burn_time_s": 11.0, "peak_thrust_n": 3000.0, "scenario": "x",
               "events": [{"name": "ARMED", "time_s": 1.0},
                          {"name": "VALVE_OPENED", "time_s": 2.3}]}
    m = measures(summary, "VALVE_OPENED")
    assert m["t0_s"] == 2.3
    assert m["peak_thrust_from_t0_s"] == pytest.approx(2.2)
    assert m["liquid_depletion_from_t0_s"] == pytest.approx(11.7)
    assert "burn_from_t0_s" not in m and m["burn_time_s"] == 11.0
    assert math.isnan(measures(summary, "NO_SUCH_EVENT")["liquid_depletion_from_t0_s"])


def test_checks_pass_fail_and_table() -> None:
    """A relative check passes inside its band only; NaN fails; the table shows paper, ours,
    difference (absolute and %) and the verdict."""
    c = Check.relative("peak thrust", "f", 3156.9, 0.10, "N")
    assert (c.low, c.high) == pytest.approx((2841.21, 3472.59))
    res = evaluate([c, Check.between("depletion", "t", 9.0, 14.0, 10.0, "s")],
                   {"f": 3473.0, "t": math.nan})
    assert [r.passed for r in res] == [False, False]
    assert evaluate([c], {"f": 2841.3})[0].passed
    assert res[0].difference == pytest.approx(316.1)

    class _Run:
        case, label, checks = PV1, "real", res
    table = format_table([_Run()])
    assert "+316.1 N (+10.0 %)" in table and table.count("FAIL") == 2
    assert "3157 N" in table and "9..14 s" in table


def test_plot_writes_a_png(tmp_path) -> None:
    """Three panels from synthetic runs: a non-trivial PNG file (> 10 kB)."""
    t = np.linspace(0.0, 10.0, 201)
    runs = [RunSeries(lab, t, 3000.0 * np.exp(-t / k), 30e5 * np.exp(-t / k),
                      65e5 - 1e5 * t) for lab, k in (("ideal", 20.0), ("real", 15.0))]
    path = plot_static_fire(tmp_path / "x.png", "synthetic", runs,
                            PlotMarks(points=(PaperPoint("thrust", 2.2, 3156.9, "test"),)))
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 10_000


def test_unknown_case_is_bad_input(tmp_path) -> None:
    """An unknown case name is a ScenarioError naming the known cases (CLI: exit 2)."""
    with pytest.raises(ScenarioError, match="known: phoenix_1a_static_fire"):
        run_validation(["no_such_case"], tmp_path)


def test_registry_scenarios_load_and_validate() -> None:
    """Every registered scenario parses and passes the full parameter validation; the static
    fires run at 5 ms and end on the flight computer's STATIC_FIRE_COMPLETE."""
    from hybrid_sitl.scenario import load
    static_fires = [c for c in CASES.values() if c.figure == "static_fire"]
    assert len(static_fires) == 2
    for case in CASES.values():
        sc = load(case.scenario)
        assert sc.nodes, case.name
        if case in static_fires:
            assert sc.run.step_s == 0.005 and "flight_computer" in sc.nodes
            assert "STATIC_FIRE_COMPLETE" in sc.clock.end_on_events


# ------------------------------------------------------------------ slow: coupled runs
@pytest.mark.slow
@pytest.mark.parametrize("mode", MODES)
def test_pv1_peak_thrust(mode: str) -> None:
    """PV-1 peak thrust 3156.9 N within 10 % (ours 2955 N ideal, 2954 N real, -6.4 %)."""
    assert _m(PV1, mode)["peak_thrust_n"] == pytest.approx(3156.9, rel=0.10)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="as-designed injector run as tested gives 29.8 bar "
                   "(-19.1 %); the test's CF 1.23 vs our 1.42 (see module docstring)")
@pytest.mark.parametrize("mode", MODES)
def test_pv1_peak_chamber_pressure(mode: str) -> None:
    """PV-1 peak chamber pressure 36.8 bar within 15 % (ours 29.8 bar: known failure)."""
    assert _m(PV1, mode)["peak_chamber_pressure_pa"] == pytest.approx(36.8e5, rel=0.15)


@pytest.mark.slow
@pytest.mark.parametrize("mode", MODES)
def test_pv1_under_predicts_chamber_pressure_like_hrpc(mode: str) -> None:
    """What we claim instead: below the test (as HRPC was), by less than 25 % (ours -19.1 %),
    with the thrust coefficient at the peak 1.40-1.50 (ours 1.42), not the test's 1.23."""
    m = _m(PV1, mode)
    assert 0.75 * 36.8e5 < m["peak_chamber_pressure_pa"] < 36.8e5
    cf = m["peak_thrust_n"] / (m["peak_chamber_pressure_pa"] * math.pi / 4 * 0.0298 ** 2)
    assert 1.40 < cf < 1.50


@pytest.mark.slow
@pytest.mark.parametrize("mode", [
    pytest.param("ideal", marks=pytest.mark.xfail(
        strict=True, reason="ideal-gas tank holds 2.2 kg more liquid: 15.5 s > 14 s")),
    "real"])
def test_pv1_liquid_depletion(mode: str) -> None:
    """PV-1 liquid depletion 9-14 s after valve opening (test ~10 s; ours real 13.7 s,
    ideal 15.5 s: known failure of the ideal-gas tank)."""
    assert 9.0 <= _m(PV1, mode)["liquid_depletion_from_t0_s"] <= 14.0


@pytest.mark.slow
def test_pv1_real_tank_is_closer_to_the_test() -> None:
    """docs/validation.md asks which tank model gets closer to the test's ~10 s: the real-fluid
    one (13.7 s vs 15.5 s), by more than 1 s."""
    real = _m(PV1, "real")["liquid_depletion_from_t0_s"]
    ideal = _m(PV1, "ideal")["liquid_depletion_from_t0_s"]
    assert abs(real - 10.0) < abs(ideal - 10.0) - 1.0


@pytest.mark.slow
@pytest.mark.parametrize("mode", MODES)
def test_ssrp_peak_thrust(mode: str) -> None:
    """SSRP peak thrust 4500-6500 N (reported > 5000 N; ours 4774 N ideal, 4693 N real)."""
    assert 4500.0 <= _m(SSRP, mode)["peak_thrust_n"] <= 6500.0


@pytest.mark.slow
@pytest.mark.parametrize("mode", MODES)
def test_ssrp_liquid_depletion(mode: str) -> None:
    """SSRP liquid depletion 10-15 s (Karabeyoglu 11.2 s, HRPC 13.8 s; ours 12.4 s ideal,
    12.6 s real)."""
    assert 10.0 <= _m(SSRP, mode)["liquid_depletion_from_t0_s"] <= 15.0


@pytest.mark.slow
@pytest.mark.parametrize("case", [PV1, SSRP])
@pytest.mark.parametrize("mode", MODES)
def test_mass_conservation_on_the_coupled_run(case: str, mode: str) -> None:
    """N2O + helium loaded = liquid + vapour + helium in the tank + expelled, at every
    /feed/state, to 1e-6 relative; the tank has expelled at step k + 1 what the motor drew
    by step k, to 1e-9 of the load; the run burns through its liquid (phase changes) and
    expels most of the load (> 80 %)."""
    res = _batch(case, mode)
    feed = [r.msg for r in res.records if r.topic == topics.FEED_STATE]
    motor = [r.msg for r in res.records if r.topic == topics.MOTOR_STATE]
    loaded = feed[0]["n2o_loaded_kg"] + feed[0]["helium_loaded_kg"]
    worst = max(abs(m["liquid_mass_kg"] + m["vapour_mass_kg"] + m["helium_mass_kg"]
                    + m["n2o_expelled_kg"] + m["helium_expelled_kg"] - loaded) for m in feed)
    assert worst <= 1e-6 * loaded
    drawn = max(abs(f["n2o_expelled_kg"] - m["oxidiser_drawn_kg"])
                + abs(f["helium_expelled_kg"] - m["helium_drawn_kg"])
                for f, m in zip(feed[1:], motor[:-1], strict=True))
    assert drawn <= 1e-9 * loaded
    assert feed[-1]["phase"] != 1
    assert res.summary["oxidiser_expelled_kg"] > 0.8 * feed[0]["n2o_loaded_kg"]
    assert res.summary["end_reason"] == "event STATIC_FIRE_COMPLETE"
