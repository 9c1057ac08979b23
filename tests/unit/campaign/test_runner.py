"""One campaign run on its own (no Dask): the row of a good run, of an invalid sample and of
a run that raises; the summary's landing point."""

from __future__ import annotations

import pytest

from hybrid_sitl.campaign.paths import resolve
from hybrid_sitl.campaign.runner import RunSpec, figures, fly
from hybrid_sitl.engine.batch import run_batch
from hybrid_sitl.engine.record import Record
from hybrid_sitl.summary import summarize
from hybrid_sitl.topics import ENVIRONMENT, SIM_EVENTS


def _spec(toy, overrides: dict, scenario: dict | None = None, **kw) -> RunSpec:
    data = toy.data if scenario is None else scenario
    params = resolve(data, list(overrides))
    return RunSpec(run=3, seed=11, scenario=data, nodes=tuple(n for n in data if n not in (
        "/**", "sim_clock")), params=params, overrides=overrides, inputs=overrides, **kw)


def test_a_good_run_is_the_batch_summary_as_a_row(toy) -> None:
    row = fly(_spec(toy, {"vehicle.mass.dry_mass_kg": 14.0}, name="toy"))
    data = {**toy.data, "vehicle": {**toy.data["vehicle"],
                                    "mass": {**toy.data["vehicle"]["mass"], "dry_mass_kg": 14.0}}}
    direct = run_batch(data, seed=11).summary
    assert (row["run"], row["seed"], row["status"], row["error"]) == (3, 11, "ok", "")
    assert row["vehicle.mass.dry_mass_kg"] == 14.0
    for key in ("apogee_m", "max_q_pa", "touchdown_distance_m", "fc_apogee_estimate_m",
                "touchdown_east_m", "touchdown_north_m"):
        assert row[key] == direct[key]
    assert row["touchdown_east_m"] ** 2 + row["touchdown_north_m"] ** 2 == pytest.approx(
        row["touchdown_distance_m"] ** 2, rel=1e-6)
    assert row["events"].split()[-1].startswith("LANDED@")
    assert row["wall_s"] > 0.0


def test_an_invalid_sample_is_a_failed_row_naming_the_parameter(toy) -> None:
    row = fly(_spec(toy, {"vehicle.mass.dry_mass_kg": -2.0}))
    assert row["status"] == "failed" and row["seed"] == 11
    assert row["error"] == "invalid sample: vehicle.mass.dry_mass_kg = -2.0: must be > 0"
    assert "apogee_m" not in row


def test_a_run_that_raises_is_a_failed_row(toy) -> None:
    data = {**toy.data, "crasher": {"component_class": "campaign_toys:Crasher",
                                    "crash_at_s": 0.5}}
    row = fly(_spec(toy, {"crasher.crash_at_s": 0.5}, scenario=data))
    assert row["status"] == "failed"
    assert row["error"] == "RuntimeError: crasher: crashed at 0.50 s as asked"


def test_end_on_and_t_end_shorten_a_run(toy) -> None:
    row = fly(_spec(toy, {"vehicle.mass.dry_mass_kg": 15.0}, end_on=("APOGEE",)))
    assert row["end_reason"] == "event APOGEE" and row["touchdown_distance_m"] is None
    assert row["apogee_m"] > 20.0   # the vehicle's APOGEE event within the 1 s that follows
    assert row["apogee_time_s"] < row["sim_time_s"] < row["apogee_time_s"] + 1.01
    short = fly(_spec(toy, {"vehicle.mass.dry_mass_kg": 15.0}, t_end_s=1.0))
    assert short["sim_time_s"] == 1.0 and short["end_reason"] == "t_end"


def test_summary_carries_the_touchdown_point() -> None:
    env = {"altitude_agl_m": 0.0, "altitude_asl_m": 10.0, "dynamic_pressure_pa": 0.0,
           "mach": 0.0, "acceleration_east_m_s2": 0.0, "acceleration_north_m_s2": 0.0,
           "acceleration_up_m_s2": 0.0, "static_margin_cal": 2.0}
    recs = [Record(ENVIRONMENT, 0, env),
            Record(SIM_EVENTS, 5 * 10 ** 9, {"name": "TOUCHDOWN", "detail":
                   "t_s=5.0 altitude_m=0 speed_m_s=6.0 east_m=-30.5 north_m=40.0 "
                   "distance_m=50.3"})]
    s = summarize(recs)
    assert (s["touchdown_east_m"], s["touchdown_north_m"], s["touchdown_distance_m"]) == (
        -30.5, 40.0, 50.3)


def test_figures_keep_scalars_and_list_the_events() -> None:
    out = figures({"scenario": "x", "seed": 3, "apogee_m": 10.0, "wall_time_s": 1.0,
                   "parachute_deployments": [{"stage": 1}], "fc_final_phase": "LANDED",
                   "events": [{"name": "APOGEE", "time_s": 4.0}, {"name": "LANDED",
                                                                  "time_s": 9.5}]})
    assert out == {"apogee_m": 10.0, "fc_final_phase": "LANDED",
                   "events": "APOGEE@4.000 LANDED@9.500"}
