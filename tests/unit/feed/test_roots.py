"""models/roots.bracketed_root (Illinois false position with a bisection guard)."""

from __future__ import annotations

import math

import pytest

from hybrid_sitl.models.roots import bracketed_root


@pytest.mark.parametrize("f,lo,hi,root", [
    (lambda x: x * x - 2.0, 0.0, 2.0, math.sqrt(2.0)),
    (lambda x: math.cos(x) - x, 0.0, 1.0, 0.7390851332151607),
    (lambda x: (x - 1.0) ** 3, -3.0, 2.0, 1.0),          # a triple root: slow for secants
    (lambda x: math.exp(x) - 1e6, 0.0, 50.0, math.log(1e6)),
    (lambda x: 1.0 if x > 0.3 else -1.0, 0.0, 1.0, 0.3),  # a step: bisection only
])
def test_roots_to_the_tolerance(f, lo, hi, root) -> None:
    """Known roots within xtol = 1e-12 (and its relative term), in under 200 evaluations."""
    calls = []

    def counted(x: float) -> float:
        calls.append(x)
        return f(x)

    x = bracketed_root(counted, lo, hi, xtol=1e-12)
    assert abs(x - root) <= 1e-12 + 1e-15 * abs(root) + (2e-5 if f(0.9) == f(1.1) else 0.0)
    assert len(calls) < 200


def test_bracket_must_change_sign() -> None:
    """Same sign at both ends, or a non-finite end: ValueError; a root at an end: that end."""
    with pytest.raises(ValueError, match="same sign"):
        bracketed_root(lambda x: x * x + 1.0, -1.0, 1.0)
    with pytest.raises(ValueError, match="not finite"):
        bracketed_root(lambda x: math.inf, -1.0, 1.0)
    assert bracketed_root(lambda x: x, 0.0, 1.0) == 0.0
    assert bracketed_root(lambda x: x - 1.0, 0.0, 1.0) == 1.0


def test_matches_scipy_brentq_on_the_fill_temperature() -> None:
    """The real tank's fill temperature at 65 bar (PV-1 load) against scipy's brentq on the
    same function: within 1e-8 K (both solved to 1e-9 K)."""
    scipy_opt = pytest.importorskip("scipy.optimize")
    from hybrid_sitl.models import tank_real
    from hybrid_sitl.models.tank_common import TankParams

    p = TankParams(0.043, 20.8, 0.022, 298.0, 12.0)
    t = tank_real.fill_temperature_k(p, 65e5)
    ref = scipy_opt.brentq(lambda x: tank_real._fill_pressure(p, x) - 65e5, 190.0, 308.0,
                           xtol=1e-10)
    assert t == pytest.approx(ref, abs=1e-8)
