"""A recorded message, the common currency of the batch engine, the bag tools and summaries."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True, slots=True)
class Record:
    """One message on one topic, as a core dict (see ``hybrid_sitl.components.base``)."""

    topic: str
    t_ns: int               # log time = sim time the message was published at
    msg: dict[str, Any]
