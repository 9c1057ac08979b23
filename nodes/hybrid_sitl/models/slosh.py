"""Fuel slosh: the spring-mass-damper equivalent model of USU thesis chapter 5 (Ibrahim's
model with the thesis' corrections), in pitch and yaw, as an internal load of the vehicle.

Equivalent model of an upright cylindrical tank (radius R, fill height h = m_f / (rho pi R^2),
eq. 5.1) under a longitudinal acceleration g (the fluid settled aft, its free surface
toward the nose): a rigid mass m0 with inertia I0 at -h0 from the fluid's CG plus, per mode
n, a mass m_n at +h_n on a spring k_n = m_n w_n^2 with damping 2 zeta m_n w_n (eq. 5.9):
- w_n^2 = xi_n g / R tanh(xi_n h / R) (eq. 5.5), xi_n the roots of J1' (scipy);
- m_n = 2 m_f R tanh(xi_n h / R) / (xi_n h (xi_n^2 - 1)) (eq. 5.24, its trend Fig. 5.4);
- h_n = h/2 [1 - 4R tanh(xi_n h / 2R) / (xi_n h)] (eq. 5.25);
- I_f = m_f [h^2/12 + R^2/4 - 4 R^2 sum (1 - 2R tanh(xi_n h / 2R) / (xi_n h)) / (xi_n
  (xi_n^2 - 1))] with the thesis' 4 R^2 in place of Ibrahim's 8 R^2 (eq. 5.28 for 5.26);
  the solid fluid's I_s = m_f (h^2/12 + R^2/4) (eq. 5.27);
- m0 = m_f - sum m_n (eq. 5.2), m0 h0 = sum m_n h_n (eq. 5.4), I0 = I_f - m0 h0^2 -
  sum m_n h_n^2 (eq. 5.3).
Mode n obeys eq. 5.10, m_n (z'' + z_n'' + h_n theta'') + k_n z_n + 2 zeta m_n w_n z_n' -
m_n g theta = 0: the tank's lateral acceleration at the mass and the lateral part of the
effective gravity drive it. Under pure pitching the fluid's force and moment on the tank
are eqs 5.14 and 5.15 (with the thesis' sign on m0 h0: :func:`hydrodynamic_force_moment`),
for a harmonic pitching theta = Theta sin(W t) eqs 5.20 and 5.21
(:func:`harmonic_force_moment`, which replace Ibrahim's 5.22-5.23), and the thesis steps
eq. 5.10 in discrete time through the bilinear transform (section 5.5, eqs 5.29-5.37:
:func:`discrete_response`). The tests check our integration against both.

In the vehicle (:class:`SloshLoad`, ``models.dynamics.base.InternalLoad``): each mode has a
lateral displacement and velocity in the body y and z directions (yaw and pitch planes),
with the mass at x_n = x_f + h_n along FLU x from the vehicle's CG (x_f: the fluid's CG).
Its drive is the lateral part, in the body, of ``g_vec - a_cg - alpha x r_n`` (gravity,
the CG's acceleration and the angular acceleration of that stage: linear sloshing, the
products of rates are left out); the settling acceleration that sets w_n is the constant
``longitudinal_acceleration_m_s2`` (the thesis' g; the thesis gives no value for its orbit,
we assume 1 g). The vehicle feels each spring and damper: force m_n (w_n^2 z_n + 2 zeta w_n
z_n') along the displacement at x_n, and its moment about the CG (pitch M_y = -x_n F_z, yaw
M_z = x_n F_y). The modes are separate bodies, so the vehicle's pitch and yaw inertia
(which holds the fluid as a solid: Table 2.1's GLOM tensor) loses what they and the
non-rotating fluid carry: ``(I_s - I_f) + sum m_n x_n^2`` (:meth:`SloshLoad.inertia_loss`;
at low frequency the modes give their sum m_n x_n^2 back and the fluid's inertia is I_f,
as the model requires). The mass and CG are kept (translation counts the modal masses twice
laterally: a small error in 6-DOF, none in the 3-DOF mode, whose translation is frozen).
Roll slosh is not modelled (as in the thesis).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from operator import mul

import numpy as np
from scipy.special import jnp_zeros

from hybrid_sitl.models.errors import require, require_positive, require_range
from hybrid_sitl.models.frames import Rotation, rotation_entries, to_body, to_world
from hybrid_sitl.models.loads import HeldInputs

__all__ = ["SloshLoad", "SloshModes", "SloshParams", "discrete_response",
           "harmonic_force_moment", "hydrodynamic_force_moment", "inertia_ratios",
           "modal_mass_ratios", "slosh_modes"]

G0_M_S2 = 9.80665
Vec3 = tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class SloshParams:
    """The tank, its fluid and the model's modes (USU Table 6.1 for the defaults' sources)."""

    fluid_mass_kg: float
    fluid_density_kg_m3: float
    tank_radius_m: float
    tank_length_m: float
    fluid_cg_from_nose_m: float
    damping_ratio: float = 0.7
    modes: int = 10
    longitudinal_acceleration_m_s2: float = G0_M_S2

    def __post_init__(self) -> None:
        require_positive("fluid_mass_kg", self.fluid_mass_kg)
        require_positive("fluid_density_kg_m3", self.fluid_density_kg_m3)
        require_positive("tank_radius_m", self.tank_radius_m)
        require_positive("tank_length_m", self.tank_length_m)
        require_range("damping_ratio", self.damping_ratio, 0.0, 10.0)
        require(1 <= self.modes <= 40, "modes", self.modes, "must be in [1, 40]")
        require(self.longitudinal_acceleration_m_s2 > 0.0, "longitudinal_acceleration_m_s2",
                self.longitudinal_acceleration_m_s2,
                "must be > 0 (the settling acceleration that gives the modes their "
                "frequencies, eq. 5.5)")
        h = self.fill_height_m
        full = self.fluid_density_kg_m3 * math.pi * self.tank_radius_m ** 2 * self.tank_length_m
        require(h <= self.tank_length_m * (1.0 + 1e-9), "fluid_mass_kg", self.fluid_mass_kg,
                f"would stand {h:.4g} m high in the {self.tank_length_m:g} m tank at "
                f"{self.fluid_density_kg_m3:g} kg/m3 (eq. 5.1): at most {full:.4g} kg")

    @property
    def fill_height_m(self) -> float:
        """Undisturbed fluid height h = m_f / (rho pi R^2) (USU eq. 5.1)."""
        return self.fluid_mass_kg / (self.fluid_density_kg_m3 * math.pi
                                     * self.tank_radius_m ** 2)


@dataclass(frozen=True, slots=True)
class SloshModes:
    """The equivalent model's parameters (module docstring), modes first to last."""

    mass_kg: tuple[float, ...]          # m_n
    height_m: tuple[float, ...]         # h_n above the fluid's CG (toward the surface)
    omega_rad_s: tuple[float, ...]      # w_n
    damping_ratio: float
    rigid_mass_kg: float                # m0
    rigid_height_m: float               # h0 (the rigid mass sits at -h0)
    rigid_inertia_kg_m2: float          # I0 about the rigid mass
    fluid_inertia_kg_m2: float          # I_f (eq. 5.28) about the fluid's CG
    solid_inertia_kg_m2: float          # I_s (eq. 5.27)


def _roots(n: int) -> list[float]:
    return [float(x) for x in jnp_zeros(1, n)]


def modal_mass_ratios(h_over_r: float, n: int) -> list[float]:
    """m_n / m_f for n = 1..``n`` (USU eq. 5.24; the curves of Fig. 5.4)."""
    require_positive("h_over_r", h_over_r)
    return [2.0 * math.tanh(x * h_over_r) / (x * h_over_r * (x * x - 1.0)) for x in _roots(n)]


def _inertia_sum(h_over_r: float, roots: Sequence[float], coefficient: float) -> float:
    """The eq. 5.26/5.28 bracket over R^2 m_f: h^2/(12 R^2) + 1/4 - coefficient sum."""
    s = sum((1.0 - 2.0 * math.tanh(x * h_over_r / 2.0) / (x * h_over_r)) / (x * (x * x - 1.0))
            for x in roots)
    return h_over_r ** 2 / 12.0 + 0.25 - coefficient * s


def inertia_ratios(h_over_r: float, n: int, coefficient: float = 4.0) -> tuple[float, float]:
    """(I0 / I_s, I_f / I_s) of a tank at ``h_over_r`` with ``n`` modes (Figs 5.5-5.6):
    eq. 5.28 with ``coefficient`` 4 (the thesis), eq. 5.26 with 8 (Ibrahim)."""
    require_positive("h_over_r", h_over_r)
    roots = _roots(n)
    solid = h_over_r ** 2 / 12.0 + 0.25
    fluid = _inertia_sum(h_over_r, roots, coefficient)
    m = modal_mass_ratios(h_over_r, n)
    hn = [h_over_r / 2.0 * (1.0 - 4.0 * math.tanh(x * h_over_r / 2.0) / (x * h_over_r))
          for x in roots]
    m0 = 1.0 - sum(m)
    h0 = sum(a * b for a, b in zip(m, hn, strict=True)) / m0
    rigid = fluid - m0 * h0 * h0 - sum(a * b * b for a, b in zip(m, hn, strict=True))
    return rigid / solid, fluid / solid


def slosh_modes(params: SloshParams) -> SloshModes:
    """The equivalent model of ``params`` (eqs 5.1-5.5, 5.24, 5.25, 5.27, 5.28)."""
    p = params
    r, h, mf, g = p.tank_radius_m, p.fill_height_m, p.fluid_mass_kg, \
        p.longitudinal_acceleration_m_s2
    roots = _roots(p.modes)
    mass = tuple(mf * x for x in modal_mass_ratios(h / r, p.modes))
    height = tuple(h / 2.0 * (1.0 - 4.0 * r * math.tanh(x * h / (2.0 * r)) / (x * h))
                   for x in roots)
    omega = tuple(math.sqrt(x * g / r * math.tanh(x * h / r)) for x in roots)
    m0 = mf - sum(mass)
    h0 = sum(m * hn for m, hn in zip(mass, height, strict=True)) / m0
    i_f = mf * r * r * _inertia_sum(h / r, roots, 4.0)
    i0 = i_f - m0 * h0 * h0 - sum(m * hn * hn for m, hn in zip(mass, height, strict=True))
    return SloshModes(mass, height, omega, p.damping_ratio, m0, h0, i0, i_f,
                      mf * (h * h / 12.0 + r * r / 4.0))


# ------------------------------------------------------------------ the thesis' closed forms
def hydrodynamic_force_moment(modes: SloshModes, z_m: Sequence[float],
                              z_ddot_m_s2: Sequence[float], theta_rad: float,
                              theta_ddot_rad_s2: float, g_m_s2: float) -> tuple[float, float]:
    """The fluid's force along the tank's z axis and moment about its y axis under pure
    pitching about the fluid's CG (USU eqs 5.14 and 5.15) from the modal displacements and
    accelerations: ``F_z = (m0 h0 - sum m_n h_n) theta'' - sum m_n z_n''`` and
    ``M_y = (I0 + m0 h0^2) theta'' - g sum m_n z_n + sum m_n h_n (z_n'' + h_n theta'')``."""
    del theta_rad
    md = modes
    mh = sum(m * hn for m, hn in zip(md.mass_kg, md.height_m, strict=True))
    f = (md.rigid_mass_kg * md.rigid_height_m - mh) * theta_ddot_rad_s2 - sum(
        m * a for m, a in zip(md.mass_kg, z_ddot_m_s2, strict=True))
    moment = ((md.rigid_inertia_kg_m2 + md.rigid_mass_kg * md.rigid_height_m ** 2)
              * theta_ddot_rad_s2
              - g_m_s2 * sum(m * z for m, z in zip(md.mass_kg, z_m, strict=True))
              + sum(m * hn * (a + hn * theta_ddot_rad_s2)
                    for m, hn, a in zip(md.mass_kg, md.height_m, z_ddot_m_s2, strict=True)))
    return f, moment


def harmonic_force_moment(modes: SloshModes, amplitude_rad: float, frequency_rad_s: float,
                          t_s: float, g_m_s2: float) -> tuple[float, float]:
    """Steady force and moment of an undamped tank pitching as theta = Theta sin(W t)
    (USU eqs 5.20 and 5.21, from eq. 5.19 ``z_n = (g + h_n W^2) Theta sin(W t) / (w_n^2 -
    W^2)`` in eqs 5.16 and 5.15)."""
    w2 = frequency_rad_s ** 2
    s = amplitude_rad * math.sin(frequency_rad_s * t_s)
    md = modes
    terms = [(m, hn, (g_m_s2 + hn * w2) / (wn * wn - w2))
             for m, hn, wn in zip(md.mass_kg, md.height_m, md.omega_rad_s, strict=True)]
    f = w2 * s * sum(m * a for m, _, a in terms)
    moment = -s * w2 * (md.rigid_inertia_kg_m2 + md.rigid_mass_kg * md.rigid_height_m ** 2
                        + sum(m * hn * hn for m, hn, _ in terms)
                        + sum(m * (hn * w2 + g_m_s2) ** 2 / (w2 * (wn * wn - w2))
                              for (m, hn, _), wn in zip(terms, md.omega_rad_s, strict=True)))
    return f, moment


def discrete_response(modes: SloshModes, theta_rad: Sequence[float], dt_s: float,
                      g_m_s2: float) -> list[list[float]]:
    """Modal displacements z_n[i] for tank angles theta[i] sampled every ``dt_s``, starting at
    rest: the thesis' discrete-time model (section 5.5). Eq. 5.29 ``Z_n / Theta = (g - s^2
    h_n) / (s^2 + 2 zeta w_n s + w_n^2)`` through the bilinear transform s = 2/dt (z - 1) /
    (z + 1) (eq. 5.30) gives eq. 5.35 (eqs 5.36-5.37 in matrix form):
    ``z[i+1] = A z[i] - B z[i-1] + C (theta[i+1] + theta[i-1]) + 2 D theta[i]`` with
    ``A = 2 (1 - a^2) / e``, ``B = (1 - 2 zeta a + a^2) / e``, ``C = (g (dt/2)^2 - h_n) /
    e``, ``D = (g (dt/2)^2 + h_n) / e``, ``e = 1 + 2 zeta a + a^2``, ``a = w_n dt / 2``.
    Returns one list per mode."""
    half2 = (0.5 * dt_s) ** 2
    zeta = modes.damping_ratio
    out = []
    for wn, hn in zip(modes.omega_rad_s, modes.height_m, strict=True):
        a = 0.5 * wn * dt_s
        e = 1.0 + 2.0 * zeta * a + a * a
        ca, cb = 2.0 * (1.0 - a * a) / e, (1.0 - 2.0 * zeta * a + a * a) / e
        cc, cd = (g_m_s2 * half2 - hn) / e, (g_m_s2 * half2 + hn) / e
        z = [0.0] * len(theta_rad)
        for i in range(len(theta_rad) - 1):
            z_prev = z[i - 1] if i > 0 else 0.0
            th_prev = theta_rad[i - 1] if i > 0 else theta_rad[0]
            z[i + 1] = (ca * z[i] - cb * z_prev + cc * (theta_rad[i + 1] + th_prev)
                        + 2.0 * cd * theta_rad[i])
        out.append(z)
    return out


# ------------------------------------------------------------------ the vehicle's load
class SloshLoad:
    """Fuel slosh in pitch and yaw as an ``InternalLoad`` (module docstring).

    States (``size`` = 4 n): lateral displacements then velocities of the n modes in body
    y, then the same in body z [m, m/s]. ``gravity_m_s2(altitude_m)`` is the gravity at a
    CG height above the pad (None: no gravity)."""

    def __init__(self, params: SloshParams,
                 gravity_m_s2: Callable[[float], float] | None = None) -> None:
        self.params = params
        self.modes = md = slosh_modes(params)
        self.n = n = len(md.mass_kg)
        self.size = 4 * n
        self._k = [m * w * w for m, w in zip(md.mass_kg, md.omega_rad_s, strict=True)]
        self._c = [2.0 * md.damping_ratio * m * w
                   for m, w in zip(md.mass_kg, md.omega_rad_s, strict=True)]
        self._w2 = [w * w for w in md.omega_rad_s]
        self._c2 = [2.0 * md.damping_ratio * w for w in md.omega_rad_s]
        self._gravity = gravity_m_s2
        self._cg: float | None = None
        self._x: list[float] = []
        self._kc: list[float] = []
        self._kcx: list[float] = []
        self._pose: Sequence[float] | None = None
        self._r: Rotation = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)   # set with _pose

    def initial(self) -> list[float]:
        """At rest in the tank."""
        return [0.0] * self.size

    def positions_m(self, cg_from_nose_m: float) -> list[float]:
        """x_n: each modal mass along FLU x from the vehicle's CG [m]."""
        if cg_from_nose_m != self._cg:
            x_f = cg_from_nose_m - self.params.fluid_cg_from_nose_m
            self._x = [x_f + hn for hn in self.modes.height_m]
            # spring then damper coefficients, matching one axis' (u..., v...) states
            self._kc = self._k + self._c
            self._kcx = ([k * x for k, x in zip(self._k, self._x, strict=True)]
                         + [c * x for c, x in zip(self._c, self._x, strict=True)])
            self._cg = cg_from_nose_m
        return self._x

    def _rotation(self, pose: Sequence[float]) -> Rotation:
        """R(q) of ``pose``, kept for the other call of the same stage (same object)."""
        if pose is not self._pose:
            self._pose = pose
            self._r = rotation_entries(pose[6], pose[7], pose[8], pose[9])
        return self._r

    def inertia_loss(self, cg_from_nose_m: float) -> float:
        """What the pitch and yaw inertia about the CG lose to the modes and the fluid that
        does not turn with the tank: ``(I_s - I_f) + sum m_n x_n^2`` [kg m^2]."""
        md = self.modes
        x = self.positions_m(cg_from_nose_m)
        return (md.solid_inertia_kg_m2 - md.fluid_inertia_kg_m2
                + sum(m * xn * xn for m, xn in zip(md.mass_kg, x, strict=True)))

    def rigid_inertia(self, inertia_kg_m2: np.ndarray, cg_from_nose_m: float) -> np.ndarray:
        """A vehicle inertia tensor about its CG (FLU, holding the fluid as a solid) without
        :meth:`inertia_loss` in pitch and yaw: what the rigid body keeps."""
        loss = self.inertia_loss(cg_from_nose_m)
        least = min(float(inertia_kg_m2[1, 1]), float(inertia_kg_m2[2, 2]))
        require(loss < least, "fluid_mass_kg", self.params.fluid_mass_kg,
                f"its sloshing part carries {loss:.4g} kg m^2 of pitch and yaw inertia, more "
                f"than the vehicle's {least:.4g} kg m^2")
        out = np.array(inertia_kg_m2, dtype=float)
        out[1, 1] -= loss
        out[2, 2] -= loss
        return out

    def force_moment(self, t_s: float, pose: Sequence[float], x: Sequence[float],
                     held: HeldInputs) -> tuple[Vec3, Vec3]:
        """The springs' and dampers' force on the vehicle (ENU) and moment about its CG
        (FLU): per axis F = sum (k_n u_n + c_n v_n), M = sum x_n (k_n u_n + c_n v_n)."""
        self.positions_m(held.mass.cg_from_nose_m)
        kc, kcx, z = self._kc, self._kcx, x[2 * self.n:]
        fy, mz = sum(map(mul, kc, x)), sum(map(mul, kcx, x))   # map stops after 2 n
        fz, my = sum(map(mul, kc, z)), -sum(map(mul, kcx, z))
        return to_world(self._rotation(pose), 0.0, fy, fz), (0.0, my, mz)

    def rates(self, t_s: float, pose: Sequence[float], x: Sequence[float], accel_enu: Vec3,
              alpha_flu: Vec3, held: HeldInputs) -> list[float]:
        """d/dt of the states: eq. 5.10 per mode and axis, driven by the lateral effective
        gravity minus the tank's acceleration at the mass (module docstring)."""
        pos = self.positions_m(held.mass.cg_from_nose_m)
        g = self._gravity(pose[2]) if self._gravity is not None else 0.0
        ax, ay, az = accel_enu
        if ax or ay or az or g:
            _, gy, gz = to_body(self._rotation(pose), -ax, -ay, -az - g)   # g_vec - a_cg
        else:
            gy = gz = 0.0
        _, alpha_y, alpha_z = alpha_flu
        n = self.n
        uy, vy, uz, vz = x[:n], x[n:2 * n], x[2 * n:3 * n], x[3 * n:]
        w2, c2 = self._w2, self._c2
        # the tank point's lateral acceleration at x_n from the rotation is alpha x r_n
        dvy = [gy - alpha_z * xn - k * u - q * v
               for xn, k, u, q, v in zip(pos, w2, uy, c2, vy, strict=True)]
        dvz = [gz + alpha_y * xn - k * u - q * v
               for xn, k, u, q, v in zip(pos, w2, uz, c2, vz, strict=True)]
        return [*vy, *dvy, *vz, *dvz]
