"""Telemetry: MAVLink messages built from the latest core message dicts of our topics.

Each builder reads the latest message of the topics it needs (core dicts,
``components/base.py`` conventions: ROS field names, stamps in integer ns) and returns a
pymavlink message, or None while its data has not arrived. Units and frames are
common.xml's (``io/mavlink_frames.py`` for the conversions). Sources:

- HEARTBEAT: MAV_TYPE_ROCKET, MAV_AUTOPILOT_GENERIC; base_mode CUSTOM_MODE_ENABLED, plus
  SAFETY_ARMED while ``/fc/state`` ``armed`` (the flight computer's flag: from ARMED until
  disarm, abort, landing or the end of a static fire); custom_mode = the phase (PAD=0 ...
  ABORT=9); system_status STANDBY on the ground, ACTIVE from ARMED to MAIN, CRITICAL after
  an abort.
- SYS_STATUS: sensors present/enabled/healthy (gyro, accelerometer, barometer, GPS: healthy
  while heard within ``STALE_S``); errors_comm = incoming frames dropped (malformed or by
  signing), errors_count1..4 = unsigned, wrongly signed, replayed, malformed; no battery.
- GPS_RAW_INT: ``/sensors/gps`` (NavSatFix: degE7, alt MSL mm from the ellipsoidal height
  less the pad's geoid height, h_acc/v_acc from the covariance); speed and course over
  ground from ``/vehicle/odom``.
- GLOBAL_POSITION_INT, ATTITUDE: ``/vehicle/odom`` (truth: ENU position from the pad, FLU
  twist) on the pad's site; without odometry (a static fire) ATTITUDE comes from the
  flight computer's estimate (``/fc/state``) and the rates from ``/sensors/imu``.
- VFR_HUD: airspeed and MSL altitude from ``/vehicle/environment``, throttle = the main
  valve's commanded position [%] (``/fc/state``).
- ALTITUDE: monotonic = the flight computer's estimate above the pad, amsl from
  ``/vehicle/environment``, local = relative = terrain = height above the pad (flat
  ground).
- HIGHRES_IMU: ``/sensors/imu`` specific force and rates in FRD, ``/sensors/baro`` [hPa]
  and its US76 pressure altitude, the air temperature [degC]; no magnetometer.
- SCALED_PRESSURE: ``/sensors/baro`` [hPa], air temperature [cdegC].
- NAMED_VALUE_FLOAT: CHAMBER_PA and TANK_PA (the flight computer's readings [Pa]),
  THRUST_N [N] and OF_RATIO [1] (``/motor/state``).
- EXTENDED_SYS_STATE: landed state from the phase; HOME_POSITION: the pad.
- STATUSTEXT: one per ``/fc/events`` and ``/sim/events`` message (chunked past 50 chars).
"""

from __future__ import annotations

import math
from typing import Any

from pymavlink.dialects.v20 import common as mav

from hybrid_sitl import topics
from hybrid_sitl.components.flight_phases import Phase
from hybrid_sitl.io import mavlink_frames as fr
from hybrid_sitl.models.estimator import pressure_altitude_m

STALE_S = 2.0      # a sensor not heard for this long (wall) is reported unhealthy
UINT16_MAX = 65535
STATUSTEXT_LEN = 50
NAMED_VALUES = (("CHAMBER_PA", topics.FC_STATE, "chamber_pressure_pa"),
                ("TANK_PA", topics.FC_STATE, "tank_pressure_pa"),
                ("THRUST_N", topics.MOTOR_STATE, "thrust_n"),
                ("OF_RATIO", topics.MOTOR_STATE, "of_ratio"))
ACTIVE = frozenset(range(Phase.ARMED, Phase.MAIN + 1))
AIRBORNE = frozenset({Phase.POWERED, Phase.COAST, Phase.APOGEE, Phase.DROGUE})
SEVERITY = {"ABORT": mav.MAV_SEVERITY_CRITICAL, "COUNTDOWN_HOLD": mav.MAV_SEVERITY_WARNING,
            "LAUNCH_DETECTED": mav.MAV_SEVERITY_NOTICE, "APOGEE": mav.MAV_SEVERITY_NOTICE,
            "DROGUE_DEPLOYED": mav.MAV_SEVERITY_NOTICE,
            "MAIN_DEPLOYED": mav.MAV_SEVERITY_NOTICE, "LANDED": mav.MAV_SEVERITY_NOTICE}
_SENSORS = ((topics.IMU, mav.MAV_SYS_STATUS_SENSOR_3D_GYRO | mav.MAV_SYS_STATUS_SENSOR_3D_ACCEL),
            (topics.BARO, mav.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE),
            (topics.GPS, mav.MAV_SYS_STATUS_SENSOR_GPS))


def clamp_int(value: float, lo: int, hi: int, unknown: int) -> int:
    """``value`` rounded into [lo, hi]; ``unknown`` for NaN or infinity."""
    if not math.isfinite(value):
        return unknown
    return int(max(lo, min(hi, round(value))))


def _vec(d: dict[str, Any]) -> fr.Vec3:
    return d["x"], d["y"], d["z"]


def _quat(d: dict[str, Any]) -> tuple[float, float, float, float]:
    return d["w"], d["x"], d["y"], d["z"]


class Telemetry:
    """The latest message of each topic and the builders; see the module docstring."""

    def __init__(self, site: fr.Site | None = None) -> None:
        self.site = site
        self.latest: dict[str, dict[str, Any]] = {}
        self.heard: dict[str, float] = {}   # topic -> wall time of its latest message
        self.t_ns = 0                       # sim time (/clock)
        self.drops = {"unsigned": 0, "bad_signature": 0, "replayed": 0, "malformed": 0}
        self.received = 0                   # incoming frames, good or not

    def update(self, topic: str, msg: dict[str, Any], wall_s: float) -> None:
        """Keep ``msg`` as the latest of ``topic``."""
        self.latest[topic] = msg
        self.heard[topic] = wall_s

    # -- derived quantities ---------------------------------------------------------------
    @property
    def boot_ms(self) -> int:
        """Sim time [ms] (MAVLink's time since boot)."""
        return self.t_ns // 1_000_000 & 0xFFFFFFFF

    @property
    def usec(self) -> int:
        """Sim time [us]."""
        return self.t_ns // 1000

    def phase(self) -> Phase | None:
        """The flight computer's phase, if heard."""
        st = self.latest.get(topics.FC_STATE)
        if st is None:
            return None
        try:
            return Phase(st["phase"])
        except ValueError:
            return None

    def armed(self) -> bool:
        """The flight computer's armed flag."""
        st = self.latest.get(topics.FC_STATE)
        return bool(st and st["armed"])

    def velocity_enu(self) -> fr.Vec3 | None:
        """CG velocity in the world [m/s] (odometry twist is in the body frame)."""
        odom = self.latest.get(topics.ODOM)
        if odom is None:
            return None
        r = fr.quaternion_matrix(*_quat(odom["pose"]["pose"]["orientation"]))
        return fr.body_to_world(r, _vec(odom["twist"]["twist"]["linear"]))

    def euler(self) -> fr.Vec3 | None:
        """(roll, pitch, yaw) NED/FRD [rad] from odometry, else the FC's estimate."""
        odom = self.latest.get(topics.ODOM)
        if odom is not None:
            return fr.euler_ned_frd(*_quat(odom["pose"]["pose"]["orientation"]))
        st = self.latest.get(topics.FC_STATE)
        if st is not None:
            return fr.euler_ned_frd(st["attitude_w"], st["attitude_x"], st["attitude_y"],
                                    st["attitude_z"])
        return None

    def rates_frd(self) -> fr.Vec3 | None:
        """Body rates FRD [rad/s]: odometry, else the IMU."""
        odom = self.latest.get(topics.ODOM)
        if odom is not None:
            return fr.flu_to_frd(_vec(odom["twist"]["twist"]["angular"]))
        imu = self.latest.get(topics.IMU)
        return fr.flu_to_frd(_vec(imu["angular_velocity"])) if imu is not None else None

    def _ground_track(self) -> tuple[float, float] | None:
        v = self.velocity_enu()
        if v is None:
            return None
        return math.hypot(v[0], v[1]), math.degrees(math.atan2(v[0], v[1])) % 360.0

    # -- builders -------------------------------------------------------------------------
    def heartbeat(self) -> Any:
        """HEARTBEAT (always)."""
        phase = self.phase()
        if phase == Phase.ABORT:
            status = mav.MAV_STATE_CRITICAL
        else:
            status = mav.MAV_STATE_ACTIVE if phase in ACTIVE else mav.MAV_STATE_STANDBY
        mode = mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
        if self.armed():
            mode |= mav.MAV_MODE_FLAG_SAFETY_ARMED
        return mav.MAVLink_heartbeat_message(mav.MAV_TYPE_ROCKET, mav.MAV_AUTOPILOT_GENERIC,
                                             mode, int(phase or 0), status, 3)

    def sys_status(self, wall_s: float) -> Any:
        """SYS_STATUS (always)."""
        present = healthy = 0
        for topic, bits in _SENSORS:
            if topic in self.heard:
                present |= bits
                if wall_s - self.heard[topic] < STALE_S:
                    healthy |= bits
        d = self.drops
        dropped = sum(d.values())
        rate = clamp_int(1e4 * dropped / self.received, 0, 10_000, 0) if self.received else 0
        return mav.MAVLink_sys_status_message(
            present, present, healthy, 0, UINT16_MAX, -1, -1, rate, min(dropped, UINT16_MAX),
            *(min(d[k], UINT16_MAX) for k in ("unsigned", "bad_signature", "replayed",
                                                "malformed")))

    def gps_raw_int(self) -> Any:
        """GPS_RAW_INT from the last fix."""
        fix = self.latest.get(topics.GPS)
        if fix is None:
            return None
        geoid = self.site.geoid_height_m if self.site is not None else 0.0
        cov = fix["position_covariance"]
        known = fix["position_covariance_type"] > 0
        h_acc = math.sqrt(max(cov[0], cov[4])) if known else math.nan
        v_acc = math.sqrt(cov[8]) if known else math.nan
        track = self._ground_track()
        vel = clamp_int(track[0] * 100.0, 0, UINT16_MAX - 1, UINT16_MAX) if track else UINT16_MAX
        cog = clamp_int(track[1] * 100.0, 0, 35999, UINT16_MAX) \
            if track and track[0] > 0.1 else UINT16_MAX
        fix_type = mav.GPS_FIX_TYPE_3D_FIX if fix["status"]["status"] >= 0 \
            else mav.GPS_FIX_TYPE_NO_FIX
        big = 2**31 - 1
        return mav.MAVLink_gps_raw_int_message(
            fix["header"]["stamp"] // 1000, fix_type, fr.deg_e7(fix["latitude"]),
            fr.deg_e7(fix["longitude"]), clamp_int((fix["altitude"] - geoid) * 1e3, -big, big, 0),
            UINT16_MAX, UINT16_MAX, vel, cog, 255,
            clamp_int(fix["altitude"] * 1e3, -big, big, 0),
            clamp_int(h_acc * 1e3, 0, 2**32 - 1, 0), clamp_int(v_acc * 1e3, 0, 2**32 - 1, 0),
            0, 0, 0)

    def global_position_int(self) -> Any:
        """GLOBAL_POSITION_INT from odometry on the pad's site."""
        odom = self.latest.get(topics.ODOM)
        if odom is None or self.site is None:
            return None
        enu = _vec(odom["pose"]["pose"]["position"])
        lat, lon, _, msl = self.site.geodetic(enu)
        v = fr.enu_to_ned(self.velocity_enu() or (0.0, 0.0, 0.0))
        euler = self.euler()
        hdg = clamp_int(fr.heading_deg(euler[2]) * 100.0, 0, 35999, UINT16_MAX) \
            if euler else UINT16_MAX
        big = 2**31 - 1
        return mav.MAVLink_global_position_int_message(
            self.boot_ms, fr.deg_e7(lat), fr.deg_e7(lon), clamp_int(msl * 1e3, -big, big, 0),
            clamp_int((msl - self.site.msl_altitude_m) * 1e3, -big, big, 0),
            *(clamp_int(c * 100.0, -32767, 32767, 0) for c in v), hdg)

    def attitude(self) -> Any:
        """ATTITUDE (roll, pitch, yaw NED/FRD and body rates)."""
        euler = self.euler()
        if euler is None:
            return None
        rates = self.rates_frd() or (0.0, 0.0, 0.0)
        return mav.MAVLink_attitude_message(self.boot_ms, *euler, *rates)

    def vfr_hud(self) -> Any:
        """VFR_HUD."""
        env = self.latest.get(topics.ENVIRONMENT)
        odom = self.latest.get(topics.ODOM)
        if env is None and odom is None:
            return None
        track = self._ground_track() or (0.0, 0.0)
        euler = self.euler()
        heading = int(fr.heading_deg(euler[2])) if euler else 0
        st = self.latest.get(topics.FC_STATE)
        throttle = clamp_int(st["valve_position"] * 100.0, 0, 100, 0) if st else 0
        v = self.velocity_enu() or (0.0, 0.0, 0.0)
        alt = env["altitude_asl_m"] if env else math.nan
        airspeed = env["airspeed_m_s"] if env else track[0]
        return mav.MAVLink_vfr_hud_message(airspeed, track[0], heading, throttle, alt, v[2])

    def altitude(self) -> Any:
        """ALTITUDE."""
        env = self.latest.get(topics.ENVIRONMENT)
        st = self.latest.get(topics.FC_STATE)
        odom = self.latest.get(topics.ODOM)
        if env is None and st is None:
            return None
        local = odom["pose"]["pose"]["position"]["z"] if odom else \
            (env["altitude_agl_m"] if env else math.nan)
        return mav.MAVLink_altitude_message(
            self.usec, st["altitude_m"] if st else math.nan,
            env["altitude_asl_m"] if env else math.nan, local, local, local, -1.0)

    def _air_temperature_c(self) -> float:
        env = self.latest.get(topics.ENVIRONMENT)
        return env["temperature_k"] - 273.15 if env else math.nan

    def highres_imu(self) -> Any:
        """HIGHRES_IMU."""
        imu = self.latest.get(topics.IMU)
        if imu is None:
            return None
        acc = fr.flu_to_frd(_vec(imu["linear_acceleration"]))
        gyro = fr.flu_to_frd(_vec(imu["angular_velocity"]))
        baro = self.latest.get(topics.BARO)
        fields = 0b111111
        p_hpa = alt = math.nan
        if baro is not None:
            p_hpa = baro["fluid_pressure"] / 100.0
            alt = pressure_altitude_m(baro["fluid_pressure"])
            fields |= mav.HIGHRES_IMU_UPDATED_ABS_PRESSURE | mav.HIGHRES_IMU_UPDATED_PRESSURE_ALT
        temp = self._air_temperature_c()
        if math.isfinite(temp):
            fields |= mav.HIGHRES_IMU_UPDATED_TEMPERATURE
        return mav.MAVLink_highres_imu_message(self.usec, *acc, *gyro, 0.0, 0.0, 0.0, p_hpa,
                                               0.0, alt, temp, fields, 0)

    def scaled_pressure(self) -> Any:
        """SCALED_PRESSURE."""
        baro = self.latest.get(topics.BARO)
        if baro is None:
            return None
        temp = clamp_int(self._air_temperature_c() * 100.0, -32768, 32767, 0)
        return mav.MAVLink_scaled_pressure_message(self.boot_ms, baro["fluid_pressure"] / 100.0,
                                                   0.0, temp, 0)

    def named_values(self) -> list[Any]:
        """NAMED_VALUE_FLOAT, one per quantity with a finite value."""
        out = []
        for name, topic, field in NAMED_VALUES:
            msg = self.latest.get(topic)
            if msg is not None and math.isfinite(msg[field]):
                out.append(mav.MAVLink_named_value_float_message(self.boot_ms, name.encode(),
                                                                 msg[field]))
        return out

    def extended_sys_state(self) -> Any:
        """EXTENDED_SYS_STATE (landed state from the nominal-track phase)."""
        st = self.latest.get(topics.FC_STATE)
        if st is None:
            return None
        track = st["track_phase"]
        if track in AIRBORNE:
            landed = mav.MAV_LANDED_STATE_IN_AIR
        elif track == Phase.IGNITION:
            landed = mav.MAV_LANDED_STATE_TAKEOFF
        elif track == Phase.MAIN:
            landed = mav.MAV_LANDED_STATE_LANDING
        else:
            landed = mav.MAV_LANDED_STATE_ON_GROUND
        return mav.MAVLink_extended_sys_state_message(mav.MAV_VTOL_STATE_UNDEFINED, landed)

    def home_position(self) -> Any:
        """HOME_POSITION: the pad."""
        if self.site is None:
            return None
        s = self.site
        return mav.MAVLink_home_position_message(
            fr.deg_e7(s.latitude_deg), fr.deg_e7(s.longitude_deg),
            clamp_int(s.msl_altitude_m * 1e3, -2**31, 2**31 - 1, 0), 0.0, 0.0, 0.0,
            [1.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0, self.usec)


def chunks(text: str, severity: int, chunk_id: int) -> list[Any]:
    """STATUSTEXT messages for ``text``: one if it fits in 50 characters, else 50-character
    chunks sharing ``chunk_id`` (the last one ends in a NUL, as the protocol wants)."""
    raw = text.encode("ascii", "replace")
    if len(raw) <= STATUSTEXT_LEN:
        return [mav.MAVLink_statustext_message(severity, raw, 0, 0)]
    parts = [raw[i:i + STATUSTEXT_LEN] for i in range(0, len(raw), STATUSTEXT_LEN)]
    if len(parts[-1]) == STATUSTEXT_LEN:
        parts.append(b"")
    return [mav.MAVLink_statustext_message(severity, c, chunk_id & 0xFFFF or 1, i)
            for i, c in enumerate(parts)]


def statustext(event: dict[str, Any], source: str, chunk_id: int) -> list[Any]:
    """STATUSTEXT for one flight event: ``T+12.34 APOGEE: detail`` (``sim`` events
    prefixed), chunked when longer than 50 characters."""
    t_s = event["header"]["stamp"] / 1e9
    name = event["name"]
    prefix = "sim " if source == topics.SIM_EVENTS else ""
    text = f"T+{t_s:.2f} {prefix}{name}" + (f": {event['detail']}" if event["detail"] else "")
    return chunks(text, SEVERITY.get(name, mav.MAV_SEVERITY_INFO), chunk_id)
