"""Fixtures of the replay tests: a recorded Phoenix-1A flight (batch engine, to 56 s) whose
main parachute opens early (``recovery.main_altitude_m`` 4900 m, 266 m below apogee, so
drogue and main both happen within the short run), the same bag in sqlite3, and bags
derived from it (a topic left out, other custom data)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest
from replay_bags import T_END_S, copy_bag, early_main_scenario

from hybrid_sitl.cli import main


@pytest.fixture(scope="session")
def main_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """hybrid-sitl run (batch, seed 0) of the early-main Phoenix-1A to 56 s, MCAP."""
    base = tmp_path_factory.mktemp("early_main")
    scenario = early_main_scenario(base / "phoenix_early_main.yaml")
    bag = base / "bag"
    assert main(["run", str(scenario), "--engine", "batch", "--t-end", str(T_END_S),
                 "--record", str(bag), "--no-report"]) == 0
    return bag


@pytest.fixture(scope="session")
def main_bag_sqlite(main_bag: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return copy_bag(main_bag, tmp_path_factory.mktemp("early_main_db") / "bag", "sqlite3")


@pytest.fixture
def derived_bag(main_bag: Path, tmp_path: Path) -> Callable[..., Path]:
    """``derived_bag(name, drop=..., custom_data=...)``: a copy of the flight in tmp_path."""
    def make(name: str, **kwargs: object) -> Path:
        return copy_bag(main_bag, tmp_path / name, **kwargs)  # type: ignore[arg-type]
    return make
