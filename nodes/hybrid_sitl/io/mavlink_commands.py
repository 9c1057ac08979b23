"""Commands a ground station sends, and the small answers it expects at connect.

COMMAND_LONG / COMMAND_INT map onto the flight computer's std_srvs/Trigger services:

| MAVLink command | param1 | service |
|---|---|---|
| MAV_CMD_COMPONENT_ARM_DISARM (400) | 1 | ``/fc/arm`` |
| MAV_CMD_COMPONENT_ARM_DISARM (400) | 0 | ``/fc/disarm`` |
| MAV_CMD_NAV_TAKEOFF (22) | any | ``/fc/launch`` (starts the ignition sequence) |
| MAV_CMD_DO_FLIGHTTERMINATION (185) | > 0.5 | ``/fc/abort`` |

The COMMAND_ACK carries the service's answer: ACCEPTED when it succeeded, DENIED when the
flight computer refused (its interlocks: the reason goes out as a STATUSTEXT too), FAILED
when there is no such service or it did not answer in time. MAV_CMD_REQUEST_MESSAGE and
MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES send the message asked for (AUTOPILOT_VERSION,
HOME_POSITION or any telemetry message of ours); MAV_CMD_SET_MESSAGE_INTERVAL sets a
telemetry message's rate; anything else is UNSUPPORTED.

MAVLink FTP (FILE_TRANSFER_PROTOCOL): not offered. Every request but TerminateSession and
ResetSessions (acknowledged) is answered with a NAK (UnknownCommand), so a ground station
that tries FTP for the parameters (MAVProxy does) falls back to the parameter protocol at
once. Missions: none (MISSION_COUNT 0; an upload is UNSUPPORTED).
"""

from __future__ import annotations

from typing import Any

from pymavlink.dialects.v20 import common as mav

from hybrid_sitl import __version__

ARM, DISARM, LAUNCH, ABORT = "/fc/arm", "/fc/disarm", "/fc/launch", "/fc/abort"
SERVICES = (ARM, DISARM, LAUNCH, ABORT)
FTP_HEADER = 12
FTP_PAYLOAD = 251
FTP_TERMINATE_SESSION, FTP_RESET_SESSIONS = 1, 2
FTP_ACK, FTP_NAK = 128, 129
FTP_ERR_UNKNOWN_COMMAND = 7
CAPABILITIES = (mav.MAV_PROTOCOL_CAPABILITY_MAVLINK2 | mav.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT
                | mav.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST
                | mav.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
                | mav.MAV_PROTOCOL_CAPABILITY_MISSION_INT)


def service_for(command: int, param1: float) -> tuple[str | None, int]:
    """The flight-computer service a command maps to, or (None, the MAV_RESULT to answer)."""
    if command == mav.MAV_CMD_COMPONENT_ARM_DISARM:
        if param1 == 1.0:
            return ARM, mav.MAV_RESULT_ACCEPTED
        if param1 == 0.0:
            return DISARM, mav.MAV_RESULT_ACCEPTED
        return None, mav.MAV_RESULT_DENIED
    if command == mav.MAV_CMD_NAV_TAKEOFF:
        return LAUNCH, mav.MAV_RESULT_ACCEPTED
    if command == mav.MAV_CMD_DO_FLIGHTTERMINATION:
        return (ABORT, mav.MAV_RESULT_ACCEPTED) if param1 > 0.5 else \
            (None, mav.MAV_RESULT_DENIED)
    return None, mav.MAV_RESULT_UNSUPPORTED


def result_for(success: bool | None) -> int:
    """MAV_RESULT of a service outcome: True, False (refused), None (no answer)."""
    if success is None:
        return mav.MAV_RESULT_FAILED
    return mav.MAV_RESULT_ACCEPTED if success else mav.MAV_RESULT_DENIED


def ack(command: int, result: int, target_system: int, target_component: int) -> Any:
    """COMMAND_ACK to the sender of ``command``."""
    return mav.MAVLink_command_ack_message(command, result, 0, 0, target_system,
                                           target_component)


def ftp_reply(payload: bytes | list[int]) -> bytes | None:
    """The FTP reply payload to a request payload (None for a truncated request)."""
    data = bytes(payload)
    if len(data) < FTP_HEADER:
        return None
    seq = int.from_bytes(data[0:2], "little")
    session, opcode = data[2], data[3]
    if opcode in (FTP_ACK, FTP_NAK):   # a reply, not a request
        return None
    if opcode in (FTP_TERMINATE_SESSION, FTP_RESET_SESSIONS):
        reply, size, body = FTP_ACK, 0, b""
    else:
        reply, size, body = FTP_NAK, 1, bytes([FTP_ERR_UNKNOWN_COMMAND])
    header = ((seq + 1) & 0xFFFF).to_bytes(2, "little") + bytes(
        [session, reply, size, opcode, 0, 0]) + b"\0\0\0\0"
    return (header + body).ljust(FTP_PAYLOAD, b"\0")


def autopilot_version() -> Any:
    """AUTOPILOT_VERSION: our capabilities and hybrid_sitl's version as flight software."""
    parts = [int(p) if p.isdigit() else 0 for p in __version__.split(".")[:3]]
    major, minor, patch = (parts + [0, 0, 0])[:3]
    version = (major << 24) | (minor << 16) | (patch << 8) | 0xFF   # 0xFF: release
    return mav.MAVLink_autopilot_version_message(
        CAPABILITIES, version, 0, 0, 0, [0] * 8, [0] * 8, [0] * 8, 0, 0, 0, [0] * 18)
