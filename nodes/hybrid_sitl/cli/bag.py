"""``hybrid-sitl bag info|verify|recover|export BAG``: the bag tools.

    bag info BAG                         what ``ros2 bag info`` prints
    bag verify BAG                       CRCs and counts; exit 1 when a check fails
    bag recover BAG                      repair a bag whose recorder was killed
    bag export BAG --csv DIR [--topics T ...]   one CSV per topic

A missing, truncated or corrupt bag, or a topic the bag does not hold, is one line naming
what is wrong and exit 2 (:mod:`hybrid_sitl.exit_codes`).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from hybrid_sitl.params import ScenarioError


def register(sub: Any) -> None:
    """Add the ``bag`` parser and its actions."""
    b = sub.add_parser("bag", help="bag tools: info, verify, recover, export")
    actions = b.add_subparsers(dest="action", required=True)
    for name, text in (("info", "print what `ros2 bag info` prints"),
                       ("verify", "check CRCs and per-topic counts"),
                       ("recover", "repair a bag whose recorder was killed")):
        a = actions.add_parser(name, help=text)
        a.add_argument("path", type=Path, metavar="BAG")
    e = actions.add_parser("export", help="one CSV per topic")
    e.add_argument("path", type=Path, metavar="BAG")
    e.add_argument("--csv", type=Path, required=True, metavar="DIR",
                   help="directory for the CSV files (created)")
    e.add_argument("--topics", nargs="+", metavar="T", help="only these topics")
    b.set_defaults(func=cmd_bag)


def cmd_bag(args: argparse.Namespace) -> int:
    """Run one bag action; a BagError becomes one line and exit 2."""
    from hybrid_sitl.io import bags

    try:
        if args.action == "info":
            print(bags.format_info(bags.bag_info(args.path)))
            return 0
        if args.action == "verify":
            report = bags.verify(args.path)
            print(report)
            return 0 if report.ok else 1
        if args.action == "recover":
            from hybrid_sitl.io.bags.recover import format_recover_report
            print(format_recover_report(bags.recover(args.path)), end="")
            return 0
        from hybrid_sitl.io.export import export_csv
        for done in export_csv(args.path, args.csv, args.topics):
            print(f"{done.path}: {done.rows} rows, {done.columns} columns ({done.topic})")
        return 0
    except bags.BagError as exc:
        raise ScenarioError(" ".join(str(exc).split())) from None   # one line
