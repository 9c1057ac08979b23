"""The vehicle's published messages built from a pose and its environment (``vehicle``).

Plain dicts with the ROS field names (``components.base``), every field set and Python
floats only (the vehicle declares ``canonical_outputs``): nav_msgs/Odometry (CG in
``world`` ENU, attitude body->world, twist in ``base_link`` FLU), hybrid_msgs/Environment,
the header-less fields of hybrid_msgs/MassProperties, and the sensors' readings
(``models.sensors``) as sensor_msgs/Imu, FluidPressure and NavSatFix.
"""

from __future__ import annotations

import math
from typing import Any

from hybrid_sitl.components.base import fluid_pressure
from hybrid_sitl.models.dynamics import Pose
from hybrid_sitl.models.frames import Rotation, to_body
from hybrid_sitl.models.loads import Environment
from hybrid_sitl.models.mass_properties import MassState
from hybrid_sitl.models.sensors import Barometer, BaroReading, Gps, GpsReading, Imu, ImuReading

__all__ = ["baro_msgs", "environment", "gps_msgs", "imu_msgs", "mass_fields", "odometry"]

Msg = dict[str, Any]
_NO_ORIENTATION = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]   # REP-145: none measured
STATUS_FIX = 0                       # sensor_msgs/NavSatStatus
SERVICE_GPS = 1
COVARIANCE_TYPE_DIAGONAL_KNOWN = 2   # sensor_msgs/NavSatFix


def imu_msgs(readings: list[ImuReading], imu: Imu) -> list[Msg]:
    """sensor_msgs/Imu of each reading (no orientation: ``orientation_covariance[0] = -1``)."""
    frame, gyro_cov, accel_cov = imu.params.frame_id, imu.gyro_covariance, imu.accel_covariance
    out = []
    for stamp, (ax, ay, az), (wx, wy, wz) in readings:
        out.append({
            "header": {"stamp": stamp, "frame_id": frame},
            "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0},
            "orientation_covariance": list(_NO_ORIENTATION),
            "angular_velocity": {"x": wx, "y": wy, "z": wz},
            "angular_velocity_covariance": list(gyro_cov),
            "linear_acceleration": {"x": ax, "y": ay, "z": az},
            "linear_acceleration_covariance": list(accel_cov),
        })
    return out


def baro_msgs(readings: list[BaroReading], baro: Barometer) -> list[Msg]:
    """sensor_msgs/FluidPressure of each reading [Pa]."""
    frame, variance = baro.params.frame_id, baro.variance_pa2
    return [fluid_pressure(stamp, value, variance, frame) for stamp, value in readings]


def gps_msgs(readings: list[GpsReading], gps: Gps) -> list[Msg]:
    """sensor_msgs/NavSatFix of each fix (covariance diagonal in ENU, known)."""
    frame = gps.params.frame_id
    return [{"header": {"stamp": stamp, "frame_id": frame},
             "status": {"status": STATUS_FIX, "service": SERVICE_GPS},
             "latitude": lat, "longitude": lon, "altitude": alt,
             "position_covariance": list(gps.position_covariance),
             "position_covariance_type": COVARIANCE_TYPE_DIAGONAL_KNOWN}
            for stamp, lat, lon, alt in readings]


def odometry(t_ns: int, pose: Pose, rotation: Rotation) -> Msg:
    """nav_msgs/Odometry of a pose (``rotation``: R(q) of its attitude)."""
    px, py, pz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz = pose
    bx, by, bz = to_body(rotation, vx, vy, vz)
    return {
        "header": {"stamp": t_ns, "frame_id": "world"},
        "child_frame_id": "base_link",
        "pose": {"pose": {"position": {"x": px, "y": py, "z": pz},
                          "orientation": {"x": qx, "y": qy, "z": qz, "w": qw}},
                 "covariance": [0.0] * 36},
        "twist": {"twist": {"linear": {"x": bx, "y": by, "z": bz},
                            "angular": {"x": wx, "y": wy, "z": wz}},
                  "covariance": [0.0] * 36},
    }


def environment(t_ns: int, pose: Pose, accel: tuple[float, float, float], env: Environment,
                launch_altitude_m: float, cg_from_nose_m: float, thrust_n: float,
                rail_travel_m: float, on_rail: bool, landed: bool, drogue_deployed: bool,
                main_deployed: bool) -> Msg:
    """hybrid_msgs/Environment at a pose: air, wind, gravity, aero figures and status."""
    pz = pose[2]
    air = env.air
    aero = env.aero
    wind = env.wind_enu_m_s
    ux, uy, uz = env.air_velocity_enu_m_s
    airspeed = math.sqrt(ux * ux + uy * uy + uz * uz)
    return {
        "header": {"stamp": t_ns, "frame_id": "world"},
        "altitude_agl_m": pz,
        "altitude_asl_m": launch_altitude_m + pz,
        "ambient_pressure_pa": air.pressure_pa,
        "density_kg_m3": air.density_kg_m3,
        "temperature_k": air.temperature_k,
        "speed_of_sound_m_s": air.speed_of_sound_m_s,
        "gravity_m_s2": env.gravity_m_s2,
        "wind_east_m_s": wind[0],
        "wind_north_m_s": wind[1],
        "wind_up_m_s": wind[2],
        "airspeed_m_s": airspeed,
        "mach": airspeed / air.speed_of_sound_m_s,
        "dynamic_pressure_pa": 0.5 * air.density_kg_m3 * airspeed * airspeed,
        "angle_of_attack_rad": aero[1] if aero else 0.0,
        "drag_coefficient": aero[2] if aero else 0.0,
        "cp_from_nose_m": aero[3] if aero else math.nan,
        "cg_from_nose_m": cg_from_nose_m,
        "static_margin_cal": aero[4] if aero else math.nan,
        "thrust_n": thrust_n,
        "acceleration_east_m_s2": accel[0],
        "acceleration_north_m_s2": accel[1],
        "acceleration_up_m_s2": accel[2],
        "distance_along_rail_m": rail_travel_m,
        "on_rail": on_rail,
        "landed": landed,
        "drogue_deployed": drogue_deployed,
        "main_deployed": main_deployed,
        "parachute_drag_area_m2": env.chute_area_m2,
    }


def mass_fields(ms: MassState, oxidiser_kg: float, fuel_kg: float) -> Msg:
    """hybrid_msgs/MassProperties without its header."""
    (ixx, ixy, ixz), (_, iyy, iyz), (_, _, izz) = ms.inertia_flu_kg_m2.tolist()
    return {
        "mass_kg": ms.mass_kg, "propellant_mass_kg": ms.propellant_mass_kg,
        "oxidiser_mass_kg": oxidiser_kg, "fuel_mass_kg": fuel_kg,
        "cg_from_nose_m": ms.cg_from_nose_m,
        "ixx_kg_m2": ixx, "iyy_kg_m2": iyy, "izz_kg_m2": izz, "ixy_kg_m2": ixy,
        "ixz_kg_m2": ixz, "iyz_kg_m2": iyz,
        "liquid_column_length_m": ms.liquid_column_length_m,
    }
