"""The flight computer as a node: its std_srvs/Trigger services and their interlocks, in a
manual countdown (``--manual``: ``countdown.manual: true``) of the PV-1 static fire in the
ROS graph."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from conftest_graph import REPO, assert_no_orphans, cli_popen, wait_for_node

STATIC = REPO / "params" / "phoenix_1a_static_fire.yaml"


def call(executor, client, timeout_s: float = 20.0):
    from std_srvs.srv import Trigger

    assert client.wait_for_service(timeout_sec=timeout_s)
    future = client.call_async(Trigger.Request())
    deadline = time.monotonic() + timeout_s
    while not future.done() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.1)
    assert future.done()
    return future.result()


@pytest.mark.slow
def test_services_and_interlocks(tmp_path: Path, graph_env: dict,
                                 monkeypatch: pytest.MonkeyPatch) -> None:
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from std_srvs.srv import Trigger

    text = STATIC.read_text().replace("    mode: real ", "    mode: ideal ")
    scenario = tmp_path / "manual.yaml"
    scenario.write_text(text)
    summary = tmp_path / "summary.json"
    # --manual paces the run at the wall clock; 10x keeps the test short, and the backstop
    # leaves the operator (this test) 20 s of wall time before the countdown must be done.
    proc = cli_popen(["run", str(scenario), "--manual", "--rtf", "10", "--t-end", "200",
                      "--no-record", "--no-report", "--quiet", "--summary-json", str(summary)],
                     graph_env)
    for key in ("ROS_DOMAIN_ID", "FASTRTPS_DEFAULT_PROFILES_FILE"):
        monkeypatch.setenv(key, graph_env[key])
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(graph_env["ROS_DOMAIN_ID"]))
    try:
        wait_for_node(graph_env["HYBRID_SITL_TEST_TAG"], "container")
        node = rclpy.create_node("test_operator", context=ctx)
        executor = SingleThreadedExecutor(context=ctx)
        executor.add_node(node)
        clients = {n: node.create_client(Trigger, f"/fc/{n}") for n in
                   ("arm", "disarm", "launch", "abort")}
        refused = call(executor, clients["launch"], timeout_s=60.0)
        assert not refused.success and "armed" in refused.message
        assert not call(executor, clients["disarm"]).success
        assert call(executor, clients["arm"]).success
        refused_again = call(executor, clients["arm"])
        assert not refused_again.success and "pad" in refused_again.message
        assert call(executor, clients["launch"]).success
        out, err = proc.communicate(timeout=600)
        assert proc.returncode == 0, out + err
    finally:
        if proc.poll() is None:
            proc.terminate()
            proc.communicate(timeout=60)
        rclpy.try_shutdown(context=ctx)
    data = json.loads(summary.read_text())
    names = [e["name"] for e in data["events"]]
    assert names.index("ARMED") < names.index("IGNITER_FIRED") < names.index("VALVE_OPENED")
    assert "STATIC_FIRE_COMPLETE" in names and data["peak_thrust_n"] > 2000.0
    assert_no_orphans(graph_env["HYBRID_SITL_TEST_TAG"])
