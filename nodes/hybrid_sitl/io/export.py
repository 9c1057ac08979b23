"""A bag as CSV files, one per topic, for spreadsheets and pandas: :func:`export_csv`.

Columns: ``log_time_ns`` and ``log_time_s`` (the bag's log time: the sim time the message
was published at), then every field flattened with dots (``pose.pose.position.x``), array
elements numbered (``covariance.0`` .. ``covariance.35``; a variable-length sequence gets
as many columns as its longest occurrence, shorter ones leave the rest empty), and every
``builtin_interfaces`` Time or Duration as two columns, nanoseconds and seconds
(``header.stamp_ns``, ``header.stamp_s``). Types come from the definitions embedded in the
bag, so any bag exports, not only ours. A file is named after its topic (``/vehicle/odom``
-> ``vehicle_odom.csv``). Numbers are written in full precision (Python's ``repr``).
"""

from __future__ import annotations

import csv
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hybrid_sitl.io.bags.errors import BagError
from hybrid_sitl.io.bags.metadata import bag_info
from hybrid_sitl.io.bags.reader import bag_library, read_bag
from hybrid_sitl.messages import Field, TypeLibrary
from hybrid_sitl.timebase import ns_to_s

__all__ = ["ExportedTopic", "csv_name", "export_csv", "flatten"]

_MISSING = object()


@dataclass(frozen=True, slots=True)
class ExportedTopic:
    """One CSV written by :func:`export_csv`."""

    topic: str
    path: Path
    rows: int
    columns: int


def csv_name(topic: str) -> str:
    """The file name of a topic's CSV (``/vehicle/odom`` -> ``vehicle_odom.csv``)."""
    return topic.strip("/").replace("/", "_") + ".csv"


def flatten(lib: TypeLibrary, typ: str, msg: Any, lengths: dict[str, int],
            prefix: str = "") -> Iterator[tuple[str, Any]]:
    """(column, value) pairs of a message (``msg`` may be ``_MISSING``: names only, values
    empty); ``lengths`` gives the column count of each variable-length sequence."""
    for f in lib.fields(typ):
        name = prefix + f.name
        value = msg.get(f.name, _MISSING) if isinstance(msg, dict) else _MISSING
        if not f.container:
            yield from _element(lib, f, name, value, lengths)
            continue
        n = f.size if f.container == "array" else lengths.get(name, 0)
        items = value if isinstance(value, list) else []
        for i in range(n):
            yield from _element(lib, f, f"{name}.{i}", items[i] if i < len(items) else _MISSING,
                                lengths)


def _element(lib: TypeLibrary, f: Field, name: str, value: Any,
             lengths: dict[str, int]) -> Iterator[tuple[str, Any]]:
    if f.is_time:
        yield f"{name}_ns", "" if value is _MISSING else value
        yield f"{name}_s", "" if value is _MISSING else ns_to_s(value)
    elif f.is_message:
        yield from flatten(lib, f.element, value, lengths, name + ".")
    else:
        yield name, "" if value is _MISSING else value


def _sequence_lengths(lib: TypeLibrary, typ: str, msg: dict[str, Any], out: dict[str, int],
                      prefix: str = "") -> None:
    for f in lib.fields(typ):
        name, value = prefix + f.name, msg.get(f.name)
        if f.container == "sequence" and isinstance(value, list):
            out[name] = max(out.get(name, 0), len(value))
        if f.is_message:
            items = ([] if value is None else value) if f.container else [value]
            for i, item in enumerate(items):
                if isinstance(item, dict):
                    sub = f"{name}.{i}." if f.container else f"{name}."
                    _sequence_lengths(lib, f.element, item, out, sub)


def _has_sequence(lib: TypeLibrary, typ: str) -> bool:
    return any(f.container == "sequence" or (f.is_message and _has_sequence(lib, f.element))
               for f in lib.fields(typ))


def export_csv(bag: str | Path, out_dir: str | Path,
               topics: Iterable[str] | None = None) -> list[ExportedTopic]:
    """Write one CSV per topic of ``bag`` (default every topic) into ``out_dir``."""
    bag, out = Path(bag), Path(out_dir)
    info = bag_info(bag)
    wanted = list(topics) if topics is not None else [t.name for t in info.topics]
    types = {name: info.topic(name).type for name in wanted}
    lib = bag_library(bag)
    for typ in set(types.values()):
        if not lib.knows(typ):
            raise BagError(f"{bag}: no embedded definition of {typ}")
    lengths: dict[str, dict[str, int]] = {t: {} for t in wanted}
    varying = [t for t in wanted if _has_sequence(lib, types[t])]
    if varying:
        for rec in read_bag(bag, varying):
            _sequence_lengths(lib, types[rec.topic], rec.msg, lengths[rec.topic])
    out.mkdir(parents=True, exist_ok=True)
    files, writers, rows = {}, {}, dict.fromkeys(wanted, 0)
    try:
        for name in wanted:
            files[name] = open(out / csv_name(name), "w", newline="")  # noqa: SIM115
            writers[name] = csv.writer(files[name])
            header = [c for c, _ in flatten(lib, types[name], _MISSING, lengths[name])]
            writers[name].writerow(["log_time_ns", "log_time_s", *header])
        for rec in read_bag(bag, wanted):
            values = [v for _, v in flatten(lib, types[rec.topic], rec.msg, lengths[rec.topic])]
            writers[rec.topic].writerow([rec.t_ns, ns_to_s(rec.t_ns), *values])
            rows[rec.topic] += 1
    finally:
        for fh in files.values():
            fh.close()
    return [ExportedTopic(name, out / csv_name(name), rows[name],
                          2 + sum(1 for _ in flatten(lib, types[name], _MISSING, lengths[name])))
            for name in wanted]
