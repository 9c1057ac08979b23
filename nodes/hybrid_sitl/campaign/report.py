"""A campaign's ``index.html``: what was run, the statistics of its figures, its plots and
its failed runs (with their seeds, to reproduce them), in one self-contained page next to
the PNGs (no script, no external resource)."""

from __future__ import annotations

import html
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

__all__ = ["write_index"]

_STYLE = """body{font-family:system-ui,sans-serif;margin:2em;max-width:1200px;color:#222}
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;
text-align:right}th{background:#f0f0f0}td:first-child,th:first-child{text-align:left}
img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}.fail td{text-align:left}"""


def _num(v: float) -> str:
    return f"{v:.5g}"


def _table(header: Sequence[str] | None, rows: Sequence[Sequence[str]], cls: str = "") -> str:
    head = "" if header is None else (
        "<tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>")
    body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>"
                   for r in rows)
    return f'<table class="{cls}">{head}{body}</table>'


def write_index(out: Path, *, title: str, facts: Mapping[str, Any],
                stats: Mapping[str, Mapping[str, float]], images: Sequence[Path],
                failures: Sequence[Mapping[str, Any]] = (),
                extra: Sequence[tuple[str, Sequence[str], Sequence[Sequence[str]]]] = ()
                ) -> Path:
    """Write ``out/index.html``; ``facts`` (name: value) describe the campaign, ``stats``
    are :func:`results.statistics`, ``extra`` more (heading, header, rows) tables."""
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}"
             f"</title><style>{_STYLE}</style></head><body><h1>{html.escape(title)}</h1>"]
    parts.append(_table(None, [(str(k), str(v)) for k, v in facts.items()]))
    if stats:
        cols = ("n", "mean", "std", "min", "p5", "p50", "p95", "max")
        parts.append("<h2>Statistics of the successful runs</h2>")
        parts.append(_table(("figure", *cols), [
            (name, *(f"{int(s[c])}" if c == "n" else _num(s[c]) for c in cols))
            for name, s in stats.items()]))
    for heading, header, rows in extra:
        parts.append(f"<h2>{html.escape(heading)}</h2>")
        parts.append(_table(header, rows))
    for img in images:
        parts.append(f'<div><img src="{html.escape(img.name)}" alt="{html.escape(img.stem)}">'
                     "</div>")
    parts.append(f"<h2>Failed runs ({len(failures)})</h2>")
    if failures:
        parts.append(_table(("run", "seed", "error"), [
            (str(f["run"]), str(f["seed"]), str(f.get("error", ""))) for f in failures],
            "fail"))
    else:
        parts.append("<p>none</p>")
    parts.append("</body></html>\n")
    path = out / "index.html"
    path.write_text("".join(parts))
    return path
