"""Phase-plane bang-bang attitude control with a linear hysteresis band (USU thesis ch. 3).

Each controlled axis is its own phase plane of body-axis angle error ``theta'`` (horizontal)
and rate error ``omega_a`` (vertical); pitch and yaw are decided independently, roll
optionally with the same law (section 3.2). Everything here is plain floats: the controller
runs it at 1 kHz.

The law (eqs 3.7-3.11):
- target envelope: ``|theta'| <= theta_TE`` (the user's angle limit, its half-width) and
  ``|omega_a| <= omega_TE`` with ``omega_TE = N t_min / I_a`` (eq. 3.11: the rate change of
  one minimum burn, N the control torque of one thruster about the axis, I_a the axis'
  moment of inertia, t_min the minimum thruster activation time; the envelope's full height
  is twice that, "a positive or negative-induced burn", section 3.0);
- switching lines of slope ``-1/tau`` (eq. 3.9) through the envelope's corners (eq. 3.10):
  ``omega_1 = -theta'/tau + (omega_TE + theta_TE/tau)`` (upper, eq. 3.10a) and
  ``omega_2 = -theta'/tau - (omega_TE + theta_TE/tau)`` (lower, eq. 3.10b). The band
  between them is the hysteresis band (eqs 3.7-3.8 give its widths through Wertz's system
  gain K, which the thesis never sets: the intercepts of eq. 3.10 fix it instead);
- above the upper line the axis fires for a negative torque, below the lower line for a
  positive one, inside the band it coasts; a burn lasts at least ``t_min`` even when the
  state re-enters the band before that ("thruster activation within the hysteresis band may
  only occur if the MTAT has not been exceeded at the time of entry").

``tau``: the thesis gives "2.5 sec^-1" (section 6.0). A slope of -2.5 1/s would put its
case 4 start (zero angle, 5 deg/s) inside the band (the upper line crosses zero angle at
1.59 + 7.5 = 9.1 deg/s), where section 6.4 says it starts outside and burns at once; with
``tau = 2.5 s`` (slope -0.4 1/s) the line crosses at 2.8 deg/s, case 4 starts outside and
cases 1-3 inside, as the thesis describes. So ``tau`` is a time constant in seconds.

The corners and the half-height are the printed ones (eq. 3.10: ``+ (omega_TE +
theta_TE/tau)``; section 3.0: the height "twice the value of the minimum induced angular
velocity change"), and cases 1-3 bear them out: case 1 coasts at 5 deg/s to the upper line
at ``tau (omega_TE + theta_TE/tau - 5 deg/s)`` = 70 deg before its first burn (the thesis:
"displaced by as much as 82 degrees"). Lines through the other corners, or a half-height of
``N t_min / (2 I_a)``, lower cases 1-3's deviations well below the thesis' (docs/acs.md).

Angle errors (section 3.1): the attitude is given as aerospace Euler angles (bank phi,
elevation theta, azimuth psi: the 3-2-1 sequence of the FRD body relative to local
north-east-down, the thesis' frames), converted from our quaternion (FLU body -> ENU world)
by ``models.frames.euler_angles``. :func:`errors_euler` is eq. 3.5 (the target's nose
direction seen in the body, eqs 3.2-3.4; exact for a level target, theta_0 = 0),
:func:`errors_small_angle` eq. 3.6. Both return the errors about the FLU body axes
(REP-103): roll about x is the thesis' phi', but FLU y and z point opposite to FRD y and z,
so the pitch and yaw errors are -theta' and -psi'; the FLU body rates (``/vehicle/odom``
twist) are the matching rate errors, so each phase plane keeps the thesis' orientation
(d error / dt = rate).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from hybrid_sitl.models.errors import require, require_positive

__all__ = ["AxisLaw", "AxisState", "decide", "envelope_rate_rad_s", "errors_euler",
           "errors_small_angle", "switching_lines", "wrap_pi"]

TWO_PI = 2.0 * math.pi


def wrap_pi(angle_rad: Any) -> Any:
    """``angle_rad`` (a float or an array) wrapped into [-pi, pi)."""
    return (angle_rad + math.pi) % TWO_PI - math.pi


def envelope_rate_rad_s(torque_nm: float, inertia_kg_m2: float,
                        min_activation_time_s: float) -> float:
    """Target envelope half-height ``omega_TE = N t_min / I_a`` [rad/s] (USU eq. 3.11)."""
    require_positive("torque_nm", torque_nm)
    require_positive("inertia_kg_m2", inertia_kg_m2)
    require_positive("min_activation_time_s", min_activation_time_s)
    return torque_nm * min_activation_time_s / inertia_kg_m2


@dataclass(frozen=True, slots=True)
class AxisLaw:
    """The phase-plane law of one axis (module docstring): ``tau`` [s], envelope half-width
    [rad] and half-height [rad/s], minimum activation time [ns]."""

    time_constant_s: float
    angle_limit_rad: float
    rate_limit_rad_s: float
    min_on_ns: int

    def __post_init__(self) -> None:
        require(self.time_constant_s > 0.0, "time_constant_s", self.time_constant_s,
                "must be > 0 (the switching lines' slope is -1/time_constant_s)")
        require(self.angle_limit_rad > 0.0, "angle_limit_rad", self.angle_limit_rad,
                "must be > 0 (the target envelope's half-width)")
        require(self.rate_limit_rad_s > 0.0, "rate_limit_rad_s", self.rate_limit_rad_s,
                "must be > 0 (the target envelope's half-height, eq. 3.11)")
        require(self.min_on_ns > 0, "min_on_ns", self.min_on_ns, "must be > 0")

    @property
    def intercept_rad_s(self) -> float:
        """``omega_TE + theta_TE / tau``: where the upper line crosses zero angle."""
        return self.rate_limit_rad_s + self.angle_limit_rad / self.time_constant_s


def switching_lines(angle_error_rad: float, law: AxisLaw) -> tuple[float, float]:
    """Rate error on the upper and lower switching line at ``angle_error_rad`` [rad/s]
    (USU eqs 3.10a and 3.10b)."""
    s = -angle_error_rad / law.time_constant_s
    b = law.intercept_rad_s
    return s + b, s - b


@dataclass(frozen=True, slots=True)
class AxisState:
    """One axis: the sign of the commanded torque (-1, 0, +1) and when that burn began."""

    torque: int = 0
    since_ns: int = 0


COAST = AxisState()


def decide(angle_error_rad: float, rate_error_rad_s: float, t_ns: int, state: AxisState,
           law: AxisLaw) -> AxisState:
    """The axis' command at ``t_ns`` (section 3.2): fire against the rate above the upper or
    below the lower switching line, coast inside the band, but keep a burn going until it has
    lasted the minimum activation time."""
    if state.torque != 0 and t_ns - state.since_ns < law.min_on_ns:
        return state
    s = -angle_error_rad / law.time_constant_s
    b = law.intercept_rad_s
    if rate_error_rad_s > s + b:
        want = -1
    elif rate_error_rad_s < s - b:
        want = 1
    else:
        want = 0
    if want == state.torque:
        return state
    return AxisState(want, t_ns) if want else COAST


def _lib(x: Any) -> Any:
    """``math`` for a float (the controller's hot path), ``numpy`` for arrays (summaries)."""
    return math if isinstance(x, float) else np


def _clip1(lib: Any, x: Any) -> Any:
    return max(-1.0, min(1.0, x)) if lib is math else np.clip(x, -1.0, 1.0)


def errors_euler(bank: Any, elevation: Any, azimuth: Any, bank0: Any, elevation0: Any,
                 azimuth0: Any) -> tuple[Any, Any, Any]:
    """Body-axis angle errors about FLU x, y, z [rad] from Euler angles, USU eq. 3.5
    (floats, or arrays of them).

    The target's nose direction seen in the body (eq. 3.2 with the angle differences):
    ``x = c(dth) c(dps)``, ``y = s(ph) s(dth) c(dps) - c(ph) s(dps)``,
    ``z = c(ph) s(dth) c(dps) + s(ph) s(dps)``; ``theta' = atan(z / x)`` (eq. 3.3, as atan2
    so that errors beyond 90 deg keep their quadrant), ``psi' = asin(-y)`` (eq. 3.4), roll
    ``phi' = phi - phi_0``. Returned in FLU: ``(phi', -theta', -psi')``.
    """
    lib = _lib(bank)
    dth = elevation - elevation0
    dps = wrap_pi(azimuth - azimuth0)
    sph, cph = lib.sin(bank), lib.cos(bank)
    sth, cth = lib.sin(dth), lib.cos(dth)
    sps, cps = lib.sin(dps), lib.cos(dps)
    x = cth * cps
    y = sph * sth * cps - cph * sps
    z = cph * sth * cps + sph * sps
    return wrap_pi(bank - bank0), -lib.atan2(z, x), -lib.asin(_clip1(lib, -y))


def errors_small_angle(bank: Any, elevation: Any, azimuth: Any, bank0: Any,
                       elevation0: Any, azimuth0: Any) -> tuple[Any, Any, Any]:
    """Body-axis angle errors about FLU x, y, z [rad], small-angle form USU eq. 3.6 (eq. 2.5
    times the perturbation time; floats or arrays): ``phi' = dphi - dpsi s(theta)``,
    ``theta' = dtheta c(phi) + dpsi s(phi) c(theta_0)``,
    ``psi' = -dtheta s(phi) + dpsi c(phi) c(theta_0)``; returned as ``(phi', -theta',
    -psi')``."""
    lib = _lib(bank)
    dth = elevation - elevation0
    dps = wrap_pi(azimuth - azimuth0)
    sph, cph = lib.sin(bank), lib.cos(bank)
    c0 = lib.cos(elevation0)
    phi_p = wrap_pi(bank - bank0) - dps * lib.sin(elevation)
    theta_p = dth * cph + dps * sph * c0
    psi_p = -dth * sph + dps * cph * c0
    return phi_p, -theta_p, -psi_p
