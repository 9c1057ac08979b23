"""Model warnings as one line in the run's log format: ``[node] [WARN] what it means``.

A model that leaves its validated envelope says so with :class:`ModelWarning` (one line
saying what it means for the result); a note known to be harmless (a table gap filled from
its neighbours) is a :class:`ModelNotice`, which goes to the debug log (shown with
``HYBRID_SITL_DEBUG=1``). :func:`install` replaces Python's warning display (file, line and
the source line under it) in every process of a run: the CLI (batch engine), the container
and isolated nodes. The node named in the line is the one being built or stepped
(:func:`attribute`), else the process's own name.
"""

from __future__ import annotations

import os
import sys
import warnings
from typing import TextIO

from hybrid_sitl.models.errors import ModelNotice

__all__ = ["attribute", "install"]

_source = ["hybrid-sitl"]


def attribute(node: str) -> None:
    """Name the node whose work raises the warnings from now on."""
    _source[0] = node.lstrip("/") or _source[0]


def install(process: str) -> None:
    """Show warnings as one log line each, attributed to the node at work (or ``process``)."""
    _source[0] = process
    debug = os.environ.get("HYBRID_SITL_DEBUG") == "1"

    def show(message: Warning | str, category: type[Warning], filename: str, lineno: int,
             file: TextIO | None = None, line: str | None = None) -> None:
        if issubclass(category, ModelNotice) and not debug:
            return
        severity = "DEBUG" if issubclass(category, ModelNotice) else "WARN"
        text = " ".join(str(message).split())
        print(f"[{_source[0]}] [{severity}] {text}", file=file or sys.stdout, flush=True)

    warnings.showwarning = show

