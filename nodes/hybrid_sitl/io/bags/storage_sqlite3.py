"""sqlite3 storage (``<bag>_0.db3``): rosbag2's database layout, schema version 4.

Tables as rosbag2 Jazzy's ``SqliteStorage::initialize`` creates them (``schema``,
``metadata``, ``topics``, ``message_definitions``, ``messages`` with its timestamp index).
Rows are buffered and committed together by :meth:`SqliteSink.flush`, which the writer
calls at the latest every ``chunk_interval_s`` of wall time: committed rows survive a
killed recorder (rollback journal on disk; ``synchronous=OFF``, so not a power cut). The
``metadata`` table holds the metadata YAML from the start (custom data included) and the
final one after :meth:`SqliteSink.close`, as rosbag2 stores it.
"""

from __future__ import annotations

import sqlite3
import time
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from hybrid_sitl.io.bags.errors import BagError

__all__ = ["DB_SCHEMA_VERSION", "SqliteSink", "definitions", "iter_messages", "stored_metadata"]

DB_SCHEMA_VERSION = 4
_TABLES = (
    "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL)",
    "CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, "
    "metadata TEXT NOT NULL)",
    "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
    "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL, "
    "type_description_hash TEXT NOT NULL)",
    "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL, "
    "encoding TEXT NOT NULL, encoded_message_definition TEXT NOT NULL, "
    "type_description_hash TEXT NOT NULL)",
    "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
    "timestamp INTEGER NOT NULL, data BLOB NOT NULL)",
    "CREATE INDEX timestamp_idx ON messages (timestamp ASC)",
)
_MAX_ROWS = 20_000   # rows held before they are inserted (and committed) anyway


class SqliteSink:
    """A rosbag2 sqlite3 database being written. Not thread-safe by itself: the writer
    serialises every call with its lock (the connection may be used from any thread)."""

    def __init__(self, file_path: Path, ros_distro: str, bag_version: int,
                 metadata_yaml: str) -> None:
        if file_path.exists():
            raise BagError(f"{file_path}: already exists")
        self._conn = sqlite3.connect(file_path, check_same_thread=False)
        self._conn.execute("PRAGMA synchronous=OFF")
        for statement in _TABLES:
            self._conn.execute(statement)
        self._conn.execute("INSERT INTO schema(schema_version, ros_distro) VALUES(?, ?)",
                           (DB_SCHEMA_VERSION, ros_distro))
        self._version = bag_version
        self._conn.execute("INSERT INTO metadata(metadata_version, metadata) VALUES(?, ?)",
                           (bag_version, metadata_yaml))
        self._conn.commit()
        self._types: set[str] = set()
        self._rows: list[tuple[int, int, bytes]] = []
        #: rows are waiting for the next commit
        self.pending = False
        #: monotonic time of the last commit
        self.flushed_at = time.monotonic()

    def topic(self, name: str, type_name: str, qos_yaml: str, type_hash: str,
              encoding: str, text: str) -> int:
        """Add a topic (and its type's definition, once); returns the topic id."""
        cur = self._conn.execute(
            "INSERT INTO topics(name, type, serialization_format, offered_qos_profiles, "
            "type_description_hash) VALUES(?, ?, 'cdr', ?, ?)",
            (name, type_name, qos_yaml, type_hash))
        if type_name not in self._types:
            self._types.add(type_name)
            self._conn.execute(
                "INSERT INTO message_definitions(topic_type, encoding, "
                "encoded_message_definition, type_description_hash) VALUES(?, ?, ?, ?)",
                (type_name, encoding, text, type_hash))
        self._conn.commit()
        return int(cur.lastrowid or 0)

    def message(self, topic_id: int, t_ns: int, data: bytes) -> None:
        """Queue one message row."""
        self._rows.append((topic_id, t_ns, data))
        self.pending = True
        if len(self._rows) >= _MAX_ROWS:
            self.flush()

    def flush(self) -> None:
        """Insert the queued rows and commit."""
        if self._rows:
            self._conn.executemany(
                "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)", self._rows)
            self._rows = []
        self._conn.commit()
        self.pending, self.flushed_at = False, time.monotonic()

    def close(self, metadata_yaml: str) -> None:
        """Commit everything, store the final metadata and close the database."""
        try:
            self.flush()
            self._conn.execute("DELETE FROM metadata")
            self._conn.execute("INSERT INTO metadata(metadata_version, metadata) VALUES(?, ?)",
                               (self._version, metadata_yaml))
            self._conn.commit()
        finally:
            self._conn.close()


def _connect(file: Path) -> sqlite3.Connection:
    try:
        return sqlite3.connect(f"file:{file}?mode=ro", uri=True)
    except sqlite3.Error as exc:
        raise BagError(f"{file}: cannot open the database ({exc})") from None


def _query(file: Path, sql: str, args: Iterable[Any] = ()) -> list[tuple[Any, ...]]:
    conn = _connect(file)
    try:
        return conn.execute(sql, tuple(args)).fetchall()
    except sqlite3.DatabaseError as exc:
        raise BagError(f"{file}: not a rosbag2 sqlite3 database ({exc})") from None
    finally:
        conn.close()


def definitions(file: Path) -> dict[str, str]:
    """``{type: ros2msg text}`` of every type stored in the database."""
    rows = _query(file, "SELECT topic_type, encoded_message_definition FROM message_definitions")
    return {str(t): str(text) for t, text in rows}


def stored_metadata(file: Path) -> str:
    """The metadata YAML stored in the database ('' if there is none)."""
    rows = _query(file, "SELECT metadata FROM metadata ORDER BY id DESC LIMIT 1")
    return str(rows[0][0]) if rows else ""


def iter_messages(file: Path, topics: Iterable[str] | None = None
                  ) -> Iterator[tuple[str, str, int, bytes]]:
    """(topic, type, timestamp, data) of every message in timestamp order (insertion order
    among equal times)."""
    sql = ("SELECT t.name, t.type, m.timestamp, m.data FROM messages m "
           "JOIN topics t ON m.topic_id = t.id")
    names = list(topics) if topics is not None else None
    if names is not None:
        sql += f" WHERE t.name IN ({', '.join('?' * len(names))})"
    conn = _connect(file)
    try:
        for name, typ, t_ns, data in conn.execute(sql + " ORDER BY m.timestamp, m.id",
                                                  tuple(names or ())):
            yield str(name), str(typ), int(t_ns), bytes(data)
    except sqlite3.DatabaseError as exc:
        raise BagError(f"{file}: not a rosbag2 sqlite3 database ({exc})") from None
    finally:
        conn.close()
