"""``hybrid-sitl acs-study`` end to end on short runs: the sweeps' points, the fit, the
estimate comparison, the JSON and the figures (hybrid_sitl/acs_study.py)."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest

from hybrid_sitl.acs_study import estimate_variant, point_scenario, run_study
from hybrid_sitl.cli import main
from hybrid_sitl.params import load_yaml

REPO = Path(__file__).resolve().parents[3]
CASE4 = load_yaml(REPO / "params" / "usu_acs_case4.yaml")


def test_point_and_estimate_scenarios() -> None:
    """A point scales the motor's thrust and the controller's torques with F and sets t_min;
    the estimate variant adds the IMU and the stage estimator and switches the source."""
    sc = point_scenario(CASE4, 15.06, 0.25)
    assert sc["motor"]["acs"]["thruster"]["thrust_scale"] == pytest.approx(15.06 / 31.891)
    assert sc["acs_controller"]["pitch"]["torque_nm"] == pytest.approx(15.06 * 0.2725)
    assert sc["acs_controller"]["min_activation_time_s"] == 0.25
    assert CASE4["acs_controller"]["min_activation_time_s"] == 1.0      # base untouched
    est = estimate_variant(CASE4)
    assert est["acs_controller"]["attitude_source"] == "estimate"
    assert est["flight_computer"]["estimator"]["initial_attitude_wxyz"] == pytest.approx(
        [1.0, 0.0, 0.0, 0.0], abs=1e-15)                                  # level, east


@pytest.mark.slow
def test_short_study(tmp_path: Path) -> None:
    """Two thrusts and one t_min for 8 s: J = F (t_min + 2 zeta / w_n) within the per-burn
    spread (3 %), a larger J gives a larger angle, files written."""
    out = io.StringIO()
    res = run_study(tmp_path, thrusts_n=(1.51, 7.53), bits_n_s=(1.57,), t_end_s=8.0,
                    stream=out, progress=lambda line: None)
    assert [p.sweep for p in res.points] == ["thrust", "thrust", "mtat"]
    for p in res.points:
        tail = p.thrust_n * 2.0 * 1.25 / 500.0
        assert p.min_impulse_bit_n_s == pytest.approx(p.nominal_bit_n_s + tail, rel=0.03)
    assert res.points[1].limit_cycle_angle_deg > res.points[0].limit_cycle_angle_deg
    assert res.slope_deg_per_n_s > 0.0
    assert set(res.estimate) == {"truth", "estimate"}
    assert res.estimate["estimate"]["estimate_error_max_deg"] > 0.0
    doc = json.loads((tmp_path / "acs_study.json").read_text())
    assert len(doc["points"]) == 3 and "slope_deg_per_n_s" in doc["fit"]
    for name in ("acs_impulse_bit.png", "acs_phase_plane.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    assert "limit-cycle angle =" in out.getvalue()


def test_bad_sweep_values_exit_2(capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["acs-study", "--thrusts", "1.5,-2"])
    assert exc.value.code == 2
    assert "expected positive numbers" in capsys.readouterr().err
