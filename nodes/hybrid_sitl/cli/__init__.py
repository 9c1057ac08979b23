"""The ``hybrid-sitl`` command (``./hybrid-sitl`` at the repository root).

    hybrid-sitl run SCENARIO [options]          fly a scenario (ROS graph or batch engine)
    hybrid-sitl validate [CASE ...]             the papers' cases against their tables
    hybrid-sitl acs-study                       ACS limit cycle vs minimum impulse bit
    hybrid-sitl launch-file SCENARIO            the run as a ROS 2 YAML launch file
    hybrid-sitl bag info|verify|recover|export BAG   bag tools
    hybrid-sitl report BAG --out DIR            figures and index.html of a run
    hybrid-sitl replay BAG [--into NODE]        a bag on the sim clock; avionics regression
    hybrid-sitl montecarlo SCENARIO ...         Monte Carlo campaign on Dask
    hybrid-sitl optimise SCENARIO --vary ...    design optimisation on Dask

Each command lives in its own module of this package and registers its parser in
:data:`COMMANDS`. Exit codes: :mod:`hybrid_sitl.exit_codes`.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from importlib import import_module

from hybrid_sitl import exit_codes, notices
from hybrid_sitl.params import ScenarioError

# Modules of this package with ``register(subparsers)``; each sets ``func`` on its parser.
COMMANDS = ("run", "validate", "acs_study", "launch_file", "bag", "report", "replay",
            "montecarlo", "optimise")


def parser() -> argparse.ArgumentParser:
    """The whole command line."""
    p = argparse.ArgumentParser(prog="hybrid-sitl",
                                description="Software-in-the-loop simulator for hybrid "
                                            "rockets on ROS 2.")
    sub = p.add_subparsers(dest="command", required=True)
    for name in COMMANDS:
        import_module(f"{__name__}.{name}").register(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point: parse, dispatch, turn bad input into one line and exit code 2."""
    args = parser().parse_args(argv)
    # the command line as given (a bag records it): argv when called in-process
    args.command_line = ["hybrid-sitl", *(sys.argv[1:] if argv is None else argv)]
    os.environ.setdefault("MPLBACKEND", "Agg")
    notices.install("hybrid-sitl")
    func: Callable[[argparse.Namespace], int] = args.func
    try:
        return func(args)
    except ScenarioError as exc:
        print(f"hybrid-sitl: {exc}", file=sys.stderr)
        return exit_codes.BAD_INPUT
    except KeyboardInterrupt:
        print("hybrid-sitl: interrupted", file=sys.stderr)
        return exit_codes.SIGINT
