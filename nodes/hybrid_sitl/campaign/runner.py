"""One campaign run on a Dask worker: the scenario with its sampled values written in, flown
in the batch engine (in the worker's process) or in the ROS graph (``hybrid-sitl run
--engine graph`` as a subprocess on the worker's own ``ROS_DOMAIN_ID``), turned into one
result row.

A row is ``run``, ``seed``, ``status`` ("ok" or "failed"), ``error`` (empty, or one line:
``invalid sample: node.param = value: allowed`` when a sampled value fails the same
parameter checks as any run, else the exception), the sampled inputs by path, the
summary's figures (``figures``), ``warnings`` (the distinct warnings the run raised, e.g. a
thermochemistry table clamped, kept with the run instead of flooding the campaign's
output) and ``wall_s`` (the run's wall time, the only column that differs between two
campaigns with the same seed). A failing run never raises: it is a row, so the campaign
goes on.
"""

from __future__ import annotations

import ctypes
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from hybrid_sitl.campaign.paths import ParamPath, apply
from hybrid_sitl.engine.batch import build_components, build_run
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.params import ALL_NODES
from hybrid_sitl.summary import RUN_ONLY_KEYS

__all__ = ["RunSpec", "figures", "fly", "set_domains", "write_scenario"]

ENGINES = ("batch", "graph")
# With ``end_on``, a run goes on this long after the first such event: the flight computer
# and the vehicle (truth) both report APOGEE, the flight computer a little before or after.
END_DELAY_S = 1.0
# Summary keys that are not figures of the flight (the row has its own run and seed).
_NOT_FIGURES = RUN_ONLY_KEYS | {"scenario", "seed", "parachute_deployments", "events"}
_DOMAIN: dict[str, int] = {}
try:   # loaded here, not in the forked child (a dlopen there could deadlock)
    _LIBC: ctypes.CDLL | None = ctypes.CDLL("libc.so.6", use_errno=True)
except OSError:   # pragma: no cover - not glibc Linux
    _LIBC = None


class InvalidSample(Exception):
    """A sampled scenario failed the parameter checks (message: ``node.param = v: allowed``)."""


@dataclass(frozen=True)
class RunSpec:
    """Everything a worker needs for one run (pickled to it)."""

    run: int
    seed: int
    scenario: dict[str, Any]
    nodes: tuple[str, ...]
    params: dict[str, ParamPath] = field(default_factory=dict)
    overrides: dict[str, Any] = field(default_factory=dict)
    inputs: dict[str, float] = field(default_factory=dict)
    engine: str = "batch"
    t_end_s: float | None = None
    end_on: tuple[str, ...] | None = None
    name: str = ""


def figures(summary: Mapping[str, Any]) -> dict[str, Any]:
    """The summary's scalar figures, plus ``events`` as ``NAME@time_s`` words in order."""
    out = {k: v for k, v in summary.items()
           if k not in _NOT_FIGURES and (v is None or isinstance(v, (int, float, str)))}
    out["events"] = " ".join(f"{e['name']}@{e['time_s']:.3f}" for e in summary.get("events", ()))
    return out


def write_scenario(data: Mapping[str, Any], path: Path) -> None:
    """``data`` (``Scenario.data`` form) as a ROS 2 parameter file."""
    doc = {node: {"ros__parameters": section} for node, section in data.items()}
    path.write_text(yaml.safe_dump(doc, sort_keys=False))


def set_domains(domains: Mapping[str, int], dask_worker: Any = None) -> int | None:
    """Run on every worker (``Client.run``): remember this worker's ROS domain."""
    address = dask_worker.address if dask_worker is not None else ""
    if address in domains:
        _DOMAIN["id"] = int(domains[address])
    return _DOMAIN.get("id")


def _located(data: Mapping[str, Any], spec: RunSpec, exc: ParameterError) -> str:
    """The failing parameter with its node section, as ``scenario.load`` names it."""
    try:
        run, _ = build_run(data, spec.seed, spec.t_end_s)
    except ParameterError as err:
        return f"{ALL_NODES if err.param in ('step_s', 'seed') else 'sim_clock'}.{err}"
    for name in spec.nodes:
        try:
            build_components(data, (name,), run)
        except ParameterError as err:
            return f"{name}.{err}"
    return str(exc)


def _fly_batch(data: dict[str, Any], spec: RunSpec) -> dict[str, Any]:
    from hybrid_sitl.engine.batch import run_batch

    return run_batch(data, seed=spec.seed, t_end_s=spec.t_end_s, nodes=spec.nodes,
                     scenario_name=spec.name).summary


def _die_with_parent() -> None:   # pragma: no cover - runs in the child before exec
    """The graph run gets SIGTERM if the worker dies (Linux prctl PR_SET_PDEATHSIG = 1)."""
    if _LIBC is not None:
        _LIBC.prctl(1, signal.SIGTERM)


def _fly_graph(data: dict[str, Any], spec: RunSpec) -> dict[str, Any]:
    with tempfile.TemporaryDirectory(prefix="hybrid_sitl_campaign_") as tmp:
        scen = Path(tmp) / f"{spec.name or 'scenario'}_run{spec.run}.yaml"
        out = Path(tmp) / "summary.json"
        write_scenario(data, scen)
        cmd = [sys.executable, "-m", "hybrid_sitl.cli", "run", str(scen), "--engine", "graph",
               "--seed", str(spec.seed), "--summary-json", str(out), "--no-record",
               "--no-report", "--quiet"]
        if spec.t_end_s is not None:
            cmd += ["--t-end", repr(spec.t_end_s)]
        env = dict(os.environ)
        if "id" in _DOMAIN:
            env["ROS_DOMAIN_ID"] = str(_DOMAIN["id"])
        env["ROS_LOG_DIR"] = str(Path(tmp) / "ros_log")
        proc = subprocess.run(cmd, env=env, capture_output=True, text=True,
                              preexec_fn=_die_with_parent)
        if proc.returncode != 0:
            lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("hybrid-sitl:")]
            last = lines[-1] if lines else (proc.stderr.strip().splitlines() or ["?"])[-1]
            last = last.removeprefix("hybrid-sitl: ").removeprefix(f"{scen}: ")
            if proc.returncode == 2:
                raise InvalidSample(last)
            raise RuntimeError(f"graph run exit {proc.returncode}: {last}")
        return json.loads(out.read_text())


def fly(spec: RunSpec) -> dict[str, Any]:
    """Fly one run and return its row (module docstring); never raises for a bad run."""
    row: dict[str, Any] = {"run": spec.run, "seed": spec.seed, "status": "ok", "error": ""}
    row.update(spec.inputs)
    wall0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _fly_into(row, spec)
    seen = dict.fromkeys(str(w.message).splitlines()[0] for w in caught if str(w.message))
    row["warnings"] = " | ".join(seen)[:500]
    row["wall_s"] = time.perf_counter() - wall0
    return row


def _fly_into(row: dict[str, Any], spec: RunSpec) -> None:
    data: dict[str, Any] = dict(spec.scenario)
    try:
        data = apply(spec.scenario, spec.params, spec.overrides)
        if spec.end_on is not None:
            clock = data.setdefault("sim_clock", {})
            clock["end_on_events"] = list(spec.end_on)
            clock["end_delay_s"] = END_DELAY_S
        if spec.engine == "graph":
            summary = _fly_graph(data, spec)
        else:
            try:
                summary = _fly_batch(data, spec)
            except ParameterError as exc:
                raise InvalidSample(_located(data, spec, exc)) from None
        row.update(figures(summary))
    except InvalidSample as exc:
        row.update(status="failed", error=f"invalid sample: {exc}")
    except Exception as exc:  # noqa: BLE001 - a failed run is a row, never a crash
        first = str(exc).strip().splitlines()
        row.update(status="failed",
                   error=f"{type(exc).__name__}: {first[0] if first else ''}".strip(": "))
