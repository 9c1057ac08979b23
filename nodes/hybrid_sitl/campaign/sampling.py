"""Seeding and sampling of a campaign's runs: a pure function of (campaign seed, run index).

Run ``i`` of a campaign with seed ``S`` draws from ``numpy.random.SeedSequence(S,
spawn_key=(i,))`` (exactly ``SeedSequence(S).spawn(n)[i]`` for any n > i): its simulation
seed (the scenario's ``seed``, which drives sensor noise and gusts) is that sequence's
first 32-bit word, and each dispersed input draws its one uniform number from its own
child ``SeedSequence(S, spawn_key=(i, crc32(name)))``. So a run's inputs depend on neither
the number of workers nor the order in which runs finish, a campaign extended with more
runs (or resumed) keeps the runs it had, and adding a dispersion to a file leaves the
other inputs' draws as they were.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from hybrid_sitl.campaign.dispersions import Dispersions

__all__ = ["Sample", "run_seed", "sample", "uniform"]


@dataclass(frozen=True, slots=True)
class Sample:
    """One run's draw: its simulation seed, the sampled inputs (result columns) and what to
    write into the scenario (by path)."""

    run: int
    seed: int
    inputs: dict[str, float]
    overrides: dict[str, Any]


def run_seed(campaign_seed: int, run: int) -> int:
    """The simulation seed of run ``run`` (a 32-bit integer)."""
    ss = np.random.SeedSequence(campaign_seed, spawn_key=(run,))
    return int(ss.generate_state(1, np.uint32)[0])


def uniform(campaign_seed: int, run: int, name: str) -> float:
    """The uniform number in [0, 1) that input ``name`` of run ``run`` draws."""
    ss = np.random.SeedSequence(campaign_seed, spawn_key=(run, zlib.crc32(name.encode())))
    return float(np.random.default_rng(ss).random())


def sample(disp: Dispersions, campaign_seed: int, run: int) -> Sample:
    """Run ``run``'s inputs (module docstring)."""
    inputs: dict[str, float] = {}
    overrides: dict[str, Any] = {}
    for name, (param, dist) in disp.params.items():
        value = float(dist.sample(uniform(campaign_seed, run, name)))
        if param.integer:
            value = float(round(value))
        inputs[name] = value
        overrides[name] = value
    if disp.wind is not None:
        u = {k: uniform(campaign_seed, run, f"wind.{k}") for k in disp.wind.draws}
        columns, lists = disp.wind.profile(u)
        inputs.update(columns)
        overrides.update({f"vehicle.wind.{k}": v for k, v in lists.items()})
    return Sample(run, run_seed(campaign_seed, run), inputs, overrides)
