"""The campaign tests' toy flight (``campaign_toys.toy_data``) as a scenario file."""

from __future__ import annotations

from pathlib import Path

import pytest
from campaign_toys import THRUST_CURVE, toy_data

from hybrid_sitl import scenario as scenario_mod
from hybrid_sitl.campaign.runner import write_scenario


@pytest.fixture(scope="session")
def toy_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The toy scenario as a parameter file."""
    folder = tmp_path_factory.mktemp("toy")
    curve = folder / "curve.csv"
    curve.write_text(THRUST_CURVE)
    path = folder / "toy_flight.yaml"
    write_scenario(toy_data(curve), path)
    return path


@pytest.fixture(scope="session")
def toy(toy_path: Path) -> scenario_mod.Scenario:
    """The toy scenario, loaded and validated."""
    return scenario_mod.load(toy_path)
