"""``hybrid-sitl launch-file SCENARIO``: the run as a ROS 2 YAML launch file."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from hybrid_sitl.cli.common import default_bag


def register(sub: Any) -> None:
    """Add the ``launch-file`` parser."""
    lf = sub.add_parser("launch-file", help="write the scenario as a ROS 2 YAML launch file")
    lf.add_argument("scenario", type=Path)
    lf.add_argument("--out", type=Path, help="default: SCENARIO.launch.yaml")
    lf.add_argument("--bag", type=Path, help="bag the recorder creates (default bags/...)")
    lf.add_argument("--isolate", action="append", default=[], metavar="NODE",
                    help="an entry of its own for NODE ('all': every node), as run --isolate")
    lf.set_defaults(func=cmd_launch_file)


def cmd_launch_file(args: argparse.Namespace) -> int:
    """``hybrid-sitl launch-file``."""
    from hybrid_sitl import scenario as scenario_mod
    from hybrid_sitl.engine.launch_file import write_launch_file

    scen = scenario_mod.load(args.scenario)
    out = args.out or args.scenario.with_suffix(".launch.yaml")
    bag = args.bag or default_bag(args.scenario)
    print(write_launch_file(scen.path, scen.data, scen.nodes, out, bag,
                            (*scen.clock.isolate, *args.isolate)))
    return 0
