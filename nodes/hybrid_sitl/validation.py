"""``hybrid-sitl validate``: run the papers' validation cases and compare with the papers.

Each case (``CASES``) is a scenario file under ``params/`` plus its target checks from
``docs/validation.md``. A case runs in the batch engine once per tank model it lists
(``tank_modes``: the oxidiser feed's ``mode`` is overridden to ``ideal`` and ``real``; a
case without a tank lists ``()`` and runs once as written). For every run the runner prints
one table row per check (case, run, quantity, paper, ours, difference, tolerance, pass or
fail), writes ``<case>.png`` (thrust, chamber and tank pressure against time, runs overlaid,
the paper's points marked; ``hybrid_sitl.io.validation_plots``) and ``<case>.json`` (the
summaries and the checks) under ``out_dir``, and returns 0 when every check passed, else 1.

Times: a case may name an event (``time_zero_event``, e.g. the flight computer's
``VALVE_OPENED``) as the paper's time zero; quantities ending in ``_from_t0_s`` are the
summary's times minus that event's time. Other cases register here (Stanford flight, USU
ACS, Sutton): a :class:`Case` with its scenario path and checks.
"""

from __future__ import annotations

import copy
import json
import math
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, TextIO

import numpy as np

from hybrid_sitl import topics
from hybrid_sitl.engine.batch import BatchResult, run_batch
from hybrid_sitl.params import ScenarioError
from hybrid_sitl.scenario import load_data
from hybrid_sitl.summary import json_safe
from hybrid_sitl.timebase import ns_to_s

if TYPE_CHECKING:
    from hybrid_sitl.io.validation_plots import PlotMarks

__all__ = ["CASES", "Case", "Check", "CheckResult", "RunResult", "evaluate", "format_table",
           "case_scenario", "measures", "run_case", "run_validation", "series"]

REPO = Path(__file__).resolve().parents[2]
PARAMS = REPO / "params"


@dataclass(frozen=True, slots=True)
class Check:
    """One target: ``low <= ours <= high`` for the measure ``key`` (SI units).

    ``paper`` is the paper's value shown in the table (None: the paper gives a range or
    a statement only); ``tolerance`` is the text shown for the allowed range; ``unit`` and
    ``scale`` convert SI for display (e.g. "bar", 1e-5).
    """

    quantity: str
    key: str
    low: float
    high: float
    paper: float | None = None
    tolerance: str = ""
    unit: str = ""
    scale: float = 1.0

    @staticmethod
    def relative(quantity: str, key: str, paper: float, rel: float, unit: str = "",
                 scale: float = 1.0) -> Check:
        """Within ``rel`` (fraction) of the paper's value."""
        return Check(quantity, key, paper * (1.0 - rel), paper * (1.0 + rel), paper,
                     f"+/-{rel * 100:g} %", unit, scale)

    @staticmethod
    def between(quantity: str, key: str, low: float, high: float, paper: float | None = None,
                unit: str = "", scale: float = 1.0) -> Check:
        """In [low, high]."""
        return Check(quantity, key, low, high, paper,
                     f"{low * scale:g}..{high * scale:g} {unit}".strip(), unit, scale)


@dataclass(frozen=True, slots=True)
class Case:
    """A validation case: scenario, runs, checks and what the plot marks from the paper."""

    name: str
    scenario: Path
    checks: tuple[Check, ...]
    source: str = ""
    tank_modes: tuple[str, ...] = ("ideal", "real")
    time_zero_event: str = ""
    plot_marks: Callable[[], PlotMarks] | None = None   # built lazily (matplotlib import)
    plot_t_max_s: float | None = None
    # the figure of the case: the static fires' thrust and pressures against the paper's
    # points, or one of the run report's figures (io/report_figures.py) of the first run
    figure: Literal["static_fire", "trajectory", "acs_phase_plane"] = "static_fire"


@dataclass(frozen=True, slots=True)
class CheckResult:
    """A check applied to one run."""

    check: Check
    ours: float
    passed: bool

    @property
    def difference(self) -> float:
        """ours - paper (NaN without a paper value)."""
        return self.ours - self.check.paper if self.check.paper is not None else math.nan


@dataclass(frozen=True)
class RunResult:
    """One run of a case: its label (tank model), measures, checks and series."""

    case: str
    label: str
    measures: dict[str, float]
    checks: list[CheckResult]
    summary: dict[str, Any] = field(repr=False)
    series: dict[str, np.ndarray] = field(repr=False)
    records: list[Any] = field(repr=False, default_factory=list)   # for report figures

    @property
    def passed(self) -> bool:
        """All checks passed."""
        return all(c.passed for c in self.checks)


def _pv1_marks() -> PlotMarks:
    from hybrid_sitl.io.validation_plots import PaperPoint, PlotMarks, ReferenceTime, TargetBand
    return PlotMarks(
        points=(PaperPoint("thrust", 2.2, 3156.9, "test peak 3156.9 N at 2.2 s"),
                PaperPoint("chamber_pressure", 2.2, 36.8e5, "test 36.8 bar at 2.2 s"),
                PaperPoint("tank_pressure", 0.0, 65e5, "fill 65 bar (Table 2)")),
        bands=(TargetBand("thrust", 0.9 * 3156.9, 1.1 * 3156.9, "target peak +/-10 %"),
               TargetBand("chamber_pressure", 0.85 * 36.8e5, 1.15 * 36.8e5,
                          "target peak +/-15 %")),
        times=(ReferenceTime(10.0, "test: liquid N2O gone (about 10 s)"),))


def _ssrp_marks() -> PlotMarks:
    from hybrid_sitl.io.validation_plots import PlotMarks, ReferenceTime, TargetBand
    return PlotMarks(
        bands=(TargetBand("thrust", 4500.0, 6500.0, "target peak 4500-6500 N"),),
        times=(ReferenceTime(11.2, "liquid gone: Karabeyoglu 11.2 s"),
               ReferenceTime(13.8, "liquid gone: HRPC 13.8 s")))


CASES: dict[str, Case] = {
    "phoenix_1a_static_fire": Case(
        "phoenix_1a_static_fire", PARAMS / "phoenix_1a_static_fire.yaml",
        (Check.relative("peak thrust", "peak_thrust_n", 3156.9, 0.10, "N"),
         Check.relative("peak chamber pressure", "peak_chamber_pressure_pa", 36.8e5, 0.15,
                        "bar", 1e-5),
         Check.between("liquid depletion", "liquid_depletion_from_t0_s", 9.0, 14.0, 10.0,
                       "s")),
        source="HRPC section 4, Table 2 (PV-1 hot-fire test, August 2013)",
        time_zero_event="VALVE_OPENED", plot_marks=_pv1_marks, plot_t_max_s=22.0),
    "ssrp_phase2_static_fire": Case(
        "ssrp_phase2_static_fire", PARAMS / "ssrp_phase2_static_fire.yaml",
        (Check.between("peak thrust", "peak_thrust_n", 4500.0, 6500.0, 5000.0, "N"),
         Check.between("liquid depletion", "liquid_depletion_from_t0_s", 10.0, 15.0, 11.2,
                       "s")),
        source="HRPC section 3.3, Table 1 (SSRP phase 2; Karabeyoglu's model)",
        time_zero_event="VALVE_OPENED", plot_marks=_ssrp_marks, plot_t_max_s=22.0),
}


CASES["stanford_3in_flight"] = Case(
    "stanford_3in_flight", PARAMS / "stanford_3in_flight.yaml",
    (Check.relative("apogee (barometric)", "apogee_m", 2871.0, 0.15, "m"),),
    source="Stanford 3-inch N2O / Al-paraffin rocket, flight (G-Wiz barometric apogee)",
    tank_modes=(), figure="trajectory")


def _usu(name: str, section: str, *checks: Check) -> Case:
    """A USU ACS thesis case (chapter 6): one run as written (no tank)."""
    return Case(name, PARAMS / f"{name}.yaml", checks,
                source=f"USU ACS thesis section {section} (3-DOF attitude, 450 km)",
                tank_modes=(), figure="acs_phase_plane")


def _deviation(paper_deg: float) -> Check:
    """The largest elevation or azimuth deviation, within a factor 1.5 (docs/validation.md)."""
    return Check("max attitude deviation", "max_attitude_deviation_deg", paper_deg / 1.5,
                 paper_deg * 1.5, paper_deg, "factor 1.5", "deg")


def _impulse_bit(paper_n_s: float) -> Check:
    return Check.relative("minimum impulse bit", "min_impulse_bit_n_s", paper_n_s, 0.10,
                          "N s")


# Envelope half-width +/-3 deg (thesis section 6.0): held when the last 20 s stay inside.
_HELD = Check.between("envelope held, last 20 s", "final_window_max_error_deg", 0.0, 3.0,
                      None, "deg")
_NOT_HELD = Check.between("not stabilised, last 20 s", "final_window_max_error_deg", 3.0,
                          180.0, None, "deg")
CASES.update({
    "usu_acs_case1": _usu("usu_acs_case1", "6.1", _deviation(82.0), _NOT_HELD,
                          _impulse_bit(39.0)),
    "usu_acs_case2": _usu("usu_acs_case2", "6.2", _deviation(42.0), _impulse_bit(15.44)),
    "usu_acs_case3": _usu("usu_acs_case3", "6.3", _deviation(19.0), _impulse_bit(7.50)),
    "usu_acs_case4": _usu("usu_acs_case4", "6.4", _deviation(9.0), _HELD, _impulse_bit(1.57)),
    "usu_acs_sub1n": _usu("usu_acs_sub1n", "6.5", _impulse_bit(0.752)),
})


# ------------------------------------------------------------------ measures and checks
def _event_time_s(summary: Mapping[str, Any], name: str) -> float:
    for ev in summary.get("events", ()):
        if ev.get("name") == name:
            return float(ev["time_s"])
    return math.nan


def measures(summary: Mapping[str, Any], time_zero_event: str = "") -> dict[str, float]:
    """The numeric summary figures, plus ``<x>_from_t0_s`` for every ``<x>_time_s``
    (and ``burn_time_s`` excluded) shifted by the time of ``time_zero_event``."""
    out = {k: float(v) for k, v in summary.items()
           if isinstance(v, (int, float)) and not isinstance(v, bool)}
    t0 = _event_time_s(summary, time_zero_event) if time_zero_event else 0.0
    out["t0_s"] = t0
    for key in list(out):
        if key.endswith("_time_s") and key != "burn_time_s":
            out[key[: -len("_time_s")] + "_from_t0_s"] = out[key] - t0
    return out


def evaluate(checks: Sequence[Check], values: Mapping[str, float]) -> list[CheckResult]:
    """Apply ``checks`` to ``values`` (a missing or NaN value fails)."""
    out = []
    for c in checks:
        v = float(values.get(c.key, math.nan))
        out.append(CheckResult(c, v, math.isfinite(v) and c.low <= v <= c.high))
    return out


def series(result: BatchResult, t0_s: float = 0.0) -> dict[str, np.ndarray]:
    """Time series of one run: motor thrust and chamber pressure, feed tank pressure."""
    motor = [(r.t_ns, r.msg) for r in result.records if r.topic == topics.MOTOR_STATE]
    feed = {r.t_ns: r.msg for r in result.records if r.topic == topics.FEED_STATE}
    t = np.array([ns_to_s(t) for t, _ in motor]) - t0_s
    tank = [float(feed[t_ns]["tank_pressure_pa"]) if t_ns in feed else math.nan
            for t_ns, _ in motor]
    return {"time_s": t,
            "thrust_n": np.array([float(m["thrust_n"]) for _, m in motor]),
            "chamber_pressure_pa": np.array([float(m["chamber_pressure_pa"]) for _, m in motor]),
            "tank_pressure_pa": np.array(tank)}


# ------------------------------------------------------------------ running
def case_scenario(case: Case, mode: str | None) -> dict[str, Any]:
    """The case's scenario with the tank model set to ``mode`` (None: as written)."""
    scenario = load_data(case.scenario)
    if mode is not None:
        scenario = copy.deepcopy(scenario)
        scenario.setdefault("oxidiser_feed", {})["mode"] = mode
    return scenario


def run_case(case: Case, progress: Callable[[str, float], None] | None = None
             ) -> list[RunResult]:
    """Run ``case`` once per tank model and check every run."""
    out = []
    for mode in case.tank_modes or (None,):
        label = mode or "as written"
        cb = (lambda t, lab=label: progress(lab, t)) if progress is not None else None
        result = run_batch(case_scenario(case, mode), scenario_name=case.name, progress=cb)
        values = measures(result.summary, case.time_zero_event)
        out.append(RunResult(case.name, label, values, evaluate(case.checks, values),
                             result.summary, series(result, values["t0_s"]),
                             result.records if case.figure != "static_fire" else []))
    return out


# ------------------------------------------------------------------ output
def _fmt(v: float | None, scale: float) -> str:
    if v is None or not math.isfinite(v):
        return "-"
    x = v * scale
    return f"{x:.4g}" if abs(x) < 1e5 else f"{x:.6g}"


TABLE_HEAD = ("case", "run", "quantity", "paper", "ours", "difference", "tolerance", "result")


def table_rows(runs: Sequence[RunResult]) -> list[tuple[str, ...]]:
    """One row per check of every run (the columns of :data:`TABLE_HEAD`)."""
    rows: list[tuple[str, ...]] = []
    for run in runs:
        for cr in run.checks:
            c = cr.check
            unit = f" {c.unit}" if c.unit else ""
            diff = cr.difference
            rel = (f" ({diff / c.paper * 100:+.1f} %)"
                   if c.paper not in (None, 0.0) and math.isfinite(diff) else "")
            rows.append((run.case, run.label, c.quantity,
                         _fmt(c.paper, c.scale) + (unit if c.paper is not None else ""),
                         _fmt(cr.ours, c.scale) + unit,
                         (f"{diff * c.scale:+.4g}{unit}{rel}" if math.isfinite(diff) else "-"),
                         c.tolerance, "pass" if cr.passed else "FAIL"))
    return rows


def format_table(runs: Sequence[RunResult]) -> str:
    """The comparison table: case, run, quantity, paper, ours, difference, tolerance, result."""
    head = TABLE_HEAD
    rows = [head, *table_rows(runs)]
    widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(r, widths, strict=True)).rstrip()
             for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


BEGIN, END = "<!-- BEGIN hybrid-sitl validate -->", "<!-- END hybrid-sitl validate -->"


def markdown_table(runs: Sequence[RunResult]) -> str:
    """The comparison table as Markdown (a failed check in bold)."""
    lines = ["| " + " | ".join(TABLE_HEAD) + " |", "|" + "---|" * len(TABLE_HEAD)]
    for row in table_rows(runs):
        cells = [c.replace("|", "/") for c in row]
        if cells[-1] == "FAIL":
            cells[-1] = "**FAIL**"
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write_markdown(path: Path, runs: Sequence[RunResult]) -> None:
    """Put the table into ``path`` between its BEGIN/END markers (or write the file)."""
    table = f"{BEGIN}\n{markdown_table(runs)}\n{END}"
    text = path.read_text() if path.exists() else ""
    if BEGIN in text and END in text:
        head, _, rest = text.partition(BEGIN)
        text = head + table + rest.partition(END)[2]
    else:
        text = table + "\n"
    path.write_text(text)


def _plot(case: Case, runs: Sequence[RunResult], out_dir: Path) -> Path:
    if case.figure != "static_fire":
        from hybrid_sitl.io import report_figures
        from hybrid_sitl.io.report_data import RunData

        fig = getattr(report_figures, case.figure)(RunData(runs[0].records))
        path = out_dir / f"{case.name}.png"
        fig.suptitle(f"{case.name}: {case.source}", fontsize=9)
        fig.savefig(path, format="png")
        return path
    from hybrid_sitl.io.validation_plots import PlotMarks, RunSeries, plot_static_fire
    marks = case.plot_marks() if case.plot_marks is not None else PlotMarks()
    data = [RunSeries(f"ours, {r.label} tank" if case.tank_modes else "ours",
                      r.series["time_s"], r.series["thrust_n"],
                      r.series["chamber_pressure_pa"], r.series["tank_pressure_pa"])
            for r in runs]
    return plot_static_fire(out_dir / f"{case.name}.png", f"{case.name}: {case.source}",
                            data, marks, case.plot_t_max_s)


def _write_json(case: Case, runs: Sequence[RunResult], out_dir: Path) -> Path:
    path = out_dir / f"{case.name}.json"
    doc = {"case": case.name, "scenario": str(case.scenario), "source": case.source,
           "runs": [{"run": r.label, "passed": r.passed, "summary": r.summary,
                     "checks": [{"quantity": c.check.quantity, "key": c.check.key,
                                 "paper": c.check.paper, "ours": c.ours,
                                 "low": c.check.low, "high": c.check.high,
                                 "passed": c.passed} for c in r.checks]}
                    for r in runs]}
    path.write_text(json.dumps(json_safe(doc), indent=2, default=str) + "\n")
    return path


def run_validation(cases: list[str], out_dir: Path, stream: TextIO | None = None,
                   markdown: Path | None = None) -> int:
    """Run ``cases`` (all of ``CASES`` when empty), print the table, save plots and JSON
    (and the table into ``markdown``: ``docs/validation.md``).

    Returns 0 when every check of every run passed, else 1. An unknown case name raises
    ``ScenarioError`` (the CLI turns it into one line and exit 2).
    """
    out = stream or sys.stdout
    names = list(cases) or list(CASES)
    unknown = [n for n in names if n not in CASES]
    if unknown:
        raise ScenarioError(f"unknown validation case(s) {', '.join(unknown)} "
                            f"(known: {', '.join(CASES)})")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    all_runs: list[RunResult] = []
    for i, name in enumerate(names, 1):
        case = CASES[name]

        def progress(label: str, t_s: float, _i: int = i, _name: str = name) -> None:
            # A live counter on a terminal; one line per run in a log.
            head = f"[{_i}/{len(names)}] {_name} [{label}]"
            if sys.stderr.isatty():
                print(f"\r{head}: sim t = {t_s:6.1f} s", end="", file=sys.stderr, flush=True)
            elif t_s == 0.0:
                print(f"{head}: running", file=sys.stderr, flush=True)

        runs = run_case(case, progress)
        if sys.stderr.isatty():
            print(file=sys.stderr)
        png = _plot(case, runs, out_dir)
        js = _write_json(case, runs, out_dir)
        print(f"[{i}/{len(names)}] {name}: {'pass' if all(r.passed for r in runs) else 'FAIL'}"
              f" (plot {png}, summary {js})", file=sys.stderr, flush=True)
        all_runs.extend(runs)
    print(format_table(all_runs), file=out)
    if markdown is not None:
        write_markdown(markdown, all_runs)
    failed = [r for r in all_runs if not r.passed]
    print(f"\n{len(all_runs) - len(failed)} of {len(all_runs)} runs passed every check; "
          f"plots and summaries in {out_dir}", file=out)
    return 0 if not failed else 1
