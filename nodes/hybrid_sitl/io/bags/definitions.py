"""What a bag embeds about each message type: the ``ros2msg`` schema text and the RIHS01
type hash (:func:`definition`), and the way back from embedded texts to a library
(:func:`library_from_schemas`), so a bag decodes without our package.

The schema text follows rosbag2's ``LocalMessageDefinitionSource::get_full_text``: the
root type's .msg text as written (comments included), then for every dependency, depth
first, in sorted order of the names as written in the referencing .msg and each type once,
``"\\n"``, a line of 80 ``=``, a line ``MSG: pkg/Type`` and that type's .msg text
(rosbag2 ``docs/message_definition_encoding.md``). A standard type's .msg text is the file
of an installed ROS prefix when one is found (then the text is byte-for-byte what rosbag2
writes), else rosbags' generated text for that type (same fields, no comments); both come
from :class:`hybrid_sitl.messages.TypeLibrary`, the one schema source.
"""

from __future__ import annotations

import re
import weakref
from collections.abc import Iterable
from dataclasses import dataclass

from rosbags.typesys.store import Typestore

from hybrid_sitl.messages import MsgDefError, TypeLibrary, normalize_type, register_texts

__all__ = ["SCHEMA_ENCODING", "SEPARATOR", "MsgDef", "definition", "library_from_schemas",
           "msg_dependencies", "split_schema"]

SEPARATOR = "=" * 80
SCHEMA_ENCODING = "ros2msg"

# rosbag2's MSG_FIELD_TYPE_REGEX and PRIMITIVE_TYPES (local_message_definition_source.cpp).
_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_PRIMITIVES = frozenset({
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
    "int32", "uint32", "int64", "uint64", "string", "wstring",
})
_SECTION = re.compile(r"^={80}\n(MSG|IDL): *(\S+)[ \t]*\n", re.MULTILINE)


@dataclass(frozen=True, slots=True)
class MsgDef:
    """What a bag stores about one message type."""

    type_name: str      # 'pkg/msg/Type'
    encoding: str       # 'ros2msg'
    text: str           # full schema text (root definition and all dependencies)
    type_hash: str      # 'RIHS01_<sha256 hex>'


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


def full_text(library: TypeLibrary, type_name: str) -> str:
    """The rosbag2 ``ros2msg`` schema text of ``type_name`` (see module docstring)."""
    seen: set[str] = set()

    def append(name: str, depth: int) -> str:
        if depth <= 0:
            raise MsgDefError(f"recursion too deep resolving {type_name}")
        text = library.own_text(name)
        out = [text]
        for dep in sorted(msg_dependencies(text, name.split("/")[0])):
            if dep not in seen:
                seen.add(dep)
                out.append(f"\n{SEPARATOR}\nMSG: {dep}\n")
                out.append(append(normalize_type(dep), depth - 1))
        return "".join(out)

    return append(normalize_type(type_name), 50)


_CACHE: weakref.WeakKeyDictionary[TypeLibrary, dict[str, MsgDef]] = weakref.WeakKeyDictionary()


def definition(library: TypeLibrary, type_name: str) -> MsgDef:
    """Schema text and RIHS01 hash of ``type_name`` (cached per library)."""
    name = normalize_type(type_name)
    cache = _CACHE.setdefault(library, {})
    if name not in cache:
        if not library.knows(name):
            raise MsgDefError(f"unknown message type {name}: no .msg found for it")
        cache[name] = MsgDef(name, SCHEMA_ENCODING, full_text(library, name),
                             library.typestore.hash_rihs01(name))
    return cache[name]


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
    register_texts(store, texts)
    return TypeLibrary(store, texts, use_installed=False)
