"""Monte Carlo campaigns on real Dask LocalClusters (loopback, worker processes) with the toy
flight: identical rows on 1 and 2 workers, failed runs reported without stopping the
campaign, resume, the tables, plots and report."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from hybrid_sitl import scenario as scenario_mod
from hybrid_sitl.campaign import dispersions, montecarlo
from hybrid_sitl.campaign.results import ellipse_axes, read_rows, spearman
from hybrid_sitl.campaign.sampling import sample
from hybrid_sitl.params import ScenarioError

HERE = Path(__file__).resolve().parent
TOY_DISPERSIONS = """
dispersions:
  vehicle.mass.dry_mass_kg: {distribution: normal, std: 1.0, bounds: [12, 18]}
  vehicle.rail.elevation_deg: {distribution: uniform, low: 80.0, high: 90.0}
  vehicle.rail.azimuth_deg: {distribution: uniform, low: 0.0, high: 360.0}
  vehicle.aero.drag_multiplier: {distribution: triangular, low: 0.8, high: 1.3}
  vehicle.wind.gust_intensity_m_s: {distribution: uniform, low: 0.0, high: 1.0}
wind:
  altitude_m: [0, 10, 50, 200]
  speed_m_s: {distribution: uniform, low: 0.0, high: 6.0}
  direction_deg: {distribution: uniform, low: 0.0, high: 360.0}
"""
FAILING_DISPERSIONS = """
dispersions:
  vehicle.mass.dry_mass_kg: {distribution: normal, std: 12.0}
  crasher.crash_at_s: {distribution: uniform, low: -6.0, high: 4.0}
"""


def _without_wall(rows: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]


@pytest.fixture(scope="module")
def schedulers():
    """Addresses of a 1-worker and a 2-worker LocalCluster (loopback), whose workers can
    import the test toys."""
    from dask.distributed import LocalCluster

    old = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (str(HERE), old) if p)
    try:
        kw = dict(threads_per_worker=1, processes=True, host="127.0.0.1",
                  dashboard_address="127.0.0.1:0", silence_logs=40)
        with LocalCluster(n_workers=1, **kw) as one, LocalCluster(n_workers=2, **kw) as two:
            yield {1: one.scheduler_address, 2: two.scheduler_address}
    finally:
        if old is None:
            os.environ.pop("PYTHONPATH", None)
        else:
            os.environ["PYTHONPATH"] = old


def _campaign(tmp: Path, scen, text: str, runs: int, seed: int = 3) -> montecarlo.Campaign:
    path = tmp / "disp.yaml"
    path.write_text(text)
    return montecarlo.Campaign(scen, dispersions.load(path, scen.data, scen.nodes), runs, seed)


@pytest.fixture(scope="module")
def reference(tmp_path_factory, toy, schedulers):
    """The 4-run toy campaign on 2 workers: (campaign, out dir, rows)."""
    tmp = tmp_path_factory.mktemp("mc_ref")
    c = _campaign(tmp, toy, TOY_DISPERSIONS, 4)
    rows = montecarlo.run(c, tmp / "out", scheduler=schedulers[2])
    return c, tmp / "out", rows


def test_one_and_two_workers_give_identical_rows(tmp_path: Path, toy, schedulers,
                                                 reference) -> None:
    c, _, rows2 = reference
    rows1 = montecarlo.run(c, tmp_path / "one", scheduler=schedulers[1])
    assert [r["run"] for r in rows2] == [0, 1, 2, 3]
    assert all(r["status"] == "ok" for r in rows2)
    assert _without_wall(rows1) == _without_wall(rows2)
    apogees = {r["apogee_m"] for r in rows2}
    assert len(apogees) == 4 and all(a > 10.0 for a in apogees)   # the samples do vary
    for r in rows2:   # the row's inputs are the run's sample
        assert {k: r[k] for k in c.dispersions.columns} == sample(c.dispersions, 3,
                                                                  r["run"]).inputs


def test_tables_plots_and_report(reference) -> None:
    import pyarrow.parquet as pq

    c, out, rows = reference
    header = (out / "results.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["run", "seed", "status", "error"]
    assert header[4:4 + len(c.dispersions.columns)] == list(c.dispersions.columns)
    for name in ("apogee_m", "max_q_pa", "touchdown_distance_m", "touchdown_east_m",
                 "touchdown_north_m", "events", "fc_apogee_estimate_m", "wall_s"):
        assert name in header
    table = pq.read_table(out / "results.parquet").to_pylist()
    assert [t["apogee_m"] for t in table] == [r["apogee_m"] for r in rows]
    for png in ("apogee", "landing", "loads", "sensitivity"):
        assert (out / f"{png}.png").stat().st_size > 10_000
    page = (out / "index.html").read_text()
    assert "Statistics of the successful runs" in page and "apogee_m" in page
    mean = np.mean([r["apogee_m"] for r in rows])
    assert f"{mean:.5g}" in page
    assert "Failed runs (0)" in page


def test_failed_runs_are_reported_and_the_campaign_goes_on(tmp_path: Path, toy_path,
                                                           schedulers, capsys) -> None:
    data = scenario_mod.load(toy_path).data
    data["crasher"] = {"component_class": "campaign_toys:Crasher"}
    path = tmp_path / "crashing.yaml"
    from hybrid_sitl.campaign.runner import write_scenario
    write_scenario(data, path)
    scen = scenario_mod.load(path)
    c = _campaign(tmp_path, scen, FAILING_DISPERSIONS, 6, seed=1)
    expect = []
    for i in range(6):
        s = sample(c.dispersions, 1, i).inputs
        expect.append("invalid" if s["vehicle.mass.dry_mass_kg"] <= 0.0
                      else "crash" if s["crasher.crash_at_s"] >= 0.0 else "ok")
    assert {"invalid", "crash", "ok"} <= set(expect)   # seed 1 gives all three kinds
    rows = montecarlo.run(c, tmp_path / "out", scheduler=schedulers[2])
    err = capsys.readouterr().err
    for row, kind in zip(rows, expect, strict=True):
        if kind == "ok":
            assert row["status"] == "ok" and row["apogee_m"] > 0.0
            continue
        assert row["status"] == "failed"
        assert f"run {row['run']} (seed {row['seed']}) failed: {row['error']}" in err
        failed = tmp_path / "out" / "failed" / f"run_{row['run']:05d}.yaml"
        if kind == "invalid":
            assert row["error"].startswith("invalid sample: vehicle.mass.dry_mass_kg = -")
            with pytest.raises(ScenarioError, match="vehicle.mass.dry_mass_kg = -"):
                scenario_mod.load(failed)     # the saved sample reproduces the refusal
        else:
            assert row["error"].startswith("RuntimeError: crasher: crashed at")
            assert scenario_mod.load(failed).run.seed == row["seed"]
    page = (tmp_path / "out" / "index.html").read_text()
    assert f"Failed runs ({6 - expect.count('ok')})" in page


def test_resume_keeps_finished_runs_and_flies_the_rest(tmp_path: Path, toy, schedulers,
                                                       reference) -> None:
    _, _, full = reference
    c2 = _campaign(tmp_path, toy, TOY_DISPERSIONS, 2)
    montecarlo.run(c2, tmp_path / "out", scheduler=schedulers[2])
    log = tmp_path / "out" / "runs.jsonl"
    first = log.read_text()
    with log.open("a") as f:          # a run killed while its line was being written
        f.write('{"run": 2, "seed": 1, "sta')
    with pytest.raises(ScenarioError, match="holds a campaign already"):
        montecarlo.run(c2, tmp_path / "out", scheduler=schedulers[2])
    other = montecarlo.Campaign(toy, c2.dispersions, 4, seed=4)
    with pytest.raises(ScenarioError, match="another seed"):
        montecarlo.run(other, tmp_path / "out", scheduler=schedulers[2], resume=True)
    c4 = montecarlo.Campaign(toy, c2.dispersions, 4, seed=3)
    rows = montecarlo.run(c4, tmp_path / "out", scheduler=schedulers[2], resume=True)
    assert log.read_text().startswith(first)
    assert len(read_rows(log)) == 4
    assert _without_wall(rows) == _without_wall(full)


def test_sensitivity_and_ellipse_statistics() -> None:
    """Spearman's rho of a monotone but nonlinear dependence is 1 (-1 falling); the
    covariance ellipse of a rotated normal cloud has its sigmas and its axis."""
    rng = np.random.default_rng(0)
    x = rng.uniform(0, 1, 300)
    noise = rng.uniform(0, 1, 300)
    rows = [{"status": "ok", "x": a, "n": b, "apogee_m": np.exp(3 * a), "touchdown_distance_m":
             -a ** 3} for a, b in zip(x, noise, strict=True)]
    rho = spearman(rows, ["x", "n"], ["apogee_m", "touchdown_distance_m"])
    assert rho["x"]["apogee_m"] == pytest.approx(1.0)
    assert rho["x"]["touchdown_distance_m"] == pytest.approx(-1.0)
    assert abs(rho["n"]["apogee_m"]) < 0.2
    angle = np.radians(30.0)
    pts = rng.normal(size=(20000, 2)) * [50.0, 10.0]
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    pts = pts @ rot.T + [100.0, -40.0]
    centre, semi, vectors = ellipse_axes(pts[:, 0], pts[:, 1])
    np.testing.assert_allclose(centre, [100.0, -40.0], atol=1.5)
    np.testing.assert_allclose(semi, [10.0, 50.0], rtol=0.03)
    assert abs(abs(vectors[:, 1] @ [np.cos(angle), np.sin(angle)]) - 1.0) < 1e-3


def test_manifest_records_the_campaign(reference) -> None:
    c, out, _ = reference
    manifest = json.loads((out / "campaign.json").read_text())
    assert manifest["seed"] == 3 and manifest["runs"] == 4 and manifest["engine"] == "batch"
    assert manifest["inputs"] == list(c.dispersions.columns)
