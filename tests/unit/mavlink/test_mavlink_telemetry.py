"""Telemetry messages from core message dicts: units and frames as common.xml gives them."""

from __future__ import annotations

import math

import pytest
from pymavlink.dialects.v20 import common as mav

from hybrid_sitl import messages, topics
from hybrid_sitl.io.mavlink_frames import Site
from hybrid_sitl.io.mavlink_telemetry import Telemetry, clamp_int, statustext
from hybrid_sitl.models import geodesy
from hybrid_sitl.models.estimator import pressure_altitude_m

SITE = Site(-34.61, 20.30, 50.0, 30.0)      # geoid height 20 m
S45 = math.sqrt(0.5)


def msg(topic: str, **fields) -> dict:
    d = messages.template(topics.topic(topic).type)
    for key, value in fields.items():
        node = d
        *path, last = key.split("__")
        for p in path:
            node = node[p]
        node[last] = value
    return d


def odom_pitched_45_east(speed: float = 100.0) -> dict:
    """Nose 45 deg up towards east (rotation about world north by -45 deg), flying along the
    nose at ``speed`` (twist in the body frame), 1000 m east, 2000 m north, 500 m up."""
    return msg(topics.ODOM,
               pose__pose__position={"x": 1000.0, "y": 2000.0, "z": 500.0},
               pose__pose__orientation={"w": math.cos(-math.pi / 8), "x": 0.0,
                                        "y": math.sin(-math.pi / 8), "z": 0.0},
               twist__twist__linear={"x": speed, "y": 0.0, "z": 0.0},
               twist__twist__angular={"x": 0.1, "y": 0.2, "z": 0.3})


@pytest.fixture
def tel() -> Telemetry:
    t = Telemetry(SITE)
    t.t_ns = 12_345_678_901
    return t


def test_attitude_and_rates(tel: Telemetry) -> None:
    tel.update(topics.ODOM, odom_pitched_45_east(), 0.0)
    a = tel.attitude()
    assert (a.roll, a.pitch, a.yaw) == pytest.approx((0.0, math.pi / 4, math.pi / 2), abs=1e-6)
    assert (a.rollspeed, a.pitchspeed, a.yawspeed) == pytest.approx((0.1, -0.2, -0.3), abs=1e-6)
    assert a.time_boot_ms == 12345


def test_global_position_int(tel: Telemetry) -> None:
    tel.update(topics.ODOM, odom_pitched_45_east(100.0), 0.0)
    g = tel.global_position_int()
    lat, lon, h = geodesy.enu_to_geodetic((1000.0, 2000.0, 500.0), -34.61, 20.30, 50.0)
    assert (g.lat, g.lon) == (round(lat * 1e7), round(lon * 1e7))
    assert g.alt == pytest.approx((h - 20.0) * 1e3, abs=1)              # MSL, mm
    assert g.relative_alt == pytest.approx((h - 20.0 - 30.0) * 1e3, abs=1)
    # above the pad's ellipsoid point, less the Earth's curvature over the 2236 m: d^2 / 2R
    assert g.relative_alt == pytest.approx(500_000 + 2236.07**2 / (2 * 6.37e6) * 1e3, abs=20)
    # 100 m/s along the nose: 70.7 m/s east and up; NED cm/s, z down
    assert (g.vx, g.vy, g.vz) == (0, round(100 * S45 * 100), -round(100 * S45 * 100))
    assert g.hdg == 9000


def test_no_site_no_global_position() -> None:
    t = Telemetry(None)
    t.update(topics.ODOM, odom_pitched_45_east(), 0.0)
    assert t.global_position_int() is None and t.attitude() is not None


def test_gps_raw_int(tel: Telemetry) -> None:
    cov = [4.0, 0, 0, 0, 6.25, 0, 0, 0, 25.0]
    tel.update(topics.GPS, msg(topics.GPS, header__stamp=2_000_000_000, latitude=-34.6,
                               longitude=20.31, altitude=530.0, position_covariance=cov,
                               position_covariance_type=2, status__status=0), 0.0)
    tel.update(topics.ODOM, odom_pitched_45_east(100.0), 0.0)
    g = tel.gps_raw_int()
    assert g.time_usec == 2_000_000 and g.fix_type == mav.GPS_FIX_TYPE_3D_FIX
    assert (g.lat, g.lon) == (-346000000, 203100000)
    assert (g.alt, g.alt_ellipsoid) == (510_000, 530_000)      # MSL = ellipsoid - 20 m
    assert (g.h_acc, g.v_acc) == (2500, 5000)                  # mm, 1 sigma
    assert g.vel == round(100 * S45 * 100) and g.cog == 9000   # cm/s, cdeg (east)
    assert g.eph == 65535 and g.satellites_visible == 255      # unknown


def test_pressures_imu_and_temperature(tel: Telemetry) -> None:
    tel.update(topics.BARO, msg(topics.BARO, fluid_pressure=95_000.0), 0.0)
    tel.update(topics.ENVIRONMENT, msg(topics.ENVIRONMENT, temperature_k=288.15,
                                       altitude_asl_m=530.0, airspeed_m_s=123.0), 0.0)
    tel.update(topics.IMU, msg(topics.IMU, linear_acceleration={"x": 9.8, "y": 1.0, "z": 2.0},
                               angular_velocity={"x": 0.1, "y": 0.2, "z": 0.3}), 0.0)
    s = tel.scaled_pressure()
    assert s.press_abs == pytest.approx(950.0) and s.temperature == 1500      # hPa, cdegC
    h = tel.highres_imu()
    assert (h.xacc, h.yacc, h.zacc) == pytest.approx((9.8, -1.0, -2.0))       # FRD
    assert (h.xgyro, h.ygyro, h.zgyro) == pytest.approx((0.1, -0.2, -0.3))
    assert h.abs_pressure == pytest.approx(950.0)
    assert h.pressure_alt == pytest.approx(pressure_altitude_m(95_000.0), abs=1e-3)
    assert abs(h.pressure_alt - 540.0) < 5.0       # US76: 95 kPa at about 540 m
    assert h.temperature == pytest.approx(15.0)
    assert h.fields_updated == 0b1_1010_0011_1111  # acc, gyro, abs pressure, alt, temperature
    v = tel.vfr_hud()
    assert v.airspeed == pytest.approx(123.0) and v.alt == pytest.approx(530.0)


def test_heartbeat_armed_and_phase(tel: Telemetry) -> None:
    hb = tel.heartbeat()
    assert (hb.type, hb.autopilot) == (mav.MAV_TYPE_ROCKET, mav.MAV_AUTOPILOT_GENERIC) == (9, 0)
    assert hb.base_mode == mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    for phase, armed, status in ((0, False, mav.MAV_STATE_STANDBY),
                                 (1, True, mav.MAV_STATE_ACTIVE),
                                 (3, True, mav.MAV_STATE_ACTIVE),
                                 (8, False, mav.MAV_STATE_STANDBY),
                                 (9, False, mav.MAV_STATE_CRITICAL)):
        tel.update(topics.FC_STATE, msg(topics.FC_STATE, phase=phase, armed=armed), 0.0)
        hb = tel.heartbeat()
        assert bool(hb.base_mode & mav.MAV_MODE_FLAG_SAFETY_ARMED) is armed
        assert (hb.custom_mode, hb.system_status) == (phase, status)


def test_named_values(tel: Telemetry) -> None:
    tel.update(topics.FC_STATE, msg(topics.FC_STATE, chamber_pressure_pa=3.2e6,
                                    tank_pressure_pa=math.nan), 0.0)
    tel.update(topics.MOTOR_STATE, msg(topics.MOTOR_STATE, thrust_n=3000.0, of_ratio=6.5), 0.0)
    got = {m.name: m.value for m in tel.named_values()}
    assert got == {"CHAMBER_PA": pytest.approx(3.2e6), "THRUST_N": pytest.approx(3000.0),
                   "OF_RATIO": pytest.approx(6.5)}      # no reading yet: no TANK_PA


def test_sys_status_counts_drops(tel: Telemetry) -> None:
    tel.update(topics.IMU, msg(topics.IMU), 10.0)
    tel.drops.update(unsigned=3, bad_signature=2, replayed=1, malformed=4)
    tel.received = 100
    s = tel.sys_status(11.0)
    bits = mav.MAV_SYS_STATUS_SENSOR_3D_GYRO | mav.MAV_SYS_STATUS_SENSOR_3D_ACCEL
    assert s.onboard_control_sensors_present == s.onboard_control_sensors_health == bits
    assert tel.sys_status(20.0).onboard_control_sensors_health == 0    # stale
    assert (s.errors_comm, s.drop_rate_comm) == (10, 1000)
    assert (s.errors_count1, s.errors_count2, s.errors_count3, s.errors_count4) == (3, 2, 1, 4)


def test_statustext_chunks() -> None:
    short = statustext(msg(topics.FC_EVENTS, header__stamp=42_630_000_000, name="APOGEE",
                           detail="x"), topics.FC_EVENTS, 5)
    assert [m.text for m in short] == ["T+42.63 APOGEE: x"]
    assert short[0].severity == mav.MAV_SEVERITY_NOTICE and short[0].id == 0
    abort = statustext(msg(topics.FC_EVENTS, name="ABORT", detail="d" * 120),
                       topics.FC_EVENTS, 7)
    assert [len(m.text) for m in abort] == [50, 50, 14 + 120 - 100]
    assert {m.id for m in abort} == {7}
    assert [m.chunk_seq for m in abort] == [0, 1, 2]
    assert abort[0].severity == mav.MAV_SEVERITY_CRITICAL
    exact = statustext(msg(topics.SIM_EVENTS, name="TOUCHDOWN", detail="e" * (100 - 22)),
                       topics.SIM_EVENTS, 1)
    assert exact[0].text.startswith("T+0.00 sim TOUCHDOWN")
    assert [len(m.text) for m in exact] == [50, 50, 0]   # the last chunk ends in a NUL


def test_clamp() -> None:
    assert clamp_int(1e9, -32767, 32767, 0) == 32767
    assert clamp_int(math.nan, 0, 10, 99) == 99
    assert clamp_int(-2.6, -10, 10, 0) == -3
