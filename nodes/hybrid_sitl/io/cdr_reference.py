"""A core message dict as rosbags' own message class, so that rosbags' serialiser
(``Typestore.serialize_cdr``) can encode it: the independent reference the compiled
encoder of :mod:`hybrid_sitl.io.cdr` is tested equal to (tests/unit/bags) and timed
against (bench/bag_write.py). Takes complete dicts only (every field present)."""

from __future__ import annotations

import keyword
from typing import Any

import numpy as np

from hybrid_sitl.messages import TIME_TYPES, TypeLibrary

__all__ = ["rosbags_message", "rosbags_serialize"]

_NUMPY = {"bool": np.bool_, "byte": np.int8, "char": np.uint8, "int8": np.int8,
          "uint8": np.uint8, "int16": np.int16, "uint16": np.uint16, "int32": np.int32,
          "uint32": np.uint32, "int64": np.int64, "uint64": np.uint64, "float32": np.float32,
          "float64": np.float64}
_BASE, _NESTED = 1, 2   # rosbags' Nodetype values (3 array, 4 sequence)


def rosbags_message(library: TypeLibrary, typ: str, msg: dict[str, Any]) -> Any:
    """The rosbags object of ``msg`` (a complete core dict of ``typ``)."""
    store = library.typestore
    kwargs = {}
    for name, (kind, spec) in store.fielddefs[typ][1]:
        attr = f"{name}_" if keyword.iskeyword(name) else name
        kwargs[attr] = _field(library, int(kind), spec, msg[name])
    return store.types[typ](**kwargs)


def _field(library: TypeLibrary, kind: int, spec: Any, value: Any) -> Any:
    if kind == _BASE:    # rosbags packs ``byte`` as int8; the core holds an octet 0..255
        return value - 256 if spec[0] == "byte" and value > 127 else value
    if kind == _NESTED:
        if spec in TIME_TYPES:
            sec, nanosec = divmod(value, 10**9)
            return library.typestore.types[spec](sec=sec, nanosec=nanosec)
        return rosbags_message(library, spec, value)
    (sub_kind, sub), _ = spec
    if int(sub_kind) == _BASE and sub[0] in _NUMPY:
        if sub[0] == "byte":
            value = [v - 256 if v > 127 else v for v in value]
        return np.array(value, dtype=_NUMPY[sub[0]])
    return [_field(library, int(sub_kind), sub, v) for v in value]


def rosbags_serialize(library: TypeLibrary, typ: str, msg: dict[str, Any]) -> bytes:
    """rosbags' CDR bytes (little endian) of a complete core dict."""
    return bytes(library.typestore.serialize_cdr(rosbags_message(library, typ, msg), typ))
