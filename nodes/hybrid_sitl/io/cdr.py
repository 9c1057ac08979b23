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

from hybrid_sitl.messages import Field, MsgDefError, TypeLibrary, default_library, normalize_type
from hybrid_sitl.timebase import NS_PER_S

__all__ = ["CdrError", "decode", "decoder", "default_msg", "encode", "encoder"]

HEADER_LE = b"\x00\x01\x00\x00"
_CHAR = {"bool": "?", "byte": "B", "char": "B", "octet": "B", "int8": "b", "uint8": "B",
         "int16": "h", "uint16": "H", "int32": "i", "uint32": "I", "int64": "q",
         "uint64": "Q", "float32": "f", "float64": "d"}
_OCTETS = frozenset({"byte", "char", "octet", "uint8"})
_INT_RANGE = {c: (0, 2 ** (8 * struct.calcsize(c)) - 1) if c.isupper()
              else (-2 ** (8 * struct.calcsize(c) - 1), 2 ** (8 * struct.calcsize(c) - 1) - 1)
              for c in "bBhHiIqQ"}
_ZEROS = tuple(bytes(k) for k in range(8))


class CdrError(ValueError):
    """A message dict does not fit its type, or bytes do not decode as the type."""


class _Shape(Exception):  # noqa: N818 - internal signal: "not a complete dict, complete it"
    """A dict has another number of keys than its type has fields."""


# Everything a compiled encoder raises on an incomplete or mistyped dict.
_RETRY = (_Shape, KeyError, TypeError, AttributeError, IndexError, ValueError,
          OverflowError, struct.error)


class _Source:
    """Source text of one compiled function, with the alignment known at compile time.

    The position is known modulo ``mod`` (1, 2, 4 or 8) to be ``res``, counted from the
    end of the encapsulation header. Pending fixed fields (``fmt``) become one Struct.
    """

    def __init__(self, library: TypeLibrary, order: str) -> None:
        self.lib = library
        self.order = order
        self.lines: list[str] = []
        self.env: dict[str, Any] = {"Z": _ZEROS, "NS": NS_PER_S, "CdrError": CdrError,
                                    "_Shape": _Shape, "pack": struct.pack,
                                    "unpack_from": struct.unpack_from}
        self.depth = 1
        self.count = 0
        self.mod, self.res = 8, 0
        self.fmt: list[str] = []

    def var(self, stem: str) -> str:
        self.count += 1
        return f"{stem}{self.count}"

    def emit(self, text: str) -> None:
        self.lines.append("    " * self.depth + text)

    def pad(self, align: int, pos: str) -> int | str:
        """Align the position to ``align``: the number of pad bytes when the alignment is
        known here, else the expression that computes it from ``pos`` at run time."""
        if self.mod >= align:
            pad = -self.res % align
            self.res = (self.res + pad) % self.mod
            return pad
        self.mod, self.res = align, 0
        return f"(4 - {pos}) & {align - 1}"

    def advance(self, size: int) -> None:
        self.res = (self.res + size) % self.mod

    def unknown(self) -> None:
        self.mod, self.res = 1, 0

    def after_sequence(self, before: tuple[int, int], size: int) -> None:
        """State after a sequence of ``size``-byte elements: the empty and the non-empty
        cases merged (the largest power of two on which both agree)."""
        filled_mod = min(self.mod, size & -size)
        filled = (filled_mod, self.res % filled_mod)
        mod = min(before[0], filled[0])
        while mod > 1 and before[1] % mod != filled[1] % mod:
            mod //= 2
        self.mod, self.res = mod, before[1] % mod

    def compile(self, name: str, header: list[str]) -> Callable[..., Any]:
        src = "\n".join(header + self.lines)
        exec(compile(src, f"<{name}>", "exec"), self.env)  # noqa: S102 - our own source
        return self.env["run"]


class _Encoder(_Source):
    def __init__(self, library: TypeLibrary) -> None:
        super().__init__(library, "<")
        self.args: list[str] = []

    def flush(self) -> None:
        if self.fmt:
            name = self.var("S")
            self.env[name] = struct.Struct("<" + "".join(self.fmt))
            self.emit(f"b += {name}.pack({', '.join(self.args)})")
            self.fmt, self.args = [], []

    def align(self, align: int) -> None:
        pad = self.pad(align, "len(b)")
        if isinstance(pad, str):
            self.flush()
            self.emit(f"b += Z[{pad}]")
        elif pad:
            self.fmt.append(f"{pad}x")

    def put(self, char: str, count: int, args: list[str]) -> None:
        size = struct.calcsize(char)
        self.align(size)
        self.fmt.append(char if count == 1 else f"{count}{char}")
        self.args.extend(args)
        self.advance(size * count)

    def message(self, typ: str, d: str, path: str) -> None:
        fields = self.lib.fields(typ)
        self.emit(f"if len({d}) != {len(fields)}: raise _Shape")
        for f in fields:
            self.field(f, f"{d}[{f.name!r}]", f"{path}.{f.name}")

    def field(self, f: Field, v: str, path: str) -> None:
        if not f.container:
            self.element(f, v, path)
            return
        x = self.var("x")
        self.emit(f"{x} = {v}")
        if f.container == "array":
            self.emit(f"if len({x}) != {f.size}: raise CdrError("
                      f"f'{path}: fixed array of {f.size}, got {{len({x})}} values')")
            if f.element in _CHAR:
                self.put(_CHAR[f.element], f.size, [f"*{x}"])
            else:
                self.loop(f, x, path)
            return
        n = self.var("n")
        self.emit(f"{n} = len({x})")
        if f.size:
            self.emit(f"if {n} > {f.size}: raise CdrError("
                      f"f'{path}: bounded sequence of at most {f.size}, got {{{n}}}')")
        self.put("I", 1, [n])
        if f.element not in _CHAR:
            self.loop(f, x, path)
            return
        self.flush()
        char = _CHAR[f.element]
        size = struct.calcsize(char)
        before = (self.mod, self.res)
        self.emit(f"if {n}:")
        self.depth += 1
        pad = self.pad(size, "len(b)")
        if pad:
            self.emit(f"b += Z[{pad}]")
        self.emit(f"b += bytes({x})" if f.element in _OCTETS
                  else f"b += pack(f'<{{{n}}}{char}', *{x})")
        self.depth -= 1
        self.after_sequence(before, size)

    def loop(self, f: Field, x: str, path: str) -> None:
        self.flush()
        e = self.var("e")
        self.emit(f"for {e} in {x}:")
        self.depth += 1
        self.unknown()
        self.element(f, e, f"{path}[]")
        self.flush()
        self.depth -= 1
        self.unknown()

    def element(self, f: Field, v: str, path: str) -> None:
        if f.is_time:
            t = self.var("t")
            self.emit(f"{t} = {v}")
            self.put("i", 1, [f"{t} // NS"])
            self.put("I", 1, [f"{t} % NS"])
        elif f.is_message:
            m = self.var("m")
            self.emit(f"{m} = {v}")
            self.message(f.element, m, path)
        elif f.element == "string":
            s = self.var("s")
            if f.string_bound:
                self.emit(f"if len({v}) > {f.string_bound}: raise CdrError("
                          f"f'{path}: string of at most {f.string_bound} characters')")
            self.emit(f"{s} = {v}.encode()")
            self.put("I", 1, [f"len({s}) + 1"])
            self.flush()
            self.emit(f"b += {s}")
            self.emit("b.append(0)")
            self.unknown()
        elif f.element in _CHAR:
            self.put(_CHAR[f.element], 1, [v])
        else:
            raise CdrError(f"{path}: {f.element} is not supported")


class _Decoder(_Source):
    def __init__(self, library: TypeLibrary, order: str) -> None:
        super().__init__(library, order)
        self.items = 0          # values in the pending Struct
        self.tuple = ""         # name of the tuple the pending Struct unpacks into

    def flush(self) -> None:
        if self.fmt:
            name = self.var("S")
            self.env[name] = s = struct.Struct(self.order + "".join(self.fmt))
            self.emit(f"{self.tuple} = {name}.unpack_from(d, o)")
            self.emit(f"o += {s.size}")
            self.fmt, self.items, self.tuple = [], 0, ""

    def align(self, align: int) -> None:
        pad = self.pad(align, "o")
        if isinstance(pad, str):
            self.flush()
            self.emit(f"o += {pad}")
        elif pad:
            self.fmt.append(f"{pad}x")

    def take(self, char: str, count: int) -> tuple[str, int]:
        """Read ``count`` items; returns (tuple name, index of the first)."""
        size = struct.calcsize(char)
        self.align(size)
        if not self.tuple:
            self.tuple = self.var("r")
        self.fmt.append(char if count == 1 else f"{count}{char}")
        first = self.items
        self.items += count
        self.advance(size * count)
        return self.tuple, first

    def message(self, typ: str) -> str:
        items = [f"{f.name!r}: {self.field(f)}" for f in self.lib.fields(typ)]
        return "{" + ", ".join(items) + "}"

    def field(self, f: Field) -> str:
        if not f.container:
            return self.element(f)
        if f.container == "array" and f.element in _CHAR:
            r, i = self.take(_CHAR[f.element], f.size)
            return f"list({r}[{i}:{i + f.size}])"
        if f.container == "array":
            return self.loop(f, str(f.size))
        r, i = self.take("I", 1)
        n = self.var("n")
        self.flush()
        self.emit(f"{n} = {r}[{i}]")
        if f.element not in _CHAR:
            return self.loop(f, n)
        char = _CHAR[f.element]
        size = struct.calcsize(char)
        x = self.var("x")
        before = (self.mod, self.res)
        self.emit(f"if {n}:")
        self.depth += 1
        pad = self.pad(size, "o")
        if pad:
            self.emit(f"o += {pad}")
        if f.element in _OCTETS:
            self.emit(f"{x} = list(d[o:o + {n}])")
        else:
            self.emit(f"{x} = list(unpack_from(f'{self.order}{{{n}}}{char}', d, o))")
        self.emit(f"o += {size} * {n}")
        self.depth -= 1
        self.emit("else:")
        self.emit(f"    {x} = []")
        self.after_sequence(before, size)
        return x

    def loop(self, f: Field, count: str) -> str:
        self.flush()
        out = self.var("l")
        self.emit(f"{out} = []")
        self.emit(f"for _ in range({count}):")
        self.depth += 1
        self.unknown()
        value = self.element(f)
        self.flush()
        self.emit(f"{out}.append({value})")
        self.depth -= 1
        self.unknown()
        return out

    def element(self, f: Field) -> str:
        if f.is_time:
            r, i = self.take("i", 1)
            self.take("I", 1)
            return f"{r}[{i}] * NS + {r}[{i + 1}]"
        if f.is_message:
            return self.message(f.element)
        if f.element == "string":
            r, i = self.take("I", 1)
            self.flush()
            s = self.var("s")
            self.emit(f"{s} = str(d[o:o + {r}[{i}] - 1], 'utf-8')")
            self.emit(f"o += {r}[{i}]")
            self.unknown()
            return s
        if f.element in _CHAR:
            r, i = self.take(_CHAR[f.element], 1)
            return f"{r}[{i}]"
        raise CdrError(f"{f.name}: {f.element} is not supported")


def _compile_encoder(library: TypeLibrary, typ: str) -> Callable[[Mapping[str, Any]], bytes]:
    gen = _Encoder(library)
    gen.message(typ, "m", typ.rsplit("/", 1)[-1])
    gen.flush()
    gen.emit("return bytes(b)")
    return gen.compile(f"encode {typ}", ["def run(m):", f"    b = bytearray({HEADER_LE!r})"])


def _compile_decoder(library: TypeLibrary, typ: str, order: str
                     ) -> Callable[[bytes | memoryview], dict[str, Any]]:
    gen = _Decoder(library, order)
    value = gen.message(typ)
    gen.flush()
    gen.emit("if o > len(d): raise CdrError(f'data ends after {len(d)} bytes')")
    gen.emit(f"return {value}")
    return gen.compile(f"decode {typ}", ["def run(d):", "    o = 4"])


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
        fast = codecs.encoders[typ] = _compile_encoder(codecs.library, typ)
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
            fn = codecs.decoders[(typ, order)] = _compile_decoder(codecs.library, typ, order)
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
    char = _CHAR.get(f.element, "")
    if char in _INT_RANGE:
        lo, hi = _INT_RANGE[char]
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)) \
                or not lo <= v <= hi:
            raise CdrError(f"{path}: {f.element} must be an integer in [{lo}, {hi}], "
                           f"got {v!r}")
    return v
