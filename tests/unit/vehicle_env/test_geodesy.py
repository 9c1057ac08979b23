"""WGS84 geodetic <-> ECEF <-> ENU conversions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid_sitl.models import geodesy as geo

A = 6_378_137.0
F = 1 / 298.257223563
B = A * (1 - F)
E2 = F * (2 - F)


def heikkinen(ecef: np.ndarray) -> tuple[float, float, float]:
    """Heikkinen's closed-form ECEF -> geodetic (Zhu 1993), independent of Bowring."""
    x, y, z = ecef
    ep2 = (A * A - B * B) / (B * B)
    r = math.hypot(x, y)
    f54 = 54 * B * B * z * z
    g = r * r + (1 - E2) * z * z - E2 * (A * A - B * B)
    c = E2 * E2 * f54 * r * r / g ** 3
    s = (1 + c + math.sqrt(c * c + 2 * c)) ** (1 / 3)
    p = f54 / (3 * (s + 1 / s + 1) ** 2 * g * g)
    q = math.sqrt(1 + 2 * E2 * E2 * p)
    r0 = -p * E2 * r / (1 + q) + math.sqrt(
        0.5 * A * A * (1 + 1 / q) - p * (1 - E2) * z * z / (q * (1 + q)) - 0.5 * p * r * r)
    u = math.hypot(r - E2 * r0, z)
    v = math.sqrt((r - E2 * r0) ** 2 + (1 - E2) * z * z)
    z0 = B * B * z / (A * v)
    return (math.degrees(math.atan((z + ep2 * z0) / r)), math.degrees(math.atan2(y, x)),
            u * (1 - B * B / (A * v)))


def test_special_points() -> None:
    np.testing.assert_allclose(geo.geodetic_to_ecef(0.0, 0.0, 0.0), [A, 0, 0], atol=1e-9)
    np.testing.assert_allclose(geo.geodetic_to_ecef(90.0, 0.0, 0.0), [0, 0, B], atol=1e-6)
    np.testing.assert_allclose(geo.geodetic_to_ecef(0.0, 90.0, 100.0), [0, A + 100, 0],
                               atol=1e-6)
    lat, _lon, h = geo.ecef_to_geodetic(np.array([0.0, 0.0, B + 50.0]))
    assert lat == pytest.approx(90.0) and h == pytest.approx(50.0, abs=1e-6)


def test_round_trip_and_independent_inverse() -> None:
    """500 random points (lat +-89.9, h -500 m .. 120 km): round trip within 1e-10 deg and
    1e-6 m; Bowring agrees with Heikkinen's closed form within 1e-9 deg and 1e-5 m."""
    rng = np.random.default_rng(42)
    for lat, lon, h in zip(rng.uniform(-89.9, 89.9, 500), rng.uniform(-180, 180, 500),
                           rng.uniform(-500, 120_000, 500), strict=True):
        ecef = geo.geodetic_to_ecef(lat, lon, h)
        back = geo.ecef_to_geodetic(ecef)
        assert back[0] == pytest.approx(lat, abs=1e-10)
        assert back[1] == pytest.approx(lon, abs=1e-10)
        assert back[2] == pytest.approx(h, abs=1e-6)
        other = heikkinen(ecef)
        assert back[0] == pytest.approx(other[0], abs=1e-9)
        assert back[2] == pytest.approx(other[2], abs=1e-5)


def test_enu_round_trip_and_local_scale() -> None:
    """Site 35.35 N, -117.81 E, 700 m. Up 1000 m: same lat/lon, h + 1000 (1 mm: the ellipsoid
    normal is the up axis). North 100 m: dlat = 100 / M, M = a (1 - e^2) /
    (1 - e^2 sin^2 phi)^1.5 (meridian radius), to 1e-6 relative. East 100 m:
    dlon = 100 / (N cos phi). Random ENU points to 100 km round-trip within 1e-6 m."""
    lat0, lon0, h0 = 35.35, -117.81, 700.0
    lat, lon, h = geo.enu_to_geodetic(np.array([0.0, 0.0, 1000.0]), lat0, lon0, h0)
    assert (lat, lon) == pytest.approx((lat0, lon0), abs=1e-12)
    assert h == pytest.approx(1700.0, abs=1e-6)
    phi = math.radians(lat0)
    m = A * (1 - E2) / (1 - E2 * math.sin(phi) ** 2) ** 1.5
    n = A / math.sqrt(1 - E2 * math.sin(phi) ** 2)
    lat, _, _ = geo.enu_to_geodetic(np.array([0.0, 100.0, 0.0]), lat0, lon0, h0)
    assert math.radians(lat - lat0) == pytest.approx(100.0 / (m + h0), rel=1e-6)
    _, lon, _ = geo.enu_to_geodetic(np.array([100.0, 0.0, 0.0]), lat0, lon0, h0)
    assert math.radians(lon - lon0) == pytest.approx(100.0 / ((n + h0) * math.cos(phi)),
                                                     rel=1e-6)
    rng = np.random.default_rng(1)
    for enu in rng.uniform(-100_000, 100_000, (200, 3)):
        g = geo.enu_to_geodetic(enu, lat0, lon0, h0)
        np.testing.assert_allclose(geo.geodetic_to_enu(*g, lat0, lon0, h0), enu, atol=1e-6)
