"""Run summaries: pure functions of the recorded message stream (graph and batch alike)."""
