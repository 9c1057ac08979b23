"""Bad input to the attitude-control scenarios: one line naming the file, the parameter and
what is allowed, exit code 2, nothing run (the CLI in-process, as tests/unit/core/
test_bad_input.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hybrid_sitl.cli import main

REPO = Path(__file__).resolve().parents[3]
# the case-4 scenario, its relative thrust-curve path made absolute (the copies live in tmp)
CASE4 = (REPO / "params" / "usu_acs_case4.yaml").read_text().replace(
    "file: data/", f"file: {REPO / 'params' / 'data'}/")
LAYOUT_Y = "      direction_y: [0.0, 0.0, -1.0, 1.0, 0.0, 0.0]"


def edit(old: str, new: str) -> str:
    assert old in CASE4, old
    return CASE4.replace(old, new, 1)


@pytest.mark.parametrize("text, must_contain", [
    (edit("time_constant_s: 2.5", "time_constant_s: 0.0"),
     "acs_controller.time_constant_s = 0.0: must be > 0 (the switching lines' slope"),
    (edit("time_constant_s: 2.5", "time_constant_s: -2.5"),
     "acs_controller.time_constant_s = -2.5: must be > 0"),
    (edit("angle_limit_deg: 3.0", "angle_limit_deg: 0.0"),
     "acs_controller.angle_limit_deg = 0.0: must be in (0, 90)"),
    (edit("torque_nm: 0.41148         # CASE: 1.51 N x 0.2725 m\n      inertia_kg_m2: 14.787",
          "torque_nm: -0.4\n      inertia_kg_m2: 14.787"),
     "acs_controller.pitch.torque_nm = -0.4: must be > 0 (one thruster's torque sets the "
     "envelope height"),
    (edit("min_activation_time_s: 1.0", "min_activation_time_s: 0.0005"),
     "acs_controller.min_activation_time_s = 0.0005: must be >= the control period "
     "1/control_rate_hz = 0.001 s"),
    (edit(LAYOUT_Y, "      direction_y: [0.0, 0.0, -2.0, 1.0, 0.0, 0.0]"),
     "vehicle.thrusters.direction_x[2] = (0.0, -2.0, 0.0): thrust direction of thruster 2 "
     "must be a unit vector (its length is 2)"),
    (edit("      count: 6 ", "      count: 4 "),
     "acs_controller.thruster_count = 6: must equal motor.acs.count (4) and the number of "
     "vehicle.thrusters (6)"),
    (edit("thruster_count: 6 ", "thruster_count: 8 "),
     "acs_controller.thruster_count = 8: must equal motor.acs.count (6) and the number of "
     "vehicle.thrusters (6)"),
    (edit("position_from_nose_m: [1.5726, 1.5726, 1.5726, 1.5726, 1.2476, 1.2476]",
          "position_from_nose_m: [1.5726, 1.5726, 1.5726, 1.5726, 1.2476]"),
     "vehicle.thrusters.position_y_m = (0.0, 0.0, -0.1524, -0.1524, -0.1524, -0.1524): must "
     "have one entry per thruster (5)"),
    (edit("      negative_thruster: 3", "      negative_thruster: 2"),
     "acs_controller.yaw.negative_thruster = 2: must differ from positive_thruster"),
    (edit("      negative_thruster: 3", "      negative_thruster: 7"),
     "acs_controller.yaw.negative_thruster = 7: must be a thruster index below thruster_count"),
    (edit("error_model: euler", "error_model: exact"),
     "acs_controller.error_model = 'exact': must be one of 'euler', 'small_angle'"),
    (edit("fluid_density_kg_m3: 947.53", "fluid_density_kg_m3: 47.53"),
     "vehicle.slosh.fluid_mass_kg = 43.73: would stand 12.61 m high in the 0.6502 m tank"),
])
def test_bad_acs_scenario_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture,
                                          monkeypatch: pytest.MonkeyPatch, text: str,
                                          must_contain: str) -> None:
    monkeypatch.chdir(REPO)            # the scenario's thrust-curve path is the repo's
    path = tmp_path / "acs.yaml"
    path.write_text(text)
    code = main(["run", str(path), "--engine", "batch", "--no-record", "--quiet"])
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert str(path) in lines[0] and must_contain in lines[0], lines[0]
    assert "Traceback" not in err
