"""Seeding: every run's draw is a pure function of (campaign seed, run index), the numpy
SeedSequence spawn tree; independent of how many runs there are, of the order they are
drawn in and of the other dispersions in the file."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hybrid_sitl.campaign import dispersions
from hybrid_sitl.campaign.sampling import run_seed, sample, uniform

TWO = """
dispersions:
  vehicle.mass.dry_mass_kg: {distribution: normal, std: 0.3}
  vehicle.rail.elevation_deg: {distribution: uniform, low: 84.0, high: 86.0}
"""
ONE = """
dispersions:
  vehicle.mass.dry_mass_kg: {distribution: normal, std: 0.3}
"""


def _load(tmp_path: Path, text: str, toy) -> dispersions.Dispersions:
    path = tmp_path / "d.yaml"
    path.write_text(text)
    return dispersions.load(path, toy.data, toy.nodes)


def test_run_seed_is_the_spawned_child() -> None:
    children = np.random.SeedSequence(42).spawn(10)
    for i in (0, 3, 9):
        assert run_seed(42, i) == int(children[i].generate_state(1, np.uint32)[0])
    assert len({run_seed(42, i) for i in range(1000)}) == 1000
    assert run_seed(42, 0) != run_seed(43, 0)


def test_draws_do_not_depend_on_order_or_on_other_dispersions(tmp_path: Path, toy) -> None:
    two, one = _load(tmp_path, TWO, toy), _load(tmp_path, ONE, toy)
    forward = [sample(two, 5, i) for i in range(6)]
    backward = [sample(two, 5, i) for i in reversed(range(6))][::-1]
    assert forward == backward
    for i in range(6):
        assert sample(one, 5, i).inputs["vehicle.mass.dry_mass_kg"] == \
            forward[i].inputs["vehicle.mass.dry_mass_kg"]
        assert sample(one, 5, i).seed == forward[i].seed
    assert len({s.inputs["vehicle.mass.dry_mass_kg"] for s in forward}) == 6


def test_inputs_follow_their_distribution(tmp_path: Path, toy) -> None:
    """2000 runs: the dry mass N(15, 0.3) and the elevation U(84, 86) have their moments
    (4 standard errors on the means, 6 % on the standard deviations)."""
    two = _load(tmp_path, TWO, toy)
    m = np.array([sample(two, 1, i).inputs["vehicle.mass.dry_mass_kg"] for i in range(2000)])
    e = np.array([sample(two, 1, i).inputs["vehicle.rail.elevation_deg"] for i in range(2000)])
    assert abs(m.mean() - 15.0) < 4 * 0.3 / np.sqrt(2000)
    assert abs(m.std(ddof=1) / 0.3 - 1.0) < 0.06
    assert abs(e.mean() - 85.0) < 4 * (2 / np.sqrt(12)) / np.sqrt(2000)
    assert 84.0 <= e.min() and e.max() <= 86.0
    assert abs(np.corrcoef(m, e)[0, 1]) < 0.1      # independent streams


def test_uniform_streams_are_uniform() -> None:
    u = np.array([uniform(0, i, "x") for i in range(4000)])
    assert abs(u.mean() - 0.5) < 4 * np.sqrt(1 / 12) / np.sqrt(4000)
    assert 0.0 <= u.min() and u.max() < 1.0
