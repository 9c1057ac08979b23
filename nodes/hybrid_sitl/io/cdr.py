"""Core message dicts <-> CDR bytes for any type a :class:`~hybrid_sitl.io.msgdefs.TypeLibrary`
knows, through rosbags' serialiser (``Typestore.serialize_cdr`` / ``deserialize_cdr``).

Core dict convention (``hybrid_sitl.components.base``): keys are the ROS field names, nested
messages are nested dicts, arrays are lists, and every ``builtin_interfaces/msg/Time`` (so
``header.stamp``, ``Clock.clock``) and ``builtin_interfaces/msg/Duration`` is one integer
of nanoseconds (``hybrid_sitl.timebase`` conversions: sec = ns // 1e9, nanosec = ns % 1e9).

Encoding fills every field a dict leaves out (or sets to None) with its default: the
default written in the .msg (``float64 w 1`` of geometry_msgs/Quaternion, when the library
holds the .msg text), else 0, 0.0, False, "", a fixed-size array of those, an empty
sequence, or a default nested message. A key that is not a field of the type is an error
(a misspelt field would otherwise be silently dropped). Decoding returns every field; a
decoded dict encodes back to the same bytes, and a dict of representable values decodes
back to the same dict. ``byte`` is an octet 0..255; float32 values round to float32.
"""

from __future__ import annotations

import ast
import keyword
import struct
import weakref
from collections.abc import Mapping
from typing import Any

import numpy as np
from rosbags.serde import SerdeError
from rosbags.typesys.base import Nodetype

from hybrid_sitl.io.msgdefs import TypeLibrary, default_library, normalize_type
from hybrid_sitl.timebase import ns_to_stamp, stamp_to_ns

__all__ = ["CdrError", "decode", "default_msg", "encode"]

_TIME_TYPES = frozenset({"builtin_interfaces/msg/Time", "builtin_interfaces/msg/Duration"})
_DTYPES: dict[str, Any] = {
    "bool": np.bool_, "byte": np.uint8, "char": np.uint8, "int8": np.int8, "uint8": np.uint8,
    "int16": np.int16, "uint16": np.uint16, "int32": np.int32, "uint32": np.uint32,
    "int64": np.int64, "uint64": np.uint64, "float32": np.float32, "float64": np.float64,
}


class CdrError(ValueError):
    """A message dict does not fit its type, or bytes do not decode as the type."""


def _scalar_default(base: str) -> Any:
    if base == "bool":
        return False
    if base.startswith(("string", "wstring")):
        return ""
    if base.startswith("float"):
        return 0.0
    return 0


def _typed_default(desc: tuple, value: Any) -> Any:
    if desc[0] != Nodetype.BASE:
        return value
    base = desc[1][0]
    if base.startswith("float"):
        return float(value)
    if base == "bool":
        return bool(value)
    if base in _DTYPES:
        return int(value)
    return value


def _strip_comment(line: str) -> str:
    """The line up to its first ``#`` outside a quoted string."""
    quote = ""
    for i, ch in enumerate(line):
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch == "#":
            return line[:i]
    return line


def _parse_default(text: str) -> Any:
    if text.lower() in ("true", "false"):
        return text.lower() == "true"
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


# (message class, ((field name, attribute name, field description), ...), field names)
_Plan = tuple[type, tuple[tuple[str, str, tuple], ...], frozenset[str]]


class _Codec:
    """Per-library conversion tables, built lazily per type."""

    def __init__(self, library: TypeLibrary) -> None:
        self.library = library
        self.store = library.typestore
        self._msg_defaults: dict[str, dict[str, Any]] = {}
        self._plans: dict[str, _Plan] = {}
        self._defaults: dict[str, dict[str, Any]] = {}
        self._default_objs: dict[str, Any] = {}

    def written_defaults(self, typ: str) -> dict[str, Any]:
        """Defaults written in the type's .msg text (``float64 w 1``); constants excluded."""
        if typ not in self._msg_defaults:
            out: dict[str, Any] = {}
            try:
                text = self.library.own_text(typ)
            except LookupError:
                text = ""
            for line in text.splitlines():
                tokens = _strip_comment(line).split(None, 2)
                if len(tokens) == 3 and "=" not in tokens[1] and not tokens[2].startswith("="):
                    out[tokens[1]] = _parse_default(tokens[2].strip())
            self._msg_defaults[typ] = out
        return self._msg_defaults[typ]

    # ---- dict -> rosbags object -------------------------------------------------------
    def build(self, typ: str, value: Any, path: str) -> Any:
        if typ in _TIME_TYPES:
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise CdrError(f"{path}: {typ} is an integer of nanoseconds, got {value!r}")
            sec, nanosec = ns_to_stamp(int(value))
            return self.store.types[typ](sec=sec, nanosec=nanosec)
        if not isinstance(value, Mapping):
            raise CdrError(f"{path}: {typ} must be a mapping, got {type(value).__name__}")
        cls, entries, names = self._plan(typ)
        if not value:
            return self._default_obj(typ)
        for key in value:
            if key not in names:
                unknown = sorted(k for k in value if k not in names)
                raise CdrError(f"{path}: {typ} has no field {', '.join(unknown)} "
                               f"(fields: {', '.join(e[0] for e in entries)})")
        defaults = self._default_fields(typ)
        kwargs = {}
        for name, attr, desc in entries:
            field_value = value.get(name)
            kwargs[attr] = (defaults[attr] if field_value is None
                            else self.build_field(desc, field_value, f"{path}.{name}"))
        return cls(**kwargs)

    def _plan(self, typ: str) -> _Plan:
        plan = self._plans.get(typ)
        if plan is None:
            fields = self.store.fielddefs[typ][1]
            entries = tuple((name, _attr(name), desc) for name, desc in fields)
            plan = self._plans[typ] = (self.store.types[typ], entries,
                                       frozenset(name for name, _ in fields))
        return plan

    def _default_fields(self, typ: str) -> dict[str, Any]:
        """``{attribute: default value object}``; shared between messages, never mutated."""
        fields = self._defaults.get(typ)
        if fields is None:
            written = self.written_defaults(typ)
            fields = {}
            for name, attr, desc in self._plan(typ)[1]:
                has_default = name in written and not _is_message(desc)
                value = _typed_default(desc, written[name]) if has_default else None
                fields[attr] = self.build_field(desc, value, f"{typ}.{name}")
            self._defaults[typ] = fields
        return fields

    def _default_obj(self, typ: str) -> Any:
        obj = self._default_objs.get(typ)
        if obj is None:
            obj = self._default_objs[typ] = self._plan(typ)[0](**self._default_fields(typ))
        return obj

    def build_field(self, desc: tuple, value: Any, path: str) -> Any:
        kind = desc[0]
        if kind == Nodetype.BASE:
            base, _ = desc[1]
            if value is None:
                return _scalar_default(base)
            if base == "byte":  # an octet 0..255 in the core; rosbags packs it as int8
                if not 0 <= value <= 255:
                    raise CdrError(f"{path}: byte must be in [0, 255], got {value!r}")
                return value - 256 if value > 127 else value
            return value
        if kind == Nodetype.NAME:
            return self.build(desc[1], _empty(desc[1]) if value is None else value, path)
        (sub_kind, sub), size = desc[1]
        if value is None:
            value = [None] * size if kind == Nodetype.ARRAY else []
        if kind == Nodetype.ARRAY and len(value) != size:
            raise CdrError(f"{path}: fixed array of {size}, got {len(value)} values")
        if kind == Nodetype.SEQUENCE and size and len(value) > size:
            raise CdrError(f"{path}: bounded sequence of at most {size}, got {len(value)}")
        if sub_kind == Nodetype.BASE:
            base = sub[0]
            if base in _DTYPES:
                items = [_scalar_default(base) if v is None else v for v in value]
                try:
                    return np.array(items, dtype=_DTYPES[base])
                except (OverflowError, ValueError, TypeError) as exc:
                    raise CdrError(f"{path}: {exc}") from None
            return [_scalar_default(base) if v is None else v for v in value]
        return [self.build(sub, _empty(sub) if v is None else v, f"{path}[{i}]")
                for i, v in enumerate(value)]

    # ---- rosbags object -> dict -------------------------------------------------------
    def to_dict(self, typ: str, obj: Any) -> Any:
        if typ in _TIME_TYPES:
            return stamp_to_ns(obj.sec, obj.nanosec)
        out = {}
        for name, desc in self.store.fielddefs[typ][1]:
            out[name] = self.field_to_py(desc, getattr(obj, _attr(name)))
        return out

    def field_to_py(self, desc: tuple, value: Any) -> Any:
        kind = desc[0]
        if kind == Nodetype.BASE:
            return value & 0xFF if desc[1][0] == "byte" else value
        if kind == Nodetype.NAME:
            return self.to_dict(desc[1], value)
        (sub_kind, sub), _ = desc[1]
        if sub_kind == Nodetype.BASE:
            if isinstance(value, np.ndarray):
                dtype = _DTYPES.get(sub[0])
                return (value.astype(dtype) if dtype is not None else value).tolist()
            return list(value)
        return [self.to_dict(sub, v) for v in value]


def _is_message(desc: tuple) -> bool:
    if desc[0] == Nodetype.NAME:
        return True
    return desc[0] != Nodetype.BASE and desc[1][0][0] == Nodetype.NAME


def _empty(typ: str) -> Any:
    return 0 if typ in _TIME_TYPES else {}


def _attr(name: str) -> str:
    return f"{name}_" if keyword.iskeyword(name) else name


_CODECS: weakref.WeakKeyDictionary[TypeLibrary, _Codec] = weakref.WeakKeyDictionary()


def _codec(library: TypeLibrary | None) -> _Codec:
    lib = library if library is not None else default_library()
    codec = _CODECS.get(lib)
    if codec is None:
        codec = _CODECS[lib] = _Codec(lib)
    return codec


def _known(codec: _Codec, type_name: str) -> str:
    typ = normalize_type(type_name)
    if typ not in codec.store.fielddefs:
        raise CdrError(f"unknown message type {typ}")
    return typ


def encode(type_name: str, msg: Mapping[str, Any], library: TypeLibrary | None = None) -> bytes:
    """CDR bytes (little endian, with the 4-byte encapsulation header) of a core dict."""
    codec = _codec(library)
    typ = _known(codec, type_name)
    obj = codec.build(typ, msg, typ.rsplit("/", 1)[-1])
    try:
        return bytes(codec.store.serialize_cdr(obj, typ, little_endian=True))
    except (struct.error, OverflowError, TypeError, ValueError) as exc:
        raise CdrError(f"{typ}: cannot serialise: {exc}") from None


def decode(type_name: str, data: bytes | memoryview,
           library: TypeLibrary | None = None) -> dict[str, Any]:
    """The core dict of CDR bytes of ``type_name``."""
    codec = _codec(library)
    typ = _known(codec, type_name)
    try:
        obj = codec.store.deserialize_cdr(data, typ)
    except (SerdeError, IndexError, struct.error, ValueError) as exc:
        raise CdrError(f"{typ}: cannot deserialise {len(data)} bytes: {exc}") from None
    return codec.to_dict(typ, obj)


def default_msg(type_name: str, library: TypeLibrary | None = None) -> dict[str, Any]:
    """The dict every field of which holds its default (what an empty dict encodes to)."""
    codec = _codec(library)
    typ = _known(codec, type_name)
    return codec.to_dict(typ, codec.build(typ, {}, typ))
