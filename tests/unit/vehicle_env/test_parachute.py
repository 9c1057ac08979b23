"""Parachute deployment, inflation and terminal speed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid_sitl.models.atmosphere import us76
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.parachute import Parachute, ParachuteParams, drag_force_n, terminal_speed


def test_drag_area_timeline() -> None:
    """Deploy at 10 s, lag 1 s, inflation 0.5 s: 0 until 11 s, half at 11.25 s, full at 11.5."""
    chute = Parachute(ParachuteParams(cd_s_m2=2.0, deploy_lag_s=1.0, inflation_time_s=0.5))
    assert chute.drag_area_m2(20.0) == 0.0
    chute.deploy(10.0)
    chute.deploy(15.0)          # ignored: the first command latches
    assert chute.deploy_time_s == 10.0
    assert chute.drag_area_m2(10.99) == 0.0
    assert chute.drag_area_m2(11.25) == pytest.approx(1.0)
    assert chute.drag_area_m2(11.5) == pytest.approx(2.0)
    assert chute.drag_area_m2(100.0) == pytest.approx(2.0)
    assert not chute.inflated(11.4) and chute.inflated(11.5)
    chute.reset()
    assert not chute.deployed and chute.drag_area_m2(100.0) == 0.0


def test_terminal_speed_stanford_main() -> None:
    """Stanford's main was sized for ~5 m/s: 8.0 kg, g = 9.80665, rho(1190 m) from US76
    = 1.0911 kg/m3 (table: 1.1117 at 1 km, 1.0581 at 1.5 km), CdS = 2 m g / (rho v^2) =
    5.752 m2 at 5 m/s; and back."""
    rho = us76(1190.0).density_kg_m3
    assert rho == pytest.approx(1.0911, abs=2e-4)
    cd_s = 2 * 8.0 * 9.80665 / (rho * 25.0)
    assert cd_s == pytest.approx(5.752, abs=2e-3)
    assert terminal_speed(8.0, 9.80665, rho, cd_s) == pytest.approx(5.0, rel=1e-12)


def test_descent_converges_to_terminal_speed() -> None:
    """Integrating m dv/dt = -m g + 1/2 rho CdS v^2 from rest reaches v_t within 1e-4."""
    m, g, rho, cd_s = 8.0, 9.80665, 1.2, 1.5
    v = np.zeros(3)
    dt = 1e-3
    for _ in range(20_000):
        v = v + dt * (np.array([0, 0, -g]) + drag_force_n(cd_s, rho, v) / m)
    assert -v[2] == pytest.approx(terminal_speed(m, g, rho, cd_s), rel=1e-4)
    assert math.isclose(v[0], 0.0) and math.isclose(v[1], 0.0)


@pytest.mark.parametrize(("kwargs", "param"), [
    ({"cd_s_m2": 0.0}, "cd_s_m2"),
    ({"cd_s_m2": -1.0}, "cd_s_m2"),
    ({"cd_s_m2": 1.0, "deploy_lag_s": -0.1}, "deploy_lag_s"),
    ({"cd_s_m2": 1.0, "inflation_time_s": -1.0}, "inflation_time_s"),
])
def test_bad_parachute(kwargs: dict, param: str) -> None:
    with pytest.raises(ParameterError) as err:
        ParachuteParams(**kwargs)
    assert err.value.param == param
