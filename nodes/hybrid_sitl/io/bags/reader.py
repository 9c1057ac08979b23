"""Read a rosbag2 bag, either storage: raw CDR records (:func:`read_raw`) or decoded core
dicts (:func:`read_bag`, with the definitions embedded in the bag, never our .msg files),
and check the lockstep's per-step guarantee on them (:func:`per_step_problems`)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any, NamedTuple

from hybrid_sitl.engine.record import Record
from hybrid_sitl.io import cdr
from hybrid_sitl.io.bags import storage_mcap, storage_sqlite3
from hybrid_sitl.io.bags.definitions import library_from_schemas
from hybrid_sitl.io.bags.errors import BagError
from hybrid_sitl.io.bags.metadata import bag_info, storage_files
from hybrid_sitl.messages import MsgDefError, TypeLibrary
from hybrid_sitl.models.errors import require_positive

__all__ = ["RawRecord", "bag_definitions", "bag_library", "per_step_problems", "read_bag",
           "read_raw"]


class RawRecord(NamedTuple):
    """One stored message, still serialised."""

    topic: str
    type: str
    t_ns: int
    data: bytes


def bag_definitions(path: str | Path) -> dict[str, str]:
    """``{type: embedded ros2msg text}`` of every type stored in the bag."""
    storage, files = storage_files(Path(path))
    if storage == "sqlite3":
        return storage_sqlite3.definitions(files[0])
    out: dict[str, str] = {}
    for file in files:
        out.update(storage_mcap.schemas(file))
    return out


def bag_library(path: str | Path) -> TypeLibrary:
    """A type library built only from the definitions embedded in the bag."""
    try:
        return library_from_schemas(bag_definitions(path).items())
    except MsgDefError as exc:
        raise BagError(f"{path}: embedded message definitions: {exc}") from None


def _check_topics(bag: Path, topics: Iterable[str] | None) -> list[str] | None:
    if topics is None:
        return None
    wanted = list(topics)
    if bag.is_dir():
        known = {t.name for t in bag_info(bag).topics}
        missing = [t for t in wanted if t not in known]
        if missing:
            raise BagError(f"{bag}: no topic {', '.join(missing)} in the bag (topics: "
                           f"{', '.join(sorted(known)) or 'none'})")
    return wanted


def read_raw(path: str | Path, topics: Iterable[str] | None = None) -> Iterator[RawRecord]:
    """Every stored message of ``topics`` (default all; a topic the bag lacks is a
    BagError) in log-time order, MCAP chunk CRCs checked."""
    bag = Path(path)
    storage, files = storage_files(bag)
    wanted = _check_topics(bag, topics)
    read = storage_mcap.iter_messages if storage == "mcap" else storage_sqlite3.iter_messages
    for file in files:
        for topic, typ, t_ns, data in read(file, wanted):
            yield RawRecord(topic, typ, t_ns, data)


def read_bag(path: str | Path, topics: Iterable[str] | None = None) -> Iterator[Record]:
    """Every message as a :class:`~hybrid_sitl.engine.record.Record` with a core dict,
    decoded with the definitions embedded in the bag."""
    library = bag_library(path)
    decoders: dict[str, Callable[[Any], dict[str, Any]]] = {}
    for raw in read_raw(path, topics):
        decode = decoders.get(raw.type)
        if decode is None:
            try:
                decode = decoders[raw.type] = cdr.decoder(raw.type, library)
            except cdr.CdrError as exc:
                raise BagError(f"{path}: {raw.topic}: {exc}") from None
        try:
            msg = decode(raw.data)
        except cdr.CdrError as exc:
            raise BagError(f"{path}: {raw.topic} at {raw.t_ns} ns: {exc}") from None
        yield Record(raw.topic, raw.t_ns, msg)


def per_step_problems(records: Iterable[Record | RawRecord], topics: Iterable[str],
                      step_ns: int, n_steps: int | None = None) -> list[str]:
    """What breaks the lockstep guarantee "a per-step topic holds exactly one message per
    step" (``hybrid_sitl.topics.PER_STEP``): for each of ``topics``, messages off the step
    grid, steps with more than one message, and steps without one, for k = 0 ..
    ``n_steps`` - 1 (default: up to the last step any of the topics reached)."""
    require_positive("step_ns", step_ns)
    wanted = list(topics)
    seen: dict[str, Counter[int]] = {t: Counter() for t in wanted}
    off_grid: Counter[str] = Counter()
    for rec in records:
        if rec.topic in seen:
            if rec.t_ns % step_ns:
                off_grid[rec.topic] += 1
            else:
                seen[rec.topic][rec.t_ns // step_ns] += 1
    if n_steps is None:
        n_steps = 1 + max((max(c) for c in seen.values() if c), default=-1)
    problems = []
    for topic in wanted:
        counts = seen[topic]
        if off_grid[topic]:
            problems.append(f"{topic}: {off_grid[topic]} messages off the {step_ns} ns grid")
        doubled = sorted(k for k, n in counts.items() if n > 1)
        missing = [k for k in range(n_steps) if k not in counts]
        extra = sorted(k for k in counts if k >= n_steps)
        for what, ks in (("more than one message", doubled), ("no message", missing),
                         ("message after the last step", extra)):
            if ks:
                shown = ", ".join(map(str, ks[:10])) + (", ..." if len(ks) > 10 else "")
                problems.append(f"{topic}: {len(ks)} steps with {what} (k = {shown})")
    return problems
