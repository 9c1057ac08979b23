"""The recorded flight the replay tests use and the bags derived from it (a module of its
own: test files import it, and two ``conftest`` modules in one session would shadow each
other's names)."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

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


