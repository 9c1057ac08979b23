"""Frame transforms between the world (ENU) and the body (FLU), in floats: the one place.

REP-103: the world frame is ENU with its origin at the pad, the body frame FLU (x out of the
nose). The attitude is the unit quaternion ``q = (w, x, y, z)`` (scalar first) that rotates
body vectors into the world: ``v_enu = R(q) v_flu`` and ``v_flu = R(q)^T v_enu``. ``R`` is
passed as its nine entries row by row (:func:`rotation_entries`), so one rotation computed
per state serves every vector transformed at that state. Floats throughout: this is the
vehicle's hot path, where numpy on 3-vectors costs more than the arithmetic (the numpy forms
for tests and plots are ``rigid_body.quat_to_matrix``, ``rotate_to_world``,
``rotate_to_body``). ``models/dynamics/_kernel6.c`` writes the same three functions in C
with the same operation order (``tests/unit/vehicle/test_compiled_kernel.py``).

Attitudes given as Euler angles (USU thesis section 2.4, the aerospace 3-2-1 sequence of the
FRD body relative to north-east-down: bank, elevation, azimuth): :func:`euler_angles` and
:func:`quaternion_from_euler` convert from and to our quaternion; :class:`EulerAttitude` is
such an attitude as parameters (degrees).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from hybrid_sitl.models.errors import require_range

__all__ = ["EulerAttitude", "Rotation", "euler_angles", "quaternion_from_euler",
           "rotation_entries", "to_body", "to_world"]

#: R(q) row by row: (r00, r01, r02, r10, r11, r12, r20, r21, r22)
Rotation = tuple[float, float, float, float, float, float, float, float, float]


def rotation_entries(w: float, x: float, y: float, z: float) -> Rotation:
    """The nine entries of R(q) (body -> world), row by row, for a unit quaternion."""
    return (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
            2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
            2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y))


def to_world(r: Rotation, x: float, y: float, z: float) -> tuple[float, float, float]:
    """A body (FLU) vector in the world (ENU): ``R v``."""
    return (r[0] * x + r[1] * y + r[2] * z, r[3] * x + r[4] * y + r[5] * z,
            r[6] * x + r[7] * y + r[8] * z)


def to_body(r: Rotation, x: float, y: float, z: float) -> tuple[float, float, float]:
    """A world (ENU) vector in the body (FLU): ``R^T v``."""
    return (r[0] * x + r[3] * y + r[6] * z, r[1] * x + r[4] * y + r[7] * z,
            r[2] * x + r[5] * y + r[8] * z)


def euler_angles(qw: Any, qx: Any, qy: Any, qz: Any) -> tuple[Any, Any, Any]:
    """(bank, elevation, azimuth) [rad] of a unit quaternion body FLU -> world ENU (floats,
    or arrays of them).

    Aerospace 3-2-1 Euler angles of the FRD body relative to north-east-down: elevation the
    nose above the horizon, azimuth its compass direction (0 north, pi/2 east), bank about
    the nose, right side down positive. With R the rotation FLU -> ENU, the NED <- FRD
    matrix is N = P R D (P swaps east/north and flips up, D = diag(1, -1, -1)), so
    elevation = asin(R20), azimuth = atan2(R00, R10), bank = atan2(R21, R22).
    """
    lib = math if isinstance(qw, float) else np
    r00 = 1.0 - 2.0 * (qy * qy + qz * qz)
    r10 = 2.0 * (qx * qy + qw * qz)
    r20 = 2.0 * (qx * qz - qw * qy)
    r21 = 2.0 * (qy * qz + qw * qx)
    r22 = 1.0 - 2.0 * (qx * qx + qy * qy)
    s = max(-1.0, min(1.0, r20)) if lib is math else np.clip(r20, -1.0, 1.0)
    return lib.atan2(r21, r22), lib.asin(s), lib.atan2(r00, r10)


def quaternion_from_euler(bank_rad: float, elevation_rad: float, azimuth_rad: float
                          ) -> tuple[float, float, float, float]:
    """The unit quaternion body FLU -> world ENU (w, x, y, z) of :func:`euler_angles`'
    angles (its inverse): ENU <- FLU = P Rz(azimuth) Ry(elevation) Rx(bank) D."""
    # Body FLU -> ENU is a rotation about world up by (pi/2 - azimuth), then about body y by
    # -elevation, then about body x by bank (FLU x = FRD x, positive right side down).
    psi = 0.5 * math.pi - azimuth_rad
    cz, sz = math.cos(0.5 * psi), math.sin(0.5 * psi)
    cy, sy = math.cos(-0.5 * elevation_rad), math.sin(-0.5 * elevation_rad)
    cx, sx = math.cos(0.5 * bank_rad), math.sin(0.5 * bank_rad)
    # qz (x) qy
    w1, x1, y1, z1 = cz * cy, -sz * sy, cz * sy, sz * cy
    # (qz (x) qy) (x) qx
    return (w1 * cx - x1 * sx, w1 * sx + x1 * cx, y1 * cx + z1 * sx, z1 * cx - y1 * sx)


@dataclass(frozen=True, slots=True)
class EulerAttitude:
    """An attitude as parameters: nose elevation above the horizon, its compass azimuth (0
    north, 90 east) and the bank about the nose (right side down positive) [deg]."""

    elevation_deg: float = 0.0
    azimuth_deg: float = 0.0
    bank_deg: float = 0.0

    def __post_init__(self) -> None:
        require_range("elevation_deg", self.elevation_deg, -90.0, 90.0)
        require_range("azimuth_deg", self.azimuth_deg, -360.0, 360.0)
        require_range("bank_deg", self.bank_deg, -180.0, 180.0)

    def radians(self) -> tuple[float, float, float]:
        """(bank, elevation, azimuth) [rad], the order of :func:`euler_angles`."""
        return (math.radians(self.bank_deg), math.radians(self.elevation_deg),
                math.radians(self.azimuth_deg))

    def quaternion(self) -> tuple[float, float, float, float]:
        """The attitude as a unit quaternion body FLU -> world ENU (w, x, y, z)."""
        return quaternion_from_euler(*self.radians())
