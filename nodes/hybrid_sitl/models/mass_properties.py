"""Vehicle mass, centre of gravity and inertia: dry structure plus the propellant loads.

Positions along the body are measured from the nose tip, positive aft (toward the tail):
``*_from_nose_m``. Inertia tensors are in the FLU body frame (x forward out of the nose,
y left, z up) about the stated point. The propellant is axisymmetric on the body axis.

Two models (``inertia_scaling``):

- ``"components"`` (HYROPS-like, HRPC section 3.4): the dry structure (mass, CG, inertia
  about its own CG) plus
  * liquid N2O settled aft in the tank (thrust and drag push it toward the tail) as a solid
    cylinder of the tank's inner diameter and length ``V_l / A_tank`` with
    ``V_l = m_l / rho_l``: as the tank drains the column shortens and its CG moves aft,
    which is how HYROPS couples the residual oxidiser column to the vehicle CG;
  * vapour N2O and helium spread uniformly over the whole tank (a solid cylinder of the
    full tank length);
  * the fuel grain as a thick-walled cylinder (outer diameter, port diameter, length) with
    its CG at the grain centre;
  combined with the parallel-axis theorem I_cg = sum(I_i + m_i (|d_i|^2 E - d_i d_i^T)).
- ``"usu_linear"`` (USU ACS thesis section 2.3, eqs. 2.1-2.3): the CG moves linearly from
  the wet (GLOM) CG to the dry CG (eqs. 2.1-2.2; the thesis steps it linearly in time, here
  linearly in the fraction of propellant mass used, which is the same at constant mass
  flow), and the inertia is the wet tensor scaled by m / m_wet and shifted to the new CG
  (eq. 2.3): I = (m / m_wet) I_wet + m (|d|^2 E - d d^T) with d the CG shift in FLU. The
  extraction of eq. 2.3 lost its minus signs; the off-diagonal terms are the standard
  parallel-axis ones, -m d_i d_j. Eq. 2.4, the mass used per step from thrust and Isp,
  is ``usu_consumed_mass_kg`` (for a thruster without a feed model).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from hybrid_sitl.models.errors import (
    ParameterError,
    require,
    require_non_negative,
    require_positive,
)

__all__ = [
    "MassParams",
    "MassState",
    "check_inertia",
    "cylinder_inertia_kg_m2",
    "mass_properties",
    "parallel_axis_kg_m2",
    "usu_consumed_mass_kg",
]


def check_inertia(prefix: str, ixx: float, iyy: float, izz: float, ixy: float = 0.0,
                  ixz: float = 0.0, iyz: float = 0.0) -> None:
    """Raise ParameterError unless the tensor is a physical inertia tensor.

    Physical means: principal moments (eigenvalues) >= 0 and each principal moment no larger
    than the sum of the other two (triangle inequality); for a diagonal tensor these are
    ixx, iyy, izz themselves.
    """
    for name, v in (("ixx", ixx), ("iyy", iyy), ("izz", izz)):
        require(math.isfinite(v), f"{prefix}{name}_kg_m2", v, "must be finite")
        require_non_negative(f"{prefix}{name}_kg_m2", v)
    for name, v, a, b in (("ixx", ixx, iyy, izz), ("iyy", iyy, ixx, izz),
                          ("izz", izz, ixx, iyy)):
        require(v <= a + b + 1e-12 * (a + b + v), f"{prefix}{name}_kg_m2", v,
                "must be <= the sum of the other two moments (triangle inequality)")
    tensor = _tensor(ixx, iyy, izz, ixy, ixz, iyz)
    eig = np.linalg.eigvalsh(tensor)
    scale = max(ixx, iyy, izz, 1e-300)
    if eig[0] < -1e-12 * scale:
        raise ParameterError(f"{prefix}ixy_kg_m2", (ixy, ixz, iyz),
                             "products of inertia too large: the tensor must be positive "
                             "semi-definite")
    if eig[2] > eig[0] + eig[1] + 1e-12 * scale:
        raise ParameterError(f"{prefix}ixy_kg_m2", (ixy, ixz, iyz),
                             "principal moments violate the triangle inequality")


def _tensor(ixx: float, iyy: float, izz: float, ixy: float, ixz: float, iyz: float
            ) -> np.ndarray:
    # Products given as the tensor's off-diagonal entries (I_xy = -sum m x y convention).
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=float)


@dataclass(frozen=True, slots=True)
class MassParams:
    """Dry structure, tank and grain geometry, and the mass-model choice.

    Dry inertia is about the dry CG in FLU; products are the tensor's off-diagonal entries.
    ``tank_top_from_nose_m`` is the forward end of the tank's inner volume. The ``wet_*``
    fields are only used (and then required) with ``inertia_scaling = "usu_linear"``:
    wet mass, wet CG and wet inertia about the wet CG (USU Table 2.1 "GLOM").
    """

    dry_mass_kg: float
    dry_cg_from_nose_m: float
    dry_ixx_kg_m2: float
    dry_iyy_kg_m2: float
    dry_izz_kg_m2: float
    body_length_m: float
    tank_top_from_nose_m: float
    tank_inner_diameter_m: float
    tank_length_m: float
    grain_centre_from_nose_m: float
    grain_outer_diameter_m: float
    grain_length_m: float
    dry_ixy_kg_m2: float = 0.0
    dry_ixz_kg_m2: float = 0.0
    dry_iyz_kg_m2: float = 0.0
    inertia_scaling: Literal["components", "usu_linear"] = "components"
    wet_mass_kg: float = 0.0
    wet_cg_from_nose_m: float = 0.0
    wet_ixx_kg_m2: float = 0.0
    wet_iyy_kg_m2: float = 0.0
    wet_izz_kg_m2: float = 0.0
    wet_ixy_kg_m2: float = 0.0
    wet_ixz_kg_m2: float = 0.0
    wet_iyz_kg_m2: float = 0.0

    def __post_init__(self) -> None:
        require_positive("dry_mass_kg", self.dry_mass_kg)
        require_positive("body_length_m", self.body_length_m)
        body = f"must be inside the body, in [0, {self.body_length_m:g}] m from the nose"
        require(0.0 <= self.dry_cg_from_nose_m <= self.body_length_m, "dry_cg_from_nose_m",
                self.dry_cg_from_nose_m, body)
        check_inertia("dry_", self.dry_ixx_kg_m2, self.dry_iyy_kg_m2, self.dry_izz_kg_m2,
                      self.dry_ixy_kg_m2, self.dry_ixz_kg_m2, self.dry_iyz_kg_m2)
        require_positive("tank_inner_diameter_m", self.tank_inner_diameter_m)
        require_positive("tank_length_m", self.tank_length_m)
        require(0.0 <= self.tank_top_from_nose_m
                and self.tank_top_from_nose_m + self.tank_length_m <= self.body_length_m,
                "tank_top_from_nose_m", self.tank_top_from_nose_m,
                f"tank must lie inside the body: 0 <= top and top + length <= "
                f"{self.body_length_m:g} m")
        require_positive("grain_outer_diameter_m", self.grain_outer_diameter_m)
        require_positive("grain_length_m", self.grain_length_m)
        half = 0.5 * self.grain_length_m
        require(half <= self.grain_centre_from_nose_m <= self.body_length_m - half,
                "grain_centre_from_nose_m", self.grain_centre_from_nose_m,
                f"grain must lie inside the body: in [{half:g}, "
                f"{self.body_length_m - half:g}] m")
        require(self.inertia_scaling in ("components", "usu_linear"), "inertia_scaling",
                self.inertia_scaling, "must be 'components' or 'usu_linear'")
        if self.inertia_scaling == "usu_linear":
            require(self.wet_mass_kg > self.dry_mass_kg, "wet_mass_kg", self.wet_mass_kg,
                    f"must be > dry_mass_kg = {self.dry_mass_kg:g} for usu_linear")
            require(0.0 <= self.wet_cg_from_nose_m <= self.body_length_m,
                    "wet_cg_from_nose_m", self.wet_cg_from_nose_m, body)
            require_positive("wet_ixx_kg_m2", self.wet_ixx_kg_m2)
            check_inertia("wet_", self.wet_ixx_kg_m2, self.wet_iyy_kg_m2, self.wet_izz_kg_m2,
                          self.wet_ixy_kg_m2, self.wet_ixz_kg_m2, self.wet_iyz_kg_m2)

    def dry_inertia_kg_m2(self) -> np.ndarray:
        """Dry inertia tensor about the dry CG (FLU), 3x3."""
        return _tensor(self.dry_ixx_kg_m2, self.dry_iyy_kg_m2, self.dry_izz_kg_m2,
                       self.dry_ixy_kg_m2, self.dry_ixz_kg_m2, self.dry_iyz_kg_m2)

    def wet_inertia_kg_m2(self) -> np.ndarray:
        """Wet (GLOM) inertia tensor about the wet CG (FLU), 3x3 (usu_linear)."""
        return _tensor(self.wet_ixx_kg_m2, self.wet_iyy_kg_m2, self.wet_izz_kg_m2,
                       self.wet_ixy_kg_m2, self.wet_ixz_kg_m2, self.wet_iyz_kg_m2)


@dataclass(frozen=True, slots=True)
class MassState:
    """Total mass, axial CG and inertia about the CG (FLU, 3x3) at one instant."""

    mass_kg: float
    cg_from_nose_m: float
    inertia_flu_kg_m2: np.ndarray
    propellant_mass_kg: float = 0.0
    liquid_column_length_m: float = 0.0
    liquid_cg_from_nose_m: float = math.nan


def cylinder_inertia_kg_m2(mass_kg: float, outer_radius_m: float, length_m: float,
                           inner_radius_m: float = 0.0) -> np.ndarray:
    """Inertia of a (hollow) circular cylinder about its centroid, axis along FLU x.

    I_xx = m (R^2 + r^2) / 2, I_yy = I_zz = m (3 (R^2 + r^2) + L^2) / 12.
    """
    axial, trans = _cylinder(mass_kg, outer_radius_m, length_m, inner_radius_m)
    return np.diag([axial, trans, trans])


def _cylinder(mass_kg: float, outer_radius_m: float, length_m: float,
              inner_radius_m: float = 0.0) -> tuple[float, float]:
    """(I_xx, I_yy = I_zz) of ``cylinder_inertia_kg_m2``."""
    r2 = outer_radius_m ** 2 + inner_radius_m ** 2
    return 0.5 * mass_kg * r2, mass_kg * (3.0 * r2 + length_m ** 2) / 12.0


def parallel_axis_kg_m2(mass_kg: float, offset_flu_m: np.ndarray) -> np.ndarray:
    """m (|d|^2 E - d d^T): add to an inertia about the CG to get it about a point at -d."""
    d = np.asarray(offset_flu_m, dtype=float)
    return mass_kg * (float(d @ d) * np.eye(3) - np.outer(d, d))


def _axial(from_nose_m: float, cg_from_nose_m: float) -> np.ndarray:
    # FLU x points forward, from-nose coordinates point aft: d_x = cg - position.
    return np.array([cg_from_nose_m - from_nose_m, 0.0, 0.0])


def usu_consumed_mass_kg(thrust_n: float, specific_impulse_s: float, dt_s: float,
                         g0_m_s2: float = 9.80665) -> float:
    """Propellant used over one step, dm = F dt / (g0 Isp) (USU ACS eq. 2.4)."""
    require_positive("specific_impulse_s", specific_impulse_s)
    return max(float(thrust_n), 0.0) * dt_s / (g0_m_s2 * specific_impulse_s)


def mass_properties(params: MassParams, *, liquid_n2o_kg: float, liquid_density_kg_m3: float,
                    vapour_n2o_kg: float, helium_kg: float, grain_mass_kg: float,
                    grain_port_diameter_m: float) -> MassState:
    """Mass, CG and inertia of the vehicle with the given propellant loads.

    Inputs come from ``/feed/state`` (liquid and vapour N2O, liquid density, helium) and
    ``/motor/state`` (grain mass and port diameter). Slightly negative loads (integrator
    round-off near depletion) count as zero; a liquid volume larger than the tank fills it;
    liquid with a non-positive density is treated as a thin layer on the tank bottom.
    """
    p = params
    m_l = max(float(liquid_n2o_kg), 0.0)
    m_v = max(float(vapour_n2o_kg), 0.0) + max(float(helium_kg), 0.0)
    m_g = max(float(grain_mass_kg), 0.0)
    tank_r = 0.5 * p.tank_inner_diameter_m
    tank_area = math.pi * tank_r ** 2
    tank_bottom = p.tank_top_from_nose_m + p.tank_length_m
    if m_l > 0.0 and liquid_density_kg_m3 > 0.0:
        col = min(m_l / liquid_density_kg_m3 / tank_area, p.tank_length_m)
    else:   # no liquid, or no density reported: a thin layer on the tank bottom
        col = 0.0
    x_l = tank_bottom - 0.5 * col
    x_v = p.tank_top_from_nose_m + 0.5 * p.tank_length_m
    propellant = m_l + m_v + m_g

    if p.inertia_scaling == "usu_linear":
        mass = p.dry_mass_kg + propellant
        used = (p.wet_mass_kg - mass) / (p.wet_mass_kg - p.dry_mass_kg)
        used = min(max(used, 0.0), 1.0)
        cg = p.wet_cg_from_nose_m + used * (p.dry_cg_from_nose_m - p.wet_cg_from_nose_m)
        shift = _axial(cg, p.wet_cg_from_nose_m)   # new CG relative to the wet CG, FLU
        inertia = (mass / p.wet_mass_kg) * p.wet_inertia_kg_m2() + parallel_axis_kg_m2(
            mass, shift)
        return MassState(mass, cg, inertia, propellant, col, x_l if col > 0 else math.nan)

    r_out = 0.5 * p.grain_outer_diameter_m
    r_in = min(max(0.5 * float(grain_port_diameter_m), 0.0), r_out)
    # The propellant parts: (mass, CG from the nose, own I_xx, own I_yy = I_zz). Every
    # offset from the CG is axial, so the parallel-axis term m (|d|^2 E - d d^T)
    # (parallel_axis_kg_m2) is m d_x^2 on I_yy and I_zz only.
    parts = [
        (m_l, x_l, *_cylinder(m_l, tank_r, col)),
        (m_v, x_v, *_cylinder(m_v, tank_r, p.tank_length_m)),
        (m_g, p.grain_centre_from_nose_m, *_cylinder(m_g, r_out, p.grain_length_m, r_in)),
    ]
    mass = p.dry_mass_kg + sum(m for m, _, _, _ in parts)
    cg = (p.dry_mass_kg * p.dry_cg_from_nose_m + sum(m * x for m, x, _, _ in parts)) / mass
    axial = p.dry_ixx_kg_m2
    trans = p.dry_mass_kg * (cg - p.dry_cg_from_nose_m) ** 2   # added to I_yy and I_zz
    for m, x, i_axial, i_trans in parts:
        if m > 0.0:
            axial += i_axial
            trans += i_trans + m * (cg - x) ** 2
    inertia = _tensor(axial, p.dry_iyy_kg_m2 + trans, p.dry_izz_kg_m2 + trans,
                      p.dry_ixy_kg_m2, p.dry_ixz_kg_m2, p.dry_iyz_kg_m2)
    return MassState(mass, cg, inertia, propellant, col, x_l if col > 0 else math.nan)
