"""``hybrid-sitl bag info|verify|recover PATH``."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from hybrid_sitl.params import ScenarioError


def register(sub: Any) -> None:
    """Add the ``bag`` parser."""
    b = sub.add_parser("bag", help="bag tools")
    b.add_argument("action", choices=("info", "verify", "recover"))
    b.add_argument("path", type=Path)
    b.set_defaults(func=cmd_bag)


def cmd_bag(args: argparse.Namespace) -> int:
    """``hybrid-sitl bag info|verify|recover``."""
    from hybrid_sitl import io

    if not args.path.exists():
        raise ScenarioError(f"{args.path}: no such bag")
    try:
        if args.action == "info":
            print(io.format_info(io.bag_info(args.path)))
            return 0
        if args.action == "verify":
            report = io.verify(args.path)
            print(report)
            return 0 if report.ok else 1
        print(io.format_recover_report(io.recover(args.path)))
        return 0
    except io.BagError as exc:
        raise ScenarioError(str(exc)) from None
