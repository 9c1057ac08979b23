"""Pad levelling, gyro integration and tilt (models/attitude_estimator.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid_sitl.models import attitude_estimator as att
from hybrid_sitl.models.errors import ParameterError


@pytest.mark.parametrize("tilt_deg", [0.0, 3.0, 15.0, 60.0, 120.0])
def test_levelling_maps_gravity_to_up_and_gives_the_tilt(tilt_deg: float) -> None:
    """At rest f_body = R^T (0, 0, g): the levelled q maps f to +z and tilt is exact."""
    th = math.radians(tilt_deg)
    # nose (body x) at tilt th towards east, rolled 40 deg about the nose
    roll = math.radians(40.0)
    f_body = 9.81 * np.array([math.cos(th), math.sin(th) * math.sin(roll),
                              math.sin(th) * math.cos(roll)])
    q = att.level_quaternion(f_body)
    up = att.rotate_to_world(q, f_body)
    np.testing.assert_allclose(up, [0.0, 0.0, 9.81], atol=1e-12)
    assert att.tilt_rad(q) == pytest.approx(th, abs=1e-9)


def test_vertical_rocket_on_pad() -> None:
    q = att.level_quaternion([9.81, 0.0, 0.0])
    np.testing.assert_allclose(att.rotate_to_world(q, [1.0, 0.0, 0.0]), [0, 0, 1], atol=1e-12)
    assert att.tilt_rad(q) == pytest.approx(0.0, abs=1e-9)


def test_gyro_integration_constant_rate_is_exact() -> None:
    """Pitch rate 0.5 rad/s for 1 s in 200 steps: tilt grows by exactly 0.5 rad."""
    q = att.level_quaternion([9.81, 0.0, 0.0])
    for _ in range(200):
        q = att.integrate_gyro(q, (0.0, 0.5, 0.0), 0.005)
    assert att.tilt_rad(q) == pytest.approx(0.5, abs=1e-9)
    # a roll about the nose does not change the tilt
    for _ in range(100):
        q = att.integrate_gyro(q, (3.0, 0.0, 0.0), 0.01)
    assert att.tilt_rad(q) == pytest.approx(0.5, abs=1e-9)


def test_quarter_turn_maps_axes() -> None:
    """A 90 deg turn about body z (yaw rate 1 rad/s for pi/2 s) maps body x to world y."""
    q = att.IDENTITY
    q = att.integrate_gyro(q, (0.0, 0.0, 1.0), math.pi / 2.0)
    np.testing.assert_allclose(att.rotate_to_world(q, (1.0, 0.0, 0.0)), (0, 1, 0), atol=1e-12)
    assert att.multiply(q, att.Quaternion(q.w, -q.x, -q.y, -q.z)).w == pytest.approx(1.0)


def test_attitude_in_place_equals_the_functions() -> None:
    """The in-place attitude the FC runs gives the functions' quaternions bit for bit."""
    rng = np.random.default_rng(5)
    f0 = [9.7, 0.3, -0.8]
    a = att.Attitude()
    a.level(*f0)
    q = att.level_quaternion(f0)
    assert a.quaternion() == q
    for k in range(300):
        w = rng.normal(0.0, 0.5, 3).tolist() if k % 50 else [1e-15, 0.0, -1e-15]
        a.integrate(*w, 0.005)
        q = att.integrate_gyro(q, w, 0.005)
        assert a.quaternion() == q
        f = rng.normal(0.0, 20.0, 3).tolist()
        assert att.up_component(a, *f) == att.rotate_to_world(q, f)[2]
        assert att.tilt_rad(a) == att.tilt_rad(q)
    assert att.Quaternion(2.0, 0.0, 0.0, 0.0).normalised() == att.IDENTITY
    a.level(0.0, 0.0, -9.81)  # upside down
    assert a.quaternion() == att.level_quaternion([0.0, 0.0, -9.81]) == att.Quaternion(
        0.0, 1.0, 0.0, 0.0)


def test_zero_quaternion_and_zero_specific_force_are_rejected() -> None:
    with pytest.raises(ParameterError, match="quaternion"):
        att.Quaternion(0.0, 0.0, 0.0, 0.0).normalised()
    with pytest.raises(ParameterError, match="specific_force_flu"):
        att.level_quaternion([0.0, 0.0, 0.0])
