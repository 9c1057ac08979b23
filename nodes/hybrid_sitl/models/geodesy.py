"""WGS84 geodesy: geodetic <-> ECEF <-> local ENU (origin at the launch pad).

Geodetic to ECEF (NIMA TR8350.2 eq. 4-14): with N = a / sqrt(1 - e^2 sin^2 phi),
``X = (N + h) cos phi cos lam``, ``Y = (N + h) cos phi sin lam``,
``Z = (N (1 - e^2) + h) sin phi``. ECEF to geodetic by Bowring's iteration on the reduced
latitude (converges to < 1e-12 rad in 3-4 iterations anywhere near the Earth's surface; 8
are run). ENU <-> ECEF by the rotation with rows east = (-sin lam, cos lam, 0),
north = (-sin phi cos lam, -sin phi sin lam, cos phi), up = (cos phi cos lam,
cos phi sin lam, sin phi). Heights are above the WGS84 ellipsoid (as NavSatFix wants).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

__all__ = [
    "WGS84_A_M",
    "WGS84_F",
    "ecef_to_enu",
    "ecef_to_geodetic",
    "enu_rotation",
    "enu_to_ecef",
    "enu_to_geodetic",
    "geodetic_to_ecef",
    "geodetic_to_enu",
]

WGS84_A_M = 6_378_137.0
WGS84_F = 1.0 / 298.257223563
WGS84_B_M = WGS84_A_M * (1.0 - WGS84_F)
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)
WGS84_EP2 = WGS84_E2 / (1.0 - WGS84_E2)


def geodetic_to_ecef(latitude_deg: float, longitude_deg: float, height_m: float
                     ) -> np.ndarray:
    """ECEF position (m) of a geodetic point (degrees, height above the ellipsoid)."""
    phi = math.radians(latitude_deg)
    lam = math.radians(longitude_deg)
    n = WGS84_A_M / math.sqrt(1.0 - WGS84_E2 * math.sin(phi) ** 2)
    return np.array([(n + height_m) * math.cos(phi) * math.cos(lam),
                     (n + height_m) * math.cos(phi) * math.sin(lam),
                     (n * (1.0 - WGS84_E2) + height_m) * math.sin(phi)])


def ecef_to_geodetic(ecef_m: np.ndarray) -> tuple[float, float, float]:
    """(latitude_deg, longitude_deg, height_m) of an ECEF point (Bowring's iteration)."""
    x, y, z = (float(c) for c in ecef_m)
    lam = math.atan2(y, x)
    p = math.hypot(x, y)
    beta = math.atan2(z, (1.0 - WGS84_F) * p)
    phi = 0.0
    for _ in range(8):
        phi = math.atan2(z + WGS84_EP2 * WGS84_B_M * math.sin(beta) ** 3,
                         p - WGS84_E2 * WGS84_A_M * math.cos(beta) ** 3)
        beta = math.atan2((1.0 - WGS84_F) * math.sin(phi), math.cos(phi))
    sin_phi = math.sin(phi)
    n = WGS84_A_M / math.sqrt(1.0 - WGS84_E2 * sin_phi ** 2)
    if abs(math.cos(phi)) > 1e-10:
        h = p / math.cos(phi) - n
    else:
        h = abs(z) - WGS84_B_M
    return math.degrees(phi), math.degrees(lam), h


def enu_rotation(latitude_deg: float, longitude_deg: float) -> np.ndarray:
    """3x3 matrix whose rows are the local east, north, up unit vectors in ECEF."""
    phi = math.radians(latitude_deg)
    lam = math.radians(longitude_deg)
    sp, cp, sl, cl = math.sin(phi), math.cos(phi), math.sin(lam), math.cos(lam)
    return np.array([[-sl, cl, 0.0], [-sp * cl, -sp * sl, cp], [cp * cl, cp * sl, sp]])


def enu_to_ecef(enu_m: np.ndarray | Sequence[float], latitude_deg: float, longitude_deg: float,
                height_m: float) -> np.ndarray:
    """ECEF of a point given in the ENU frame anchored at the geodetic origin."""
    origin = geodetic_to_ecef(latitude_deg, longitude_deg, height_m)
    return origin + enu_rotation(latitude_deg, longitude_deg).T @ np.asarray(enu_m, float)


def ecef_to_enu(ecef_m: np.ndarray, latitude_deg: float, longitude_deg: float,
                height_m: float) -> np.ndarray:
    """ENU coordinates of an ECEF point relative to the geodetic origin."""
    origin = geodetic_to_ecef(latitude_deg, longitude_deg, height_m)
    return enu_rotation(latitude_deg, longitude_deg) @ (np.asarray(ecef_m, float) - origin)


def enu_to_geodetic(enu_m: np.ndarray | Sequence[float], latitude_deg: float, longitude_deg: float,
                    height_m: float) -> tuple[float, float, float]:
    """(latitude_deg, longitude_deg, height above ellipsoid m) of a local ENU point."""
    return ecef_to_geodetic(enu_to_ecef(enu_m, latitude_deg, longitude_deg, height_m))


def geodetic_to_enu(lat_deg: float, lon_deg: float, h_m: float, latitude0_deg: float,
                    longitude0_deg: float, height0_m: float) -> np.ndarray:
    """Local ENU (m) of a geodetic point relative to the geodetic origin."""
    return ecef_to_enu(geodetic_to_ecef(lat_deg, lon_deg, h_m), latitude0_deg,
                       longitude0_deg, height0_m)
