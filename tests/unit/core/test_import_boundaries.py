"""The layers import only downwards: models -> components -> engine -> nodes -> cli.

Read from the source (``ast``), so a lazy import inside a function counts too: models
import neither ROS (rclpy, message packages) nor the layers above them, nor plotting or
YAML; components never import ROS; the engine, io and summaries stay ROS-free (the graph's
rclpy code lives in ``nodes/``).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[3] / "nodes" / "hybrid_sitl"
ROS = ("rclpy", "rosgraph_msgs", "std_msgs", "sensor_msgs", "nav_msgs", "geometry_msgs",
       "builtin_interfaces", "std_srvs", "rcl_interfaces", "hybrid_msgs")
ABOVE_MODELS = tuple(f"hybrid_sitl.{p}" for p in
                     ("components", "engine", "nodes", "io", "cli", "summary", "campaign"))
FORBIDDEN = {
    "models": ROS + ABOVE_MODELS + ("matplotlib", "yaml"),
    "components": ROS + tuple(f"hybrid_sitl.{p}" for p in ("engine", "nodes", "cli", "io")),
    "engine": ROS + ("hybrid_sitl.nodes", "hybrid_sitl.cli"),
    "io": ROS + ("hybrid_sitl.nodes", "hybrid_sitl.cli"),
    "summary": ROS + ("hybrid_sitl.nodes", "hybrid_sitl.cli", "matplotlib"),
}


def imports(path: Path) -> list[tuple[int, str]]:
    """(line, module) of every import in ``path``, relative imports resolved."""
    tree = ast.parse(path.read_text(), str(path))
    package = ".".join(("hybrid_sitl", *path.relative_to(PKG).parent.parts))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                out.append((node.lineno, f"{base}.{node.module}" if node.module else base))
            else:
                out.append((node.lineno, node.module or ""))
    return out


@pytest.mark.parametrize("layer", sorted(FORBIDDEN))
def test_layer_imports_only_downwards(layer: str) -> None:
    bad = []
    for path in sorted((PKG / layer).rglob("*.py")):
        for line, module in imports(path):
            for prefix in FORBIDDEN[layer]:
                if module == prefix or module.startswith(prefix + "."):
                    bad.append(f"{path.relative_to(PKG)}:{line} imports {module}")
    assert not bad, "\n".join(bad)


def test_the_check_sees_imports() -> None:
    """The checker finds a top-level and a function-level import (it is not vacuous)."""
    found = [m for _, m in imports(PKG / "nodes" / "container.py")]
    assert "rclpy" in found and "hybrid_sitl.summary" in found
