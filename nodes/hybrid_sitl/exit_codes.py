"""The one home of the process exit codes of the CLI, the launcher and every node.

0 success; 1 the run failed (a node died, a component raised), or ``replay --into`` found
the outputs different from the recorded ones (as ``diff`` exits 1); 2 bad input (scenario,
parameter, bag, URL: one line naming it); 3 a stall (a participant did not report a step
within ``stall_timeout_s``) or a strict-lockstep violation; 4 participants never came up;
128 + N when stopped by signal N (130 SIGINT, 143 SIGTERM), as shells report it.
"""

from __future__ import annotations

import signal

OK = 0
RUN_FAILED = 1
DIFFERENT = 1     # replay --into: an event appeared, disappeared or moved (as diff(1))
BAD_INPUT = 2
STALL = 3
STARTUP = 4


def interrupted(signum: int) -> int:
    """The exit code of a run stopped by signal ``signum`` (130 for SIGINT)."""
    return 128 + int(signum)


SIGINT = interrupted(signal.SIGINT)
SIGTERM = interrupted(signal.SIGTERM)

REASONS = {RUN_FAILED: "a node failed", BAD_INPUT: "bad parameter", STALL: "stall",
           STARTUP: "participants never came up"}
