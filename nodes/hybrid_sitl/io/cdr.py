"""Core message dicts <-> CDR bytes, with a function compiled once per type from its field
plan (:class:`hybrid_sitl.messages.TypeLibrary`, the one schema source).

CDR here is what rclpy's ``serialize_message`` (Fast CDR, XCDR version 1) writes for
ROS 2: the 4-byte encapsulation header (``00 01 00 00``, little endian), then the fields
in order, each primitive aligned to its own size counted from the end of that header
(float64 and 64-bit integers to 8), a string as uint32 length (with the NUL), its UTF-8
bytes and a NUL, a sequence as uint32 count then its elements (no alignment for an empty
one), a fixed array as its elements, a nested message inline. Padding bytes are written as
zeros (rclpy leaves them uninitialised; see tests/unit/bags/test_cdr_vs_rclpy.py).

The compiled encoder reads every field with one subscription, packs each run of fixed
fields whose alignment is known at compile time with one ``struct.Struct`` (padding
included), pads at run time only after a string or sequence, and checks each dict's key
count so a misspelt field cannot be dropped silently. When the dict is not complete (a
field left out or None, which means "default"), :func:`encode` completes it with the
schema's defaults, checks it with messages naming the field, and encodes again.

Core dict convention (``hybrid_sitl.components.base``): keys are the ROS field names,
nested messages are nested dicts, arrays are lists, and every
``builtin_interfaces/msg/Time`` or ``Duration`` is one integer of nanoseconds (sec = ns //
1e9, nanosec = ns % 1e9). A decoded dict encodes back to the same bytes; ``byte`` is an
octet 0..255; float32 values round to float32. ``wstring`` is not supported.
"""

from __future__ import annotations

import struct
import weakref
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from hybrid_sitl.io.cdr_compile import CHAR, CdrError, Shape, compile_decoder, compile_encoder
from hybrid_sitl.messages import Field, MsgDefError, TypeLibrary, default_library, normalize_type

__all__ = ["CdrError", "decode", "decoder", "default_msg", "encode", "encoder"]

_INT_RANGE = {c: (0, 2 ** (8 * struct.calcsize(c)) - 1) if c.isupper()
              else (-2 ** (8 * struct.calcsize(c) - 1), 2 ** (8 * struct.calcsize(c) - 1) - 1)
              for c in "bBhHiIqQ"}


# Everything a compiled encoder raises on an incomplete or mistyped dict.
_RETRY = (Shape, KeyError, TypeError, AttributeError, IndexError, ValueError,
          OverflowError, struct.error)


class _Codecs:
    """Compiled functions of one library, per type."""

    def __init__(self, library: TypeLibrary) -> None:
        self.library = library
        self.encoders: dict[str, Callable[[Mapping[str, Any]], bytes]] = {}
        self.decoders: dict[tuple[str, str], Callable[[Any], dict[str, Any]]] = {}


_CODECS: weakref.WeakKeyDictionary[TypeLibrary, _Codecs] = weakref.WeakKeyDictionary()


def _codecs(library: TypeLibrary | None) -> _Codecs:
    lib = library if library is not None else default_library()
    codecs = _CODECS.get(lib)
    if codecs is None:
        codecs = _CODECS[lib] = _Codecs(lib)
    return codecs


def _known(library: TypeLibrary, type_name: str) -> str:
    try:
        typ = normalize_type(type_name)
    except MsgDefError as exc:
        raise CdrError(str(exc)) from None
    if not library.knows(typ):
        raise CdrError(f"unknown message type {typ}")
    return typ


def encoder(type_name: str, library: TypeLibrary | None = None
            ) -> Callable[[Mapping[str, Any]], bytes]:
    """The encoder of ``type_name``: ``msg dict -> CDR bytes``, completing incomplete
    dicts as :func:`encode` does. Look it up once and call it per message."""
    codecs = _codecs(library)
    typ = _known(codecs.library, type_name)
    fast = codecs.encoders.get(typ)
    if fast is None:
        fast = codecs.encoders[typ] = compile_encoder(codecs.library, typ)
    lib = codecs.library

    def encode_one(msg: Mapping[str, Any]) -> bytes:
        try:
            return fast(msg)
        except CdrError:
            raise
        except _RETRY:
            pass
        full = _complete(lib, typ, msg, typ.rsplit("/", 1)[-1])
        try:
            return fast(full)
        except CdrError:
            raise
        except _RETRY as exc:
            raise CdrError(f"{typ}: cannot serialise: {exc}") from None

    return encode_one


def encode(type_name: str, msg: Mapping[str, Any], library: TypeLibrary | None = None) -> bytes:
    """CDR bytes (little endian, with the 4-byte encapsulation header) of a core dict."""
    return encoder(type_name, library)(msg)


def decoder(type_name: str, library: TypeLibrary | None = None
            ) -> Callable[[bytes | memoryview], dict[str, Any]]:
    """The decoder of ``type_name``: ``CDR bytes -> msg dict`` (either byte order)."""
    codecs = _codecs(library)
    typ = _known(codecs.library, type_name)

    def compiled(order: str) -> Callable[[Any], dict[str, Any]]:
        fn = codecs.decoders.get((typ, order))
        if fn is None:
            fn = codecs.decoders[(typ, order)] = compile_decoder(codecs.library, typ, order)
        return fn

    little = compiled("<")

    def decode_one(data: bytes | memoryview) -> dict[str, Any]:
        try:
            if data[0] == 0 and data[1] == 1:
                return little(data)
            if data[0] == 0 and data[1] == 0:
                return compiled(">")(data)
        except (struct.error, IndexError, UnicodeDecodeError, CdrError) as exc:
            raise CdrError(f"{typ}: cannot deserialise {len(data)} bytes: {exc}") from None
        head = bytes(data[:4]).hex()
        raise CdrError(f"{typ}: cannot deserialise {len(data)} bytes: encapsulation {head} "
                       "is not plain CDR")

    return decode_one


def decode(type_name: str, data: bytes | memoryview,
           library: TypeLibrary | None = None) -> dict[str, Any]:
    """The core dict of CDR bytes of ``type_name``."""
    return decoder(type_name, library)(data)


def default_msg(type_name: str, library: TypeLibrary | None = None) -> dict[str, Any]:
    """The dict every field of which holds its default (what an empty dict encodes to)."""
    codecs = _codecs(library)
    return codecs.library.template(_known(codecs.library, type_name))


# ---- completing a dict (the slow path: defaults, and errors that name the field) ----------
def _complete(lib: TypeLibrary, typ: str, value: Any, path: str) -> dict[str, Any]:
    if not isinstance(value, Mapping):
        raise CdrError(f"{path}: {typ} must be a mapping, got {type(value).__name__}")
    fields = lib.fields(typ)
    names = {f.name for f in fields}
    unknown = sorted(str(k) for k in value if k not in names)
    if unknown:
        raise CdrError(f"{path}: {typ} has no field {', '.join(unknown)} "
                       f"(fields: {', '.join(f.name for f in fields)})")
    out = {}
    for f in fields:
        v = value.get(f.name)
        where = f"{path}.{f.name}"
        if v is None:
            out[f.name] = lib.default(f)
        elif f.container:
            if isinstance(v, (str, bytes, Mapping)) or not hasattr(v, "__len__"):
                raise CdrError(f"{where}: expected a list, got {type(v).__name__}")
            blank = Field(f.name, f.element, string_bound=f.string_bound)
            out[f.name] = [lib.default(blank) if e is None else
                           _complete_element(lib, f, e, f"{where}[{i}]")
                           for i, e in enumerate(v)]
        else:
            out[f.name] = _complete_element(lib, f, v, where)
    return out


def _complete_element(lib: TypeLibrary, f: Field, v: Any, path: str) -> Any:
    if f.is_time:
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
            raise CdrError(f"{path}: {f.element} is an integer of nanoseconds, got {v!r}")
        return int(v)
    if f.is_message:
        return _complete(lib, f.element, v, path)
    char = CHAR.get(f.element, "")
    if char in _INT_RANGE:
        lo, hi = _INT_RANGE[char]
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)) \
                or not lo <= v <= hi:
            raise CdrError(f"{path}: {f.element} must be an integer in [{lo}, {hi}], "
                           f"got {v!r}")
    return v
