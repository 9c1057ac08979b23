"""Mass, CG and inertia from the dry structure, the N2O loads and the grain."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.mass_properties import (
    MassParams,
    cylinder_inertia_kg_m2,
    mass_properties,
    usu_consumed_mass_kg,
)

BASE = MassParams(dry_mass_kg=10.0, dry_cg_from_nose_m=1.0, dry_ixx_kg_m2=0.1,
                  dry_iyy_kg_m2=5.0, dry_izz_kg_m2=5.0, body_length_m=2.5,
                  tank_top_from_nose_m=0.5, tank_inner_diameter_m=0.1, tank_length_m=1.0,
                  grain_centre_from_nose_m=1.9, grain_outer_diameter_m=0.1,
                  grain_length_m=0.4)
EMPTY = {"liquid_n2o_kg": 0.0, "liquid_density_kg_m3": 800.0, "vapour_n2o_kg": 0.0,
         "helium_kg": 0.0, "grain_mass_kg": 0.0, "grain_port_diameter_m": 0.1}


def _points_inertia(masses, points, about):
    """Inertia tensor of point masses about ``about`` (all FLU), by definition."""
    r = points - about
    return (np.sum(masses * np.einsum("ij,ij->i", r, r)) * np.eye(3)
            - np.einsum("i,ij,ik->jk", masses, r, r))


def _hollow_cylinder_points(mass, r_out, r_in, length, centre_x, n=60):
    """Point masses filling a hollow cylinder (equal-volume cells), axis along FLU x."""
    radii_edges = np.linspace(r_in, r_out, n + 1)
    r = 0.5 * (radii_edges[1:] + radii_edges[:-1])
    area = np.pi * (radii_edges[1:] ** 2 - radii_edges[:-1] ** 2)
    th = np.linspace(0, 2 * np.pi, 4 * n, endpoint=False)
    x = centre_x + (np.arange(n) + 0.5) / n * length - length / 2
    rr, tt, xx = np.meshgrid(r, th, x, indexing="ij")
    w = np.broadcast_to(area[:, None, None], rr.shape)
    pts = np.stack([xx.ravel(), (rr * np.cos(tt)).ravel(), (rr * np.sin(tt)).ravel()], 1)
    wts = w.ravel() / w.sum() * mass
    return wts, pts


def test_dry_only() -> None:
    s = mass_properties(BASE, **EMPTY)
    assert s.mass_kg == 10.0
    assert s.cg_from_nose_m == 1.0
    np.testing.assert_allclose(s.inertia_flu_kg_m2, np.diag([0.1, 5.0, 5.0]))


def test_cylinder_closed_form_against_point_masses() -> None:
    """m (R^2 + r^2)/2 and m (3 (R^2 + r^2) + L^2)/12 vs. a 60x240x60 point cloud (0.1 %)."""
    w, pts = _hollow_cylinder_points(2.0, 0.05, 0.02, 0.4, 0.0)
    numeric = _points_inertia(w, pts, np.zeros(3))
    closed = cylinder_inertia_kg_m2(2.0, 0.05, 0.4, 0.02)
    np.testing.assert_allclose(np.diag(numeric), np.diag(closed), rtol=1e-3)
    assert closed[0, 0] == pytest.approx(2.0 * (0.05 ** 2 + 0.02 ** 2) / 2)


def test_grain_composite_against_point_masses() -> None:
    """Dry body + 2 kg grain (OD 0.1, port 0.04, L 0.4 at 1.9 m): M = 12 kg,
    x_cg = (10 * 1.0 + 2 * 1.9) / 12 = 1.15 m; inertia about the CG against a point cloud of
    the grain plus the dry body's own tensor shifted by parallel axis (0.1 %)."""
    s = mass_properties(BASE, **{**EMPTY, "grain_mass_kg": 2.0, "grain_port_diameter_m": 0.04})
    assert s.mass_kg == pytest.approx(12.0)
    assert s.cg_from_nose_m == pytest.approx(1.15)
    w, pts = _hollow_cylinder_points(2.0, 0.05, 0.02, 0.4, -1.9)   # FLU x = -from_nose
    grain = _points_inertia(w, pts, np.array([-1.15, 0.0, 0.0]))
    dry = np.diag([0.1, 5.0 + 10.0 * 0.15 ** 2, 5.0 + 10.0 * 0.15 ** 2])
    np.testing.assert_allclose(s.inertia_flu_kg_m2, grain + dry, rtol=1e-3, atol=1e-9)


def test_liquid_column_settles_aft_and_moves_cg() -> None:
    """3 kg of liquid at 800 kg/m3 in a 0.1 m tank: column V/A = 0.00375 / 0.0078540 =
    0.477465 m at the aft end (tank bottom 1.5 m), liquid CG 1.5 - 0.238732 = 1.261268 m.
    Draining moves the liquid CG aft toward the tank bottom; a full tank puts it at 1.0 m."""
    s = mass_properties(BASE, **{**EMPTY, "liquid_n2o_kg": 3.0})
    assert s.liquid_column_length_m == pytest.approx(0.477465, abs=1e-6)
    assert s.liquid_cg_from_nose_m == pytest.approx(1.261268, abs=1e-6)
    assert s.cg_from_nose_m == pytest.approx((10.0 + 3.0 * 1.261268) / 13.0, abs=1e-6)
    loads = np.linspace(6.0, 0.2, 30)
    liquid_cg = [mass_properties(BASE, **{**EMPTY, "liquid_n2o_kg": m}).liquid_cg_from_nose_m
                 for m in loads]
    assert np.all(np.diff(liquid_cg) > 0.0)
    assert liquid_cg[-1] == pytest.approx(1.5 - 0.5 * 0.2 / 800 / (math.pi * 0.0025), abs=1e-9)
    full = mass_properties(BASE, **{**EMPTY, "liquid_n2o_kg": 800 * math.pi * 0.0025})
    assert full.liquid_cg_from_nose_m == pytest.approx(1.0)
    assert full.liquid_column_length_m == pytest.approx(1.0)


def test_vapour_and_helium_fill_tank_uniformly() -> None:
    """0.5 kg vapour + 0.1 kg helium: CG at the tank centre 1.0 m, transverse inertia of a
    solid 1 m cylinder 0.6 (3 * 0.0025 + 1) / 12 = 0.050375 kg m2."""
    dry_at_tank = dataclasses.replace(BASE, dry_cg_from_nose_m=1.0)
    s = mass_properties(dry_at_tank, **{**EMPTY, "vapour_n2o_kg": 0.5, "helium_kg": 0.1})
    assert s.cg_from_nose_m == pytest.approx(1.0)
    assert s.inertia_flu_kg_m2[1, 1] == pytest.approx(5.0 + 0.050375)
    assert s.inertia_flu_kg_m2[0, 0] == pytest.approx(0.1 + 0.6 * 0.0025 / 2)


USU = {
    "dry_mass_kg": 60.0, "dry_cg_from_nose_m": 1.9736 - 0.7689, "dry_ixx_kg_m2": 0.7,
    "dry_iyy_kg_m2": 12.0, "dry_izz_kg_m2": 12.0, "body_length_m": 1.9736,
    "tank_top_from_nose_m": 0.2, "tank_inner_diameter_m": 0.3048, "tank_length_m": 0.6502,
    "grain_centre_from_nose_m": 1.7, "grain_outer_diameter_m": 0.1, "grain_length_m": 0.2,
    "inertia_scaling": "usu_linear", "wet_mass_kg": 74.61,
    "wet_cg_from_nose_m": 1.9736 - 0.6735, "wet_ixx_kg_m2": 0.785, "wet_iyy_kg_m2": 14.787,
    "wet_izz_kg_m2": 14.794, "wet_ixy_kg_m2": 0.048, "wet_ixz_kg_m2": 0.013,
    "wet_iyz_kg_m2": -0.002,
}


def test_usu_linear_scaling() -> None:
    """USU Table 2.1 (GLOM 74.61 kg, CG 67.35 cm and dry CG 76.89 cm forward of the throat
    of a 197.36 cm stage, GLOM inertia); dry mass 60 kg assumed (not in the table).
    Full load: the GLOM values back. Half the propellant used: CG halfway (eqs. 2.1-2.2),
    I = (m / m0) I0 + m (|d|^2 E - d d^T), d = 0.0477 m axial (eq. 2.3)."""
    p = MassParams(**USU)
    full = mass_properties(p, **{**EMPTY, "liquid_n2o_kg": 14.61})
    assert full.mass_kg == pytest.approx(74.61)
    assert full.cg_from_nose_m == pytest.approx(1.9736 - 0.6735)
    np.testing.assert_allclose(full.inertia_flu_kg_m2, p.wet_inertia_kg_m2(), atol=1e-12)
    half = mass_properties(p, **{**EMPTY, "liquid_n2o_kg": 14.61 / 2})
    m = 60.0 + 14.61 / 2
    d = (0.7689 - 0.6735) / 2
    assert half.cg_from_nose_m == pytest.approx(1.9736 - 0.6735 - d)
    expect = m / 74.61 * p.wet_inertia_kg_m2() + m * d * d * np.diag([0.0, 1.0, 1.0])
    np.testing.assert_allclose(half.inertia_flu_kg_m2, expect, rtol=1e-12)
    dry = mass_properties(p, **EMPTY)
    assert dry.cg_from_nose_m == pytest.approx(1.9736 - 0.7689)


@pytest.mark.parametrize(("change", "param"), [
    ({"dry_mass_kg": -1.0}, "dry_mass_kg"),
    ({"dry_mass_kg": 0.0}, "dry_mass_kg"),
    ({"dry_iyy_kg_m2": -5.0}, "dry_iyy_kg_m2"),
    ({"dry_ixx_kg_m2": 11.0}, "dry_ixx_kg_m2"),                   # 11 > 5 + 5
    ({"dry_ixy_kg_m2": 4.0}, "dry_ixy_kg_m2"),                    # principal moments break
    ({"dry_cg_from_nose_m": -0.1}, "dry_cg_from_nose_m"),
    ({"dry_cg_from_nose_m": 2.6}, "dry_cg_from_nose_m"),
    ({"tank_length_m": 2.5}, "tank_top_from_nose_m"),
    ({"tank_inner_diameter_m": 0.0}, "tank_inner_diameter_m"),
    ({"grain_centre_from_nose_m": 2.4}, "grain_centre_from_nose_m"),
    ({"grain_length_m": -0.4}, "grain_length_m"),
    ({"body_length_m": 0.0}, "body_length_m"),
    ({"inertia_scaling": "usu_linear", "wet_mass_kg": 9.0}, "wet_mass_kg"),
])
def test_bad_mass_params(change: dict, param: str) -> None:
    with pytest.raises(ParameterError) as err:
        dataclasses.replace(BASE, **change)
    assert err.value.param == param
    assert err.value.allowed


def test_triangle_inequality_message() -> None:
    with pytest.raises(ParameterError, match="triangle inequality"):
        dataclasses.replace(BASE, dry_izz_kg_m2=10.2)


def test_usu_eq_2_4_consumed_mass() -> None:
    """dm = F dt / (g0 Isp): 15.06 N for 1 s at Isp 197 s -> 15.06 / (9.80665 * 197)
    = 7.7954e-3 kg (USU thruster thrust and the measured Isp of 197 s)."""
    assert usu_consumed_mass_kg(15.06, 197.0, 1.0) == pytest.approx(7.7954e-3, rel=1e-4)
    assert usu_consumed_mass_kg(-1.0, 197.0, 1.0) == 0.0
    with pytest.raises(ParameterError):
        usu_consumed_mass_kg(10.0, 0.0, 1.0)
