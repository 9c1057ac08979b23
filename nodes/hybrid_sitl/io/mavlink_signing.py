"""MAVLink 2 message signing: the key, the timestamp, and checking what comes in.

The MAVLink 2 signing specification (mavlink.io "Message signing"): a signed frame has the
``MAVLINK_IFLAG_SIGNED`` (0x01) incompatibility flag and a 13-byte trailer after the CRC:
link id (1 byte), timestamp (6 bytes, little-endian, units of 10 us since
2015-01-01 00:00 GMT) and signature (6 bytes) = the first 48 bits of
``sha256(secret_key + header + payload + CRC + link_id + timestamp)`` with the frame
from its start marker. A receiver keeps the last timestamp per stream (link id, system,
component) and drops a frame whose timestamp does not increase (a replay); a new stream is
accepted when its timestamp is within one minute of our own clock.

The key: 32 bytes, from a file holding exactly those bytes, or sha256 of a passphrase (what
MAVProxy's ``signing key PASSPHRASE`` and QGroundControl derive from the text typed).

Outgoing frames are signed by pymavlink (``MAVLink.signing``, which this module sets up);
incoming frames are checked here rather than by pymavlink, because pymavlink stores a
frame's timestamp before it checks the signature (a forged frame with a far-future
timestamp would then lock the real ground station out) and does not tell a replay from a
bad signature.
"""

from __future__ import annotations

import hashlib
import hmac
import time
from enum import Enum
from pathlib import Path
from typing import Any

KEY_BYTES = 32
IFLAG_SIGNED = 0x01
SIGNATURE_BLOCK = 13
EPOCH_2015_S = 1_420_070_400          # 2015-01-01 00:00:00 UTC in Unix seconds
TICKS_PER_S = 100_000                 # timestamp unit 10 us
NEW_STREAM_WINDOW = 60 * TICKS_PER_S  # a new stream may lag our clock by one minute


class SigningError(ValueError):
    """A signing key that cannot be used (one line, exit 2): ``source`` is the key file or
    "passphrase"."""

    def __init__(self, source: str, why: str) -> None:
        self.source = source
        self.why = why
        super().__init__(f"MAVLink signing key {source}: {why}")


class Verdict(Enum):
    """What the check made of an incoming frame."""

    OK = "ok"
    UNSIGNED = "unsigned"
    BAD_SIGNATURE = "bad_signature"
    REPLAYED = "replayed"


def key_from_passphrase(passphrase: str) -> bytes:
    """The 32-byte key of a passphrase: sha256 of its UTF-8 bytes (as MAVProxy)."""
    if not passphrase:
        raise SigningError("passphrase", "must not be empty")
    return hashlib.sha256(passphrase.encode("utf-8")).digest()


def key_from_file(path: str | Path) -> bytes:
    """A key file's 32 bytes."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise SigningError(f"file {p}", f"cannot read it ({exc.strerror})") from None
    if len(data) != KEY_BYTES:
        raise SigningError(f"file {p}", f"holds {len(data)} bytes, must hold exactly "
                           f"{KEY_BYTES} (e.g. head -c 32 /dev/urandom > {p.name})")
    return data


def timestamp_now(unix_s: float | None = None) -> int:
    """The signing timestamp of a Unix time (now by default), in 10 us since 2015."""
    t = time.time() if unix_s is None else unix_s
    return max(0, int((t - EPOCH_2015_S) * TICKS_PER_S))


def setup_outgoing(mav: Any, key: bytes, link_id: int = 0) -> None:
    """Make pymavlink sign every frame ``mav`` packs from now on."""
    mav.signing.secret_key = key
    mav.signing.sign_outgoing = True
    mav.signing.link_id = link_id
    mav.signing.timestamp = max(mav.signing.timestamp, timestamp_now())


def signature(key: bytes, frame: bytes) -> bytes:
    """The 6-byte signature of a signed frame (all of it but its last 6 bytes)."""
    return hashlib.sha256(key + frame[:-6]).digest()[:6]


class Verifier:
    """Checks incoming frames against the key; counts what it drops."""

    def __init__(self, key: bytes) -> None:
        self.key = key
        self.streams: dict[tuple[int, int, int], int] = {}
        self.counts = {v: 0 for v in Verdict}

    def check(self, frame: bytes) -> Verdict:
        """The verdict on one whole frame (MAVLink 1 frames cannot be signed)."""
        verdict = self._check(frame)
        self.counts[verdict] += 1
        return verdict

    def _check(self, frame: bytes) -> Verdict:
        if len(frame) < 12 + SIGNATURE_BLOCK or frame[0] != 0xFD \
                or not frame[2] & IFLAG_SIGNED:
            return Verdict.UNSIGNED
        if not hmac.compare_digest(signature(self.key, frame), frame[-6:]):
            return Verdict.BAD_SIGNATURE
        link_id = frame[-13]
        stamp = int.from_bytes(frame[-12:-6], "little")
        stream = (link_id, frame[5], frame[6])
        last = self.streams.get(stream)
        if last is None:
            if stamp + NEW_STREAM_WINDOW < timestamp_now():
                return Verdict.REPLAYED
        elif stamp <= last:
            return Verdict.REPLAYED
        self.streams[stream] = stamp
        return Verdict.OK

    @property
    def dropped(self) -> int:
        """Frames dropped so far (every verdict but OK)."""
        return sum(n for v, n in self.counts.items() if v is not Verdict.OK)
