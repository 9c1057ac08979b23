"""Run a user's node (a plain ROS shell's python3 script) beside a hybrid-sitl run."""

from __future__ import annotations

import subprocess
from pathlib import Path

from conftest_graph import cli, stop_user_node


def run_with_user_node(script: Path, scenario: Path, env: dict[str, str],
                       user_env: dict[str, str], cwd: Path, run_args: list[str],
                       timeout: float = 1500.0) -> tuple[subprocess.CompletedProcess, str]:
    """Start ``script --ros-args --params-file scenario`` with ``user_env``, run
    ``hybrid-sitl run scenario RUN_ARGS`` to completion, stop the script; return the run's
    result and the script's output."""
    log_path = cwd / f"{script.stem}.log"
    with log_path.open("w") as log:
        node = subprocess.Popen(["python3", str(script), "--ros-args", "--params-file",
                                 str(scenario)], env=user_env, cwd=cwd, stdout=log,
                                stderr=subprocess.STDOUT, text=True)
        try:
            res = cli(["run", str(scenario), *run_args], env, timeout=timeout)
        finally:
            stop_user_node(node)
    return res, log_path.read_text()
