"""A recorded Phoenix-1A batch run for the bag tests (its own module: test files import it,
and two ``conftest`` modules in one session would shadow each other's names)."""

from __future__ import annotations

from pathlib import Path

REPO = Path(__file__).resolve().parents[3]
FLIGHT_ARGS = ("--engine", "batch", "--t-end", "20", "--seed", "3", "--no-report")


def record_flight(bag: Path, *extra: str) -> int:
    """``hybrid-sitl run params/phoenix_1a_flight.yaml`` (batch, 20 s) into ``bag``."""
    from hybrid_sitl.cli import main
    return main(["run", str(REPO / "params" / "phoenix_1a_flight.yaml"), *FLIGHT_ARGS,
                 "--record", str(bag), *extra])
