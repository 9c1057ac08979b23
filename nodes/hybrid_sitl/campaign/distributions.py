"""The distributions a dispersion can take, each optionally truncated to bounds.

Sampling is by the inverse of the cumulative distribution (closed forms; the normal's
through ``scipy.special.ndtr``/``ndtri``), restricted to the bounds:
``x = F^-1(F(lo) + u (F(hi) - F(lo)))`` for ``u`` uniform in [0, 1), so a truncated normal
(or uniform, or triangular) is drawn exactly with one uniform number per sample and never
by rejection (the number of draws per run is fixed, whatever the bounds).

- ``normal``: ``mean`` (default: the scenario's value), ``std`` > 0.
- ``uniform``: ``low`` < ``high``.
- ``triangular``: ``low`` <= ``mode`` <= ``high`` (``mode`` default: the scenario's value),
  ``low`` < ``high``.

``bounds: [lo, hi]`` (either may be ``.inf``/``-.inf``) truncates any of them; bounds must
contain the distribution's mean (refused otherwise: the dispersion would not be around the
value it claims).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import special

__all__ = ["KINDS", "Distribution", "parse"]

KINDS = ("normal", "uniform", "triangular")
_KEYS = {"normal": ("mean", "std"), "uniform": ("low", "high"),
         "triangular": ("low", "mode", "high")}


class DistributionError(ValueError):
    """A dispersion's distribution is not well defined (message says what is allowed)."""


@dataclass(frozen=True, slots=True)
class Distribution:
    """One parameter's distribution: ``kind`` with its ``shape`` values, truncated to
    ``[lo, hi]``."""

    kind: str
    shape: tuple[float, ...]
    lo: float = -math.inf
    hi: float = math.inf

    def cdf(self, x: np.ndarray | float) -> np.ndarray:
        """The untruncated cumulative distribution F(x)."""
        x = np.asarray(x, dtype=float)
        if self.kind == "normal":
            mean, std = self.shape
            return special.ndtr((x - mean) / std)
        if self.kind == "uniform":
            low, high = self.shape
            return np.clip((x - low) / (high - low), 0.0, 1.0)
        a, c, b = self.shape
        with np.errstate(divide="ignore", invalid="ignore"):
            rising = np.where(c > a, (x - a) ** 2 / ((b - a) * (c - a)), 0.0)
            falling = np.where(b > c, 1.0 - (b - x) ** 2 / ((b - a) * (b - c)), 1.0)
        return np.where(x <= a, 0.0, np.where(x >= b, 1.0, np.where(x <= c, rising, falling)))

    def ppf(self, p: np.ndarray | float) -> np.ndarray:
        """The inverse of :meth:`cdf` for p in [0, 1]."""
        p = np.asarray(p, dtype=float)
        if self.kind == "normal":
            mean, std = self.shape
            return mean + std * special.ndtri(p)
        if self.kind == "uniform":
            low, high = self.shape
            return low + p * (high - low)
        a, c, b = self.shape
        split = (c - a) / (b - a)
        return np.where(p < split, a + np.sqrt(p * (b - a) * (c - a)),
                        b - np.sqrt(np.clip(1.0 - p, 0.0, None) * (b - a) * (b - c)))

    @property
    def mean(self) -> float:
        """The mean of the untruncated distribution."""
        if self.kind == "normal":
            return self.shape[0]
        return sum(self.shape) / len(self.shape)

    def sample(self, u: np.ndarray | float) -> np.ndarray:
        """Samples for uniform numbers ``u`` in [0, 1) (array in, array out)."""
        a, b = float(self.cdf(self.lo)), float(self.cdf(self.hi))
        x = self.ppf(a + np.asarray(u, dtype=float) * (b - a))
        return np.clip(x, self.lo, self.hi)


def _number(spec: Mapping[str, Any], key: str) -> float:
    value = spec[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DistributionError(f"{key} = {value!r}: must be a number")
    if not math.isfinite(value):
        raise DistributionError(f"{key} = {value!r}: must be finite")
    return float(value)


def parse(spec: Mapping[str, Any], nominal: float | None) -> Distribution:
    """A :class:`Distribution` from its YAML mapping (``distribution``, its values,
    optional ``bounds``); ``nominal`` is the scenario's value (the default mean / mode;
    None: they must be given)."""
    kind = spec.get("distribution")
    if kind not in KINDS:
        raise DistributionError(f"distribution = {kind!r}: must be one of {', '.join(KINDS)}")
    allowed = {"distribution", "bounds", *_KEYS[kind]}
    unknown = sorted(set(spec) - allowed)
    if unknown:
        raise DistributionError(f"unknown key '{unknown[0]}' for a {kind} distribution "
                                f"(allowed: {', '.join(sorted(allowed))})")
    defaults = {} if nominal is None else {"mean": nominal, "mode": nominal}
    values = {}
    for key in _KEYS[kind]:
        if key not in spec and key not in defaults:
            raise DistributionError(f"a {kind} distribution needs '{key}'")
        values[key] = _number(spec, key) if key in spec else float(defaults[key])
    if kind == "normal" and not values["std"] > 0.0:
        raise DistributionError(f"std = {values['std']!r}: must be > 0")
    if kind in ("uniform", "triangular") and not values["low"] < values["high"]:
        raise DistributionError(f"low = {values['low']!r}, high = {values['high']!r}: "
                                "low must be < high")
    if kind == "triangular" and not values["low"] <= values["mode"] <= values["high"]:
        raise DistributionError(f"mode = {values['mode']!r}: must be in [low, high] = "
                                f"[{values['low']!r}, {values['high']!r}]")
    lo, hi = -math.inf, math.inf
    if "bounds" in spec:
        bounds = spec["bounds"]
        if (not isinstance(bounds, list) or len(bounds) != 2
                or any(isinstance(b, bool) or not isinstance(b, (int, float)) for b in bounds)
                or any(math.isnan(b) for b in bounds)):
            raise DistributionError(f"bounds = {bounds!r}: must be a list [lo, hi] of numbers")
        lo, hi = float(bounds[0]), float(bounds[1])
        if not lo < hi:
            raise DistributionError(f"bounds = {bounds!r}: lo must be < hi")
    dist = Distribution(kind, tuple(values[k] for k in _KEYS[kind]), lo, hi)
    if not lo <= dist.mean <= hi:
        raise DistributionError(f"bounds [{lo:g}, {hi:g}] exclude the mean {dist.mean:g}")
    return dist
