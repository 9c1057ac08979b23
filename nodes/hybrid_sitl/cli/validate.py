"""``hybrid-sitl validate [CASE ...]``: the papers' cases against their tables."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from hybrid_sitl.cli.common import REPO


def register(sub: Any) -> None:
    """Add the ``validate`` parser."""
    v = sub.add_parser("validate", help="run the papers' validation cases and print the table")
    v.add_argument("cases", nargs="*")
    v.add_argument("--out", type=Path, default=REPO / "reports" / "validation")
    v.add_argument("--markdown", type=Path, metavar="FILE",
                   help="also write the table into FILE (between its markers; "
                        "docs/validation.md)")
    v.set_defaults(func=cmd_validate)


def cmd_validate(args: argparse.Namespace) -> int:
    """``hybrid-sitl validate``."""
    from hybrid_sitl.validation import run_validation

    return run_validation(args.cases, args.out, markdown=args.markdown)
