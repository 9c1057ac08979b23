"""Physically impossible scenarios are refused before anything runs: one line naming the
file, the node, the parameter and the allowed range; exit code 2 (CLI in-process)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hybrid_sitl.cli import main

REPO = Path(__file__).resolve().parents[3]
STATIC = (REPO / "params/phoenix_1a_static_fire.yaml").read_text()


def edit(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


def refused(tmp_path: Path, capsys: pytest.CaptureFixture, text: str) -> tuple[Path, str]:
    """Run ``text`` as a scenario file in the batch engine: it must stop with exit 2 and one
    line on stderr, no traceback. Returns (the file, that line)."""
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    code = main(["run", str(path), "--engine", "batch", "--no-record"])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    return path, err


CASES = [
    # overfilled tank: 40 kg of N2O at 298 K does not fit in 43 L (liquid alone 53 L)
    ("n2o_mass_kg: 20.8", "n2o_mass_kg: 40.0\n      # no fill pressure", "oxidiser_feed.tank"),
    # fill temperature above the N2O critical point (309.52 K)
    ("fill_pressure_pa: 6.5e+6", "fill_pressure_pa: 0.0", None),
    ("volume_m3: 0.043", "volume_m3: -0.043", "oxidiser_feed.tank.volume_m3"),
    ("port_diameter_m: 0.05", "port_diameter_m: 0.2", "motor.grain"),
    ("throat_diameter_m: 0.0298", "throat_diameter_m: 0.0", "motor.nozzle.throat_diameter_m"),
    ("length_m: 0.4 ", "length_m: -0.4 ", "motor.grain.length_m"),
    ("valve_delay_s: 0.3", "valve_delay_s: -0.3", "flight_computer.ignition.valve_delay_s"),
    ("chamber_pressure_threshold_pa: 5.0e+5", "chamber_pressure_threshold_pa: -5.0e+5",
     "flight_computer.ignition.chamber_pressure_threshold_pa"),
]


@pytest.mark.parametrize("old, new, param", CASES)
def test_impossible_plant_refused(tmp_path: Path, capsys: pytest.CaptureFixture, old: str,
                                  new: str, param: str | None) -> None:
    text = edit(STATIC, old, new)
    if param is None:   # the fill temperature case: no fill pressure, tank at 315 K
        text = edit(text, "temperature_k: 298.0", "temperature_k: 315.0")
        param = "oxidiser_feed.tank.temperature_k"
    if "# no fill pressure" in text:   # the temperature is then the one given (298 K)
        text = edit(text, "fill_pressure_pa: 6.5e+6", "fill_pressure_pa: 0.0")
    path, err = refused(tmp_path, capsys, text)
    assert err.startswith(f"hybrid-sitl: {path}: {param}"), err


@pytest.mark.parametrize("row", ["1.0,inf", "nan,900"])
def test_non_finite_thrust_curve_refused(tmp_path: Path, capsys: pytest.CaptureFixture,
                                         row: str) -> None:
    """A thrust curve with an infinite thrust or a NaN time: one line naming the curve's
    parameter, its file and the line; exit 2."""
    curve = tmp_path / "curve.csv"
    curve.write_text(f"time_s,thrust_n\n0.0,0.0\n{row}\n2.0,0.0\n")
    text = edit(STATIC, "    mode: chamber\n",
                f"    mode: thrust_curve\n    thrust_curve:\n      file: {curve}\n"
                "      propellant_mass_kg: 1.0\n")
    path, err = refused(tmp_path, capsys, text)
    assert err.startswith(f"hybrid-sitl: {path}: "), err
    assert "thrust_curve.file" in err and str(curve) in err
    assert "line 3: time and thrust must be finite numbers" in err
