"""Dispersion files: parameter paths checked against the scenario, refusals in one line
(the CLI's exit 2 before anything runs), the per-run wind profile, and the shipped files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hybrid_sitl import scenario as scenario_mod
from hybrid_sitl.campaign import dispersions
from hybrid_sitl.campaign.paths import apply, resolve
from hybrid_sitl.cli import main
from hybrid_sitl.params import ScenarioError

REPO = Path(__file__).resolve().parents[3]


def _file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "disp.yaml"
    path.write_text(text)
    return path


def test_paths_resolve_to_the_scenario_value_or_the_default(toy) -> None:
    p = resolve(toy.data, ["vehicle.mass.dry_mass_kg", "vehicle.wind.gust_intensity_m_s",
                           "vehicle.aero.cd_power_off[2]", "vehicle.rail.elevation_deg"])
    assert p["vehicle.mass.dry_mass_kg"].nominal == 15.0            # from the file
    assert p["vehicle.wind.gust_intensity_m_s"].nominal == 0.0      # the dataclass default
    assert p["vehicle.aero.cd_power_off[2]"].nominal == 0.55
    data = apply(toy.data, p, {"vehicle.aero.cd_power_off[2]": 0.6,
                               "vehicle.wind.gust_intensity_m_s": 1.5})
    assert data["vehicle"]["aero"]["cd_power_off"] == [0.45, 0.47, 0.6, 0.7, 0.5]
    assert data["vehicle"]["wind"] == {"gust_intensity_m_s": 1.5}
    assert toy.data["vehicle"]["aero"]["cd_power_off"][2] == 0.55   # the original untouched
    assert "wind" not in toy.data["vehicle"]


@pytest.mark.parametrize(("path", "message"), [
    ("vehicle.mass.dry_mass", "no parameter 'dry_mass' in vehicle.mass (known: "),
    ("oxidiser_feed.tank.n2o_mass_kg", "the scenario runs no node 'oxidiser_feed'"),
    ("vehicle.main.cd_s_m2", "vehicle.main is not set in the scenario"),
    ("vehicle.mode", "is not a number"),
    ("vehicle.aero.cd_power_off[9]", "index 9 outside the list of 5 entries"),
    ("vehicle", "a parameter path is node.parameter"),
])
def test_unknown_parameters_are_refused(toy, path: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message.replace("(", r"\(").replace("[", r"\[")):
        resolve(toy.data, [path])


def test_a_dispersion_file_is_checked_against_the_scenario(tmp_path: Path, toy) -> None:
    path = _file(tmp_path, """
dispersions:
  vehicle.mass.dry_mass_kg: {distribution: normal, std: 0.3}
  vehicle.rail.elevation_deg: {distribution: uniform, low: 84.0, high: 86.0}
wind:
  altitude_m: [0, 10, 100, 1000]
  speed_m_s: {distribution: uniform, low: 2.0, high: 4.0}
  direction_deg: 270.0
""")
    d = dispersions.load(path, toy.data, toy.nodes)
    assert d.columns == ("vehicle.mass.dry_mass_kg", "vehicle.rail.elevation_deg",
                         "wind.speed_m_s")
    param, dist = d.params["vehicle.mass.dry_mass_kg"]
    assert (param.nominal, dist.kind, dist.shape) == (15.0, "normal", (15.0, 0.3))


@pytest.mark.parametrize(("text", "message"), [
    ("dispersions:\n  vehicle.mass.dry_mas_kg: {distribution: normal, std: 1}\n",
     "disp.yaml: vehicle.mass.dry_mas_kg: no parameter 'dry_mas_kg'"),
    ("dispersions:\n  vehicle.mass.dry_mass_kg: {distribution: normal, std: 1, "
     "bounds: [16, 20]}\n", "disp.yaml: vehicle.mass.dry_mass_kg: bounds [16, 20] exclude "
     "the mean 15"),
    ("dispersions:\n  vehicle.mass.dry_mass_kg: 3.0\n", "must be a mapping"),
    ("dispersion:\n  vehicle.mass.dry_mass_kg: {distribution: normal, std: 1}\n",
     "unknown section 'dispersion'"),
    ("dispersions: {}\n", "no dispersions"),
    ("dispersions: [\n", "not valid YAML"),
    ("dispersions:\n  vehicle.wind.speed_m_s[0]: {distribution: normal, mean: 1, std: 1}\n"
     "wind:\n  altitude_m: [0, 10]\n  speed_m_s: 3.0\n  direction_deg: 0.0\n",
     "set by the 'wind' profile"),
    ("wind:\n  altitude_m: [5, 10]\n  speed_m_s: 3.0\n  direction_deg: 0.0\n",
     "wind: altitude_m = [5, 10]: must be a strictly increasing list"),
    ("wind:\n  altitude_m: [0, 10]\n  speed_m_s: {distribution: normal, mean: 3, std: 2}\n"
     "  direction_deg: 0.0\n", "wind: speed_m_s: can be negative"),
    ("wind:\n  profiles:\n  - {altitude_m: [0, 100], speed_m_s: [1, -2], direction_deg: [0, 0]}\n",
     "wind: profiles[0].speed_m_s"),
])
def test_refused_in_one_line(tmp_path: Path, toy, text: str, message: str) -> None:
    with pytest.raises(ScenarioError) as err:
        dispersions.load(_file(tmp_path, text), toy.data, toy.nodes)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def test_cli_refuses_before_anything_runs(tmp_path: Path, toy_path: Path, capsys) -> None:
    """Exit 2 with one line; no output directory is created."""
    path = _file(tmp_path, "dispersions:\n  vehicle.mass.nope: {distribution: normal, std: 1}\n")
    out = tmp_path / "never"
    code = main(["montecarlo", str(toy_path), "--dispersions", str(path), "--runs", "3",
                 "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert err[-1].startswith("hybrid-sitl: ") and "vehicle.mass.nope" in err[-1]
    assert len(err) == 1 and not out.exists()


def test_power_law_wind_profile(tmp_path: Path, toy) -> None:
    """speed(z) = v_ref (min(z, top) / z_ref)^alpha, direction veering linearly with z."""
    path = _file(tmp_path, """
wind:
  altitude_m: [0, 10, 100, 400, 1000]
  reference_altitude_m: 10.0
  boundary_layer_top_m: 400.0
  speed_m_s: 5.0
  direction_deg: 350.0
  shear_exponent: 0.2
  veer_deg_per_km: 20.0
""")
    d = dispersions.load(path, toy.data, toy.nodes)
    columns, lists = d.wind.profile({})
    assert columns == {}
    z = np.array([0.0, 10.0, 100.0, 400.0, 1000.0])
    expect = 5.0 * (np.minimum(z, 400.0) / 10.0) ** 0.2
    np.testing.assert_allclose(lists["speed_m_s"], expect, rtol=1e-12)
    np.testing.assert_allclose(lists["direction_deg"],
                               np.mod(350.0 + 20.0 * (z - 10.0) / 1000.0, 360.0), rtol=1e-12)
    assert lists["direction_deg"][-1] == pytest.approx(9.8)   # veered through north


def test_measured_profiles_are_drawn_whole(tmp_path: Path, toy) -> None:
    path = _file(tmp_path, """
wind:
  profiles:
  - {altitude_m: [0, 100], speed_m_s: [1, 2], direction_deg: [0, 10]}
  - {altitude_m: [0, 500], speed_m_s: [3, 6], direction_deg: [90, 120]}
""")
    d = dispersions.load(path, toy.data, toy.nodes)
    assert d.columns == ("wind.profile",)
    assert d.wind.profile({"profile": 0.2}) == (
        {"wind.profile": 0.0},
        {"altitude_m": [0.0, 100.0], "speed_m_s": [1.0, 2.0], "direction_deg": [0.0, 10.0]})
    assert d.wind.profile({"profile": 0.7})[1]["speed_m_s"] == [3.0, 6.0]


@pytest.mark.parametrize(("scenario", "disp", "count", "corner"), [
    ("stanford_3in_flight.yaml", "stanford_3in.yaml", 14,
     {"oxidiser_feed.tank.n2o_mass_kg": 1.75, "oxidiser_feed.tank.temperature_k": 303.15}),
    ("phoenix_1a_flight.yaml", "phoenix_1a.yaml", 15,
     {"oxidiser_feed.tank.n2o_mass_kg": 21.6, "oxidiser_feed.fill_pressure_pa": 7.0e6}),
])
def test_shipped_dispersion_files_load(scenario: str, disp: str, count: int,
                                       corner: dict) -> None:
    """The shipped files name real parameters of their scenarios; 200 samples of the
    vehicle and motor pass the parameter checks, and the tank at the bounds' worst corner
    (most oxidiser, warmest fill) is not overfilled, so no sample is."""
    from hybrid_sitl.campaign.sampling import sample
    from hybrid_sitl.components.registry import component_class
    from hybrid_sitl.engine.batch import build_components, build_run
    from hybrid_sitl.params import build

    scen = scenario_mod.load(REPO / "params" / scenario)
    d = dispersions.load(REPO / "params" / "dispersions" / disp, scen.data, scen.nodes)
    assert len(d.columns) == count
    run, _ = build_run(scen.data)
    for i in range(200):
        data = apply(scen.data, d.paths, sample(d, 7, i).overrides)
        for node in ("vehicle", "motor"):
            build(component_class(node).Params, {**data[node], "step_s": run.step_s})
    for name, value in corner.items():
        dist = d.params[name][1]
        assert (dist.lo, dist.hi)[1] == value
    build_components(apply(scen.data, d.paths, corner), ("oxidiser_feed",), run)
