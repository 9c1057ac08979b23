"""Message definitions: our ``hybrid_msgs`` .msg files plus the standard ROS 2 Jazzy types.

Three jobs, all without ROS installed:

- find our ``.msg`` files (:func:`hybrid_msg_dir`): an explicit override, else the
  ``HYBRID_SITL_MSG_DIR`` environment variable, else the repository's ``hybrid_msgs/msg/``,
  else ``share/hybrid_msgs/msg/`` under an ``AMENT_PREFIX_PATH`` prefix;
- build a rosbags typestore that knows them (:class:`TypeLibrary`): the Jazzy store of
  ``rosbags.typesys`` with ours registered through ``get_types_from_msg``;
- produce, per type, what a rosbag2 bag embeds (:class:`MsgDef`): the ``ros2msg`` schema
  text and the RIHS01 type hash.

The schema text follows rosbag2's ``LocalMessageDefinitionSource::get_full_text``: the
root type's .msg text as written (comments included), then for every dependency, depth
first, in sorted order of the names as written in the referencing .msg and each type once,
``"\\n"``, a line of 80 ``=``, a line ``MSG: pkg/Type`` and that type's .msg text
(rosbag2 ``docs/message_definition_encoding.md``). A standard type's .msg text is the file
of an installed ROS prefix when one is found (then the text is byte-for-byte what rosbag2
writes), else rosbags' generated text for that type (same fields, no comments).

Reading goes the other way (:func:`library_from_schemas`): the embedded texts alone build a
fresh typestore, so a bag decodes without our package.
"""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from rosbags.typesys import Stores, TypesysError, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

__all__ = [
    "MSG_DIR_ENV",
    "OUR_PACKAGE",
    "SEPARATOR",
    "MsgDef",
    "MsgDefError",
    "TypeLibrary",
    "default_library",
    "hybrid_msg_dir",
    "library_from_schemas",
    "load_msg_texts",
    "msg_dependencies",
    "normalize_type",
    "short_type",
    "split_schema",
]

OUR_PACKAGE = "hybrid_msgs"
MSG_DIR_ENV = "HYBRID_SITL_MSG_DIR"
SEPARATOR = "=" * 80
SCHEMA_ENCODING = "ros2msg"

# rosbag2's MSG_FIELD_TYPE_REGEX and PRIMITIVE_TYPES (local_message_definition_source.cpp).
_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_PRIMITIVES = frozenset({
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
    "int32", "uint32", "int64", "uint64", "string", "wstring",
})
_SECTION = re.compile(r"^={80}\n(MSG|IDL): *(\S+)[ \t]*\n", re.MULTILINE)
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*){1,2}$")


class MsgDefError(LookupError):
    """A message type or its definition cannot be found or parsed."""


@dataclass(frozen=True, slots=True)
class MsgDef:
    """What a bag stores about one message type."""

    type_name: str      # 'pkg/msg/Type'
    encoding: str       # 'ros2msg'
    text: str           # full schema text (root definition and all dependencies)
    type_hash: str      # 'RIHS01_<sha256 hex>'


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


def msg_dependencies(text: str, package: str) -> set[str]:
    """Non-primitive field types of a .msg text, as written ('pkg/Type'), rosbag2's way.

    A type without a package (``Header``) belongs to ``package``.
    """
    deps = set()
    for match in _FIELD_TYPE.finditer(text):
        typ = match.group(1)
        if typ in _PRIMITIVES:
            continue
        deps.add(typ if "/" in typ else f"{package}/{typ}")
    return deps


def _repo_msg_dir() -> Path:
    # nodes/hybrid_sitl/io/msgdefs.py -> repository root is three levels above hybrid_sitl
    return Path(__file__).resolve().parents[3] / OUR_PACKAGE / "msg"


def _share_prefixes() -> list[Path]:
    prefixes = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    prefixes.append(Path(sys.prefix))  # the ROS wheels install their share/ into the venv
    return prefixes


def hybrid_msg_dir(override: str | os.PathLike[str] | None = None) -> Path | None:
    """The directory holding our ``*.msg`` files, or None if there is none.

    Order: ``override``; ``$HYBRID_SITL_MSG_DIR``; the repository's ``hybrid_msgs/msg``;
    ``<prefix>/share/hybrid_msgs/msg`` for each ``AMENT_PREFIX_PATH`` prefix. An explicit
    override or environment value is returned even if it holds no .msg file.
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


class TypeLibrary:
    """A typestore plus the .msg text of each type it can embed in a bag.

    ``own_texts`` maps 'pkg/msg/Type' to that type's own .msg text (no dependencies).
    Types missing from it fall back to an installed .msg file, then to rosbags' generated
    text, when the typestore knows them.
    """

    def __init__(self, typestore: Typestore, own_texts: Mapping[str, str] | None = None,
                 use_installed: bool = True) -> None:
        self.typestore = typestore
        self._own = dict(own_texts or {})
        self._use_installed = use_installed
        self._defs: dict[str, MsgDef] = {}

    def knows(self, type_name: str) -> bool:
        """True if ``type_name`` can be serialised with this library."""
        return normalize_type(type_name) in self.typestore.fielddefs

    def own_text(self, type_name: str) -> str:
        """The type's own .msg text, without its dependencies."""
        name = normalize_type(type_name)
        if name in self._own:
            return self._own[name]
        if name not in self.typestore.fielddefs:
            raise MsgDefError(f"unknown message type {name}")
        text = _installed_msg_text(name) if self._use_installed else None
        if text is not None and not self._same_fields(name, text):
            text = None  # an installed .msg of another ROS version: describe what we write
        if text is None:
            full, _ = self.typestore.generate_msgdef(name, ros_version=2)
            text = full.split(SEPARATOR, 1)[0]
        self._own[name] = text
        return text

    def _same_fields(self, name: str, text: str) -> bool:
        try:
            parsed = get_types_from_msg(text, name)[name]
        except (TypesysError, ValueError, KeyError):
            return False
        return [(n, d) for n, d in parsed[1]] == [(n, d) for n, d in
                                                   self.typestore.fielddefs[name][1]]

    def full_text(self, type_name: str) -> str:
        """The rosbag2 ``ros2msg`` schema text of ``type_name`` (see module docstring)."""
        seen: set[str] = set()

        def append(name: str, depth: int) -> str:
            if depth <= 0:
                raise MsgDefError(f"recursion too deep resolving {type_name}")
            text = self.own_text(name)
            out = [text]
            for dep in sorted(msg_dependencies(text, name.split("/")[0])):
                if dep not in seen:
                    seen.add(dep)
                    out.append(f"\n{SEPARATOR}\nMSG: {dep}\n")
                    out.append(append(normalize_type(dep), depth - 1))
            return "".join(out)

        return append(normalize_type(type_name), 50)

    def definition(self, type_name: str) -> MsgDef:
        """Schema text and RIHS01 hash of ``type_name`` (cached)."""
        name = normalize_type(type_name)
        if name not in self._defs:
            if name not in self.typestore.fielddefs:
                raise MsgDefError(f"unknown message type {name}: no .msg found for it")
            self._defs[name] = MsgDef(name, SCHEMA_ENCODING, self.full_text(name),
                                      self.typestore.hash_rihs01(name))
        return self._defs[name]


def _register_texts(typestore: Typestore, texts: Mapping[str, str]) -> None:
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
    _register_texts(store, texts)
    return TypeLibrary(store, texts)


def default_library(msg_dir: str | os.PathLike[str] | None = None) -> TypeLibrary:
    """The Jazzy standard types plus our .msg files from :func:`hybrid_msg_dir` (cached).

    The cache is keyed by the resolved directory, so changing ``$HYBRID_SITL_MSG_DIR`` or
    passing another ``msg_dir`` gives another library.
    """
    found = hybrid_msg_dir(msg_dir)
    return _cached_library(str(found) if found is not None else None)


def split_schema(type_name: str, text: str) -> dict[str, str]:
    """A ``ros2msg`` schema text back into ``{'pkg/msg/Type': own text}``."""
    out: dict[str, str] = {}
    matches = list(_SECTION.finditer(text))
    root_end = matches[0].start() if matches else len(text)
    out[normalize_type(type_name)] = text[:root_end]
    for i, match in enumerate(matches):
        if match.group(1) != "MSG":
            raise MsgDefError(f"{type_name}: IDL definitions are not supported")
        end = matches[i + 1].start() if i + 1 < len(matches) else len(text)
        out[normalize_type(match.group(2))] = text[match.end():end]
    return out


def library_from_schemas(schemas: Iterable[tuple[str, str]]) -> TypeLibrary:
    """A library built only from embedded ``(type name, ros2msg text)`` pairs.

    The typestore starts empty (no Jazzy base), so every type it knows came from the bag.
    """
    texts: dict[str, str] = {}
    for type_name, text in schemas:
        texts.update(split_schema(type_name, text))
    store = Typestore()
    _register_texts(store, texts)
    return TypeLibrary(store, texts, use_installed=False)
