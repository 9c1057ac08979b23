"""``hybrid-sitl report BAG --out DIR``: a run's figures and an ``index.html`` to open in a
browser (:func:`hybrid_sitl.io.run_report.write_report`). A missing, truncated or corrupt
bag is one line naming what is wrong and exit 2."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from hybrid_sitl.params import ScenarioError


def register(sub: Any) -> None:
    """Add the ``report`` parser."""
    r = sub.add_parser("report", help="figures and index.html of a recorded run")
    r.add_argument("path", type=Path, metavar="BAG")
    r.add_argument("--out", type=Path, required=True, metavar="DIR",
                   help="directory for index.html and the PNG figures (created)")
    r.set_defaults(func=cmd_report)


def cmd_report(args: argparse.Namespace) -> int:
    """Write the report; print the page's path."""
    from hybrid_sitl.io.bags import BagError
    from hybrid_sitl.io.run_report import write_report

    try:
        page = write_report(args.path, args.out)
    except BagError as exc:
        raise ScenarioError(" ".join(str(exc).split())) from None   # one line
    print(f"report: {page}")
    return 0
