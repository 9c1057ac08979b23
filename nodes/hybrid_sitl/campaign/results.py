"""A campaign's results: the run log (one JSON line per finished run, appended as runs
finish, so an interrupted campaign keeps them), the table written from it
(``results.csv``, and ``results.parquet`` when pyarrow is importable), and the statistics
the report shows.

Columns: ``run``, ``seed``, ``status``, ``error``, the sampled inputs (dotted paths and
``wind.*``), the summary figures (``apogee_m``, ``max_q_pa``, ``touchdown_distance_m``,
``touchdown_east_m``, ``touchdown_north_m``, ``events``, ``fc_apogee_estimate_m``, ...) and
``wall_s``; one row per run, in run order. A figure a run does not have is empty.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

__all__ = ["append_row", "open_log", "columns", "ellipse_axes", "numeric", "read_rows", "spearman",
           "statistics", "write_tables"]

FIRST = ("run", "seed", "status", "error")
LAST = ("wall_s",)
PERCENTILES = (5.0, 50.0, 95.0)


def open_log(path: Path) -> Any:
    """The run log opened for appending; a last line cut short by an interruption is ended
    first, so the next row starts on a line of its own."""
    if path.exists() and path.stat().st_size:
        with path.open("rb") as f:
            f.seek(-1, 2)
            cut = f.read(1) != b"\n"
        if cut:
            with path.open("a") as f:
                f.write("\n")
    return path.open("a")


def append_row(handle: Any, row: Mapping[str, Any]) -> None:
    """One run as one JSON line, flushed to disk at once."""
    handle.write(json.dumps(row, allow_nan=False, default=float) + "\n")
    handle.flush()


def read_rows(path: Path) -> dict[int, dict[str, Any]]:
    """The run log's rows by run (a line cut short by an interruption is skipped; a run
    logged twice keeps its last row)."""
    rows: dict[int, dict[str, Any]] = {}
    if not path.exists():
        return rows
    for line in path.read_text().splitlines():
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(row, dict) and isinstance(row.get("run"), int):
            rows[row["run"]] = row
    return rows


def columns(rows: Iterable[Mapping[str, Any]], inputs: Sequence[str]) -> list[str]:
    """The table's columns: fixed first, the inputs, the figures (first-seen order)."""
    out = [*FIRST, *inputs]
    seen = set(out) | set(LAST)
    for row in rows:
        for key in row:
            if key not in seen:
                seen.add(key)
                out.append(key)
    return out + list(LAST)


def write_tables(rows: Sequence[Mapping[str, Any]], cols: Sequence[str], out: Path,
                 stem: str = "results") -> list[Path]:
    """``STEM.csv`` (and ``STEM.parquet`` when pyarrow is importable) in ``out``."""
    written = [out / f"{stem}.csv"]
    with written[0].open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for row in rows:
            w.writerow(["" if row.get(c) is None else row.get(c) for c in cols])
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return written
    table = pa.Table.from_pylist([{c: row.get(c) for c in cols} for row in rows])
    pq.write_table(table, out / f"{stem}.parquet")
    written.append(out / f"{stem}.parquet")
    return written


def numeric(rows: Sequence[Mapping[str, Any]], name: str) -> np.ndarray:
    """Column ``name`` of the successful runs as floats (NaN where a run lacks it)."""
    out = []
    for row in rows:
        if row.get("status") != "ok":
            continue
        v = row.get(name)
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            out.append(float(v))
        else:
            out.append(math.nan)
    return np.asarray(out, dtype=float)


def statistics(rows: Sequence[Mapping[str, Any]], names: Sequence[str]
               ) -> dict[str, dict[str, float]]:
    """For each figure: n, mean, std (sample, ddof 1), min, p5, p50, p95, max over the
    successful runs that have it."""
    out = {}
    for name in names:
        x = numeric(rows, name)
        x = x[np.isfinite(x)]
        if x.size == 0:
            continue
        p = np.percentile(x, PERCENTILES)
        out[name] = {"n": float(x.size), "mean": float(x.mean()),
                     "std": float(x.std(ddof=1)) if x.size > 1 else 0.0,
                     "min": float(x.min()), **{f"p{q:g}": float(v)
                                               for q, v in zip(PERCENTILES, p, strict=True)},
                     "max": float(x.max())}
    return out


def spearman(rows: Sequence[Mapping[str, Any]], inputs: Sequence[str],
             outputs: Sequence[str]) -> dict[str, dict[str, float]]:
    """Spearman's rank correlation of each input with each output over the successful
    runs that have both (NaN when fewer than 3 such runs, or an input that does not vary)."""
    out: dict[str, dict[str, float]] = {}
    for name in inputs:
        x = numeric(rows, name)
        out[name] = {}
        for target in outputs:
            y = numeric(rows, target)
            ok = np.isfinite(x) & np.isfinite(y)
            if ok.sum() < 3 or np.ptp(x[ok]) == 0.0 or np.ptp(y[ok]) == 0.0:
                out[name][target] = math.nan
                continue
            out[name][target] = float(stats.spearmanr(x[ok], y[ok]).statistic)
    return out


def ellipse_axes(east: np.ndarray, north: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(mean, semi-axes for 1 sigma, unit axis directions as columns) of the landing
    points' covariance ellipse; k sigma scales the semi-axes by k. None below 3 points."""
    ok = np.isfinite(east) & np.isfinite(north)
    if ok.sum() < 3:
        return None
    pts = np.column_stack([east[ok], north[ok]])
    cov = np.cov(pts, rowvar=False)
    values, vectors = np.linalg.eigh(cov)
    return pts.mean(axis=0), np.sqrt(np.clip(values, 0.0, None)), vectors
