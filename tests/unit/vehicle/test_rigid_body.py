"""Rigid-body kinematics and kinetics against closed-form solutions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid_sitl.models import rigid_body as rb
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.integrator import euler_step, integrate, rk4_step, rk4_step_floats


def _free(state, mass: rb.BodyMass, force=None, moment=None):
    f = np.zeros(3) if force is None else force
    m = np.zeros(3) if moment is None else moment
    return lambda t, s: rb.derivative(t, s, f, m, mass)


def test_elevation_azimuth_points_the_nose() -> None:
    """Body x = (cos el sin az, cos el cos az, sin el); body y stays horizontal."""
    el, az = math.radians(80.0), math.radians(30.0)
    r = rb.quat_to_matrix(rb.quat_from_elevation_azimuth(el, az))
    expect = [math.cos(el) * math.sin(az), math.cos(el) * math.cos(az), math.sin(el)]
    np.testing.assert_allclose(r[:, 0], expect, atol=1e-15)
    assert abs(r[2, 1]) < 1e-15
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-15)
    assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-14)
    vertical = rb.quat_to_matrix(rb.quat_from_elevation_azimuth(math.pi / 2, 0.0))
    np.testing.assert_allclose(vertical[:, 0], [0, 0, 1], atol=1e-15)


def test_rotate_round_trip() -> None:
    q = rb.quat_from_axis_angle(np.array([1.0, 2.0, -0.5]), 1.1)
    v = np.array([0.3, -4.0, 2.0])
    np.testing.assert_allclose(rb.rotate_to_body(q, rb.rotate_to_world(q, v)), v, atol=1e-14)
    # A rotation about z by 90 deg maps x to y.
    qz = rb.quat_from_axis_angle(np.array([0, 0, 1.0]), math.pi / 2)
    np.testing.assert_allclose(rb.rotate_to_world(qz, np.array([1.0, 0, 0])), [0, 1, 0],
                               atol=1e-15)


def test_constant_moment_spin_up() -> None:
    """From rest, M about x: w = M t / Ixx, roll angle = M t^2 / (2 Ixx)."""
    mass = rb.BodyMass(10.0, np.diag([2.0, 5.0, 5.0]))
    s0 = rb.RigidBodyState(np.zeros(3), np.zeros(3), np.array([1.0, 0, 0, 0]), np.zeros(3))
    s = integrate(_free(s0, mass, moment=np.array([3.0, 0, 0])), 0.0, s0, 2.0, 1e-3)
    assert s.omega_flu_rad_s[0] == pytest.approx(3.0 * 2.0 / 2.0, rel=1e-12)
    angle = 2.0 * math.atan2(s.attitude_wxyz[1], s.attitude_wxyz[0])
    assert angle == pytest.approx(3.0 * 4.0 / 4.0, rel=1e-9)


def test_torque_free_axisymmetric_precession() -> None:
    """Axisymmetric body (Iyy = Izz = It): the transverse rate rotates in the body frame at
    lambda = (It - Ixx) / It * wx (Euler's equations, closed form)."""
    ixx, it = 1.0, 4.0
    mass = rb.BodyMass(1.0, np.diag([ixx, it, it]))
    wx, w0 = 10.0, 0.5
    s0 = rb.RigidBodyState(np.zeros(3), np.zeros(3), np.array([1.0, 0, 0, 0]),
                           np.array([wx, w0, 0.0]))
    t = 3.0
    s = integrate(_free(s0, mass), 0.0, s0, t, 1e-3)
    lam = (it - ixx) / it * wx
    expect = [wx, w0 * math.cos(lam * t), -w0 * math.sin(lam * t)]
    np.testing.assert_allclose(s.omega_flu_rad_s, expect, atol=1e-9)


def test_torque_free_conserves_momentum_and_energy() -> None:
    """Asymmetric body: world angular momentum R I w and rotational energy are constants."""
    mass = rb.BodyMass(1.0, np.array([[2.0, 0.1, 0.0], [0.1, 3.0, 0.2], [0.0, 0.2, 4.0]]))
    s0 = rb.RigidBodyState(np.zeros(3), np.zeros(3), np.array([1.0, 0, 0, 0]),
                           np.array([1.0, 2.0, -0.5]))

    def invariants(s):
        h = s.rotation() @ (mass.inertia_flu_kg_m2 @ s.omega_flu_rad_s)
        return h, rb.kinetic_energy_j(s, mass)

    h0, e0 = invariants(s0)
    s = integrate(_free(s0, mass), 0.0, s0, 10.0, 5e-3)
    h1, e1 = invariants(s)
    np.testing.assert_allclose(h1, h0, atol=1e-9)
    assert e1 == pytest.approx(e0, rel=1e-10)
    assert float(s.attitude_wxyz @ s.attitude_wxyz) == pytest.approx(1.0, abs=1e-15)


def test_vacuum_projectile_is_exact() -> None:
    """Constant gravity: RK4 integrates the parabola exactly (polynomial of degree 2)."""
    mass = rb.BodyMass(2.0, np.eye(3))
    g = 9.80665
    v0 = np.array([30.0, 10.0, 50.0])
    s0 = rb.RigidBodyState(np.zeros(3), v0, np.array([1.0, 0, 0, 0]), np.zeros(3))
    t_flight = 2 * v0[2] / g
    s = integrate(_free(s0, mass, force=np.array([0, 0, -g * 2.0])), 0.0, s0, t_flight, 0.01)
    np.testing.assert_allclose(s.position_enu_m, [v0[0] * t_flight, v0[1] * t_flight, 0.0],
                               atol=1e-9)
    np.testing.assert_allclose(s.velocity_enu_m_s, [v0[0], v0[1], -v0[2]], atol=1e-10)


def test_rk4_is_fourth_order_and_euler_first() -> None:
    """Harmonic oscillator x'' = -x: halving the step divides the error by ~16 (RK4), ~2
    (Euler)."""
    def f(t, s):
        return rb.vertical_derivative(t, s, -s.height_m, 1.0)

    s0 = rb.VerticalState(1.0, 0.0)
    errs = {}
    for name, stepper in (("rk4", rk4_step), ("euler", euler_step)):
        e = []
        for h in (0.02, 0.01):
            s = integrate(f, 0.0, s0, 2.0, h, step=stepper)
            e.append(abs(s.height_m - math.cos(2.0)))
        errs[name] = e[0] / e[1]
    assert 14.0 < errs["rk4"] < 18.0
    assert 1.8 < errs["euler"] < 2.2


def test_float_rk4_equals_typed_rk4_on_6dof() -> None:
    """``rk4_step_floats`` on the packed 13 floats with ``rates_6dof`` (the vehicle's hot
    path) is the typed ``rk4_step`` with ``derivative``: same states to round-off over 2 s
    of a tumbling body under a force and a moment; with ``k1`` supplied, bit-identical to
    evaluating it."""
    mass = rb.BodyMass(3.0, np.array([[2.0, 0.1, 0.0], [0.1, 3.0, 0.2], [0.0, 0.2, 4.0]]))
    force, moment = (1.0, -2.0, -29.4), (0.3, -0.1, 0.05)
    q = rb.quat_from_axis_angle(np.array([1.0, 2.0, 0.5]), 0.7)
    s = rb.RigidBodyState(np.array([1.0, 2.0, 3.0]), np.array([5.0, -1.0, 20.0]), q,
                          np.array([1.0, 2.0, -0.5]))
    y = s.packed.tolist()

    def rate(_t, yy):
        return rb.rates_6dof(yy, *force, *moment, mass)

    h = 0.01
    for _ in range(200):
        s = rk4_step(lambda t, x: rb.derivative(t, x, force, moment, mass), 0.0, s, h)
        k1 = rate(0.0, y)
        with_k1 = rk4_step_floats(rate, 0.0, y, h, k1)
        assert with_k1 == rk4_step_floats(rate, 0.0, y, h)
        y = rb.projected_packed(with_k1)
    np.testing.assert_allclose(y, s.packed, rtol=1e-12, atol=1e-12)


def test_body_mass_inverse_and_definiteness() -> None:
    """The float adjugate inverse equals numpy's; a semi-definite tensor is refused."""
    inertia = np.array([[2.0, 0.1, -0.3], [0.1, 3.0, 0.2], [-0.3, 0.2, 4.0]])
    body = rb.BodyMass(1.0, inertia)
    np.testing.assert_allclose(body.inverse_inertia_flu, np.linalg.inv(inertia), rtol=1e-14)
    np.testing.assert_allclose(np.array(body.inverse_rows), np.linalg.inv(inertia),
                               rtol=1e-14)
    with pytest.raises(ParameterError, match="positive definite"):
        rb.BodyMass(1.0, np.diag([1.0, 1.0, 0.0]))


def test_attitude_mode_matches_6dof_rotation() -> None:
    mass = rb.BodyMass(5.0, np.diag([1.0, 2.0, 3.0]))
    w = np.array([0.2, 1.0, 0.1])
    q = rb.quat_from_axis_angle(np.array([0, 1.0, 0]), 0.3)
    m = np.array([0.0, 0.5, -0.2])
    full = integrate(_free(None, mass, moment=m), 0.0,
                     rb.RigidBodyState(np.zeros(3), np.zeros(3), q, w), 2.0, 1e-3)
    att = integrate(lambda t, s: rb.attitude_derivative(t, s, m, mass), 0.0,
                    rb.AttitudeState(q, w), 2.0, 1e-3)
    np.testing.assert_allclose(att.attitude_wxyz, full.attitude_wxyz, atol=1e-14)
    np.testing.assert_allclose(att.omega_flu_rad_s, full.omega_flu_rad_s, atol=1e-14)


@pytest.mark.parametrize("inertia", [np.diag([1.0, -1.0, 1.0]), np.array([[1, 2, 0], [0, 1, 0],
                                                                           [0, 0, 1.0]])])
def test_bad_inertia_rejected(inertia) -> None:
    with pytest.raises(ParameterError, match="inertia_flu_kg_m2"):
        rb.BodyMass(1.0, inertia)


def test_bad_state_rejected() -> None:
    with pytest.raises(ParameterError, match="attitude_wxyz"):
        rb.RigidBodyState(np.zeros(3), np.zeros(3), np.zeros(4), np.zeros(3))
    with pytest.raises(ParameterError, match="position_enu_m"):
        rb.RigidBodyState(np.array([0, np.nan, 0]), np.zeros(3), np.array([1.0, 0, 0, 0]),
                          np.zeros(3))
