"""Graph fixtures live in conftest_graph.py (shared with tests/e2e)."""

from conftest_graph import *  # noqa: F403
