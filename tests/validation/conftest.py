"""The validation runs skip the suite's canonical-message check (tests/conftest.py).

They compare numbers with the papers' tables, and they are the suite's longest batch runs
(minutes of flight at 1-5 ms), where the check costs about half again. The check changes
no number: a component that declares ``canonical_outputs`` passes its messages on as they
are either way (engine/stepper.py). The contract stays tested on every component in
every vehicle mode: tests/integration runs Phoenix-1A (6-DOF), the Sutton booster (1-DOF)
and USU case 4 (3-DOF attitude, ACS controller, slosh) under it in both engines, message
for message, and tests/unit's batch runs through the CLI (flights, static fires, replays)
run under it too.
"""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from hybrid_sitl.engine.batch import CHECK_ENV


@pytest.fixture(autouse=True, scope="module")
def _no_message_check() -> Iterator[None]:
    """Module-wide (before the modules' own module-scoped runs): the check off."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(CHECK_ENV, "0")
        yield
