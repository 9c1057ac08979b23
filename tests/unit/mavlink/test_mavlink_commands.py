"""Command mapping, COMMAND_ACK results, the FTP NAK and AUTOPILOT_VERSION."""

from __future__ import annotations

import struct

import pytest
from pymavlink.dialects.v20 import common as mav

from hybrid_sitl import __version__
from hybrid_sitl.io import mavlink_commands as cmds


@pytest.mark.parametrize(("command", "param1", "expected"), [
    (400, 1.0, (cmds.ARM, mav.MAV_RESULT_ACCEPTED)),
    (400, 0.0, (cmds.DISARM, mav.MAV_RESULT_ACCEPTED)),
    (400, 0.5, (None, mav.MAV_RESULT_DENIED)),
    (22, 0.0, (cmds.LAUNCH, mav.MAV_RESULT_ACCEPTED)),
    (185, 1.0, (cmds.ABORT, mav.MAV_RESULT_ACCEPTED)),
    (185, 0.0, (None, mav.MAV_RESULT_DENIED)),
    (21, 0.0, (None, mav.MAV_RESULT_UNSUPPORTED)),        # NAV_LAND: not ours
])
def test_service_for(command: int, param1: float, expected: tuple) -> None:
    assert cmds.service_for(command, param1) == expected


def test_results() -> None:
    assert [cmds.result_for(x) for x in (True, False, None)] == \
        [mav.MAV_RESULT_ACCEPTED, mav.MAV_RESULT_DENIED, mav.MAV_RESULT_FAILED]


def ftp_request(seq: int, opcode: int, session: int = 3) -> bytes:
    """A request as MAVProxy's mavproxy_ftp packs it ("<HBBBBBBI" + data)."""
    return struct.pack("<HBBBBBBI", seq, session, opcode, 0, 0, 0, 0, 0) + b"@PARAM/param.pck"


def test_ftp_nak_and_ack() -> None:
    reply = cmds.ftp_reply(ftp_request(41, 4))              # OpenFileRO
    seq, session, opcode, size, req, burst, _, offset = struct.unpack("<HBBBBBBI", reply[:12])
    assert (seq, session, opcode, size, req, offset) == (42, 3, cmds.FTP_NAK, 1, 4, 0)
    assert reply[12] == cmds.FTP_ERR_UNKNOWN_COMMAND and len(reply) == 251
    ack = cmds.ftp_reply(ftp_request(0xFFFF, cmds.FTP_RESET_SESSIONS))
    assert struct.unpack("<HBBB", ack[:5]) == (0, 3, cmds.FTP_ACK, 0)
    assert cmds.ftp_reply(b"\x00" * 5) is None                  # truncated
    assert cmds.ftp_reply(ftp_request(1, cmds.FTP_NAK)) is None  # a reply, not a request


def test_autopilot_version() -> None:
    v = cmds.autopilot_version()
    assert v.capabilities & mav.MAV_PROTOCOL_CAPABILITY_MAVLINK2
    assert v.capabilities & mav.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST
    assert not v.capabilities & mav.MAV_PROTOCOL_CAPABILITY_FTP
    major, minor, patch = (int(x) for x in __version__.split(".")[:3])
    assert v.flight_sw_version == (major << 24) | (minor << 16) | (patch << 8) | 0xFF
    ack = cmds.ack(400, 2, 255, 190)
    assert (ack.command, ack.result, ack.target_system, ack.target_component) == (400, 2, 255, 190)
