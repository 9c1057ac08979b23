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

:class:`Quaternion` is the immutable value the functions take and return. The flight
computer keeps its running estimate in an :class:`Attitude`, updated in place at the IMU rate
(no object per sample); the functions are written on top of it, so both give the same bits.
:func:`rotate_to_world`, :func:`up_component` and :func:`tilt_rad` take either.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

from hybrid_sitl.models.errors import ParameterError

__all__ = ["IDENTITY", "Attitude", "Quaternion", "QuaternionLike", "integrate_gyro",
           "level_quaternion", "multiply", "rotate_to_world", "tilt_rad", "up_component"]


class QuaternionLike(Protocol):
    """Anything with the components of a quaternion, scalar first (``Quaternion``,
    ``Attitude``)."""

    @property
    def w(self) -> float: ...

    @property
    def x(self) -> float: ...

    @property
    def y(self) -> float: ...

    @property
    def z(self) -> float: ...


@dataclass(frozen=True, slots=True)
class Quaternion:
    """A unit quaternion, body FLU -> world ENU, scalar first."""

    w: float
    x: float
    y: float
    z: float

    def normalised(self) -> Quaternion:
        """The same rotation with unit norm."""
        a = Attitude(self.w, self.x, self.y, self.z)
        a.normalise()
        return a.quaternion()

    def as_msg(self) -> dict[str, float]:
        """As a geometry_msgs/Quaternion dict."""
        return {"x": self.x, "y": self.y, "z": self.z, "w": self.w}


IDENTITY = Quaternion(1.0, 0.0, 0.0, 0.0)


@dataclass(slots=True)
class Attitude:
    """A running attitude estimate, changed in place: the quaternion body FLU -> world ENU.

    The flight computer updates it at the IMU rate; :meth:`quaternion` gives the value.
    """

    w: float = 1.0
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0

    def quaternion(self) -> Quaternion:
        """The current value."""
        return Quaternion(self.w, self.x, self.y, self.z)

    def normalise(self) -> None:
        """Scale to unit norm."""
        w, x, y, z = self.w, self.x, self.y, self.z
        n = math.sqrt(w * w + x * x + y * y + z * z)
        if not n > 0.0:
            raise ParameterError("quaternion", Quaternion(w, x, y, z), "must not be zero")
        self.w, self.x, self.y, self.z = w / n, x / n, y / n, z / n

    def level(self, fx: float, fy: float, fz: float) -> None:
        """Set to the smallest rotation taking the at-rest specific force direction (body
        FLU, any magnitude > 0) to world up."""
        n = math.sqrt(fx * fx + fy * fy + fz * fz)
        if not n > 0.0:
            raise ParameterError("specific_force_flu", (fx, fy, fz), "must not be zero")
        fx, fy, fz = fx / n, fy / n, fz / n
        # Rotation from unit u to unit e_z: q = normalise(1 + u.e_z, u x e_z).
        c = 1.0 + fz
        if c < 1e-9:  # upside down: any half turn about a horizontal body axis
            self.w, self.x, self.y, self.z = 0.0, 1.0, 0.0, 0.0
            return
        self.w, self.x, self.y, self.z = c, fy, -fx, 0.0
        self.normalise()

    def integrate(self, wx: float, wy: float, wz: float, dt_s: float) -> None:
        """Rotate by the body rate (FLU, rad/s) held constant over ``dt_s`` (exact then).

        ``q <- normalise(q (x) dq)``, ``dq = exp(omega dt / 2) = (cos(|omega| dt / 2),
        omega / |omega| sin(|omega| dt / 2))``, first order below ``|omega| dt`` = 1e-12;
        the Hamilton product of :func:`multiply` and :meth:`normalise` written out.
        """
        rate = math.sqrt(wx * wx + wy * wy + wz * wz)
        half = 0.5 * rate * dt_s
        if rate * dt_s < 1e-12:
            dw = 1.0
            dx = 0.5 * wx * dt_s
            dy = 0.5 * wy * dt_s
            dz = 0.5 * wz * dt_s
        else:
            s = math.sin(half) / rate
            dw = math.cos(half)
            dx = wx * s
            dy = wy * s
            dz = wz * s
        w, x, y, z = self.w, self.x, self.y, self.z
        pw = w * dw - x * dx - y * dy - z * dz
        px = w * dx + x * dw + y * dz - z * dy
        py = w * dy - x * dz + y * dw + z * dx
        pz = w * dz + x * dy - y * dx + z * dw
        n = math.sqrt(pw * pw + px * px + py * py + pz * pz)
        if not n > 0.0:
            raise ParameterError("quaternion", Quaternion(pw, px, py, pz), "must not be zero")
        self.w = pw / n
        self.x = px / n
        self.y = py / n
        self.z = pz / n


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
    wx, wy, wz = omega_flu_rad_s
    a = Attitude(q.w, q.x, q.y, q.z)
    a.integrate(float(wx), float(wy), float(wz), dt_s)
    return a.quaternion()


def rotate_to_world(q: QuaternionLike, v_flu: Sequence[float]) -> tuple[float, float, float]:
    """``R(q) v``: a body FLU vector expressed in world ENU."""
    vx, vy, vz = v_flu
    vx, vy, vz = float(vx), float(vy), float(vz)
    w, x, y, z = q.w, q.x, q.y, q.z
    # t = 2 (q_vec x v); v' = v + w t + q_vec x t
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    return (vx + w * tx + (y * tz - z * ty),
            vy + w * ty + (z * tx - x * tz),
            vz + w * tz + (x * ty - y * tx))


def up_component(q: QuaternionLike, vx: float, vy: float, vz: float) -> float:
    """``(R(q) v)_z``, the world-up component of a body FLU vector (what the vertical
    channel needs): the last line of :func:`rotate_to_world`, bit for bit."""
    w, x, y, z = q.w, q.x, q.y, q.z
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    return vz + w * tz + (x * ty - y * tx)


def level_quaternion(specific_force_flu: Sequence[float]) -> Quaternion:
    """Smallest rotation taking the at-rest specific force direction (body) to world up."""
    fx, fy, fz = specific_force_flu
    a = Attitude()
    a.level(float(fx), float(fy), float(fz))
    return a.quaternion()


def tilt_rad(q: QuaternionLike) -> float:
    """Angle between the nose (body +x) and world up [rad], 0 vertical, pi/2 horizontal."""
    # body x in world = first column of R(q); atan2 keeps precision near vertical
    ex = 1.0 - 2.0 * (q.y * q.y + q.z * q.z)
    ey = 2.0 * (q.x * q.y + q.w * q.z)
    ez = 2.0 * (q.x * q.z - q.w * q.y)
    return math.atan2(math.hypot(ex, ey), ez)
