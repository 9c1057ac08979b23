"""Run summaries: pure functions of the recorded message stream (graph and batch alike).

Each area module (``propulsion``, ``vehicle``, ``flight``) has
``summarize(records, by_topic=None) -> dict``; :func:`summarize` groups the records by topic
once (:func:`group_by_topic`, handed to every area as ``by_topic``) and merges the areas'
figures with the run's own. Because the summary is computed from the recorded messages
only, the graph and the batch engine give the same summary whenever they record the same
messages.
"""

from __future__ import annotations

import importlib
import math
from collections import defaultdict
from collections.abc import Iterator, Mapping, Sequence
from operator import attrgetter, itemgetter
from typing import Any

from hybrid_sitl.engine.record import Record
from hybrid_sitl.timebase import ns_to_s

AREAS = ("propulsion", "vehicle", "flight", "acs")
# Figures that describe how a run was executed rather than what happened in it.
RUN_ONLY_KEYS = frozenset({"engine", "wall_time_s", "real_time_factor", "bag", "report",
                           "late_messages"})


def group_by_topic(records: Sequence[Record]) -> dict[str, list[Record]]:
    """The records of each topic, in recorded order (one pass over the records)."""
    groups: defaultdict[str, list[Record]] = defaultdict(list)
    for r in records:
        groups[r.topic].append(r)
    return dict(groups)


def topic_records(records: Sequence[Record], by_topic: Mapping[str, Sequence[Record]] | None,
                  topic: str) -> Sequence[Record]:
    """The records of ``topic``: from ``by_topic`` when given, else filtered from all."""
    if by_topic is not None:
        return by_topic.get(topic, ())
    return [r for r in records if r.topic == topic]


def messages(records: Sequence[Record]) -> list[dict[str, Any]]:
    """The message of every record."""
    return list(map(attrgetter("msg"), records))


def times_s(records: Sequence[Record]) -> list[float]:
    """The log time [s] (``ns_to_s`` of ``t_ns``) of every record."""
    return list(map(ns_to_s, map(attrgetter("t_ns"), records)))


def _path(msgs: Sequence[Mapping[str, Any]], keys: tuple[str, ...]) -> Iterator[Any]:
    values: Iterator[Any] = iter(msgs)
    for key in keys:
        values = map(itemgetter(key), values)
    return values


def column(msgs: Sequence[Mapping[str, Any]], *keys: str) -> list[Any]:
    """``msg[keys[0]][keys[1]]...`` of every message, as it is (map and itemgetter: the
    loops over long runs stay in C)."""
    return list(_path(msgs, keys))


def float_column(msgs: Sequence[Mapping[str, Any]], *keys: str) -> list[float]:
    """:func:`column` with every value as ``float``."""
    return list(map(float, _path(msgs, keys)))


def summarize(records: Sequence[Record], **run: Any) -> dict[str, Any]:
    """The summary dict of a run: ``run`` figures first, then every area's figures."""
    out: dict[str, Any] = dict(run)
    by_topic = group_by_topic(records)
    topics = set(by_topic)
    for area in AREAS:
        try:
            module = importlib.import_module(f"hybrid_sitl.summary.{area}")
        except ModuleNotFoundError as exc:
            if exc.name != f"hybrid_sitl.summary.{area}":
                raise
            continue
        if getattr(module, "REQUIRES", None) and not (set(module.REQUIRES) & topics):
            continue
        out.update(module.summarize(records, by_topic))
    out.setdefault("events", [])
    return json_safe(out)


def json_safe(value: Any) -> Any:
    """``value`` with every NaN or infinite float (a figure that does not exist in this run)
    as None, through dicts, lists and tuples (as lists), so that its JSON is valid."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


def physical(summary: dict[str, Any]) -> dict[str, Any]:
    """The summary without the execution figures (what must agree between engines)."""
    return {k: v for k, v in summary.items() if k not in RUN_ONLY_KEYS}
