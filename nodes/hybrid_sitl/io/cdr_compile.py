"""Code generation of the CDR encoder and decoder of one message type (used by
:mod:`hybrid_sitl.io.cdr`, which documents the format and the dict convention).

Each function is Python source compiled once per type from the field plan of
:class:`hybrid_sitl.messages.TypeLibrary`: every field read with one subscription (or one
``struct`` unpack), each run of fixed fields whose alignment is known at compile time
packed with one ``struct.Struct`` with its padding written into the format, padding
computed at run time only after a string or a sequence. The alignment state is the
position modulo 1, 2, 4 or 8 counted from the end of the 4-byte encapsulation header.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Mapping
from typing import Any

from hybrid_sitl.messages import Field, TypeLibrary
from hybrid_sitl.timebase import NS_PER_S

__all__ = ["CHAR", "HEADER_LE", "CdrError", "Shape", "compile_decoder", "compile_encoder"]

HEADER_LE = b"\x00\x01\x00\x00"
CHAR = {"bool": "?", "byte": "B", "char": "B", "octet": "B", "int8": "b", "uint8": "B",
        "int16": "h", "uint16": "H", "int32": "i", "uint32": "I", "int64": "q",
        "uint64": "Q", "float32": "f", "float64": "d"}
_OCTETS = frozenset({"byte", "char", "octet", "uint8"})
_ZEROS = tuple(bytes(k) for k in range(8))


class CdrError(ValueError):
    """A message dict does not fit its type, or bytes do not decode as the type."""


class Shape(Exception):  # noqa: N818 - internal signal: "not a complete dict, complete it"
    """A dict has another number of keys than its type has fields."""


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
                                    "_Shape": Shape, "pack": struct.pack,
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

    pos = ""   # the generated code's position expression

    def skip(self, pad: int | str) -> str:
        """The statement that moves the position on by ``pad`` bytes."""
        raise NotImplementedError

    def flush(self) -> None:
        """Emit the pending Struct."""
        raise NotImplementedError

    def align(self, align: int) -> None:
        """Align the position to ``align`` (in the pending Struct when known here)."""
        pad = self.pad(align, self.pos)
        if isinstance(pad, str):
            self.flush()
            self.emit(self.skip(pad))
        elif pad:
            self.fmt.append(f"{pad}x")

    def begin_items(self, n: str, size: int) -> tuple[int, int]:
        """Open ``if n:`` (a sequence's elements, ``size`` bytes each, are aligned only when
        there are any) and align inside it; returns the state of the empty case."""
        before = (self.mod, self.res)
        self.emit(f"if {n}:")
        self.depth += 1
        pad = self.pad(size, self.pos)
        if pad:
            self.emit(self.skip(pad))
        return before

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

    pos = "len(b)"

    def skip(self, pad: int | str) -> str:
        return f"b += Z[{pad}]"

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
            if f.element in CHAR:
                self.put(CHAR[f.element], f.size, [f"*{x}"])
            else:
                self.loop(f, x, path)
            return
        n = self.var("n")
        self.emit(f"{n} = len({x})")
        if f.size:
            self.emit(f"if {n} > {f.size}: raise CdrError("
                      f"f'{path}: bounded sequence of at most {f.size}, got {{{n}}}')")
        self.put("I", 1, [n])
        if f.element not in CHAR:
            self.loop(f, x, path)
            return
        self.flush()
        char = CHAR[f.element]
        size = struct.calcsize(char)
        before = self.begin_items(n, size)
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
        elif f.element in CHAR:
            self.put(CHAR[f.element], 1, [v])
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

    pos = "o"

    def skip(self, pad: int | str) -> str:
        return f"o += {pad}"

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
        if f.container == "array" and f.element in CHAR:
            r, i = self.take(CHAR[f.element], f.size)
            return f"list({r}[{i}:{i + f.size}])"
        if f.container == "array":
            return self.loop(f, str(f.size))
        r, i = self.take("I", 1)
        n = self.var("n")
        self.flush()
        self.emit(f"{n} = {r}[{i}]")
        if f.element not in CHAR:
            return self.loop(f, n)
        char = CHAR[f.element]
        size = struct.calcsize(char)
        x = self.var("x")
        before = self.begin_items(n, size)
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
        if f.element in CHAR:
            r, i = self.take(CHAR[f.element], 1)
            return f"{r}[{i}]"
        raise CdrError(f"{f.name}: {f.element} is not supported")


def compile_encoder(library: TypeLibrary, typ: str) -> Callable[[Mapping[str, Any]], bytes]:
    """The compiled ``dict -> bytes`` of a complete, well-typed dict (raises Shape,
    KeyError, TypeError, struct.error... otherwise; CdrError for a wrong array length)."""
    gen = _Encoder(library)
    gen.message(typ, "m", typ.rsplit("/", 1)[-1])
    gen.flush()
    gen.emit("return bytes(b)")
    return gen.compile(f"encode {typ}", ["def run(m):", f"    b = bytearray({HEADER_LE!r})"])


def compile_decoder(library: TypeLibrary, typ: str, order: str
                    ) -> Callable[[bytes | memoryview], dict[str, Any]]:
    """The compiled ``bytes -> dict`` for byte order ``order`` ('<' or '>')."""
    gen = _Decoder(library, order)
    value = gen.message(typ)
    gen.flush()
    gen.emit("if o > len(d): raise CdrError(f'data ends after {len(d)} bytes')")
    gen.emit(f"return {value}")
    return gen.compile(f"decode {typ}", ["def run(d):", "    o = 4"])
