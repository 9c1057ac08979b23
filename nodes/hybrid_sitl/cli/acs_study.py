"""``hybrid-sitl acs-study``: limit-cycle angle against the minimum impulse bit (USU thesis
Fig. 6.17) and phase planes with the switching lines, in the batch engine
(``hybrid_sitl.acs_study``)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from hybrid_sitl.cli.common import REPO


def _floats(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated numbers, got {text!r}") from None
    if not values or any(not v > 0.0 for v in values):
        raise argparse.ArgumentTypeError(f"expected positive numbers, got {text!r}")
    return values


def register(sub: Any) -> None:
    """Add the ``acs-study`` parser."""
    from hybrid_sitl.acs_study import BITS_N_S, THRUSTS_N

    s = sub.add_parser("acs-study", help="sweep the ACS thrust and minimum activation time "
                                         "(USU Fig. 6.17) and plot the phase planes")
    s.add_argument("--out", type=Path, default=REPO / "reports" / "acs_study")
    s.add_argument("--thrusts", type=_floats, default=THRUSTS_N, metavar="N,N,...",
                   help="thrusts of the thrust sweep [N] (t_min = 1 s)")
    s.add_argument("--bits", type=_floats, default=BITS_N_S, metavar="NS,NS,...",
                   help="impulse bits of the t_min sweep [N s] (F = 30.12 N)")
    s.add_argument("--t-end", type=float, default=None, metavar="S",
                   help="sim time of each run [s] (default: the scenario's 60 s)")
    s.add_argument("--no-estimate", action="store_true",
                   help="skip case 4 on the flight computer's estimate")
    s.set_defaults(func=cmd_acs_study)


def cmd_acs_study(args: argparse.Namespace) -> int:
    """``hybrid-sitl acs-study``."""
    from hybrid_sitl.acs_study import run_study

    run_study(args.out, thrusts_n=args.thrusts, bits_n_s=args.bits, t_end_s=args.t_end,
              estimate=not args.no_estimate)
    return 0
