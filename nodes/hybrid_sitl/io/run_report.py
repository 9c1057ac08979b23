"""A run's report: PNG figures and an ``index.html`` that shows them with the summary table,
the events and the run's parameters (``hybrid-sitl report BAG --out DIR``).

:func:`write_report` reads the bag (any storage, either engine), summarises its records
(:func:`hybrid_sitl.summary.summarize`), draws every figure of
:data:`hybrid_sitl.io.report_figures.FIGURES` the run has data for, and writes the page.
The run's parameters come from the bag's ``custom_data`` (the scenario file and its text,
the command line, engine and seed: :func:`hybrid_sitl.io.bags.metadata.run_custom_data`).
The page is one self-contained file next to its images (no network, no external script);
when it has loaded, its ``body`` carries ``data-images-loaded="<loaded>/<total>"``.
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hybrid_sitl.engine.record import Record
from hybrid_sitl.io.bags.metadata import (
    ENGINE,
    SCENARIO_FILE,
    SCENARIO_YAML,
    SEED,
    BagInfo,
    bag_info,
)
from hybrid_sitl.io.bags.reader import read_bag
from hybrid_sitl.io.report_data import RunData
from hybrid_sitl.io.report_figures import FIGURES
from hybrid_sitl.summary import summarize
from hybrid_sitl.timebase import ns_to_s

__all__ = ["write_report"]

_UNITS = (("_m_s2", "m/s²"), ("_m_s", "m/s"), ("_n_s", "N s"),
          ("_kg_s", "kg/s"), ("_kg", "kg"), ("_pa", "Pa"), ("_n", "N"), ("_cal", "cal"),
          ("_m", "m"), ("_s", "s"), ("_k", "K"), ("_deg", "deg"), ("_rad", "rad"))
_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1150px; color: #222; }
h1 { margin-bottom: 0.2em; } .meta { color: #555; margin-top: 0; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; }
td, th { padding: 0.15em 0.8em; border-bottom: 1px solid #ddd; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1.5em 0; } img { max-width: 100%; height: auto; border: 1px solid #ccc; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
nav a { margin-right: 1em; }
"""
_SCRIPT = """
window.addEventListener("load", function () {
  var images = Array.prototype.slice.call(document.images);
  var loaded = images.filter(function (i) { return i.complete && i.naturalWidth > 0; });
  document.body.setAttribute("data-images-loaded", loaded.length + "/" + images.length);
});
"""


def _unit(key: str) -> tuple[str, str]:
    """(quantity, unit) of a summary key (``max_speed_m_s`` -> ``max speed``, ``m/s``)."""
    for suffix, unit in _UNITS:
        if key.endswith(suffix):
            return key[:-len(suffix)].replace("_", " "), unit
    return key.replace("_", " "), ""


def _value(value: Any) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _summary_rows(summary: dict[str, Any]) -> str:
    rows = []
    for key, value in summary.items():
        if isinstance(value, (list, dict)):
            continue
        quantity, unit = _unit(key)
        num = ' class="num"' if isinstance(value, (int, float)) else ""
        rows.append(f"<tr><td>{html.escape(quantity)}</td><td{num}>"
                    f"{html.escape(_value(value))}</td><td>{html.escape(unit)}</td></tr>")
    return "\n".join(rows)


def _event_rows(summary: dict[str, Any]) -> str:
    return "\n".join(
        f"<tr><td class=\"num\">{ev.get('time_s', 0.0):.3f}</td><td>{html.escape(ev['name'])}"
        f"</td><td class=\"num\">{(ev.get('altitude_m') or 0.0):.1f}</td></tr>"
        for ev in summary.get("events", []))


def _page(title: str, info: BagInfo, summary: dict[str, Any],
          figures: Sequence[tuple[str, str, int, int]]) -> str:
    custom = info.custom_data
    meta = (f"bag <code>{html.escape(str(info.path))}</code> · {info.storage_id} · "
            f"{ns_to_s(info.duration_ns):.3f} s of sim time · {info.message_count} messages")
    nav = " ".join(f'<a href="#{stem}">{stem.replace("_", " ")}</a>' for stem, *_ in figures)
    figs = "\n".join(
        f'<figure id="{stem}"><img src="{stem}.png" alt="{html.escape(caption)}" '
        f'width="{w}" height="{h}"><figcaption>{html.escape(caption)}</figcaption></figure>'
        for stem, caption, w, h in figures)
    params = [f"<tr><td>{html.escape(k.split('/')[-1].replace('_', ' '))}</td>"
              f"<td><code>{html.escape(v)}</code></td></tr>"
              for k, v in custom.items() if k != SCENARIO_YAML]
    scenario_yaml = custom.get(SCENARIO_YAML)
    scenario = (f"<pre>{html.escape(scenario_yaml)}</pre>" if scenario_yaml else
                "<p>The bag carries no scenario text (recorded without run parameters).</p>")
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{html.escape(title)}</title>
<style>{_STYLE}</style>
<script>{_SCRIPT}</script>
</head>
<body>
<h1>{html.escape(title)}</h1>
<p class="meta">{meta}</p>
<nav>{nav} <a href="#summary">summary</a> <a href="#parameters">parameters</a></nav>
<h2 id="summary">Summary</h2>
<table><tr><th>quantity</th><th>value</th><th>unit</th></tr>
{_summary_rows(summary)}
</table>
<h2>Events</h2>
<table><tr><th>time [s]</th><th>event</th><th>true altitude [m]</th></tr>
{_event_rows(summary)}
</table>
<h2>Figures</h2>
{figs}
<h2 id="parameters">Run parameters</h2>
<table>{''.join(params)}</table>
{scenario}
</body>
</html>
"""


def write_report(bag: str | Path, out_dir: str | Path,
                 records: Sequence[Record] | None = None) -> Path:
    """Write the figures and ``index.html`` of ``bag`` into ``out_dir``; returns the page.

    ``records`` (the bag's messages, if the caller already holds them) saves reading the
    bag again.
    """
    bag, out = Path(bag), Path(out_dir)
    info = bag_info(bag)
    records = list(read_bag(bag)) if records is None else records
    custom = info.custom_data
    name = Path(custom.get(SCENARIO_FILE, "")).stem or bag.name
    seed = custom.get(SEED)
    summary = summarize(records, scenario=name, engine=custom.get(ENGINE),
                        seed=int(seed) if seed and seed.isdigit() else seed,
                        sim_time_s=ns_to_s(info.end_ns))
    out.mkdir(parents=True, exist_ok=True)
    data = RunData(records)
    figures = []
    for stem, caption, draw in FIGURES:
        fig = draw(data)
        if fig is None:
            continue
        fig.savefig(out / f"{stem}.png", format="png")
        w, h = fig.canvas.get_width_height()
        figures.append((stem, caption, w, h))
    page = out / "index.html"
    page.write_text(_page(f"{name}: run report", info, summary, figures))
    return page
