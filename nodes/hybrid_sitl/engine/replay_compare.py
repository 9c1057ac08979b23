"""A replayed component's outputs against the recorded ones: :func:`compare`, the table of
differences (:func:`format_table`) and what makes a regression (:attr:`Comparison.ok`).

- **Events**: messages of the types in :data:`EVENT_KEYS` (``hybrid_msgs/FlightEvent``,
  keyed by ``name``). The n-th occurrence of a name in the recording is matched with its
  n-th occurrence in the replay; time is the header stamp. An event that appears,
  disappears or moves by more than ``tolerance_ns`` is a regression (the replay exits 1,
  as ``diff`` does). A component whose discrete outputs are not FlightEvents (the
  attitude controller's thruster commands) adds its type and key here.
- **Streams**: every other output topic (``/fc/state``, the commands). Messages are paired
  by log time (the step that published them) and order within it; per field (nested
  fields dotted, arrays numbered) the largest absolute difference of numbers, or the count
  of differing values of anything else, where it first happened and both values; messages
  only one side has are counted. Streams are reported, not judged.

ROS-free, on core dicts (:class:`~hybrid_sitl.engine.record.Record`).
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from hybrid_sitl.engine.record import Record
from hybrid_sitl.timebase import NS_PER_S

__all__ = ["EVENT_KEYS", "Comparison", "EventDiff", "FieldDiff", "StreamDiff", "compare",
           "format_table"]

#: Message types whose messages are events, and the key that names an event.
EVENT_KEYS: dict[str, Callable[[Mapping[str, Any]], str]] = {
    "hybrid_msgs/msg/FlightEvent": lambda msg: str(msg["name"]),
}


def _stamp(rec: Record) -> int:
    header = rec.msg.get("header")
    if isinstance(header, Mapping) and isinstance(header.get("stamp"), int):
        return int(header["stamp"])
    return rec.t_ns


@dataclass(frozen=True, slots=True)
class EventDiff:
    """One event in the recording, the replay or both."""

    topic: str
    name: str
    recorded_ns: int | None
    new_ns: int | None
    detail: str = ""

    @property
    def difference_ns(self) -> int | None:
        """new - recorded [ns], None unless both exist."""
        if self.recorded_ns is None or self.new_ns is None:
            return None
        return self.new_ns - self.recorded_ns

    def status(self, tolerance_ns: int) -> str:
        """'same', 'within' (moved no more than the tolerance), 'moved', 'appeared',
        'disappeared'."""
        diff = self.difference_ns
        if diff is None:
            return "appeared" if self.recorded_ns is None else "disappeared"
        if diff == 0:
            return "same"
        return "within" if abs(diff) <= tolerance_ns else "moved"


@dataclass(frozen=True, slots=True)
class FieldDiff:
    """The largest difference of one field of a stream."""

    field: str
    numeric: bool
    largest: float          # max |difference| (numbers) or the count of differing messages
    at_ns: int              # log time where it first reached that
    recorded: Any
    new: Any
    differing: int          # messages in which the field differs


@dataclass(frozen=True, slots=True)
class StreamDiff:
    """A non-event output topic, message by message."""

    topic: str
    recorded: int
    new: int
    compared: int
    fields_total: int
    fields: tuple[FieldDiff, ...]
    only_recorded: tuple[int, ...]     # log times of messages the replay did not publish
    only_new: tuple[int, ...]          # log times of messages the recording does not have

    @property
    def identical(self) -> bool:
        """Same messages at the same times, every field equal."""
        return not (self.fields or self.only_recorded or self.only_new)


@dataclass(frozen=True)
class Comparison:
    """Everything :func:`compare` found."""

    events: tuple[EventDiff, ...]
    streams: tuple[StreamDiff, ...]
    tolerance_ns: int
    event_topics: tuple[str, ...] = field(default=())

    @property
    def failures(self) -> list[EventDiff]:
        """Events that appeared, disappeared or moved by more than the tolerance."""
        return [e for e in self.events
                if e.status(self.tolerance_ns) in ("moved", "appeared", "disappeared")]

    @property
    def ok(self) -> bool:
        """No event failure (streams do not decide)."""
        return not self.failures

    @property
    def identical(self) -> bool:
        """Every event at its time and every stream equal, bit for bit."""
        return all(e.status(0) == "same" for e in self.events) and \
            all(s.identical for s in self.streams)

    def to_dict(self) -> dict[str, Any]:
        """JSON-able form (``--json``); times in seconds."""
        def s(t: int | None) -> float | None:
            return None if t is None else t / NS_PER_S
        return {
            "ok": self.ok, "identical": self.identical,
            "tolerance_s": self.tolerance_ns / NS_PER_S,
            "events": [{"topic": e.topic, "name": e.name, "recorded_s": s(e.recorded_ns),
                        "new_s": s(e.new_ns), "difference_s": s(e.difference_ns),
                        "status": e.status(self.tolerance_ns)} for e in self.events],
            "streams": [{"topic": st.topic, "recorded": st.recorded, "new": st.new,
                         "compared": st.compared, "only_recorded": len(st.only_recorded),
                         "only_new": len(st.only_new),
                         "fields": [{"field": f.field, "largest": f.largest,
                                     "numeric": f.numeric, "at_s": s(f.at_ns),
                                     "recorded": f.recorded, "new": f.new,
                                     "differing": f.differing} for f in st.fields]}
                        for st in self.streams]}


def _events(records: Sequence[Record], topic: str, key: Callable[[Mapping[str, Any]], str]
            ) -> dict[str, list[tuple[int, int, str]]]:
    """name -> [(stamp, position in the stream, detail)] in stream order."""
    out: dict[str, list[tuple[int, int, str]]] = defaultdict(list)
    for i, rec in enumerate(r for r in records if r.topic == topic):
        out[key(rec.msg)].append((_stamp(rec), i, str(rec.msg.get("detail", ""))))
    return out


def _leaves(value: Any, prefix: str = "") -> Iterator[tuple[str, Any]]:
    """(dotted field, value) of every leaf; a list's elements numbered."""
    if isinstance(value, Mapping):
        for k, v in value.items():
            yield from _leaves(v, f"{prefix}{k}.")
    elif isinstance(value, list):
        yield f"{prefix}len", len(value)
        for i, v in enumerate(value):
            yield from _leaves(v, f"{prefix}{i}.")
    else:
        yield prefix[:-1], value


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _same(a: Any, b: Any) -> bool:
    """Bit for bit: floats equal with the same sign (0.0 is not -0.0), NaN is NaN."""
    if isinstance(a, float) and isinstance(b, float):
        if a != a or b != b:
            return a != a and b != b
        return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)
    return type(a) is type(b) and a == b


class _FieldStats:
    __slots__ = ("at_ns", "differing", "largest", "new", "numeric", "recorded")

    def __init__(self) -> None:
        self.numeric, self.largest, self.differing = True, -1.0, 0
        self.at_ns, self.recorded, self.new = 0, None, None

    def add(self, t_ns: int, a: Any, b: Any) -> None:
        self.differing += 1
        if _is_number(a) and _is_number(b) and self.numeric:
            size = abs(b - a) if math.isfinite(a) and math.isfinite(b) else math.inf
            if size > self.largest:
                self.largest, self.at_ns, self.recorded, self.new = size, t_ns, a, b
            return
        if self.numeric:   # first non-numeric difference: count from here
            self.numeric, self.at_ns, self.recorded, self.new = False, t_ns, a, b


def _by_time(records: Sequence[Record], topic: str) -> dict[int, list[dict[str, Any]]]:
    out: dict[int, list[dict[str, Any]]] = defaultdict(list)
    for rec in records:
        if rec.topic == topic:
            out[rec.t_ns].append(rec.msg)
    return out


def _stream(topic: str, recorded: Sequence[Record], new: Sequence[Record]) -> StreamDiff:
    a, b = _by_time(recorded, topic), _by_time(new, topic)
    stats: dict[str, _FieldStats] = {}
    names: dict[str, None] = {}
    only_a: list[int] = []
    only_b: list[int] = []
    compared = 0
    for t_ns in sorted(set(a) | set(b)):
        ma, mb = a.get(t_ns, []), b.get(t_ns, [])
        only_a += [t_ns] * max(0, len(ma) - len(mb))
        only_b += [t_ns] * max(0, len(mb) - len(ma))
        for x, y in zip(ma, mb, strict=False):
            compared += 1
            la, lb = dict(_leaves(x)), dict(_leaves(y))
            for name in [*la, *(k for k in lb if k not in la)]:
                names.setdefault(name)
                va, vb = la.get(name), lb.get(name)
                if not _same(va, vb):
                    stats.setdefault(name, _FieldStats()).add(t_ns, va, vb)
    fields = tuple(FieldDiff(n, s.numeric, s.largest if s.numeric else float(s.differing),
                             s.at_ns, s.recorded, s.new, s.differing)
                   for n, s in ((n, stats[n]) for n in names if n in stats) if s.differing)
    return StreamDiff(topic, sum(map(len, a.values())), sum(map(len, b.values())), compared,
                      len(names), fields, tuple(only_a), tuple(only_b))


def compare(recorded: Sequence[Record], new: Sequence[Record], types: Mapping[str, str],
            tolerance_ns: int) -> Comparison:
    """Compare the outputs (``types``: topic -> message type) of a replay with the
    recording; see the module docstring."""
    events: list[EventDiff] = []
    streams: list[StreamDiff] = []
    event_topics = []
    for topic, typ in types.items():
        key = EVENT_KEYS.get(typ)
        if key is None:
            streams.append(_stream(topic, recorded, new))
            continue
        event_topics.append(topic)
        old_ev, new_ev = _events(recorded, topic, key), _events(new, topic, key)
        found: list[tuple[tuple[int, int, int], EventDiff]] = []
        for name in [*old_ev, *(n for n in new_ev if n not in old_ev)]:
            xs, ys = old_ev.get(name, []), new_ev.get(name, [])
            for i in range(max(len(xs), len(ys))):
                x = xs[i] if i < len(xs) else None
                y = ys[i] if i < len(ys) else None
                first = x or y
                assert first is not None
                # by time, then recorded events in their order before new ones
                order = (min(e[0] for e in (x, y) if e is not None), 0 if x else 1, first[1])
                found.append((order, EventDiff(topic, name, x[0] if x else None,
                                               y[0] if y else None, (y or first)[2])))
        events += [e for _, e in sorted(found, key=lambda item: item[0])]
    return Comparison(tuple(events), tuple(streams), tolerance_ns, tuple(event_topics))


def _s(t_ns: int | None) -> str:
    return "-" if t_ns is None else f"{t_ns / NS_PER_S:.3f}"


def _v(value: Any) -> str:
    return f"{value:.9g}" if isinstance(value, float) else str(value)


def format_table(cmp: Comparison, true_altitude: Callable[[list[float]], list[float]] | None
                 = None) -> str:
    """The table of differences a person reads (see the module docstring); with
    ``true_altitude`` (time [s] -> true height above the pad [m], from the bag's
    /vehicle/odom) each event also shows where the vehicle really was."""
    lines: list[str] = []
    tol = cmp.tolerance_ns
    for topic in cmp.event_topics:
        evs = [e for e in cmp.events if e.topic == topic]
        head = f"{topic:<22} {'recorded [s]':>12} {'new [s]':>10} {'difference [s]':>15}"
        if true_altitude is not None:
            head += f"  {'true altitude [m] recorded / new':>32}"
        lines += ["", head]
        for e in evs:
            status = e.status(tol)
            row = (f"  {e.name:<20} {_s(e.recorded_ns):>12} {_s(e.new_ns):>10} "
                   f"{_s(e.difference_ns):>15}")
            if true_altitude is not None:
                alts = [f"{true_altitude([t / NS_PER_S])[0]:.1f}" if t is not None else "-"
                        for t in (e.recorded_ns, e.new_ns)]
                row += f"  {alts[0]:>21} / {alts[1]:>8}"
            lines.append(f"{row}  {'' if status == 'same' else status.upper()}".rstrip())
        if not evs:
            lines.append("  (no events in either)")
    lines.append("")
    for st in cmp.streams:
        head = (f"{st.topic}: {st.recorded} messages recorded, {st.new} new, "
                f"{st.compared} compared")
        if not (st.recorded or st.new):
            lines.append(f"{st.topic}: no messages in either")
            continue
        if st.identical:
            lines.append(f"{head}: identical ({st.fields_total} fields, bit for bit)")
            continue
        lines.append(f"{head}; {st.fields_total - len(st.fields)} of {st.fields_total} "
                     "fields identical")
        if st.only_recorded:
            lines.append(f"  {len(st.only_recorded)} only in the recording (first at "
                         f"{_s(st.only_recorded[0])} s)")
        if st.only_new:
            lines.append(f"  {len(st.only_new)} only in the replay (first at "
                         f"{_s(st.only_new[0])} s)")
        if st.fields:
            lines.append(f"  {'field':<28} {'largest difference':>20} {'at [s]':>10}  "
                         "recorded -> new")
        for f in st.fields:
            size = _v(f.largest) if f.numeric else f"{f.differing} messages"
            lines.append(f"  {f.field:<28} {size:>20} {_s(f.at_ns):>10}  "
                         f"{_v(f.recorded)} -> {_v(f.new)}")
    fails = cmp.failures
    lines.append("")
    if cmp.identical:
        lines.append("result: identical: every event at its recorded time, every output "
                     "message equal bit for bit")
    elif not fails:
        lines.append(f"result: no event differs by more than the tolerance "
                     f"({tol / NS_PER_S:g} s)")
    else:
        what = "; ".join(f"{e.name} {e.status(tol)}" + (
            f" {e.difference_ns / NS_PER_S:+.3f} s" if e.difference_ns is not None else "")
            for e in fails)
        lines.append(f"result: {len(fails)} event(s) differ by more than the tolerance "
                     f"({tol / NS_PER_S:g} s): {what}")
    return "\n".join(lines).lstrip("\n")
