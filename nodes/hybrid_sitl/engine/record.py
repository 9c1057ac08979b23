"""A recorded message, the common currency of the batch engine, the bag tools and summaries."""

from __future__ import annotations

from typing import Any, NamedTuple


class Record(NamedTuple):
    """One message on one topic, as a core dict (see ``hybrid_sitl.components.base``).

    A named tuple (immutable, typed fields): the batch engine makes a dozen per bus step.
    """

    topic: str
    t_ns: int               # log time = sim time the message was published at [ns]
    msg: dict[str, Any]
