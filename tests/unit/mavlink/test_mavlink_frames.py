"""ENU/FLU (ours, REP-103) to NED/FRD (MAVLink common.xml): known attitudes, and every
attitude against scipy's Tait-Bryan decomposition as an independent oracle."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hybrid_sitl.io import mavlink_frames as fr
from hybrid_sitl.models import geodesy


def nose_quaternion(elevation_deg: float, azimuth_deg: float, roll_deg: float = 0.0
                    ) -> tuple[float, float, float, float]:
    """Body FLU -> world ENU for a nose at this elevation and compass azimuth, rolled about
    the nose (positive: the right side goes down), from the body axes directly."""
    el, az = math.radians(elevation_deg), math.radians(azimuth_deg)
    nose = np.array([math.cos(el) * math.sin(az), math.cos(el) * math.cos(az), math.sin(el)])
    left = np.array([-math.cos(az), math.sin(az), 0.0])   # horizontal, 90 deg left of the nose
    up = np.cross(nose, left)
    r = np.column_stack([nose, left, up])
    r = r @ Rotation.from_euler("x", roll_deg, degrees=True).as_matrix()
    x, y, z, w = Rotation.from_matrix(r).as_quat()
    return w, x, y, z


def deg(v: tuple[float, ...]) -> list[float]:
    return [math.degrees(a) for a in v]


def test_level_nose_north_is_zero() -> None:
    assert deg(fr.euler_ned_frd(*nose_quaternion(0.0, 0.0))) == pytest.approx([0, 0, 0],
                                                                             abs=1e-9)


def test_nose_up_on_the_pad_is_pitch_90() -> None:
    """A vertical rocket: pitch +90 deg; roll and yaw are one rotation, folded into yaw."""
    roll, pitch, yaw = deg(fr.euler_ned_frd(*nose_quaternion(90.0, 90.0)))
    assert pitch == pytest.approx(90.0, abs=1e-6)
    assert roll == 0.0 and yaw == pytest.approx(90.0, abs=1e-6)
    # continuous with the nose a hair off vertical towards the same azimuth
    assert deg(fr.euler_ned_frd(*nose_quaternion(89.9999, 90.0)))[2] == pytest.approx(90.0,
                                                                                    abs=1e-3)


@pytest.mark.parametrize(("elevation", "azimuth"), [(45.0, 90.0), (85.0, 90.0), (30.0, 225.0),
                                                    (-20.0, 10.0)])
def test_pitched_towards_an_azimuth(elevation: float, azimuth: float) -> None:
    """Pitched 45 deg towards east: pitch 45, yaw 90 (the Overberg rail: 85 deg, east)."""
    roll, pitch, yaw = deg(fr.euler_ned_frd(*nose_quaternion(elevation, azimuth)))
    assert (roll, pitch, yaw % 360.0) == pytest.approx((0.0, elevation, azimuth), abs=1e-9)


def test_roll_right_wing_down_is_positive() -> None:
    roll, pitch, yaw = deg(fr.euler_ned_frd(*nose_quaternion(0.0, 0.0, roll_deg=30.0)))
    assert (roll, pitch, yaw) == pytest.approx((30.0, 0.0, 0.0), abs=1e-9)


def test_random_attitudes_against_scipy() -> None:
    """R_ned_frd = T R_enu_flu S built with matrices, decomposed by scipy ('ZYX')."""
    t = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]], float)
    s = np.diag([1.0, -1.0, -1.0])
    rots = Rotation.random(300, random_state=7)
    for rot in rots:
        x, y, z, w = rot.as_quat()
        yaw, pitch, roll = Rotation.from_matrix(t @ rot.as_matrix() @ s).as_euler("ZYX")
        if abs(math.cos(pitch)) < 1e-3:
            continue
        assert fr.euler_ned_frd(w, x, y, z) == pytest.approx((roll, pitch, yaw), abs=1e-9)


def test_vectors_and_heading() -> None:
    assert fr.flu_to_frd((1.0, 2.0, 3.0)) == (1.0, -2.0, -3.0)
    assert fr.enu_to_ned((1.0, 2.0, 3.0)) == (2.0, 1.0, -3.0)
    r = fr.quaternion_matrix(*nose_quaternion(90.0, 0.0))   # nose up: body x = world up
    assert fr.body_to_world(r, (10.0, 0.0, 0.0)) == pytest.approx((0.0, 0.0, 10.0), abs=1e-12)
    assert fr.heading_deg(-math.pi / 2) == pytest.approx(270.0)
    assert fr.heading_deg(2 * math.pi) == 0.0


def test_site_geodetic_and_msl() -> None:
    """ENU from the pad to WGS84 as models.geodesy, MSL = ellipsoidal - geoid height."""
    site = fr.Site(-34.61, 20.30, 50.0, 30.0)
    lat, lon, h, msl = site.geodetic((1000.0, 2000.0, 500.0))
    assert (lat, lon, h) == geodesy.enu_to_geodetic((1000.0, 2000.0, 500.0), -34.61, 20.30,
                                                    50.0)
    assert msl == pytest.approx(h - 20.0)
    assert site.geodetic((0.0, 0.0, 0.0))[3] == pytest.approx(30.0, abs=1e-6)
    back = geodesy.geodetic_to_enu(lat, lon, h, -34.61, 20.30, 50.0)
    assert back == pytest.approx([1000.0, 2000.0, 500.0], abs=1e-6)
    assert fr.deg_e7(-34.61) == -346100000


def test_site_rejects_bad_values() -> None:
    from hybrid_sitl.models.errors import ParameterError

    with pytest.raises(ParameterError, match="pad_latitude_deg"):
        fr.Site(91.0, 0.0, 0.0, 0.0)
