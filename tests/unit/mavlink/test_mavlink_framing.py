"""Framing: garbage never costs the valid frame behind it."""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mav

from hybrid_sitl.io.mavlink_framing import Framer

GCS = mav.MAVLink(None, 255, 190)
FRAME = bytes(mav.MAVLink_command_long_message(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0).pack(GCS))
HEARTBEAT = bytes(mav.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3).pack(GCS))


def kinds(frames: list) -> list[str]:
    return [m.get_type() for m, _ in frames]


def test_a_datagram_with_junk_a_false_start_and_a_truncated_copy() -> None:
    """pymavlink's robust parser loses the COMMAND_LONG here (it skips the length a false
    start claims); the framer finds it."""
    frames, bad = Framer(stream=False).feed(b"\xfd\x09garbage" + FRAME[:7] + FRAME)
    assert kinds(frames) == ["COMMAND_LONG"] and frames[0][1] == FRAME
    assert bad == 4   # the false start, the junk after it, the truncated copy, its tail


def test_a_stream_fed_byte_by_byte() -> None:
    f = Framer(stream=True)
    got = []
    bad = 0
    for b in b"\x00\x01" + FRAME + HEARTBEAT + FRAME[:20] + HEARTBEAT + HEARTBEAT:
        frames, n = f.feed(bytes([b]))
        got += frames
        bad += n
    # the truncated frame holds back what follows until enough bytes came to reject it
    assert kinds(got) == ["COMMAND_LONG", "HEARTBEAT", "HEARTBEAT", "HEARTBEAT"]
    assert bad >= 2


def test_bad_crc_and_unknown_ids_are_rejected() -> None:
    flipped = bytearray(FRAME)
    flipped[20] ^= 0x10
    frames, bad = Framer(stream=False).feed(bytes(flipped))
    assert frames == [] and bad >= 1
    unknown = bytearray(HEARTBEAT)
    unknown[7:10] = (60000).to_bytes(3, "little")     # no dialect has message 60000
    frames, bad = Framer(stream=False).feed(bytes(unknown) + HEARTBEAT)
    assert kinds(frames) == ["HEARTBEAT"] and bad >= 1
