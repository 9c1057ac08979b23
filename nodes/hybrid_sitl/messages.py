"""The one schema source: our ``hybrid_msgs`` .msg files and the ROS 2 Jazzy standard types,
found and parsed once, and the canonical form of a core message dict.

Finding (:func:`hybrid_msg_dir`): an explicit directory, else ``$HYBRID_SITL_MSG_DIR``,
else the repository's ``hybrid_msgs/msg/``, else ``share/hybrid_msgs/msg/`` under an
``AMENT_PREFIX_PATH`` prefix (or the venv, where the ROS wheels install their ``share/``).

Parsing (:class:`TypeLibrary`): rosbags' Jazzy type store with our types registered through
``get_types_from_msg``, plus what rosbags drops: each type's own .msg text, the defaults
written in it (``float64 w 1`` of geometry_msgs/Quaternion) and its constants. Everything
else reads its field plans from here: :func:`canonical`, the CDR encoder and decoder of
:mod:`hybrid_sitl.io.cdr`, the bag schemas of :mod:`hybrid_sitl.io.bags.definitions`,
message templates (:func:`template`) and constants (:func:`constants`).

:func:`canonical` gives the dict a ROS round trip would give: missing fields filled with
the defaults an rclpy message is constructed with (the written ones, else 0, 0.0, False,
""), numbers coerced to the field's type, float32 rounded, arrays as lists,
``builtin_interfaces/Time`` and ``Duration`` as integer nanoseconds. The batch engine
canonicalises every message it passes on, which is what makes its numbers equal the
graph's: both engines hand every component exactly the same Python values.
"""

from __future__ import annotations

import ast
import os
import re
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache, lru_cache
from pathlib import Path
from typing import Any, Literal

import numpy as np
from rosbags.typesys import Stores, TypesysError, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

__all__ = [
    "MSG_DIR_ENV", "OUR_PACKAGE", "TIME_TYPES", "Field", "MsgDefError", "TypeLibrary",
    "canonical", "constants", "default_library", "field_names", "hybrid_msg_dir",
    "load_msg_texts", "normalize_type", "short_type", "template",
]

OUR_PACKAGE = "hybrid_msgs"
MSG_DIR_ENV = "HYBRID_SITL_MSG_DIR"
TIME_TYPES = frozenset({"builtin_interfaces/msg/Time", "builtin_interfaces/msg/Duration"})
INT_TYPES = frozenset({"int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
                       "uint64", "byte", "char", "octet"})
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*){1,2}$")
_BASE, _NESTED, _ARRAY, _SEQUENCE = 1, 2, 3, 4   # rosbags' Nodetype values


class MsgDefError(LookupError):
    """A message type or its definition cannot be found or parsed."""


def normalize_type(name: str) -> str:
    """'pkg/Type' or 'pkg/msg/Type' to 'pkg/msg/Type'."""
    if not _NAME.match(name):
        raise MsgDefError(f"not a ROS message type name: {name!r}")
    parts = name.split("/")
    return f"{parts[0]}/msg/{parts[1]}" if len(parts) == 2 else name


def short_type(name: str) -> str:
    """'pkg/msg/Type' to 'pkg/Type' (the form used in .msg field declarations)."""
    pkg, _, typ = normalize_type(name).split("/")
    return f"{pkg}/{typ}"


# ---- finding ------------------------------------------------------------------------------
def _repo_msg_dir() -> Path:
    # nodes/hybrid_sitl/messages.py -> the repository root is two levels above hybrid_sitl
    return Path(__file__).resolve().parents[2] / OUR_PACKAGE / "msg"


def _share_prefixes() -> list[Path]:
    prefixes = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    prefixes.append(Path(sys.prefix))  # the ROS wheels install their share/ into the venv
    return prefixes


def hybrid_msg_dir(override: str | os.PathLike[str] | None = None) -> Path | None:
    """The directory holding our ``*.msg`` files, or None if there is none (see module doc).

    An explicit override or environment value is returned even if it holds no .msg file.
    """
    if override is not None:
        return Path(override)
    env = os.environ.get(MSG_DIR_ENV)
    if env:
        return Path(env)
    repo = _repo_msg_dir()
    if repo.is_dir():
        return repo
    for prefix in _share_prefixes():
        share = prefix / "share" / OUR_PACKAGE / "msg"
        if share.is_dir():
            return share
    return None


def load_msg_texts(msg_dir: Path | None, package: str = OUR_PACKAGE) -> dict[str, str]:
    """``{'pkg/msg/Type': text}`` for every ``Type.msg`` in ``msg_dir`` (empty if None)."""
    if msg_dir is None or not msg_dir.is_dir():
        return {}
    return {f"{package}/msg/{p.stem}": p.read_text() for p in sorted(msg_dir.glob("*.msg"))}


def _installed_msg_text(type_name: str) -> str | None:
    pkg, _, typ = type_name.split("/")
    for prefix in _share_prefixes():
        path = prefix / "share" / pkg / "msg" / f"{typ}.msg"
        if path.is_file():
            return path.read_text()
    return None


# ---- parsing ------------------------------------------------------------------------------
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


def _parse_value(text: str) -> Any:
    if text.lower() in ("true", "false"):
        return text.lower() == "true"
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def _coerce(base: str, value: Any) -> Any:
    """A written default or constant as the Python value of ``base``."""
    if base.startswith("float"):
        return float(np.float32(value)) if base == "float32" else float(value)
    if base == "bool":
        return bool(value)
    if base in INT_TYPES:
        return int(value)
    return str(value)


def _zero(base: str) -> Any:
    return _coerce(base, "" if base.startswith(("string", "wstring")) else 0)


Container = Literal["", "array", "sequence"]


@dataclass(frozen=True, slots=True)
class Field:
    """One field of a message type, as the encoder, decoder and canonicaliser see it.

    ``element`` is a primitive name (``float64``, ``string``) or a message type
    ('pkg/msg/Type'; Time and Duration are integer nanoseconds in the core, ``is_time``).
    ``size`` is the length of a fixed array or the bound of a sequence (0: unbounded);
    ``string_bound`` the N of ``string<=N``. ``default`` is the written default (a tuple
    for arrays), or None for "the zero of the type".
    """

    name: str
    element: str
    container: Container = ""
    size: int = 0
    string_bound: int = 0
    default: Any = None

    @property
    def is_time(self) -> bool:
        """The element is builtin_interfaces Time or Duration (integer ns in the core)."""
        return self.element in TIME_TYPES

    @property
    def is_message(self) -> bool:
        """The element is a nested message (other than Time/Duration)."""
        return "/" in self.element and not self.is_time


def _field(name: str, node: tuple, written: Any) -> Field:
    kind, spec = int(node[0]), node[1]
    container: Container = ""
    size = 0
    if kind in (_ARRAY, _SEQUENCE):
        container = "array" if kind == _ARRAY else "sequence"
        (kind, spec), size = (int(spec[0][0]), spec[0][1]), int(spec[1])
    if kind == _NESTED:
        return Field(name, spec, container, size)
    base, bound = spec[0], int(spec[1] or 0)
    default = None
    if written is not None:
        default = (tuple(_coerce(base, v) for v in written) if container
                   else _coerce(base, written))
    return Field(name, base, container, size, bound, default)


class TypeLibrary:
    """A typestore plus what rosbags does not keep: each type's own .msg text, its
    written defaults, its constants, and the field plans built from them.

    ``own_texts`` maps 'pkg/msg/Type' to that type's own .msg text (no dependencies).
    Types missing from it fall back to an installed .msg file (``use_installed``), then to
    rosbags' generated text (which carries no defaults), when the typestore knows them.
    """

    def __init__(self, typestore: Typestore, own_texts: Mapping[str, str] | None = None,
                 use_installed: bool = True) -> None:
        self.typestore = typestore
        self._own = dict(own_texts or {})
        self._use_installed = use_installed
        self._fields: dict[str, tuple[Field, ...]] = {}

    def knows(self, type_name: str) -> bool:
        """True if ``type_name`` can be serialised with this library."""
        return normalize_type(type_name) in self.typestore.fielddefs

    def _known(self, type_name: str) -> str:
        name = normalize_type(type_name)
        if name not in self.typestore.fielddefs:
            raise MsgDefError(f"unknown message type {name}: no .msg found for it")
        return name

    def own_text(self, type_name: str) -> str:
        """The type's own .msg text, without its dependencies."""
        name = normalize_type(type_name)
        if name in self._own:
            return self._own[name]
        self._known(name)
        text = _installed_msg_text(name) if self._use_installed else None
        if text is not None and not self._same_fields(name, text):
            text = None  # an installed .msg of another ROS version: describe what we write
        if text is None:
            full, _ = self.typestore.generate_msgdef(name, ros_version=2)
            text = full.split("=" * 80, 1)[0]
        self._own[name] = text
        return text

    def _same_fields(self, name: str, text: str) -> bool:
        try:
            parsed = get_types_from_msg(text, name)[name]
        except (TypesysError, ValueError, KeyError):
            return False
        return list(parsed[1]) == list(self.typestore.fielddefs[name][1])

    def written_defaults(self, type_name: str) -> dict[str, Any]:
        """``{field: value}`` of the defaults written in the type's .msg text."""
        out: dict[str, Any] = {}
        for line in self.own_text(type_name).splitlines():
            tokens = _strip_comment(line).split(None, 2)
            if len(tokens) == 3 and "=" not in tokens[1] and not tokens[2].startswith("="):
                out[tokens[1]] = _parse_value(tokens[2].strip())
        return out

    def fields(self, type_name: str) -> tuple[Field, ...]:
        """The field plan of ``type_name``, in definition order (cached)."""
        name = self._known(type_name)
        plan = self._fields.get(name)
        if plan is None:
            written = self.written_defaults(name)
            plan = self._fields[name] = tuple(
                _field(f, node, written.get(f)) for f, node in self.typestore.fielddefs[name][1])
        return plan

    def constants(self, type_name: str) -> dict[str, Any]:
        """``{NAME: value}`` of the constants the type declares (``uint8 MAIN=2``)."""
        consts = self.typestore.fielddefs[self._known(type_name)][0]
        return {c: _coerce(base, value) for c, base, value in consts}

    def template(self, type_name: str) -> dict[str, Any]:
        """A fresh dict of ``type_name`` holding every field's default."""
        return {f.name: self.default(f) for f in self.fields(type_name)}

    def default(self, field: Field) -> Any:
        """A fresh default value of one field (the written one, else the type's zero)."""
        if field.container == "sequence":
            return list(field.default or ())
        if field.container == "array":
            if field.default is not None:
                return list(field.default)
            return [self._scalar_default(field) for _ in range(field.size)]
        return self._scalar_default(field)

    def _scalar_default(self, field: Field) -> Any:
        if field.is_time:
            return 0
        if field.is_message:
            return self.template(field.element)
        return field.default if field.default is not None and not field.container \
            else _zero(field.element)


def register_texts(typestore: Typestore, texts: Mapping[str, str]) -> None:
    """Parse .msg texts and register them in ``typestore`` (MsgDefError on failure)."""
    types: dict = {}
    for name, text in texts.items():
        try:
            types.update(get_types_from_msg(text, name))
        except (TypesysError, ValueError) as exc:
            raise MsgDefError(f"cannot parse the definition of {name}: {exc}") from None
    if types:
        try:
            typestore.register(types)
        except TypesysError as exc:  # e.g. one type name with two different definitions
            raise MsgDefError(str(exc)) from None


@lru_cache(maxsize=8)
def _cached_library(msg_dir: str | None) -> TypeLibrary:
    texts = load_msg_texts(Path(msg_dir) if msg_dir is not None else None)
    store = get_typestore(Stores.ROS2_JAZZY)
    register_texts(store, texts)
    return TypeLibrary(store, texts)


def default_library(msg_dir: str | os.PathLike[str] | None = None) -> TypeLibrary:
    """The Jazzy standard types plus our .msg files from :func:`hybrid_msg_dir` (cached).

    The cache is keyed by the resolved directory, so changing ``$HYBRID_SITL_MSG_DIR`` or
    passing another ``msg_dir`` gives another library.
    """
    found = hybrid_msg_dir(msg_dir)
    return _cached_library(str(found) if found is not None else None)


def field_names(typename: str) -> list[str]:
    """Field names of a message type, in definition order."""
    return [f.name for f in default_library().fields(typename)]


def constants(typename: str) -> dict[str, Any]:
    """The constants of a message type (``constants('hybrid_msgs/msg/RecoveryCommand')``
    is ``{'DROGUE': 1, 'MAIN': 2}``)."""
    return default_library().constants(typename)


def template(typename: str) -> dict[str, Any]:
    """A fresh dict of ``typename`` with every field at its default (``canonical(t, {})``)."""
    return default_library().template(typename)


# ---- canonical form -----------------------------------------------------------------------
_COERCE: dict[str, Callable[[Any], Any]] = {
    "float64": float, "float32": lambda v: float(np.float32(v)),
    "bool": bool, "string": str, "wstring": str,
}


def _field_fns(lib: TypeLibrary, field: Field) -> tuple[Callable[[Any], Any], Callable[[], Any]]:
    """(coerce(value), default()) of one field.

    Nested messages coerce with their own canonicaliser directly and sequences with
    ``map``: the batch engine canonicalises every message, so the call depth counts.
    """
    if field.is_time:
        fn: Callable[[Any], Any] = int
    elif field.is_message:
        fn = _nested(field.element)
    else:
        fn = _COERCE.get(field.element, int)
    if field.container:
        elem = fn
        fn = lambda v: list(map(elem, v))  # noqa: E731
    if not field.container and (field.is_time or not field.is_message):
        value = lib.default(field)
        return fn, lambda: value             # an immutable scalar
    return fn, lambda: lib.default(field)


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
    lib = default_library()
    plan = [(f.name, *_field_fns(lib, f)) for f in lib.fields(typename)]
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
