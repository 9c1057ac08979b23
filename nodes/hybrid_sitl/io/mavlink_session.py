"""One MAVLink vehicle on one link: telemetry at wall-clock rates, the ground station's
requests, signing and the .tlog of each connection. Free of ROS: the bridge node feeds it
the latest messages (:meth:`Session.update`, :meth:`Session.event`, :meth:`Session.clock`)
and serves its requests through a :class:`Host` (the flight computer's services and
parameters); tests drive it with a fake host.

Rates are wall time (``RATES_HZ``; a ground station may change one with
MAV_CMD_SET_MESSAGE_INTERVAL, within ``MIN_PERIOD_S``..``MAX_PERIOD_S``), so a run faster
than real time decimates the telemetry instead of flooding the link. Events go out as
STATUSTEXT at once, every one.

Incoming frames: each connection has its own framer (``io/mavlink_framing.py``); on UDP
each datagram is framed afresh, so a malformed datagram cannot swallow the next. What does
not decode (bad start, length or CRC) is counted as malformed and skipped. With a
signing key every incoming frame must be signed with it and carry a timestamp newer than
its stream's last (``io/mavlink_signing.py``); the others are dropped and counted by
reason. Telemetry flows regardless. Counts are in :attr:`Session.counts` and in SYS_STATUS.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from pymavlink.dialects.v20 import common as mav

from hybrid_sitl.io import mavlink_commands as cmds
from hybrid_sitl.io import mavlink_params as params
from hybrid_sitl.io.mavlink_framing import Framer
from hybrid_sitl.io.mavlink_link import Link
from hybrid_sitl.io.mavlink_signing import Verdict, Verifier, setup_outgoing
from hybrid_sitl.io.mavlink_telemetry import Telemetry, chunks, statustext
from hybrid_sitl.io.mavlink_tlog import TlogWriter, tlog_path

RATES_HZ = {"HEARTBEAT": 1.0, "SYS_STATUS": 1.0, "EXTENDED_SYS_STATE": 1.0,
            "GPS_RAW_INT": 5.0, "GLOBAL_POSITION_INT": 10.0, "ATTITUDE": 20.0,
            "VFR_HUD": 4.0, "ALTITUDE": 4.0, "HIGHRES_IMU": 10.0, "SCALED_PRESSURE": 4.0,
            "NAMED_VALUE_FLOAT": 4.0, "HOME_POSITION": 0.2}
MIN_PERIOD_S = 0.02      # 50 Hz at most per message
MAX_PERIOD_S = 60.0
PARAM_READ_TIMEOUT_S = 5.0


class Host(Protocol):
    """What the session needs from its node: asynchronous calls, answered via ``done``."""

    def call_trigger(self, service: str, done: Callable[[bool | None, str], None]) -> None:
        """Call a std_srvs/Trigger service: done(success, message), success None when
        there is no such service or no answer came in time."""

    def read_fc_parameters(self, names: Sequence[str],
                       done: Callable[[dict[str, Any] | None], None]) -> None:
        """Read the flight computer's parameters: done({name: value or None (not
        declared)}) or done(None) when the node did not answer."""

    def write_fc_parameter(self, name: str, value: bool | float,
                      done: Callable[[bool, str], None]) -> None:
        """Set one flight-computer parameter: done(successful, reason)."""


@dataclass(frozen=True, slots=True)
class SessionConfig:
    """The vehicle's identity and the session's options."""

    system_id: int = 1
    component_id: int = 1
    signing_key: bytes | None = None
    tlog_base: str = ""            # .tlog files: tlog_path(tlog_base, n); "" writes none
    live_parameters: bool = False  # False: the flight computer reads parameters at start-up


class Session:
    """See the module docstring."""

    def __init__(self, link: Link, host: Host, config: SessionConfig,
                 telemetry: Telemetry | None = None) -> None:
        self.link = link
        self.host = host
        self.config = config
        self.telemetry = telemetry if telemetry is not None else Telemetry()
        self.out = mav.MAVLink(self, config.system_id, config.component_id)
        self.verifier = Verifier(config.signing_key) if config.signing_key else None
        if config.signing_key:
            setup_outgoing(self.out, config.signing_key)
        self.framers: dict[int, Framer] = {}
        self.tlogs: dict[int, TlogWriter] = {}
        self.periods = {name: 1.0 / hz for name, hz in RATES_HZ.items()}
        self.next_due = dict.fromkeys(RATES_HZ, 0.0)
        self.pending: dict[int, tuple[int, int]] = {}   # command -> requester in flight
        self.values: dict[str, float] | None = None     # parameters in force, once read
        self.reading = False
        self.after_read: list[Callable[[], None]] = []
        self.counts = {"received": 0, "sent": 0, "malformed": 0,
                       **{v.value: 0 for v in Verdict if v is not Verdict.OK}}
        self.sent_by_type: dict[str, int] = {}
        self._chunk_id = 0
        self._sending_to: list[int] = []

    # -- feeding ---------------------------------------------------------------------------
    def update(self, topic: str, msg: dict[str, Any]) -> None:
        """The latest message of a data topic."""
        self.telemetry.update(topic, msg, time.monotonic())

    def clock(self, t_ns: int) -> None:
        """Sim time from /clock."""
        self.telemetry.t_ns = t_ns

    def event(self, topic: str, msg: dict[str, Any]) -> None:
        """A flight event: STATUSTEXT now."""
        self._chunk_id += 1
        for m in statustext(msg, topic, self._chunk_id):
            self.send(m)

    def note(self, text: str, severity: int = mav.MAV_SEVERITY_INFO) -> None:
        """A STATUSTEXT of the bridge's own."""
        self._chunk_id += 1
        for m in chunks(text, severity, self._chunk_id):
            self.send(m)

    # -- output ----------------------------------------------------------------------------
    def write(self, frame: bytes) -> None:
        """pymavlink's file interface: one packed frame to every connection and its tlog."""
        for cid in self.link.send(bytes(frame)):
            tlog = self.tlogs.get(cid)
            if tlog is not None:
                tlog.write(bytes(frame))

    def send(self, msg: Any) -> None:
        """Pack (and sign) one message and send it."""
        self.out.send(msg)
        self.counts["sent"] += 1
        name = msg.get_type()
        self.sent_by_type[name] = self.sent_by_type.get(name, 0) + 1

    def _builders(self) -> dict[str, Callable[[], Any]]:
        t = self.telemetry
        return {"HEARTBEAT": t.heartbeat, "SYS_STATUS": lambda: t.sys_status(time.monotonic()),
                "EXTENDED_SYS_STATE": t.extended_sys_state, "GPS_RAW_INT": t.gps_raw_int,
                "GLOBAL_POSITION_INT": t.global_position_int, "ATTITUDE": t.attitude,
                "VFR_HUD": t.vfr_hud, "ALTITUDE": t.altitude, "HIGHRES_IMU": t.highres_imu,
                "SCALED_PRESSURE": t.scaled_pressure, "NAMED_VALUE_FLOAT": t.named_values,
                "HOME_POSITION": t.home_position}

    def _emit(self, name: str) -> bool:
        built = self._builders()[name]()
        if built is None:
            return False
        for msg in built if isinstance(built, list) else [built]:
            self.send(msg)
        return True

    def send_due(self, now: float) -> None:
        """Every telemetry message whose period has come round."""
        for name, due in self.next_due.items():
            if now < due:
                continue
            self._emit(name)
            nxt = due + self.periods[name]
            self.next_due[name] = nxt if nxt > now else now + self.periods[name]

    # -- the loop --------------------------------------------------------------------------
    def poll(self, timeout_s: float) -> None:
        """Wait up to ``timeout_s`` for input, handle it, send what is due."""
        self.link.wait(timeout_s)
        for cid, data in self.link.recv():
            self._receive(cid, data)
        self._connections()
        self.send_due(time.monotonic())

    def _connections(self) -> None:
        for cid in self.link.take_opened():
            if self.config.tlog_base:
                self.tlogs[cid] = TlogWriter(tlog_path(self.config.tlog_base, cid))
        for cid in self.link.take_closed():
            tlog = self.tlogs.pop(cid, None)
            if tlog is not None:
                tlog.close()
            self.framers.pop(cid, None)

    def tlog_files(self) -> list[Path]:
        """The .tlog files written so far."""
        return [t.path for t in self.tlogs.values()]

    def close(self) -> None:
        """Close the tlogs and the link."""
        for tlog in self.tlogs.values():
            tlog.close()
        self.link.close()

    # -- input -----------------------------------------------------------------------------
    def _receive(self, cid: int, data: bytes) -> None:
        self._connections()   # a new peer's tlog first
        framer = self.framers.get(cid)
        if framer is None:
            framer = self.framers[cid] = Framer(stream=not self.link.datagrams)
        frames, bad = framer.feed(data)
        for _ in range(bad):
            self.counts["received"] += 1
            self.telemetry.received += 1
            self._count("malformed")
        for msg, frame in frames:
            self.counts["received"] += 1
            self.telemetry.received += 1
            if msg.get_srcSystem() == self.config.system_id:
                continue
            if self.verifier is not None:
                verdict = self.verifier.check(frame)
                if verdict is not Verdict.OK:
                    self._count(verdict.value)
                    continue
            tlog = self.tlogs.get(cid)
            if tlog is not None:
                tlog.write(frame)
            self._dispatch(msg)

    def _count(self, key: str) -> None:
        self.counts[key] += 1
        self.telemetry.drops[key] = self.counts[key]

    def _for_us(self, msg: Any) -> bool:
        target = getattr(msg, "target_system", 0)
        comp = getattr(msg, "target_component", 0)
        return target in (0, self.config.system_id) and comp in (0, self.config.component_id)

    def _dispatch(self, msg: Any) -> None:
        kind = msg.get_type()
        if not self._for_us(msg):
            return
        src = (msg.get_srcSystem(), msg.get_srcComponent())
        if kind in ("COMMAND_LONG", "COMMAND_INT"):
            self._command(msg.command, [msg.param1, msg.param2, msg.param3, msg.param4], src)
        elif kind == "PARAM_REQUEST_LIST":
            self._read_params(self._send_all_params)
        elif kind == "PARAM_REQUEST_READ":
            index = params.index_of(msg.param_id, msg.param_index)
            if index is not None:
                self._read_params(lambda: self._send_param(index), fresh=False)
        elif kind == "PARAM_SET":
            self._param_set(msg.param_id, msg.param_value)
        elif kind == "MISSION_REQUEST_LIST":
            self.send(mav.MAVLink_mission_count_message(*src, 0, msg.mission_type))
        elif kind == "MISSION_CLEAR_ALL":
            self.send(mav.MAVLink_mission_ack_message(*src, mav.MAV_MISSION_ACCEPTED,
                                                      msg.mission_type))
        elif kind == "MISSION_COUNT":
            self.send(mav.MAVLink_mission_ack_message(*src, mav.MAV_MISSION_UNSUPPORTED,
                                                      msg.mission_type))
        elif kind == "FILE_TRANSFER_PROTOCOL":
            reply = cmds.ftp_reply(msg.payload)
            if reply is not None:
                self.send(mav.MAVLink_file_transfer_protocol_message(0, *src, list(reply)))
        elif kind == "TIMESYNC" and msg.tc1 == 0:
            self.send(mav.MAVLink_timesync_message(time.monotonic_ns(), msg.ts1))

    # -- commands ---------------------------------------------------------------------------
    def _command(self, command: int, p: list[float], src: tuple[int, int]) -> None:
        if command in (mav.MAV_CMD_REQUEST_MESSAGE, mav.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES):
            msg_id = int(p[0]) if command == mav.MAV_CMD_REQUEST_MESSAGE else \
                mav.MAVLINK_MSG_ID_AUTOPILOT_VERSION
            self.send(cmds.ack(command, self._request_message(msg_id), *src))
            return
        if command == mav.MAV_CMD_SET_MESSAGE_INTERVAL:
            self.send(cmds.ack(command, self._set_interval(int(p[0]), p[1]), *src))
            return
        service, result = cmds.service_for(command, p[0])
        if service is None:
            self.send(cmds.ack(command, result, *src))
            return
        if command in self.pending:   # a retry while the call is in flight: one answer
            return
        self.pending[command] = src

        def done(success: bool | None, message: str) -> None:
            requester = self.pending.pop(command, src)
            self.send(cmds.ack(command, cmds.result_for(success), *requester))
            if message:
                severity = mav.MAV_SEVERITY_INFO if success else mav.MAV_SEVERITY_WARNING
                self.note(f"{service.rsplit('/', 1)[-1]}: {message}", severity)

        self.host.call_trigger(service, done)

    def _name_of(self, msg_id: int) -> str | None:
        cls = mav.mavlink_map.get(msg_id)
        name = cls.msgname if cls is not None else None
        return name if name in RATES_HZ else None

    def _request_message(self, msg_id: int) -> int:
        if msg_id == mav.MAVLINK_MSG_ID_AUTOPILOT_VERSION:
            self.send(cmds.autopilot_version())
            return mav.MAV_RESULT_ACCEPTED
        name = self._name_of(msg_id)
        if name is None:
            return mav.MAV_RESULT_UNSUPPORTED
        return mav.MAV_RESULT_ACCEPTED if self._emit(name) else mav.MAV_RESULT_FAILED

    def _set_interval(self, msg_id: int, interval_us: float) -> int:
        name = self._name_of(msg_id)
        if name is None:
            return mav.MAV_RESULT_UNSUPPORTED
        if interval_us == 0:
            period = 1.0 / RATES_HZ[name]
        elif interval_us < 0:
            period = float("inf")
        else:
            period = min(MAX_PERIOD_S, max(MIN_PERIOD_S, interval_us * 1e-6))
        self.periods[name] = period
        self.next_due[name] = time.monotonic() + min(period, MAX_PERIOD_S)
        return mav.MAV_RESULT_ACCEPTED

    # -- parameters -------------------------------------------------------------------------
    def _read_params(self, then: Callable[[], None], fresh: bool = True) -> None:
        """Run ``then`` once the values are known (read again first if ``fresh``)."""
        if self.values is not None and not fresh:
            then()
            return
        self.after_read.append(then)
        if self.reading:
            return
        self.reading = True

        def done(values: dict[str, Any] | None) -> None:
            self.reading = False
            if values is not None:
                merged = params.defaults()
                merged.update({k: float(v) for k, v in values.items() if v is not None})
                self.values = merged
            waiting, self.after_read = self.after_read, []
            if self.values is None:
                self.note("flight computer parameters unavailable", mav.MAV_SEVERITY_WARNING)
                return
            for fn in waiting:
                fn()

        self.host.read_fc_parameters(params.ROS_NAMES, done)

    def _send_param(self, index: int) -> None:
        assert self.values is not None
        self.send(params.param_value(index, self.values[params.FC_PARAMS[index].ros_name]))

    def _send_all_params(self) -> None:
        for i in range(len(params.FC_PARAMS)):
            self._send_param(i)

    def _param_set(self, param_id: bytes | str, value: float) -> None:
        index = params.index_of(param_id, -1)
        if index is None:
            return
        self._read_params(lambda: self._apply(index, float(value)), fresh=False)

    def _apply(self, index: int, value: float) -> None:
        assert self.values is not None
        p = params.FC_PARAMS[index]
        why = params.check(self.values, p.ros_name, value)
        if why is None and not self.config.live_parameters:
            why = "read at start-up: set it in the scenario"
        if why is not None:
            self._send_param(index)   # the value in force
            self.note(f"{p.mavlink_id}: {why}", mav.MAV_SEVERITY_WARNING)
            return

        def applied(ok: bool, reason: str) -> None:
            if not ok:
                self._send_param(index)
                self.note(f"{p.mavlink_id} refused: {reason}", mav.MAV_SEVERITY_WARNING)
                return
            self._read_params(lambda: self._send_param(index))

        self.host.write_fc_parameter(p.ros_name, params.typed(p.ros_name, value), applied)
