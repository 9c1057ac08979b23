"""Rigid-body equations of motion: 6-DOF (quaternion), 1-DOF vertical, 3-DOF attitude only.

Frames (REP-103): the world frame is ENU with its origin at the launch pad; the body frame
is FLU (x out of the nose, z "up" when the rocket lies level). The attitude is the unit
quaternion ``q = (w, x, y, z)`` (scalar first) that rotates body vectors into the world:
``v_enu = R(q) v_flu``.

Equations (USU ACS thesis eqs 2.5-2.9 for the rotation; Newton for the translation; the
state is the centre of mass, so the CG's slow motion inside the body is not integrated):

    d(position_enu)/dt = velocity_enu
    d(velocity_enu)/dt = force_enu / m
    dq/dt              = 1/2 q (x) (0, omega_flu)          (quaternion kinematics)
    d(omega_flu)/dt    = I^-1 (moment_flu - omega_flu x I omega_flu)   (Euler's equations)

The rate of change of the inertia tensor (and jet damping) is not included: I varies
slowly on a burn time scale and enters through the mass properties each bus step.

The 1-DOF vertical mode (VT paper section 1.4; Stanford paper's 1-DOF flight) integrates
height and vertical velocity only; the 3-DOF attitude mode (USU thesis chapter 2) the
quaternion and body rates only, with the translation frozen.

States are frozen dataclasses with named fields; the integrator (``models.integrator``)
moves them with ``advanced(rate, dt)`` and re-normalises the quaternion in ``projected()``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from hybrid_sitl.models.errors import ParameterError, require, require_positive

__all__ = [
    "AttitudeRate",
    "AttitudeState",
    "BodyMass",
    "RigidBodyRate",
    "RigidBodyState",
    "VerticalRate",
    "VerticalState",
    "angular_acceleration",
    "attitude_derivative",
    "derivative",
    "kinetic_energy_j",
    "projected_packed",
    "quat_from_axis_angle",
    "quat_from_elevation_azimuth",
    "quat_multiply",
    "quat_to_matrix",
    "quaternion_rate",
    "rates_6dof",
    "rotate_to_body",
    "rotate_to_world",
    "rotation_entries",
    "vertical_derivative",
]


# --- quaternions ---------------------------------------------------------------------------

def quat_multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product p (x) q of two (w, x, y, z) quaternions."""
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return np.array([
        pw * qw - px * qx - py * qy - pz * qz,
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
    ])


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrix R(q) (body -> world) of a unit (w, x, y, z) quaternion."""
    w, x, y, z = q.tolist() if isinstance(q, np.ndarray) else q
    return np.array(rotation_entries(w, x, y, z)).reshape(3, 3)


def rotation_entries(w: float, x: float, y: float, z: float) -> tuple[float, ...]:
    """The nine entries of R(q), row by row, for a unit quaternion given as floats."""
    return (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
            2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
            2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y))


def quat_from_axis_angle(axis: np.ndarray, angle_rad: float) -> np.ndarray:
    """The unit quaternion of a rotation by ``angle_rad`` about ``axis`` (right hand)."""
    a = np.asarray(axis, dtype=float)
    n = float(np.linalg.norm(a))
    if n == 0.0:
        raise ParameterError("axis", a.tolist(), "must be a non-zero vector")
    s = math.sin(0.5 * angle_rad) / n
    return np.array([math.cos(0.5 * angle_rad), a[0] * s, a[1] * s, a[2] * s])


def quat_from_elevation_azimuth(elevation_rad: float, azimuth_rad: float) -> np.ndarray:
    """Attitude of a rocket whose nose (body x) points at ``elevation`` above the horizon and
    ``azimuth`` (compass: clockwise from north). Body y stays horizontal (no bank).

    R = Rz(psi) Ry(-elevation) with heading psi = pi/2 - azimuth measured from east, so
    body x = (cos(el) sin(az), cos(el) cos(az), sin(el)) in ENU. Vertical: pitch -90 deg
    about body y in REP-103 terms (a "90 deg pitch-up" rocket).
    """
    psi = 0.5 * math.pi - azimuth_rad
    qz = np.array([math.cos(0.5 * psi), 0.0, 0.0, math.sin(0.5 * psi)])
    qy = np.array([math.cos(-0.5 * elevation_rad), 0.0, math.sin(-0.5 * elevation_rad), 0.0])
    return quat_multiply(qz, qy)


def rotate_to_world(q: np.ndarray, v_flu: np.ndarray) -> np.ndarray:
    """A body (FLU) vector expressed in the world (ENU) frame."""
    return quat_to_matrix(q) @ v_flu


def rotate_to_body(q: np.ndarray, v_enu: np.ndarray) -> np.ndarray:
    """A world (ENU) vector expressed in the body (FLU) frame."""
    return quat_to_matrix(q).T @ v_enu


def _normalised(q: np.ndarray) -> np.ndarray:
    return np.array(_unit_quaternion(*q.tolist()))


def _unit_quaternion(w: float, x: float, y: float, z: float
                     ) -> tuple[float, float, float, float]:
    """(w, x, y, z) scaled to unit norm, sign chosen so that w >= 0 (the same rotation)."""
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if w < 0.0:
        n = -n
    return w / n, x / n, y / n, z / n


def projected_packed(y: list[float]) -> list[float]:
    """A packed 6-DOF state (position, velocity, quaternion, rates: 13 floats) with a unit
    quaternion, as :meth:`RigidBodyState.projected` (the float integrator's projection)."""
    y[6:10] = _unit_quaternion(y[6], y[7], y[8], y[9])
    return y


def _vec3(name: str, v: object) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    require(a.shape == (3,) and bool(np.all(np.isfinite(a))), name, v,
            "must be 3 finite numbers")
    return a


# --- mass ----------------------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class BodyMass:
    """Mass and inertia tensor about the CG in FLU, with the inverse cached."""

    mass_kg: float
    inertia_flu_kg_m2: np.ndarray
    inverse_inertia_flu: np.ndarray = field(init=False, repr=False, compare=False)
    inertia_rows: tuple = field(init=False, repr=False, compare=False)
    inverse_rows: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        require_positive("mass_kg", self.mass_kg)
        inertia = np.asarray(self.inertia_flu_kg_m2, dtype=float)
        require(inertia.shape == (3, 3), "inertia_flu_kg_m2", inertia.tolist(),
                "must be a symmetric 3x3 matrix")
        (a, b, c), (d, e, f), (g, h, i) = rows = inertia.tolist()
        scale = max(abs(x) for row in rows for x in row) + 1e-300
        require(max(abs(b - d), abs(c - g), abs(f - h)) <= 1e-9 * scale,
                "inertia_flu_kg_m2", rows, "must be a symmetric 3x3 matrix")
        # Sylvester's criterion on the leading minors; the inverse from the adjugate.
        minor2 = a * e - b * d
        det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
        if not (a > 0.0 and minor2 > 0.0 and det > 0.0 and math.isfinite(det)):
            raise ParameterError("inertia_flu_kg_m2", rows, "must be positive definite")
        inverse = ((e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det,
                   (f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det,
                   (d * h - e * g) / det, (b * g - a * h) / det, minor2 / det)
        object.__setattr__(self, "inertia_flu_kg_m2", inertia)
        object.__setattr__(self, "inverse_inertia_flu", np.array(inverse).reshape(3, 3))
        object.__setattr__(self, "inertia_rows", tuple(map(tuple, rows)))
        object.__setattr__(self, "inverse_rows", (inverse[0:3], inverse[3:6], inverse[6:9]))


# --- 6-DOF ---------------------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class RigidBodyState:
    """Position and velocity of the CG in the world, attitude and body rates.

    The four fields are views of one 13-vector (position, velocity, attitude, body rates),
    so that ``advanced`` is one numpy operation instead of eight (the integrator's hot path).
    """

    position_enu_m: np.ndarray
    velocity_enu_m_s: np.ndarray
    attitude_wxyz: np.ndarray
    omega_flu_rad_s: np.ndarray
    packed: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        p = _vec3("position_enu_m", self.position_enu_m)
        v = _vec3("velocity_enu_m_s", self.velocity_enu_m_s)
        w = _vec3("omega_flu_rad_s", self.omega_flu_rad_s)
        q = np.asarray(self.attitude_wxyz, dtype=float)
        require(q.shape == (4,) and bool(np.all(np.isfinite(q))) and float(q @ q) > 0.0,
                "attitude_wxyz", self.attitude_wxyz, "must be a non-zero quaternion (w,x,y,z)")
        _set_packed(self, np.concatenate([p, v, q, w]))

    def advanced(self, rate: RigidBodyRate, dt_s: float) -> RigidBodyState:
        """``self + dt_s * rate`` (quaternion not re-normalised)."""
        return _fast_state(self.packed + dt_s * rate.packed)

    def projected(self) -> RigidBodyState:
        """The same state with a unit quaternion."""
        return _fast_state(np.array(projected_packed(self.packed.tolist())))

    @classmethod
    def from_packed(cls, y: Sequence[float] | np.ndarray) -> RigidBodyState:
        """The state of 13 packed floats (position, velocity, attitude, rates), trusted to
        be finite (the integrator's own output): no validation."""
        return _fast_state(np.array(y, dtype=float))

    def rotation(self) -> np.ndarray:
        """R(q): body (FLU) -> world (ENU)."""
        return quat_to_matrix(self.attitude_wxyz)

    def nose_direction_enu(self) -> np.ndarray:
        """Unit vector of body x in the world frame."""
        return self.rotation()[:, 0]


def _set_packed(obj: RigidBodyState | RigidBodyRate, y: np.ndarray) -> None:
    """Set the four 3/4/4/3 fields of a state or rate as views of the 13-vector ``y``."""
    names = obj.__dataclass_fields__
    a, b, c, d = (n for n in names if n != "packed")
    object.__setattr__(obj, "packed", y)
    object.__setattr__(obj, a, y[0:3])
    object.__setattr__(obj, b, y[3:6])
    object.__setattr__(obj, c, y[6:10])
    object.__setattr__(obj, d, y[10:13])


def _fast_state(y: np.ndarray) -> RigidBodyState:
    """Construct from a 13-vector without validation (inside the integrator it is good)."""
    s = object.__new__(RigidBodyState)
    object.__setattr__(s, "packed", y)
    object.__setattr__(s, "position_enu_m", y[0:3])
    object.__setattr__(s, "velocity_enu_m_s", y[3:6])
    object.__setattr__(s, "attitude_wxyz", y[6:10])
    object.__setattr__(s, "omega_flu_rad_s", y[10:13])
    return s


@dataclass(frozen=True, slots=True)
class RigidBodyRate:
    """Time derivative of :class:`RigidBodyState`, field by field (views of one 13-vector,
    as the state)."""

    velocity_enu_m_s: np.ndarray
    acceleration_enu_m_s2: np.ndarray
    attitude_rate_wxyz_per_s: np.ndarray
    angular_acceleration_flu_rad_s2: np.ndarray
    packed: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _set_packed(self, np.concatenate([
            np.asarray(self.velocity_enu_m_s, float),
            np.asarray(self.acceleration_enu_m_s2, float),
            np.asarray(self.attitude_rate_wxyz_per_s, float),
            np.asarray(self.angular_acceleration_flu_rad_s2, float)]))


def _fast_rate(y: np.ndarray) -> RigidBodyRate:
    r = object.__new__(RigidBodyRate)
    object.__setattr__(r, "packed", y)
    object.__setattr__(r, "velocity_enu_m_s", y[0:3])
    object.__setattr__(r, "acceleration_enu_m_s2", y[3:6])
    object.__setattr__(r, "attitude_rate_wxyz_per_s", y[6:10])
    object.__setattr__(r, "angular_acceleration_flu_rad_s2", y[10:13])
    return r


def angular_acceleration(omega_flu_rad_s: np.ndarray, moment_flu_nm: np.ndarray,
                         mass: BodyMass) -> np.ndarray:
    """Euler's equations I w' = M - w x (I w) (USU eq. 2.7) solved for w'."""
    return np.array(_angular_acceleration(tuple(map(float, omega_flu_rad_s)),
                                          tuple(map(float, moment_flu_nm)), mass))


def _angular_acceleration(w: tuple[float, ...] | list[float], m: tuple[float, ...],
                          mass: BodyMass) -> tuple[float, float, float]:
    """USU eq. 2.7 written out in floats: numpy's cross and matmul on 3x3 cost more than
    the arithmetic."""
    wx, wy, wz = w
    mx, my, mz = m
    (a, b, c), (d, e, f), (g, h, i) = mass.inertia_rows
    hx, hy, hz = a * wx + b * wy + c * wz, d * wx + e * wy + f * wz, g * wx + h * wy + i * wz
    rx = mx - (wy * hz - wz * hy)
    ry = my - (wz * hx - wx * hz)
    rz = mz - (wx * hy - wy * hx)
    (a, b, c), (d, e, f), (g, h, i) = mass.inverse_rows
    return (a * rx + b * ry + c * rz, d * rx + e * ry + f * rz, g * rx + h * ry + i * rz)


def quaternion_rate(q: np.ndarray, omega_flu_rad_s: np.ndarray) -> np.ndarray:
    """dq/dt = 1/2 q (x) (0, w) for body rates w (USU eq. 2.9 in Hamilton form)."""
    return np.array(_quaternion_rate(tuple(map(float, q)), tuple(map(float, omega_flu_rad_s))))


def _quaternion_rate(q: tuple[float, ...] | list[float], w: tuple[float, ...] | list[float]
                     ) -> tuple[float, float, float, float]:
    qw, qx, qy, qz = q
    wx, wy, wz = w
    return (-0.5 * (qx * wx + qy * wy + qz * wz),
            0.5 * (qw * wx + qy * wz - qz * wy),
            0.5 * (qw * wy - qx * wz + qz * wx),
            0.5 * (qw * wz + qx * wy - qy * wx))


def derivative(t_s: float, state: RigidBodyState, force_enu_n: np.ndarray | tuple,
               moment_flu_nm: np.ndarray | tuple, mass: BodyMass) -> RigidBodyRate:
    """6-DOF rates for the total force (world) and moment about the CG (body); force and
    moment are any 3-sequences of floats."""
    del t_s
    fx, fy, fz = force_enu_n
    mx, my, mz = moment_flu_nm
    return _fast_rate(np.array(rates_6dof(state.packed.tolist(), fx, fy, fz, mx, my, mz,
                                          mass)))


def rates_6dof(y: list[float] | tuple[float, ...], fx: float, fy: float, fz: float,
               mx: float, my: float, mz: float, mass: BodyMass) -> tuple[float, ...]:
    """``derivative`` on a packed state (13 floats: position, velocity, quaternion, body
    rates) for the force (ENU) and moment (FLU) components; the 13 rates in the same order.
    Floats throughout: this is the 6-DOF integrator's hot path."""
    m = mass.mass_kg
    w = (y[10], y[11], y[12])
    return (y[3], y[4], y[5], fx / m, fy / m, fz / m,
            *_quaternion_rate((y[6], y[7], y[8], y[9]), w),
            *_angular_acceleration(w, (mx, my, mz), mass))


def kinetic_energy_j(state: RigidBodyState, mass: BodyMass) -> float:
    """Translational plus rotational kinetic energy."""
    w = state.omega_flu_rad_s
    v = state.velocity_enu_m_s
    return 0.5 * mass.mass_kg * float(v @ v) + 0.5 * float(w @ (mass.inertia_flu_kg_m2 @ w))


# --- 1-DOF vertical ------------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class VerticalState:
    """Height of the CG above the pad and its vertical velocity (VT paper's h, v)."""

    height_m: float
    velocity_up_m_s: float

    def advanced(self, rate: VerticalRate, dt_s: float) -> VerticalState:
        """``self + dt_s * rate``."""
        return VerticalState(self.height_m + dt_s * rate.velocity_up_m_s,
                             self.velocity_up_m_s + dt_s * rate.acceleration_up_m_s2)

    def projected(self) -> VerticalState:
        """No invariants."""
        return self


@dataclass(frozen=True, slots=True)
class VerticalRate:
    """Time derivative of :class:`VerticalState`."""

    velocity_up_m_s: float
    acceleration_up_m_s2: float


def vertical_derivative(t_s: float, state: VerticalState, force_up_n: float,
                        mass_kg: float) -> VerticalRate:
    """dh/dt = v, dv/dt = F / m (VT paper section 1.4)."""
    del t_s
    return VerticalRate(state.velocity_up_m_s, force_up_n / mass_kg)


# --- 3-DOF attitude ------------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class AttitudeState:
    """Attitude quaternion and body rates (USU thesis chapter 2)."""

    attitude_wxyz: np.ndarray
    omega_flu_rad_s: np.ndarray

    def advanced(self, rate: AttitudeRate, dt_s: float) -> AttitudeState:
        """``self + dt_s * rate`` (quaternion not re-normalised)."""
        return AttitudeState(self.attitude_wxyz + dt_s * rate.attitude_rate_wxyz_per_s,
                             self.omega_flu_rad_s + dt_s * rate.angular_acceleration_flu_rad_s2)

    def projected(self) -> AttitudeState:
        """The same state with a unit quaternion."""
        return AttitudeState(_normalised(self.attitude_wxyz), self.omega_flu_rad_s)


@dataclass(frozen=True, slots=True)
class AttitudeRate:
    """Time derivative of :class:`AttitudeState`."""

    attitude_rate_wxyz_per_s: np.ndarray
    angular_acceleration_flu_rad_s2: np.ndarray


def attitude_derivative(t_s: float, state: AttitudeState, moment_flu_nm: np.ndarray,
                        mass: BodyMass) -> AttitudeRate:
    """Quaternion kinematics and Euler's equations with the translation frozen."""
    del t_s
    return AttitudeRate(quaternion_rate(state.attitude_wxyz, state.omega_flu_rad_s),
                        angular_acceleration(state.omega_flu_rad_s, moment_flu_nm, mass))
