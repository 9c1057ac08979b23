"""Run summaries: pure functions of the recorded message stream (graph and batch alike).

Each area module (``propulsion``, ``vehicle``, ``flight``) has ``summarize(records) -> dict``;
:func:`summarize` merges them with the run's own figures. Because the summary is computed
from the recorded messages only, the graph and the batch engine give the same summary
whenever they record the same messages.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Sequence
from typing import Any

from hybrid_sitl.engine.record import Record

AREAS = ("propulsion", "vehicle", "flight")
# Figures that describe how a run was executed rather than what happened in it.
RUN_ONLY_KEYS = frozenset({"engine", "wall_time_s", "real_time_factor", "bag", "report"})


def summarize(records: Sequence[Record], **run: Any) -> dict[str, Any]:
    """The summary dict of a run: ``run`` figures first, then every area's figures."""
    out: dict[str, Any] = dict(run)
    topics = {r.topic for r in records}
    for area in AREAS:
        try:
            module = importlib.import_module(f"hybrid_sitl.summary.{area}")
        except ModuleNotFoundError as exc:
            if exc.name != f"hybrid_sitl.summary.{area}":
                raise
            continue
        if getattr(module, "REQUIRES", None) and not (set(module.REQUIRES) & topics):
            continue
        out.update(module.summarize(records))
    out.setdefault("events", [])
    return _no_nan(out)


def _no_nan(value: Any) -> Any:
    """NaN (a figure that does not exist in this run) as None, so the JSON is valid."""
    if isinstance(value, float) and math.isnan(value):
        return None
    if isinstance(value, dict):
        return {k: _no_nan(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_no_nan(v) for v in value]
    return value


def physical(summary: dict[str, Any]) -> dict[str, Any]:
    """The summary without the execution figures (what must agree between engines)."""
    return {k: v for k, v in summary.items() if k not in RUN_ONLY_KEYS}
