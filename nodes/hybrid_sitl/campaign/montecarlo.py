"""A Monte Carlo campaign: N runs of a scenario with dispersed parameters, flown on Dask.

``DIR`` receives ``campaign.json`` (what was asked: scenario and dispersion digests, seed,
engine, runs), ``runs.jsonl`` (one line per finished run, appended as each finishes),
and, at the end or on an interruption, ``results.csv`` / ``results.parquet``, the plots
(``campaign.plots``) and ``index.html``; a failed run's sampled scenario goes to
``failed/run_NNNNN.yaml`` (fly it alone with ``hybrid-sitl run FILE --seed SEED``).

``resume=True`` continues a campaign in ``DIR``: the runs already logged are kept, the rest
are flown (``runs`` may be raised to extend it); a campaign whose scenario, dispersions,
seed or engine differ from the log's is refused.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from hybrid_sitl.campaign import plots
from hybrid_sitl.campaign.cluster import DOMAIN_BASE, evaluate, open_client
from hybrid_sitl.campaign.dispersions import Dispersions
from hybrid_sitl.campaign.paths import apply
from hybrid_sitl.campaign.progress import Progress
from hybrid_sitl.campaign.report import write_index
from hybrid_sitl.campaign.results import (
    append_row,
    columns,
    open_log,
    read_rows,
    spearman,
    statistics,
    write_tables,
)
from hybrid_sitl.campaign.runner import RunSpec, write_scenario
from hybrid_sitl.campaign.sampling import sample
from hybrid_sitl.params import ScenarioError
from hybrid_sitl.scenario import Scenario

__all__ = ["Campaign", "STAT_FIGURES", "finish", "prepare", "run", "summary_lines"]

STAT_FIGURES = ("apogee_m", "apogee_time_s", "max_q_pa", "max_acceleration_m_s2",
                "max_speed_m_s", "max_mach", "rail_exit_speed_m_s", "min_static_margin_cal",
                "touchdown_distance_m", "touchdown_east_m", "touchdown_north_m",
                "touchdown_speed_m_s", "fc_apogee_estimate_m", "total_impulse_n_s",
                "peak_thrust_n")
SENSITIVITY_OUTPUTS = ("apogee_m", "touchdown_distance_m")
# what a resumed campaign must share with the log (runs may grow)
_SAME = ("scenario_digest", "dispersions_digest", "seed", "engine", "t_end_s", "end_on")


@dataclass(frozen=True)
class Campaign:
    """What to fly: the validated scenario, its dispersions and the campaign's settings."""

    scenario: Scenario
    dispersions: Dispersions
    runs: int
    seed: int = 0
    engine: str = "batch"
    t_end_s: float | None = None
    end_on: tuple[str, ...] | None = None

    def manifest(self) -> dict[str, Any]:
        """``campaign.json``."""
        data = json.dumps(self.scenario.data, sort_keys=True, default=str)
        return {"scenario": str(self.scenario.path),
                "scenario_digest": hashlib.sha256(data.encode()).hexdigest(),
                "dispersions": str(self.dispersions.source),
                "dispersions_digest": self.dispersions.digest, "seed": self.seed,
                "engine": self.engine, "runs": self.runs, "t_end_s": self.t_end_s,
                "end_on": list(self.end_on) if self.end_on is not None else None,
                "inputs": list(self.dispersions.columns)}

    def spec(self, run_index: int) -> RunSpec:
        """Run ``run_index``'s spec (its sample, the scenario, the settings)."""
        s = sample(self.dispersions, self.seed, run_index)
        return RunSpec(run=run_index, seed=s.seed, scenario=self.scenario.data,
                       nodes=self.scenario.nodes, params=self.dispersions.paths,
                       overrides=s.overrides, inputs=s.inputs, engine=self.engine,
                       t_end_s=self.t_end_s, end_on=self.end_on, name=self.scenario.name)


def prepare(c: Campaign, out: Path, resume: bool) -> dict[int, dict[str, Any]]:
    """Check ``out`` (a new campaign, or the same campaign to resume), write its manifest;
    the runs already logged. One-line ScenarioError otherwise."""
    log = out / "runs.jsonl"
    manifest = c.manifest()
    if resume:
        try:
            old = json.loads((out / "campaign.json").read_text())
        except (OSError, json.JSONDecodeError):
            raise ScenarioError(f"--resume: {out} holds no campaign (campaign.json)") from None
        for key in _SAME:
            if old.get(key) != manifest[key]:
                raise ScenarioError(f"--resume: {out} is a campaign with another {key} "
                                    f"({old.get(key)!r}, now {manifest[key]!r})")
    elif log.exists():
        raise ScenarioError(f"--out {out}: holds a campaign already; --resume it or choose "
                            "another directory")
    out.mkdir(parents=True, exist_ok=True)
    (out / "campaign.json").write_text(json.dumps(manifest, indent=2) + "\n")
    return read_rows(log)


def _save_failed(c: Campaign, row: dict[str, Any], out: Path) -> None:
    if row["status"] == "ok":
        return
    spec = c.spec(row["run"])
    folder = out / "failed"
    folder.mkdir(exist_ok=True)
    data = apply(spec.scenario, spec.params, spec.overrides)
    data.setdefault("/**", {})["seed"] = spec.seed
    write_scenario(data, folder / f"run_{row['run']:05d}.yaml")


def run(c: Campaign, out: Path, *, workers: int | None = 2, scheduler: str | None = None,
        resume: bool = False, stream: TextIO | None = None,
        domain_base: int = DOMAIN_BASE) -> list[dict[str, Any]]:
    """Fly the campaign into ``out`` (module docstring); the rows in run order. Ctrl-C
    keeps what finished (tables and report written) and re-raises KeyboardInterrupt."""
    done = prepare(c, out, resume)
    todo = [i for i in range(c.runs) if i not in done]
    failed = sum(1 for i, r in done.items() if i < c.runs and r["status"] != "ok")
    progress = Progress(c.runs, c.runs - len(todo), failed, stream=stream)
    if todo:
        progress.update(None)
        try:
            with open_client(workers, scheduler, engine=c.engine,
                             domain_base=domain_base) as client, \
                    open_log(out / "runs.jsonl") as log:
                def keep(row: dict[str, Any]) -> None:
                    append_row(log, row)
                    _save_failed(c, row, out)
                evaluate(client, [c.spec(i) for i in todo], on_row=keep, progress=progress)
        except KeyboardInterrupt:
            progress.close()
            finish(c, out)
            raise
    progress.close()
    return finish(c, out)


def finish(c: Campaign, out: Path) -> list[dict[str, Any]]:
    """Write the tables, plots and ``index.html`` from the run log; the rows."""
    logged = read_rows(out / "runs.jsonl")
    rows = [logged[i] for i in sorted(logged) if i < c.runs]
    if not rows:
        return rows
    inputs = list(c.dispersions.columns)
    write_tables(rows, columns(rows, inputs), out)
    title = c.scenario.name
    rho = spearman(rows, inputs, SENSITIVITY_OUTPUTS)
    images = [p for p in (plots.apogee_histogram(rows, out / "apogee.png", title),
                          plots.landing_scatter(rows, out / "landing.png", title),
                          plots.loads_histograms(rows, out / "loads.png", title),
                          plots.sensitivity_chart(rho, out / "sensitivity.png", title))
              if p is not None]
    failures = [r for r in rows if r["status"] != "ok"]
    walls = [r["wall_s"] for r in rows if r["status"] == "ok" and r.get("wall_s")]
    facts = {"scenario": c.scenario.path, "dispersions": c.dispersions.source,
             "engine": c.engine, "campaign seed": c.seed,
             "runs": f"{len(rows)} of {c.runs} finished, {len(failures)} failed",
             "mean wall time per run": f"{sum(walls) / len(walls):.2f} s" if walls else "-"}
    if c.t_end_s is not None:
        facts["t_end_s"] = c.t_end_s
    if c.end_on is not None:
        facts["ends on"] = " ".join(c.end_on)
    sens_rows = [(name, *(f"{rho[name][o]:+.3f}" for o in SENSITIVITY_OUTPUTS))
                 for name in inputs]
    write_index(out, title=f"Monte Carlo: {title}", facts=facts,
                stats=statistics(rows, STAT_FIGURES), images=images, failures=failures,
                extra=[("Spearman rank correlation of the inputs",
                        ("input", *SENSITIVITY_OUTPUTS), sens_rows)])
    return rows


def summary_lines(rows: Sequence[dict[str, Any]], out: Path) -> list[str]:
    """What the CLI prints at the end: the key statistics and where the results went."""
    stats = statistics(rows, ("apogee_m", "max_q_pa", "touchdown_distance_m"))
    lines = [f"  {name:<20} mean {s['mean']:10.4g}  std {s['std']:9.3g}  "
             f"p5 {s['p5']:10.4g}  p95 {s['p95']:10.4g}" for name, s in stats.items()]
    lines.append(f"results: {out / 'results.csv'}")
    lines.append(f"report: {out / 'index.html'}")
    return lines
