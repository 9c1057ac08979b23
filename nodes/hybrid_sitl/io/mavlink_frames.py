"""Frames and units between our contract and MAVLink's (common.xml).

Ours (REP-103): world ``world`` ENU (x east, y north, z up) with its origin at the pad (the
vehicle's CG there), body ``base_link`` FLU (x out of the nose, y left, z up through the
top of the airframe); the attitude quaternion rotates body vectors into the world.
MAVLink's: local NED (x north, y east, z down) and body FRD (x forward, y right, z down);
ATTITUDE gives the Tait-Bryan angles (yaw about z, then pitch about y, then roll about x:
R = Rz(yaw) Ry(pitch) Rx(roll), body FRD -> NED) in rad.

With T = ENU -> NED (swap x and y, negate z) and S = FRD -> FLU (negate y and z),
R_ned_frd = T R_enu_flu S. Its entries are those of R_enu_flu permuted and signed, so:
pitch = asin(nose's up component) (the nose's elevation), yaw = atan2(east, north) of the
nose (its compass azimuth), roll = atan2(R_enu_flu[2][1], R_enu_flu[2][2]). When the nose
points straight up or down (a rocket on its pad) yaw and roll are one rotation: roll is
then 0 and yaw carries the rotation about the vertical.

Positions: the pad's geodetic position (WGS84 latitude, longitude and ellipsoidal height,
the scenario's ``vehicle.gps`` section, as the GPS model uses it) and its altitude above
mean sea level (``vehicle.atmosphere.launch_altitude_m``); their difference is the geoid
height at the pad, applied to every MSL altitude we send.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hybrid_sitl.models.errors import require_range
from hybrid_sitl.models.geodesy import enu_to_geodetic

Vec3 = tuple[float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]
GIMBAL_LOCK_COS = 1e-6     # |cos pitch| below this: nose vertical, roll folded into yaw


def quaternion_matrix(w: float, x: float, y: float, z: float) -> Mat3:
    """Rotation matrix of a quaternion (normalised here), rows = world axes."""
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if not n > 0.0 or not math.isfinite(n):
        w, x, y, z, n = 1.0, 0.0, 0.0, 0.0, 1.0
    w, x, y, z = w / n, x / n, y / n, z / n
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
            (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
            (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)))


def ned_frd_matrix(r_enu_flu: Mat3) -> Mat3:
    """R_ned_frd = T R_enu_flu S (module docstring)."""
    (a, b, c), (d, e, f), (g, h, i) = r_enu_flu
    # rows north, east, down; the columns of FLU -> FRD flip y and z
    return ((d, -e, -f), (a, -b, -c), (-g, h, i))


def euler_ned_frd(w: float, x: float, y: float, z: float) -> Vec3:
    """(roll, pitch, yaw) [rad] for MAVLink ATTITUDE from our body FLU -> world ENU
    quaternion; yaw in (-pi, pi]."""
    n = ned_frd_matrix(quaternion_matrix(w, x, y, z))
    sin_pitch = max(-1.0, min(1.0, -n[2][0]))
    pitch = math.asin(sin_pitch)
    if math.cos(pitch) < GIMBAL_LOCK_COS:
        return 0.0, pitch, math.atan2(-n[0][1], n[1][1])
    return math.atan2(n[2][1], n[2][2]), pitch, math.atan2(n[1][0], n[0][0])


def flu_to_frd(v: Vec3) -> Vec3:
    """A body vector FLU -> FRD."""
    return v[0], -v[1], -v[2]


def enu_to_ned(v: Vec3) -> Vec3:
    """A world vector ENU -> NED."""
    return v[1], v[0], -v[2]


def body_to_world(r_enu_flu: Mat3, v: Vec3) -> Vec3:
    """A body FLU vector in world ENU."""
    (a, b, c), (d, e, f), (g, h, i) = r_enu_flu
    x, y, z = v
    return a * x + b * y + c * z, d * x + e * y + f * z, g * x + h * y + i * z


def heading_deg(yaw_rad: float) -> float:
    """Compass heading [deg] in [0, 360) of a yaw angle."""
    h = math.degrees(yaw_rad) % 360.0
    return 0.0 if h >= 360.0 else h


@dataclass(frozen=True, slots=True)
class Site:
    """The pad: WGS84 geodetic position (ellipsoidal height) and altitude above MSL."""

    latitude_deg: float
    longitude_deg: float
    ellipsoid_height_m: float
    msl_altitude_m: float

    def __post_init__(self) -> None:
        require_range("pad_latitude_deg", self.latitude_deg, -90.0, 90.0)
        require_range("pad_longitude_deg", self.longitude_deg, -180.0, 180.0)
        require_range("pad_ellipsoid_height_m", self.ellipsoid_height_m, -500.0, 10_000.0)
        require_range("pad_altitude_msl_m", self.msl_altitude_m, -500.0, 10_000.0)

    @property
    def geoid_height_m(self) -> float:
        """Ellipsoidal minus MSL height at the pad [m]."""
        return self.ellipsoid_height_m - self.msl_altitude_m

    def geodetic(self, enu_m: Vec3) -> tuple[float, float, float, float]:
        """(latitude_deg, longitude_deg, ellipsoid height m, MSL altitude m) of a point
        given in the pad's ENU frame."""
        lat, lon, h = enu_to_geodetic(enu_m, self.latitude_deg, self.longitude_deg,
                                      self.ellipsoid_height_m)
        return lat, lon, h, h - self.geoid_height_m


def deg_e7(deg: float) -> int:
    """Degrees as MAVLink's degE7 integer."""
    return int(round(deg * 1e7))
