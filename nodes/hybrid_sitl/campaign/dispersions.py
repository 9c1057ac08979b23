"""Dispersion files: which scenario parameters a Monte Carlo campaign varies, and how.

A YAML file (``params/dispersions/*.yaml``)::

    dispersions:                      # scenario parameters by dotted path (campaign.paths)
      oxidiser_feed.tank.n2o_mass_kg: {distribution: normal, std: 0.03, bounds: [1.55, 1.75]}
      vehicle.rail.elevation_deg: {distribution: uniform, low: 88.0, high: 90.0}
      vehicle.aero.drag_multiplier: {distribution: triangular, low: 1.8, high: 2.3}
    wind:                             # optional: a per-run wind profile (campaign.wind_profiles)
      altitude_m: [0, 10, 100, 500, 1000, 3000]
      speed_m_s: {distribution: normal, mean: 4.0, std: 2.0, bounds: [0, 12]}
      direction_deg: {distribution: uniform, low: 0, high: 360}

The distributions are ``campaign.distributions``' (a normal's mean and a triangle's mode
default to the scenario's value). Everything is checked against the scenario before a run
starts: a path that names no parameter, a distribution that is not well defined, or bounds
that exclude its mean is one :class:`ScenarioError` line naming the file and the path.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hybrid_sitl.campaign.distributions import Distribution, DistributionError, parse
from hybrid_sitl.campaign.paths import ParamPath, resolve
from hybrid_sitl.campaign.wind_profiles import LIST_KEYS, PowerLawWind, ProfileListWind, parse_wind
from hybrid_sitl.engine.batch import scenario_nodes
from hybrid_sitl.params import ScenarioError, read_yaml

__all__ = ["Dispersions", "load"]

_TOP = ("dispersions", "wind")


@dataclass(frozen=True)
class Dispersions:
    """A checked dispersion file: each parameter's path and distribution, and the wind."""

    source: Path
    params: dict[str, tuple[ParamPath, Distribution]]
    wind: PowerLawWind | ProfileListWind | None
    digest: str

    @property
    def columns(self) -> tuple[str, ...]:
        """The sampled inputs of every run, as result columns, in file order."""
        wind = () if self.wind is None else tuple(f"wind.{k}" for k in self.wind.draws)
        return (*self.params, *wind)

    @property
    def paths(self) -> dict[str, ParamPath]:
        """The parameter paths by name."""
        return {k: p for k, (p, _) in self.params.items()}


def load(path: str | Path, scenario: Mapping[str, Any],
         nodes: tuple[str, ...] | None = None) -> Dispersions:
    """Read and check a dispersion file against ``scenario`` (``Scenario.data``)."""
    path = Path(path)
    text, data = read_yaml(path, "dispersion")
    if not isinstance(data, dict) or not data:
        raise ScenarioError(f"{path}: expected a mapping with 'dispersions' and/or 'wind'")
    unknown = sorted(set(data) - set(_TOP))
    if unknown:
        raise ScenarioError(f"{path}: unknown section '{unknown[0]}' (known: {', '.join(_TOP)})")
    entries = data.get("dispersions") or {}
    if not isinstance(entries, dict):
        raise ScenarioError(f"{path}: dispersions: must be a mapping of parameter paths")
    for name, spec in entries.items():
        if not isinstance(spec, Mapping):
            raise ScenarioError(f"{path}: {name}: must be a mapping with 'distribution'")
    try:
        resolved = resolve(scenario, [str(n) for n in entries], nodes)
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: {exc}") from None
    params: dict[str, tuple[ParamPath, Distribution]] = {}
    for name, spec in entries.items():
        name = str(name)
        try:
            params[name] = (resolved[name], parse(spec, resolved[name].nominal))
        except DistributionError as exc:
            raise ScenarioError(f"{path}: {name}: {exc}") from None
    wind = None
    if data.get("wind") is not None:
        if "vehicle" not in (scenario_nodes(scenario) if nodes is None else nodes):
            raise ScenarioError(f"{path}: wind: the scenario runs no vehicle")
        lists = {f"vehicle.wind.{k}" for k in LIST_KEYS}
        clash = [n for n in params if n.partition("[")[0] in lists]
        if clash:
            raise ScenarioError(f"{path}: {clash[0]}: set by the 'wind' profile; disperse "
                                "one or the other")
        try:
            wind = parse_wind(data["wind"])
        except DistributionError as exc:
            raise ScenarioError(f"{path}: wind: {exc}") from None
    if not params and wind is None:
        raise ScenarioError(f"{path}: no dispersions")
    return Dispersions(path, params, wind, hashlib.sha256(text.encode()).hexdigest())
