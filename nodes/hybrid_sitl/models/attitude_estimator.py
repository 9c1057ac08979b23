"""Attitude of the flight computer: levelled on the pad from gravity, then gyro integration.

The attitude is the unit quaternion ``q = (w, x, y, z)`` that rotates FLU body vectors into
the ENU world frame (REP-103; the same convention as ``nav_msgs/Odometry`` pose
orientation): ``v_enu = q v_flu q*``.

- On the pad the accelerometer reads the specific force ``f = R^T (0, 0, g)``: its
  direction is world up seen in the body. :func:`level_quaternion` returns the smallest
  rotation that takes that direction to +z. Heading is not observable from gravity (no
  magnetometer): the minimal rotation fixes it arbitrarily, which does not matter for the
  vertical channel, the tilt or the recovery logic.
- In flight the body rate ``omega`` (FLU, rad/s, the gyro minus its pad-calibrated bias)
  is integrated with the exact exponential of a rate held constant over the sample
  interval, ``q <- q (x) exp(omega dt / 2)``: the kinematics ``q' = 1/2 q (x) (0, omega)``
  integrated in closed form for constant omega. (USU ACS eq. 2.6 writes the same kinematics
  in Euler angles; those are singular at 90 deg pitch, where a rocket sits on the pad.)

Tilt is the angle between the body x axis (the nose) and world up:
``cos(tilt) = (R e_x) . e_z = 2 (x z - w y)``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from hybrid_sitl.models.errors import require

__all__ = ["IDENTITY", "Quaternion", "integrate_gyro", "level_quaternion", "multiply",
           "rotate_to_world", "tilt_rad"]


@dataclass(frozen=True, slots=True)
class Quaternion:
    """A unit quaternion, body FLU -> world ENU, scalar first."""

    w: float
    x: float
    y: float
    z: float

    def normalised(self) -> Quaternion:
        """The same rotation with unit norm."""
        n = math.sqrt(self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z)
        require(n > 0.0, "quaternion", self, "must not be zero")
        return Quaternion(self.w / n, self.x / n, self.y / n, self.z / n)

    def as_msg(self) -> dict[str, float]:
        """As a geometry_msgs/Quaternion dict."""
        return {"x": self.x, "y": self.y, "z": self.z, "w": self.w}


IDENTITY = Quaternion(1.0, 0.0, 0.0, 0.0)


def multiply(a: Quaternion, b: Quaternion) -> Quaternion:
    """Hamilton product a (x) b."""
    return Quaternion(
        a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
        a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
        a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
        a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
    )


def integrate_gyro(q: Quaternion, omega_flu_rad_s: Sequence[float], dt_s: float) -> Quaternion:
    """Rotate ``q`` by the body rate held constant over ``dt_s`` (exact for constant rate)."""
    wx, wy, wz = (float(c) for c in omega_flu_rad_s)
    rate = math.sqrt(wx * wx + wy * wy + wz * wz)
    half = 0.5 * rate * dt_s
    if rate * dt_s < 1e-12:
        dq = Quaternion(1.0, 0.5 * wx * dt_s, 0.5 * wy * dt_s, 0.5 * wz * dt_s)
    else:
        s = math.sin(half) / rate
        dq = Quaternion(math.cos(half), wx * s, wy * s, wz * s)
    return multiply(q, dq).normalised()


def rotate_to_world(q: Quaternion, v_flu: Sequence[float]) -> tuple[float, float, float]:
    """``R(q) v``: a body FLU vector expressed in world ENU."""
    vx, vy, vz = (float(c) for c in v_flu)
    w, x, y, z = q.w, q.x, q.y, q.z
    # t = 2 (q_vec x v); v' = v + w t + q_vec x t
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    return (vx + w * tx + (y * tz - z * ty),
            vy + w * ty + (z * tx - x * tz),
            vz + w * tz + (x * ty - y * tx))


def level_quaternion(specific_force_flu: Sequence[float]) -> Quaternion:
    """Smallest rotation taking the at-rest specific force direction (body) to world up."""
    fx, fy, fz = (float(c) for c in specific_force_flu)
    n = math.sqrt(fx * fx + fy * fy + fz * fz)
    require(n > 0.0, "specific_force_flu", specific_force_flu, "must not be zero")
    fx, fy, fz = fx / n, fy / n, fz / n
    # Rotation from unit u to unit e_z: q = normalise(1 + u.e_z, u x e_z).
    c = 1.0 + fz
    if c < 1e-9:  # upside down: any half turn about a horizontal body axis
        return Quaternion(0.0, 1.0, 0.0, 0.0)
    return Quaternion(c, fy, -fx, 0.0).normalised()


def tilt_rad(q: Quaternion) -> float:
    """Angle between the nose (body +x) and world up [rad], 0 vertical, pi/2 horizontal."""
    # body x in world = first column of R(q); atan2 keeps precision near vertical
    ex = 1.0 - 2.0 * (q.y * q.y + q.z * q.z)
    ey = 2.0 * (q.x * q.y + q.w * q.z)
    ez = 2.0 * (q.x * q.z - q.w * q.y)
    return math.atan2(math.hypot(ex, ey), ez)
