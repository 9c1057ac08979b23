"""A recorded message, the common currency of the batch engine, the bag tools and summaries;
and the recorder's parameters."""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal, NamedTuple

from hybrid_sitl.engine.conductor import RunParams
from hybrid_sitl.models.errors import require, require_range

ROS_ONLY = frozenset({"use_sim_time", "lockstep_graph"})


class Record(NamedTuple):
    """One message on one topic, as a core dict (see ``hybrid_sitl.components.base``).

    A named tuple (immutable, typed fields): the batch engine makes a dozen per bus step.
    """

    topic: str
    t_ns: int               # log time = sim time the message was published at [ns]
    msg: dict[str, Any]


@dataclass(frozen=True, slots=True)
class RecorderParams:
    """The ``bag_recorder`` node's parameters (both recorders: isolated and in a container)."""

    bag_path: str = ""               # bag directory to create ("": no bag; in a container the
    #                                  run is then kept in memory for its summary only)
    storage: Literal["mcap", "sqlite3"] = "mcap"
    custom_data: str = "{}"          # JSON object of strings for the bag's metadata
    drain_timeout_s: float = 3.0     # [s] wall time to wait for the last step on shutdown

    def __post_init__(self) -> None:
        require_range("drain_timeout_s", self.drain_timeout_s, 0.0, 60.0)
        try:
            data = json.loads(self.custom_data)
        except ValueError:
            data = None
        require(isinstance(data, dict) and all(isinstance(v, str) for v in data.values()),
                "custom_data", self.custom_data, "must be a JSON object of strings")

    @property
    def custom(self) -> dict[str, str]:
        """``custom_data`` as a mapping."""
        return dict(json.loads(self.custom_data))


def recorder_params(mapping: Mapping[str, Any]) -> tuple[RunParams, RecorderParams]:
    """The recorder's run and own parameters from its node parameters (ParameterError)."""
    from hybrid_sitl.params import build

    own = {k: v for k, v in mapping.items() if k not in ROS_ONLY}
    run = build(RunParams, {k: own.pop(k) for k in ("step_s", "seed") if k in own})
    return run, build(RecorderParams, own)
