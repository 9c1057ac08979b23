"""Checks shared by the command-line tests: bad input is one line and exit 2, and a damaged
MCAP chunk to provoke it."""

from __future__ import annotations

import struct
from pathlib import Path

import pytest

from hybrid_sitl.cli import main
from hybrid_sitl.io.bags.verify import chunk_offsets


def one_line_exit_2(argv: list[str], capsys: pytest.CaptureFixture[str], *parts: str) -> str:
    """Run ``hybrid-sitl ARGV``: exit 2, one line on stderr holding every one of ``parts``."""
    code = main(argv)
    _, err = capsys.readouterr()
    assert code == 2, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    for part in parts:
        assert part in err, err
    return err


def corrupt_chunk(file: Path, number: int) -> int:
    """Flip a byte in the middle of chunk ``number`` (1-based, file order) of an MCAP file;
    return the chunk's byte offset."""
    data = bytearray(file.read_bytes())
    offsets = chunk_offsets(bytes(data))
    assert len(offsets) >= number, f"{file} has {len(offsets)} chunks"
    at = offsets[number - 1]
    (length,) = struct.unpack_from("<Q", data, at + 1)
    data[at + 9 + length // 2] ^= 0xFF
    file.write_bytes(bytes(data))
    return at
