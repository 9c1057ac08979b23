"""Write a rosbag2 bag: :class:`BagWriter`, and :func:`finalise_on_signals` for recorders.

Message time is sim time: ``log_time = publish_time = t_ns`` of the message. The writer
is thread-safe (one lock) and safe to close from a signal handler or a shutdown hook:

- a background thread closes the open MCAP chunk (or commits the sqlite3 rows) when its
  oldest message is ``chunk_interval_s`` of wall time old, so after SIGKILL
  ``hybrid-sitl bag recover`` keeps everything written up to about that long before;
- :meth:`BagWriter.close` called while the same thread is inside a write (a signal handler
  that interrupted it) does not re-enter the storage: the write finishes, then closes the
  bag; :meth:`BagWriter.raise_when_safe` likewise raises a handler's exception only once
  the write in progress is complete. :func:`finalise_on_signals` installs SIGINT/SIGTERM
  handlers that close the bag this way and raise KeyboardInterrupt / SystemExit(128 + N)
  only once the bag is finalised. A handler that raises in the middle of a write (Python's
  default SIGINT handler does) can leave the open MCAP chunk half-written: recorders
  should use one of these.
"""

from __future__ import annotations

import operator
import signal
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import FrameType, TracebackType
from typing import Any, Literal, Self

from hybrid_sitl import topics
from hybrid_sitl.io import cdr
from hybrid_sitl.io.bags.definitions import definition
from hybrid_sitl.io.bags.errors import BagError
from hybrid_sitl.io.bags.metadata import (
    BAG_VERSION,
    ROS_DISTRO,
    STORAGES,
    QosProfile,
    TopicInfo,
    dump_yaml,
    metadata_dict,
    storage_file_name,
    write_metadata,
)
from hybrid_sitl.io.bags.storage_mcap import McapSink
from hybrid_sitl.io.bags.storage_sqlite3 import SqliteSink
from hybrid_sitl.messages import TypeLibrary, default_library
from hybrid_sitl.models.errors import require, require_positive

__all__ = ["BagWriter", "finalise_on_signals", "qos_yaml"]

Storage = Literal["mcap", "sqlite3"]


def contract_qos(topic: str) -> QosProfile:
    """The QoS our nodes offer on ``topic`` (``hybrid_sitl.topics.QOS_DEPTH``: reliable,
    volatile, keep last N by the topic's lockstep kind); rosbag2's default for others."""
    entry = topics.TOPICS.get(topic)
    return QosProfile(depth=topics.QOS_DEPTH[entry.kind]) if entry else QosProfile()


def qos_yaml(profiles: Iterable[QosProfile]) -> str:
    """The YAML text rosbag2 stores as a topic's ``offered_qos_profiles``."""
    return dump_yaml([p.to_dict() for p in profiles]).strip()


@dataclass(slots=True)
class _Topic:
    name: str
    type: str
    type_hash: str
    qos: QosProfile
    channel: int
    encode: Callable[[Mapping[str, Any]], bytes]
    count: int = 0


class BagWriter:
    """Write a rosbag2 bag. Use as a context manager; :meth:`close` finalises the bag.

    ``topics`` maps topic names to 'pkg/msg/Type'; :meth:`add_topic` adds more later.
    ``library`` (default :func:`hybrid_sitl.messages.default_library`) supplies the
    definitions; ``qos`` overrides the offered QoS per topic (default reliable, keep last
    10, volatile); ``custom_data`` goes into ``metadata.yaml`` (rosbag2's ``custom_data``)
    and, for MCAP, into a metadata record at the start of the file. An exception inside
    the ``with`` block (KeyboardInterrupt too) still finalises the bag.
    """

    def __init__(self, path: str | Path, storage: Storage = "mcap",
                 topics: Mapping[str, str] | None = None, *,
                 library: TypeLibrary | None = None,
                 qos: Mapping[str, QosProfile] | None = None,
                 chunk_size_bytes: int = 1 << 20, chunk_interval_s: float = 1.0,
                 custom_data: Mapping[str, str] | None = None) -> None:
        require(storage in STORAGES, "storage", storage, "must be 'mcap' or 'sqlite3'")
        require_positive("chunk_size_bytes", chunk_size_bytes)
        require_positive("chunk_interval_s", chunk_interval_s)
        self.path = Path(path)
        if self.path.exists():
            raise BagError(f"{self.path}: already exists; choose a new bag path")
        self.storage = storage
        self.library = library if library is not None else default_library()
        self.custom_data = {str(k): str(v) for k, v in (custom_data or {}).items()}
        self.file_name = storage_file_name(self.path, storage)
        self._qos = dict(qos or {})
        self._topics: dict[str, _Topic] = {}
        self._start_ns: int | None = None
        self._end_ns = 0
        self._closed = False
        self._lock = threading.RLock()
        self._busy = False            # this writer's storage call is in progress
        self._close_pending = False   # close() came from inside a write (signal handler)
        self._raise_after: BaseException | None = None
        self.path.mkdir(parents=True)
        file = self.path / self.file_name
        self._sink: McapSink | SqliteSink
        if storage == "mcap":
            self._sink = McapSink(file, chunk_size_bytes, custom_data=self.custom_data)
        else:
            self._sink = SqliteSink(file, ROS_DISTRO, BAG_VERSION, self._metadata_yaml())
        try:
            for name, type_name in (topics or {}).items():
                self.add_topic(name, type_name)
        except BaseException:
            self._closed = True
            self._sink.close(self._metadata_yaml())
            raise
        self._interval_s = chunk_interval_s
        self._stop = threading.Event()
        threading.Thread(target=self._flush_loop, name=f"bag flush {self.path.name}",
                         daemon=True).start()

    # ---- topics ---------------------------------------------------------------------------
    def add_topic(self, name: str, type_name: str, qos: QosProfile | None = None) -> None:
        """Declare a topic (once) so messages can be written to it."""
        with self._storage_call():
            if name in self._topics:
                if self._topics[name].type != type_name:
                    raise BagError(f"{self.path}: topic {name} already has type "
                                   f"{self._topics[name].type}, not {type_name}")
                return
            mdef = definition(self.library, type_name)
            profile = qos or self._qos.get(name) or contract_qos(name)
            if isinstance(self._sink, McapSink):
                channel = self._sink.channel(name, self._sink.schema(mdef.type_name, mdef.text), {
                    "offered_qos_profiles": qos_yaml([profile]),
                    "topic_type_hash": mdef.type_hash})
            else:
                channel = self._sink.topic(name, mdef.type_name, qos_yaml([profile]),
                                           mdef.type_hash, mdef.encoding, mdef.text)
            self._topics[name] = _Topic(name, mdef.type_name, mdef.type_hash, profile, channel,
                                        cdr.encoder(mdef.type_name, self.library))

    @property
    def topics(self) -> dict[str, str]:
        """Declared topics and their types."""
        return {n: t.type for n, t in self._topics.items()}

    @property
    def counts(self) -> dict[str, int]:
        """Messages written so far, per topic."""
        return {n: t.count for n, t in self._topics.items()}

    @property
    def closed(self) -> bool:
        """True once the bag is finalised."""
        return self._closed

    def set_custom_data(self, key: str, value: str) -> None:
        """Add one ``custom_data`` entry to the final metadata."""
        with self._lock:
            self.custom_data[str(key)] = str(value)

    # ---- writing --------------------------------------------------------------------------
    def write(self, topic: str, t_ns: int, data: bytes | memoryview) -> None:
        """Store CDR bytes (with encapsulation header) of ``topic`` stamped ``t_ns``."""
        state = self._topics.get(topic)
        if state is None:
            raise BagError(f"{self.path}: topic {topic} was not declared (add_topic)")
        self._store(state, t_ns, bytes(data))

    def write_msg(self, topic: str, t_ns: int, msg: Mapping[str, Any]) -> None:
        """Serialise a core dict of ``topic``'s type (:mod:`hybrid_sitl.io.cdr`) and store
        it."""
        state = self._topics.get(topic)
        if state is None:
            raise BagError(f"{self.path}: topic {topic} was not declared (add_topic)")
        try:
            data = state.encode(msg)
        except cdr.CdrError as exc:
            raise BagError(f"{self.path}: {topic}: {exc}") from None
        self._store(state, t_ns, data)

    def _store(self, state: _Topic, t_ns: int, data: bytes) -> None:
        try:
            t_ns = operator.index(t_ns)
        except TypeError:
            raise BagError(f"{self.path}: {state.name}: time must be integer ns, got "
                           f"{t_ns!r}") from None
        if t_ns < 0:
            raise BagError(f"{self.path}: {state.name}: negative time {t_ns} ns")
        with self._lock:
            try:
                self._busy = True
                if self._closed:
                    raise BagError(f"{self.path}: bag is closed")
                self._sink.message(state.channel, t_ns, data)
                state.count += 1
                if self._start_ns is None or t_ns < self._start_ns:
                    self._start_ns = t_ns
                if t_ns > self._end_ns:
                    self._end_ns = t_ns
            finally:
                pending = self._leave()
        if pending is not None:
            raise pending

    def _leave(self) -> BaseException | None:
        """End a storage call (lock held): a close() or exception a signal handler asked
        for while it ran happens now; returns the exception to raise once unlocked."""
        self._busy = False
        if self._close_pending:
            self._close()
        exc, self._raise_after = self._raise_after, None
        return exc

    @contextmanager
    def _storage_call(self) -> Iterator[None]:
        """The lock, with this writer marked busy (for calls off the per-message path)."""
        with self._lock:
            try:
                self._busy = True
                yield
            finally:
                pending = self._leave()
        if pending is not None:
            raise pending

    # ---- flushing and closing -------------------------------------------------------------
    def _flush_loop(self) -> None:
        while not self._stop.wait(self._interval_s / 4):
            with self._storage_call():
                if self._closed:
                    return
                due = time.monotonic() - self._sink.flushed_at >= 0.75 * self._interval_s
                if self._sink.pending and due:
                    self._sink.flush()

    def flush(self) -> None:
        """Make everything written so far survive a kill: close the MCAP chunk and push it
        to the file, or commit the sqlite3 rows."""
        with self._storage_call():
            if not self._closed:
                self._sink.flush()

    def close(self) -> bool:
        """Finish the storage file and write ``metadata.yaml``. Idempotent. Returns False
        when the call interrupted this thread's own write (a signal handler): the bag is
        then finalised as soon as that write returns."""
        with self._lock:
            if self._busy:
                self._close_pending = True
                return False
            self._close()
            return True

    def raise_when_safe(self, exc: BaseException) -> None:
        """Raise ``exc`` at once, or, when called from inside this thread's own storage call
        (a signal handler that interrupted a write), as soon as that call has finished, so
        the storage is never left half-written. For signal handlers of recorders."""
        with self._lock:
            if self._busy:
                self._raise_after = exc
                return
        raise exc

    def close_then_raise(self, exc: BaseException) -> None:
        """Close the bag, then raise ``exc`` (both deferred to the end of a write this call
        interrupted: see :meth:`raise_when_safe`)."""
        self.close()
        self.raise_when_safe(exc)

    def _metadata(self) -> dict[str, Any]:
        topics = [TopicInfo(t.name, t.type, t.count, "cdr", t.type_hash, (t.qos.to_dict(),))
                  for t in self._topics.values()]
        return metadata_dict(self.storage, self.file_name, topics, self._start_ns or 0,
                             self._end_ns, self.custom_data)

    def _metadata_yaml(self, meta: Mapping[str, Any] | None = None) -> str:
        meta = meta if meta is not None else self._metadata()
        return dump_yaml(dict(meta["rosbag2_bagfile_information"])).strip()

    def _close(self) -> None:
        if self._closed:
            return
        self._closed, self._close_pending = True, False
        self._stop.set()
        meta = self._metadata()
        self._sink.close(self._metadata_yaml(meta))
        write_metadata(self.path, meta)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()


def finalise_on_signals(writer: BagWriter,
                        signals: Iterable[int] = (signal.SIGINT, signal.SIGTERM)) -> None:
    """Install handlers (main thread only) that finalise ``writer`` on each signal, then
    end the program: KeyboardInterrupt for SIGINT (Python then exits as killed by SIGINT),
    SystemExit(128 + N) for the others, raised only after the bag is complete, never from
    the middle of a write."""
    def handler(signum: int, frame: FrameType | None) -> None:
        exc: BaseException = KeyboardInterrupt() if signum == signal.SIGINT \
            else SystemExit(128 + signum)
        writer.close_then_raise(exc)

    for sig in signals:
        signal.signal(sig, handler)
