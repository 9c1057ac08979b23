"""Fixtures of the replay tests: a recorded Phoenix-1A flight (batch engine, to 56 s) whose
main parachute opens early (``recovery.main_altitude_m`` 4900 m, 266 m below apogee, so
drogue and main both happen within the short run), the same bag in sqlite3, and bags
derived from it (a topic left out, other custom data)."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

import pytest

from hybrid_sitl.cli import main
from hybrid_sitl.io.bags import BagWriter, bag_info, read_raw

REPO = Path(__file__).resolve().parents[3]
PHOENIX = REPO / "params" / "phoenix_1a_flight.yaml"
MAIN_LINE = "      main_altitude_m: 457.2     # 1500 ft (assumed; the FC default)\n"
RECORDED_MAIN_M = 4900.0
T_END_S = 56.0


def early_main_scenario(path: Path) -> Path:
    """Phoenix-1A with the main at 4900 m above the pad (one line of the file changed)."""
    text = PHOENIX.read_text()
    assert text.count(MAIN_LINE) == 1
    path.write_text(text.replace(MAIN_LINE, f"      main_altitude_m: {RECORDED_MAIN_M}\n"))
    return path


def copy_bag(src: Path, dst: Path, storage: str = "mcap", *,
             drop: Iterable[str] = (), custom_data: dict[str, str] | None = None) -> Path:
    """The messages of ``src`` as they are stored (log times, bytes) in a new bag of
    ``storage``; ``drop`` topics left out; ``custom_data`` replaces the source's."""
    info = bag_info(src)
    dropped = set(drop)
    types = {t.name: t.type for t in info.topics if t.name not in dropped}
    custom = info.custom_data if custom_data is None else custom_data
    with BagWriter(dst, storage=storage, topics=types, custom_data=custom) as w:
        for rec in read_raw(src, list(types)):
            w.write(rec.topic, rec.t_ns, rec.data)
    return dst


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
