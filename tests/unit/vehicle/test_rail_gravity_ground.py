"""Launch rail, gravity laws and ground contact."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid_sitl.models import gravity, ground, rail
from hybrid_sitl.models import rigid_body as rb
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.integrator import integrate


def test_rail_direction_matches_attitude() -> None:
    p = rail.RailParams(length_m=5.0, elevation_deg=85.0, azimuth_deg=120.0)
    d = rail.rail_direction_enu(p)
    np.testing.assert_allclose(rb.quat_to_matrix(p.attitude_wxyz)[:, 0], d, atol=1e-15)
    assert math.degrees(math.asin(d[2])) == pytest.approx(85.0)
    assert math.degrees(math.atan2(d[0], d[1])) == pytest.approx(120.0)


def test_rail_motion_and_exit_speed() -> None:
    """Constant thrust on an inclined rail: a = T/m - g sin(el) along it, so the exit
    speed is sqrt(2 a L) and the time sqrt(2 L / a)."""
    p = rail.RailParams(length_m=6.0, elevation_deg=80.0, azimuth_deg=45.0)
    d = rail.rail_direction_enu(p)
    m, thrust, g = 20.0, 1000.0, 9.80665
    force = thrust * d + np.array([0, 0, -m * g])
    a = thrust / m - g * math.sin(math.radians(80.0))
    s = rb.RigidBodyState(np.zeros(3), np.zeros(3), p.attitude_wxyz, np.zeros(3))
    dt, t = 1e-3, 0.0
    while True:
        nxt = integrate(lambda _t, x: rail.constrained_rate(x, force, m, d), t, s, t + dt, dt)
        frac = rail.rail_exit_crossing(s, nxt, d, p.length_m, dt)
        if frac is not None:
            v_exit = float(s.velocity_enu_m_s @ d) + frac * float(
                (nxt.velocity_enu_m_s - s.velocity_enu_m_s) @ d)
            t_exit = t + frac * dt
            break
        s, t = nxt, t + dt
    assert v_exit == pytest.approx(math.sqrt(2 * a * p.length_m), rel=1e-10)
    assert t_exit == pytest.approx(math.sqrt(2 * p.length_m / a), rel=1e-10)
    np.testing.assert_allclose(nxt.attitude_wxyz, p.attitude_wxyz)   # no rotation on the rail


def test_pad_carries_the_vehicle_when_thrust_is_below_weight() -> None:
    p = rail.RailParams()
    d = rail.rail_direction_enu(p)
    s = rb.RigidBodyState(np.zeros(3), np.zeros(3), p.attitude_wxyz, np.zeros(3))
    rate = rail.constrained_rate(s, np.array([0, 0, 50.0 - 10 * 9.8]), 10.0, d)
    assert np.all(rate.acceleration_enu_m_s2 == 0.0)


def test_rail_bad_input() -> None:
    with pytest.raises(ParameterError, match="elevation_deg"):
        rail.RailParams(elevation_deg=0.0)
    with pytest.raises(ParameterError, match="length_m"):
        rail.RailParams(length_m=-1.0)


def test_gravity_laws_and_potential() -> None:
    c = gravity.GravityParams()
    inv = gravity.GravityParams(model="inverse_square")
    assert gravity.gravity_m_s2(c, 1e5) == 9.80665
    r = inv.earth_radius_m
    assert gravity.gravity_m_s2(inv, r) == pytest.approx(9.80665 / 4.0)
    # d(potential)/dz == g (central difference)
    z, h = 30_000.0, 1.0
    dphi = (gravity.potential_j_kg(inv, z + h) - gravity.potential_j_kg(inv, z - h)) / (2 * h)
    assert dphi == pytest.approx(gravity.gravity_m_s2(inv, z), rel=1e-9)
    np.testing.assert_array_equal(gravity.gravity_enu_m_s2(c, 0.0), [0, 0, -9.80665])
    with pytest.raises(ParameterError, match="model"):
        gravity.GravityParams(model="flat")  # type: ignore[arg-type]


def test_inverse_square_energy_conserved() -> None:
    """Vertical shot to 200 km in inverse-square gravity: v^2/2 + phi(z) is constant."""
    p = gravity.GravityParams(model="inverse_square")

    def f(t, s):
        return rb.vertical_derivative(t, s, -gravity.gravity_m_s2(p, s.height_m), 1.0)

    s0 = rb.VerticalState(0.0, 2000.0)
    s = integrate(f, 0.0, s0, 150.0, 0.01)
    e0 = 0.5 * 2000.0 ** 2
    e1 = 0.5 * s.velocity_up_m_s ** 2 + gravity.potential_j_kg(p, s.height_m)
    assert e1 == pytest.approx(e0, rel=1e-10)
    # and it rose higher than under constant gravity would allow at the same time
    assert s.height_m > 2000.0 * 150.0 - 0.5 * 9.80665 * 150.0 ** 2


def test_touchdown_located_exactly_for_constant_acceleration() -> None:
    """z = z0 + v0 t - g t^2/2 crossing zero inside one long step is found exactly."""
    g, z0, v0, dt = 9.8, 1.0, -3.0, 1.0
    p0, u0 = np.array([0.0, 0.0, z0]), np.array([2.0, 0.0, v0])
    p1 = p0 + u0 * dt + np.array([0, 0, -0.5 * g * dt * dt])
    u1 = u0 + np.array([0, 0, -g * dt])
    td = ground.touchdown(10.0, dt, p0, u0, p1, u1)
    t_hit = (v0 + math.sqrt(v0 * v0 + 2 * g * z0)) / g
    assert td is not None
    assert td.time_s == pytest.approx(10.0 + t_hit, abs=1e-9)
    assert td.velocity_enu_m_s[2] == pytest.approx(v0 - g * t_hit, abs=1e-9)
    assert td.distance_m == pytest.approx(2.0 * t_hit, abs=1e-9)
    assert ground.touchdown(0.0, dt, p1, u1, p1, u1) is None
