"""Per-run wind profiles for a Monte Carlo campaign (the ``wind:`` block of a dispersion
file), written into ``vehicle.wind`` (``models.wind.WindParams``: parallel lists of
``altitude_m``, ``speed_m_s`` and ``direction_deg`` FROM which it blows).

Two forms:

- A power-law profile (the Hellmann/Davenport wind-shear law of the atmospheric boundary
  layer): ``speed(z) = speed_m_s (min(z, boundary_layer_top_m) / reference_altitude_m) **
  shear_exponent`` on the listed ``altitude_m`` levels (0 at the ground; constant above
  the boundary layer's top, default 500 m, where the gradient wind takes over), and a
  direction that veers linearly with height,
  ``direction(z) = direction_deg + veer_deg_per_km (z - reference_altitude_m) / 1000``
  (modulo 360). ``speed_m_s``, ``direction_deg``, ``shear_exponent`` and
  ``veer_deg_per_km`` are each a number or a distribution (``distributions.parse``, with its
  mean or mode given); ``shear_exponent`` defaults to 1/7 (neutral stability over open
  ground), ``veer_deg_per_km`` to 0.
- ``profiles``: a list of measured profiles (each ``{altitude_m, speed_m_s,
  direction_deg}``, as in a scenario); every run flies one of them, drawn with equal
  probability (its index is the ``wind.profile`` column).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from hybrid_sitl.campaign.distributions import Distribution, DistributionError, parse
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.wind import WindParams
from hybrid_sitl.params import build

__all__ = ["PowerLawWind", "ProfileListWind", "parse_wind"]

LIST_KEYS = ("altitude_m", "speed_m_s", "direction_deg")
_SAMPLED = ("speed_m_s", "direction_deg", "shear_exponent", "veer_deg_per_km")
_DEFAULTS = {"shear_exponent": 1.0 / 7.0, "veer_deg_per_km": 0.0}


@dataclass(frozen=True, slots=True)
class PowerLawWind:
    """A power-law profile whose reference speed, direction, shear and veer are drawn."""

    altitude_m: tuple[float, ...]
    reference_altitude_m: float
    boundary_layer_top_m: float
    scalars: dict[str, float | Distribution]

    @property
    def draws(self) -> tuple[str, ...]:
        """The sampled scalars (each a ``wind.NAME`` column), in a fixed order."""
        return tuple(k for k in _SAMPLED if isinstance(self.scalars[k], Distribution))

    def profile(self, u: Mapping[str, float]) -> tuple[dict[str, float], dict[str, list]]:
        """(sampled scalars by ``wind.NAME``, the ``vehicle.wind.*`` lists) for the uniform
        numbers ``u`` (one per name in :attr:`draws`)."""
        values = {}
        for key in _SAMPLED:
            spec = self.scalars[key]
            values[key] = (float(spec.sample(u[key])) if isinstance(spec, Distribution)
                           else float(spec))
        z = np.asarray(self.altitude_m)
        shear = (np.minimum(z, self.boundary_layer_top_m) / self.reference_altitude_m
                 ) ** values["shear_exponent"]
        speed = values["speed_m_s"] * shear
        direction = np.mod(values["direction_deg"] % 360.0
                           + values["veer_deg_per_km"] * (z - self.reference_altitude_m) / 1e3,
                           360.0)
        lists = {"altitude_m": [float(a) for a in z], "speed_m_s": [float(s) for s in speed],
                 "direction_deg": [float(d) for d in direction]}
        columns = {f"wind.{k}": values[k] for k in self.draws}
        if "direction_deg" in columns:
            columns["wind.direction_deg"] %= 360.0
        return columns, lists


@dataclass(frozen=True, slots=True)
class ProfileListWind:
    """Measured profiles, one drawn per run."""

    profiles: tuple[dict[str, list[float]], ...]

    @property
    def draws(self) -> tuple[str, ...]:
        """One draw: the profile."""
        return ("profile",)

    def profile(self, u: Mapping[str, float]) -> tuple[dict[str, float], dict[str, list]]:
        """(``{"wind.profile": index}``, that profile's lists)."""
        i = min(int(u["profile"] * len(self.profiles)), len(self.profiles) - 1)
        return {"wind.profile": float(i)}, {k: list(v) for k, v in self.profiles[i].items()}


def _scalar(spec: Mapping[str, Any], key: str) -> float | Distribution:
    value = spec.get(key, _DEFAULTS.get(key))
    if value is None:
        raise DistributionError(f"{key}: required (a number or a distribution)")
    if isinstance(value, Mapping):
        try:
            return parse(value, None)
        except DistributionError as exc:
            raise DistributionError(f"{key}: {exc}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise DistributionError(f"{key} = {value!r}: must be a number or a distribution")
    return float(value)


def _check_lists(profile: Mapping[str, Any], where: str) -> dict[str, list[float]]:
    if not isinstance(profile, Mapping) or set(profile) != set(LIST_KEYS):
        raise DistributionError(f"{where}: must be a mapping of exactly {', '.join(LIST_KEYS)}")
    try:
        build(WindParams, dict(profile))
    except ParameterError as exc:
        raise DistributionError(f"{where}.{exc}") from None
    return {k: [float(v) for v in profile[k]] for k in LIST_KEYS}


def parse_wind(spec: Mapping[str, Any]) -> PowerLawWind | ProfileListWind:
    """The ``wind:`` block of a dispersion file (module docstring)."""
    if not isinstance(spec, Mapping):
        raise DistributionError("must be a mapping")
    if "profiles" in spec:
        if set(spec) != {"profiles"}:
            raise DistributionError("'profiles' stands alone (a list of measured profiles)")
        items = spec["profiles"]
        if not isinstance(items, list) or not items:
            raise DistributionError("profiles: must be a non-empty list")
        return ProfileListWind(tuple(_check_lists(p, f"profiles[{i}]")
                                     for i, p in enumerate(items)))
    allowed = {"altitude_m", "reference_altitude_m", "boundary_layer_top_m", *_SAMPLED}
    unknown = sorted(set(spec) - allowed)
    if unknown:
        raise DistributionError(f"unknown key '{unknown[0]}' (allowed: "
                                f"{', '.join(sorted(allowed))}, or 'profiles')")
    levels = spec.get("altitude_m")
    if (not isinstance(levels, list) or len(levels) < 2
            or any(isinstance(a, bool) or not isinstance(a, (int, float)) for a in levels)
            or levels[0] != 0 or any(b <= a for a, b in zip(levels, levels[1:], strict=False))):
        raise DistributionError(f"altitude_m = {levels!r}: must be a strictly increasing list "
                                "of heights above the pad starting at 0")
    ref = spec.get("reference_altitude_m", 10.0)
    if isinstance(ref, bool) or not isinstance(ref, (int, float)) or not 0.0 < ref < 1e4:
        raise DistributionError(f"reference_altitude_m = {ref!r}: must be in (0, 10000) m")
    top = spec.get("boundary_layer_top_m", 500.0)
    if isinstance(top, bool) or not isinstance(top, (int, float)) or not ref <= top < 1e5:
        raise DistributionError(f"boundary_layer_top_m = {top!r}: must be in "
                                f"[reference_altitude_m, 100000) m")
    scalars = {k: _scalar(spec, k) for k in _SAMPLED}
    for key in ("speed_m_s", "shear_exponent"):
        value = scalars[key]
        low = float(value.sample(0.0)) if isinstance(value, Distribution) else value
        if low < 0.0:
            raise DistributionError(f"{key}: can be negative; must be >= 0 (give it "
                                    "bounds [0, ...])")
    return PowerLawWind(tuple(float(a) for a in levels), float(ref), float(top), scalars)
