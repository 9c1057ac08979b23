"""End-to-end tests reuse the graph fixtures (own domain, process tags)."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "integration"))

from conftest_graph import *  # noqa: E402,F403
