"""MAVLink 2 signing: keys, and the verifier against frames signed by pymavlink (an
independent implementation of the same specification)."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest
from pymavlink.dialects.v20 import common as mav

from hybrid_sitl.io import mavlink_signing as sg

KEY = bytes(range(32))


def packed(key: bytes | None, timestamp: int | None = None, link_id: int = 0,
           sysid: int = 255) -> bytes:
    """One COMMAND_LONG as a ground station packs it, signed with ``key``."""
    gcs = mav.MAVLink(None, sysid, 190)
    if key is not None:
        gcs.signing.secret_key = key
        gcs.signing.sign_outgoing = True
        gcs.signing.link_id = link_id
        gcs.signing.timestamp = sg.timestamp_now() if timestamp is None else timestamp
    return bytes(mav.MAVLink_command_long_message(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0).pack(gcs))


def test_passphrase_is_sha256_as_mavproxy() -> None:
    assert sg.key_from_passphrase("secret") == hashlib.sha256(b"secret").digest()
    with pytest.raises(sg.SigningError, match="must not be empty"):
        sg.key_from_passphrase("")


def test_key_file(tmp_path: Path) -> None:
    good = tmp_path / "good.key"
    good.write_bytes(KEY)
    assert sg.key_from_file(good) == KEY
    short = tmp_path / "short.key"
    short.write_bytes(KEY[:31])
    with pytest.raises(sg.SigningError, match="holds 31 bytes, must hold exactly 32"):
        sg.key_from_file(short)
    with pytest.raises(sg.SigningError, match="cannot read it"):
        sg.key_from_file(tmp_path / "missing.key")


def test_our_signature_equals_pymavlinks() -> None:
    frame = packed(KEY)
    assert frame[2] & sg.IFLAG_SIGNED
    assert sg.signature(KEY, frame) == frame[-6:]


def test_verdicts() -> None:
    v = sg.Verifier(KEY)
    frame = packed(KEY)
    assert v.check(frame) is sg.Verdict.OK
    assert v.check(frame) is sg.Verdict.REPLAYED              # the same frame again
    assert v.check(packed(None)) is sg.Verdict.UNSIGNED
    assert v.check(packed(b"\x01" * 32)) is sg.Verdict.BAD_SIGNATURE
    assert v.check(packed(KEY)) is sg.Verdict.OK              # a newer timestamp
    hour_old = sg.timestamp_now() - 3600 * sg.TICKS_PER_S
    assert v.check(packed(KEY, hour_old, link_id=7)) is sg.Verdict.REPLAYED   # new, stale
    assert v.counts == {sg.Verdict.OK: 2, sg.Verdict.REPLAYED: 2, sg.Verdict.UNSIGNED: 1,
                        sg.Verdict.BAD_SIGNATURE: 1}
    assert v.dropped == 4


def test_a_forged_future_timestamp_does_not_lock_out_the_key_holder() -> None:
    """pymavlink stores a stream's timestamp before checking the signature; we do not."""
    v = sg.Verifier(KEY)
    far_future = sg.timestamp_now() + 10**12
    assert v.check(packed(b"\x02" * 32, far_future)) is sg.Verdict.BAD_SIGNATURE
    assert v.check(packed(KEY)) is sg.Verdict.OK


def test_outgoing_signing_setup() -> None:
    out = mav.MAVLink(None, 1, 1)
    sg.setup_outgoing(out, KEY)
    frame = bytes(mav.MAVLink_heartbeat_message(9, 0, 0, 0, 3, 3).pack(out))
    assert sg.Verifier(KEY).check(frame) is sg.Verdict.OK
