"""The dispersion distributions: sample statistics against their analytic moments, bounds,
and refusals.

Tolerances: with n = 40 000 samples the sample mean's standard error is sigma / 200; every
mean check allows 4 standard errors, every standard deviation check 2 % (its relative
standard error is about 1 / sqrt(2 n) = 0.35 %).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from hybrid_sitl.campaign.distributions import DistributionError, parse

N = 40_000
U = np.random.default_rng(12345).random(N)


def _check(x: np.ndarray, mean: float, std: float) -> None:
    assert abs(x.mean() - mean) < 4 * std / math.sqrt(N)
    assert x.std(ddof=1) == pytest.approx(std, rel=0.02)


def test_normal_mean_defaults_to_the_nominal_value() -> None:
    d = parse({"distribution": "normal", "std": 0.5}, nominal=10.0)
    _check(d.sample(U), 10.0, 0.5)


def test_truncated_normal_matches_the_analytic_moments() -> None:
    """Mean and variance of N(0, 1) truncated to [-0.5, 2]: mu + sigma (phi(a) - phi(b)) / Z,
    var = 1 + (a phi(a) - b phi(b)) / Z - ((phi(a) - phi(b)) / Z)^2 (Johnson & Kotz)."""
    d = parse({"distribution": "normal", "mean": 0.0, "std": 1.0, "bounds": [-0.5, 2.0]}, 0.0)
    x = d.sample(U)
    a, b = -0.5, 2.0
    z = stats.norm.cdf(b) - stats.norm.cdf(a)
    shift = (stats.norm.pdf(a) - stats.norm.pdf(b)) / z
    var = 1 + (a * stats.norm.pdf(a) - b * stats.norm.pdf(b)) / z - shift ** 2
    assert x.min() >= a and x.max() <= b
    _check(x, shift, math.sqrt(var))


def test_uniform_moments() -> None:
    d = parse({"distribution": "uniform", "low": 2.0, "high": 5.0}, nominal=3.0)
    x = d.sample(U)
    assert 2.0 <= x.min() and x.max() <= 5.0
    _check(x, 3.5, 3.0 / math.sqrt(12.0))


def test_triangular_moments_and_mode_default() -> None:
    """mean (a + b + c) / 3, variance (a^2 + b^2 + c^2 - ab - ac - bc) / 18."""
    a, c, b = 1.0, 2.0, 5.0   # low, mode (the nominal value), high
    d = parse({"distribution": "triangular", "low": a, "high": b}, nominal=c)
    x = d.sample(U)
    var = (a * a + b * b + c * c - a * b - a * c - b * c) / 18.0
    _check(x, (a + b + c) / 3.0, math.sqrt(var))
    assert d.mean == pytest.approx(8.0 / 3.0)


def test_bounds_truncate_a_uniform() -> None:
    d = parse({"distribution": "uniform", "low": 0.0, "high": 10.0, "bounds": [2.0, 6.0]}, 5.0)
    x = d.sample(U)
    assert x.min() >= 2.0 and x.max() <= 6.0
    _check(x, 4.0, 4.0 / math.sqrt(12.0))


def test_one_uniform_number_per_sample_monotone() -> None:
    """The inverse-CDF draw is monotone in u (a larger u never gives a smaller value)."""
    d = parse({"distribution": "normal", "std": 2.0, "bounds": [-3.0, 4.0]}, 0.0)
    x = d.sample(np.linspace(0.0, 0.999999, 1001))
    assert np.all(np.diff(x) >= 0.0)
    assert x[0] == pytest.approx(-3.0) and x[-1] == pytest.approx(4.0, abs=1e-4)


@pytest.mark.parametrize(("spec", "message"), [
    ({"distribution": "normal", "std": 1.0, "bounds": [2.0, 3.0]}, "exclude the mean 0"),
    ({"distribution": "uniform", "low": 0.0, "high": 1.0, "bounds": [0.6, 0.9]},
     "exclude the mean 0.5"),
    ({"distribution": "normal", "std": 0.0}, "std = 0.0: must be > 0"),
    ({"distribution": "normal", "std": -1.0}, "must be > 0"),
    ({"distribution": "normal", "std": math.inf}, "must be finite"),
    ({"distribution": "normal", "std": math.nan}, "must be finite"),
    ({"distribution": "uniform", "low": 1.0, "high": 1.0}, "low must be < high"),
    ({"distribution": "uniform", "low": 0.0}, "needs 'high'"),
    ({"distribution": "triangular", "low": 0.0, "mode": 2.0, "high": 1.0}, "mode = 2.0"),
    ({"distribution": "lognormal", "std": 1.0}, "must be one of normal, uniform, triangular"),
    ({"distribution": "normal", "sigma": 1.0}, "unknown key 'sigma'"),
    ({"distribution": "normal", "std": "1"}, "must be a number"),
    ({"distribution": "normal", "std": 1.0, "bounds": [1.0]}, "must be a list [lo, hi]"),
    ({"distribution": "normal", "std": 1.0, "bounds": [1.0, -1.0]}, "lo must be < hi"),
])
def test_refusals(spec: dict, message: str) -> None:
    with pytest.raises(DistributionError, match=message.replace("[", r"\[").replace("]", r"\]")):
        parse(spec, nominal=0.0)


def test_a_mean_is_required_without_a_nominal_value() -> None:
    with pytest.raises(DistributionError, match="needs 'mean'"):
        parse({"distribution": "normal", "std": 1.0}, nominal=None)


def test_triangular_with_the_mode_at_an_end() -> None:
    """A right triangle (mode = high, as a launch stand that is at most vertical)."""
    d = parse({"distribution": "triangular", "low": 88.0, "mode": 90.0, "high": 90.0}, 90.0)
    x = d.sample(U)
    var = (88.0 ** 2 + 2 * 90.0 ** 2 - 2 * 88.0 * 90.0 - 90.0 ** 2) / 18.0
    assert x.min() >= 88.0 and x.max() <= 90.0
    _check(x, (88.0 + 180.0) / 3.0, math.sqrt(var))
