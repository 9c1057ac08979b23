"""Message schemas without ROS, and the canonical form of a core message dict.

Field lists come from our ``.msg`` files and rosbags' built-in Jazzy type store, so this works
with or without a ROS install. :func:`canonical` gives the dict a ROS round trip would give
(missing fields filled with their defaults, numbers coerced to the field's type, float32
rounded, arrays as lists, ``builtin_interfaces/Time`` as integer nanoseconds). The batch
engine canonicalises every message it passes on, which is what makes its numbers equal the
graph's: both engines hand every component exactly the same Python values.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from functools import cache, lru_cache
from pathlib import Path
from typing import Any

import numpy as np

TIME_TYPES = frozenset({"builtin_interfaces/msg/Time", "builtin_interfaces/msg/Duration"})
_REPO_MSG_DIR = Path(__file__).resolve().parents[2] / "hybrid_msgs" / "msg"


def msg_dirs() -> list[Path]:
    """Where our .msg files are: $HYBRID_SITL_MSG_DIR, the checkout, or the ament prefixes."""
    if os.environ.get("HYBRID_SITL_MSG_DIR"):
        return [Path(os.environ["HYBRID_SITL_MSG_DIR"])]
    dirs = [_REPO_MSG_DIR] if _REPO_MSG_DIR.is_dir() else []
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        cand = Path(prefix) / "share" / "hybrid_msgs" / "msg"
        if prefix and cand.is_dir():
            dirs.append(cand)
    return dirs


@lru_cache(maxsize=1)
def typestore() -> Any:
    """rosbags type store with the Jazzy standard types and all of ours registered."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    dirs = msg_dirs()
    if dirs:
        types: dict[str, Any] = {}
        for path in sorted(dirs[0].glob("*.msg")):
            types.update(get_types_from_msg(path.read_text(), f"hybrid_msgs/msg/{path.stem}"))
        store.register(types)
    return store


_BASE_COERCE: dict[str, Callable[[Any], Any]] = {
    "float64": float, "float32": lambda v: float(np.float32(v)),
    "bool": bool, "string": str, "wstring": str,
}
_INT_TYPES = frozenset({"int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
                        "uint64", "byte", "char", "octet"})


def _base(name: str) -> tuple[Callable[[Any], Any], Any]:
    if name in _BASE_COERCE:
        fn = _BASE_COERCE[name]
        return fn, fn(0) if name not in ("string", "wstring") else ""
    if name in _INT_TYPES:
        return int, 0
    raise KeyError(f"unsupported base type {name}")


def _field_fn(node: tuple[Any, Any]) -> tuple[Callable[[Any], Any], Callable[[], Any]]:
    """(coerce(value), default()) for one field definition of rosbags' fielddefs.

    Nested messages coerce with their own canonicaliser directly and sequences with
    ``map``: the batch engine canonicalises every message, so the call depth counts.
    """
    kind, spec = node
    kind = int(kind)
    if kind == 1:  # BASE
        fn, dflt = _base(spec[0])
        return fn, lambda: dflt
    if kind == 2:  # NAME (nested message)
        if spec in TIME_TYPES:
            return int, lambda: 0
        return _nested(spec), (lambda t=spec: canonical(t, {}))
    sub, size = spec
    sub_fn, sub_dflt = _field_fn(sub)
    if kind == 3:  # ARRAY of fixed size
        return (lambda v: list(map(sub_fn, v))), (lambda: [sub_dflt() for _ in range(size)])
    return (lambda v: list(map(sub_fn, v))), list  # SEQUENCE


def _nested(typename: str) -> Callable[[Any], Any]:
    """Coerce a nested message: its canonicaliser, looked up once on first use."""
    cell: list[Callable[[dict[str, Any]], dict[str, Any]]] = []

    def coerce(v: Any) -> dict[str, Any]:
        if not cell:
            cell.append(_canonicaliser(typename))
        return cell[0](v)

    return coerce


@cache
def _canonicaliser(typename: str) -> Callable[[dict[str, Any]], dict[str, Any]]:
    """The canonicaliser of one type: a function compiled once from the field plan, one
    dict display with one ``coerce(msg[name]) if name in msg else default()`` per field
    (a loop over the plan costs twice as much; the batch engine runs this on every
    message)."""
    fields = typestore().fielddefs[typename][1]
    plan = [(name, *_field_fn(node)) for name, node in fields]
    known = frozenset(name for name, *_ in plan)
    env: dict[str, Any] = {"known": known, "typename": typename}
    items = []
    for j, (name, fn, dflt) in enumerate(plan):
        env[f"f{j}"], env[f"d{j}"] = fn, dflt
        items.append(f"        {name!r}: f{j}(msg[{name!r}]) if {name!r} in msg else d{j}(),")
    src = "\n".join([
        "def run(msg):",
        "    if not known.issuperset(msg):",
        "        raise KeyError(f'{typename} has no field(s) {sorted(set(msg) - known)}')",
        "    return {", *items, "    }"])
    exec(compile(src, f"<canonical {typename}>", "exec"), env)  # noqa: S102 - our own source
    return env["run"]


def canonical(typename: str, msg: dict[str, Any]) -> dict[str, Any]:
    """The dict a ROS round trip of ``msg`` as ``typename`` would give (see module doc)."""
    return _canonicaliser(typename)(msg)


def field_names(typename: str) -> list[str]:
    """Field names of a message type, in definition order."""
    return [name for name, _ in typestore().fielddefs[typename][1]]
