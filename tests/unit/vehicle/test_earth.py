"""models/earth.py: each Earth constant is the one its source defines.

- US76 r0: the geopotential altitude of 86 km geometric is 84 852 m' (US76 Table 4's top
  layer base, eq. 18 ``H = r0 Z / (r0 + Z)``): r0 = 6 356 766 m gives 84 852.05 m'.
- IUGG mean radius R1 = (2a + b) / 3 of GRS 80 (a = 6 378 137 m, b = 6 356 752.3141 m):
  6 371 008.77 m, which the constant rounds to 0.1 m.
"""

from __future__ import annotations

import pytest

from hybrid_sitl.models import earth, estimator, gravity


def test_us76_radius_gives_the_table_geopotential() -> None:
    r0, z = earth.US76_EARTH_RADIUS_M, 86_000.0
    assert r0 * z / (r0 + z) == pytest.approx(84_852.0, abs=0.1)


def test_mean_radius_is_grs80_r1() -> None:
    a, b = 6_378_137.0, 6_356_752.3141
    assert earth.MEAN_EARTH_RADIUS_M == pytest.approx((2.0 * a + b) / 3.0, abs=0.05)


def test_each_model_uses_its_radius() -> None:
    """The plant's inverse-square gravity uses US76's r0, the flight computer's own model the
    mean radius: g falls to a quarter at one radius of height."""
    inv = gravity.GravityParams(model="inverse_square")
    assert inv.earth_radius_m == earth.US76_EARTH_RADIUS_M
    assert gravity.gravity_m_s2(inv, earth.US76_EARTH_RADIUS_M) == pytest.approx(
        earth.G0_M_S2 / 4.0, rel=1e-15)
    assert estimator.gravity_at_height_m_s2(9.8, earth.MEAN_EARTH_RADIUS_M) == pytest.approx(
        9.8 / 4.0, rel=1e-15)
    assert earth.US76_EARTH_RADIUS_M != earth.MEAN_EARTH_RADIUS_M
