"""The error of the bag tools, and what a damaged file makes the libraries underneath raise."""

from __future__ import annotations

import sqlite3
import struct

import zstandard
from mcap.exceptions import McapError

__all__ = ["CORRUPT_DATA_ERRORS", "BagError"]


class BagError(Exception):
    """A bag cannot be written, read or repaired. The message is one line naming the bag,
    what is wrong (the chunk, for a CRC failure) and, where there is one, the fix."""


# What a damaged MCAP or .db3 makes the mcap library, zstd, struct and sqlite3 raise.
CORRUPT_DATA_ERRORS = (McapError, ValueError, EOFError, struct.error, zstandard.ZstdError,
                       sqlite3.DatabaseError)
