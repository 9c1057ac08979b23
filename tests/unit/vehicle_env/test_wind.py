"""Wind profile direction convention and seeded, call-pattern-independent gusts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.wind import WindModel, WindParams


def test_direction_is_where_it_blows_from() -> None:
    """10 m/s from the north (0 deg) blows toward -y (south); from the east toward -x."""
    north = WindModel(WindParams(speed_m_s=(10.0,), direction_deg=(0.0,)),
                      np.random.default_rng(0))
    np.testing.assert_allclose(north.velocity_enu(0.0, 100.0), [0.0, -10.0, 0.0], atol=1e-12)
    east = WindModel(WindParams(speed_m_s=(10.0,), direction_deg=(90.0,)),
                     np.random.default_rng(0))
    np.testing.assert_allclose(east.velocity_enu(5.0, 0.0), [-10.0, 0.0, 0.0], atol=1e-12)


def test_profile_interpolates_components() -> None:
    """0 m: 4 m/s from 270 (toward +x); 1000 m: 8 m/s from 180 (toward +y); at 500 m the
    mean is (2, 4, 0); above the table the top value holds."""
    w = WindModel(WindParams(altitude_m=(0.0, 1000.0), speed_m_s=(4.0, 8.0),
                             direction_deg=(270.0, 180.0)), np.random.default_rng(1))
    np.testing.assert_allclose(w.velocity_enu(0.0, 500.0), [2.0, 4.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(w.velocity_enu(0.0, 5000.0), [0.0, 8.0, 0.0], atol=1e-12)


def _gusty(seed: int) -> WindModel:
    return WindModel(WindParams(gust_intensity_m_s=2.0, gust_length_scale_m=50.0,
                                gust_advection_speed_m_s=10.0, gust_vertical_ratio=0.5),
                     np.random.default_rng(seed))


def test_gusts_independent_of_call_pattern_and_seeded() -> None:
    a, b = _gusty(7), _gusty(7)
    times = np.linspace(0.0, 300.0, 701)
    dense = {t: a.velocity_enu(t, 10.0) for t in np.linspace(0.0, 300.0, 7001)}
    sparse = [b.velocity_enu(t, 10.0) for t in times[::-1]]     # reverse order, fewer calls
    for t, v in zip(times[::-1], sparse, strict=True):
        np.testing.assert_array_equal(v, a.velocity_enu(t, 10.0))
    assert len(dense) == 7001
    assert not np.allclose(_gusty(8).velocity_enu(100.0, 10.0), a.velocity_enu(100.0, 10.0))


def test_gust_statistics() -> None:
    """Gauss-Markov gusts over 2000 s (400 correlation times of 5 s): std 2.0 m/s
    horizontal and 1.0 vertical within 15 %, lag-1 s autocorrelation exp(-1/5) = 0.819
    within 0.05."""
    w = _gusty(3)
    t = np.arange(0.0, 2000.0, 0.05)
    g = np.array([w.gust_enu(x) for x in t])
    std = g.std(axis=0)
    assert std[0] == pytest.approx(2.0, rel=0.15)
    assert std[1] == pytest.approx(2.0, rel=0.15)
    assert std[2] == pytest.approx(1.0, rel=0.15)
    x = g[:, 0] - g[:, 0].mean()
    lag = 20
    rho = float(x[:-lag] @ x[lag:] / (x @ x))
    assert rho == pytest.approx(math.exp(-1.0 / 5.0), abs=0.05)


@pytest.mark.parametrize(("kwargs", "param"), [
    ({"altitude_m": (0.0, 0.0), "speed_m_s": (1.0, 1.0), "direction_deg": (0.0, 0.0)},
     "altitude_m"),
    ({"altitude_m": (0.0, 10.0), "speed_m_s": (1.0,), "direction_deg": (0.0, 0.0)},
     "speed_m_s"),
    ({"speed_m_s": (-1.0,)}, "speed_m_s"),
    ({"direction_deg": (400.0,)}, "direction_deg"),
    ({"gust_intensity_m_s": -1.0}, "gust_intensity_m_s"),
    ({"gust_length_scale_m": 0.0}, "gust_length_scale_m"),
])
def test_bad_wind(kwargs: dict, param: str) -> None:
    with pytest.raises(ParameterError) as err:
        WindParams(**kwargs)
    assert err.value.param == param
