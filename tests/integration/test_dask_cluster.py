"""Campaigns on a real Dask cluster: ``dask scheduler`` and ``dask worker`` started as
separate processes on loopback (free ports chosen by the scheduler itself, found through
its scheduler file), bounded in time and stopped afterwards with no process left; the
LocalCluster binds loopback only; the graph engine through a campaign (slow)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import psutil
import pytest

from hybrid_sitl import scenario as scenario_mod
from hybrid_sitl.campaign import dispersions, montecarlo
from hybrid_sitl.campaign.runner import fly, write_scenario

REPO = Path(__file__).resolve().parents[2]
DASK = str(Path(sys.executable).parent / "dask")
DISPERSIONS = """
dispersions:
  vehicle.mass.dry_mass_kg: {distribution: normal, std: 1.0, bounds: [12, 18]}
  vehicle.rail.elevation_deg: {distribution: uniform, low: 80.0, high: 90.0}
  vehicle.wind.gust_intensity_m_s: {distribution: uniform, low: 0.0, high: 1.0}
"""


def _toy(tmp: Path) -> scenario_mod.Scenario:
    """The campaign unit tests' toy flight (tests/unit/campaign/conftest.py)."""
    sys.path.insert(0, str(REPO / "tests" / "unit" / "campaign"))
    try:
        from campaign_toys import THRUST_CURVE, toy_data
    finally:
        sys.path.pop(0)
    (tmp / "curve.csv").write_text(THRUST_CURVE)
    write_scenario(toy_data(tmp / "curve.csv"), tmp / "toy.yaml")
    return scenario_mod.load(tmp / "toy.yaml")


def _campaign(tmp: Path, runs: int, **kw) -> montecarlo.Campaign:
    tmp.mkdir(parents=True, exist_ok=True)
    scen = _toy(tmp)
    (tmp / "disp.yaml").write_text(DISPERSIONS)
    return montecarlo.Campaign(scen, dispersions.load(tmp / "disp.yaml", scen.data,
                                                      scen.nodes), runs, 9, **kw)


def _listening(pids: list[int]) -> set[str]:
    """The addresses the processes listen on (``ip`` or ``ip:port pid`` off loopback)."""
    out = set()
    for conn in psutil.net_connections(kind="inet"):
        if conn.pid in pids and conn.status == psutil.CONN_LISTEN:
            ip = conn.laddr.ip
            out.add(ip if ip == "127.0.0.1" else f"{ip}:{conn.laddr.port} pid {conn.pid}")
    return out


def _stop(procs: list[subprocess.Popen]) -> list[psutil.Process]:
    """SIGTERM each process group, SIGKILL after 20 s; every process that was in them."""
    tree = []
    for p in procs:
        try:
            tree += [psutil.Process(p.pid), *psutil.Process(p.pid).children(recursive=True)]
        except psutil.NoSuchProcess:
            pass
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGTERM)
    for p in procs:
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait(timeout=10)
    return tree


@pytest.fixture
def dask_cluster(tmp_path: Path) -> Iterator[tuple[str, list[int]]]:
    """(scheduler address, pids of the scheduler and worker processes)."""
    from dask.distributed import Client

    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        p for p in (str(REPO / "nodes"), os.environ.get("PYTHONPATH")) if p)}
    sched_file = tmp_path / "scheduler.json"
    procs = [subprocess.Popen(
        [DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
         "--dashboard-address", "127.0.0.1:0", "--scheduler-file", str(sched_file),
         "--idle-timeout", "600"], env=env, start_new_session=True,
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    tree: list[psutil.Process] = []
    try:
        deadline = time.monotonic() + 60.0
        while not sched_file.exists() and time.monotonic() < deadline:
            assert procs[0].poll() is None, "dask scheduler exited"
            time.sleep(0.1)
        assert sched_file.exists(), "dask scheduler did not start within 60 s"
        procs.append(subprocess.Popen(
            [DASK, "worker", "--scheduler-file", str(sched_file), "--host", "127.0.0.1",
             "--nworkers", "2", "--nthreads", "1", "--no-dashboard",
             "--dashboard-address", "127.0.0.1:0", "--death-timeout", "60"],
            env=env, start_new_session=True, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL))
        with Client(scheduler_file=str(sched_file), timeout=30) as client:
            client.wait_for_workers(2, timeout=90)
            address = client.scheduler.address
            pids = [p.pid for p in procs]
            pids += [c.pid for p in procs for c in psutil.Process(p.pid).children(recursive=True)]
        yield address, pids
    finally:
        tree = _stop(procs)
    _, alive = psutil.wait_procs(tree, timeout=15)
    assert alive == [], f"left behind: {alive}"


def test_campaign_on_separate_scheduler_and_worker_processes(tmp_path: Path,
                                                             dask_cluster) -> None:
    """The rows from the cluster are the rows of the same runs flown in this process."""
    address, pids = dask_cluster
    assert address.startswith("tcp://127.0.0.1:")
    assert _listening(pids) == {"127.0.0.1"}
    c = _campaign(tmp_path, 3)
    rows = montecarlo.run(c, tmp_path / "out", scheduler=address)
    local = [fly(c.spec(i)) for i in range(3)]
    strip = lambda rs: [{k: v for k, v in r.items() if k != "wall_s"} for r in rs]  # noqa: E731
    assert strip(rows) == strip(local)
    assert all(r["status"] == "ok" for r in rows)
    assert (tmp_path / "out" / "results.csv").exists()


def test_a_bad_scheduler_address_is_one_line(tmp_path: Path) -> None:
    from hybrid_sitl.campaign.cluster import open_client
    from hybrid_sitl.params import ScenarioError

    with pytest.raises(ScenarioError, match="--scheduler tcp://127.0.0.1:9: cannot connect"):
        with open_client(scheduler="tcp://127.0.0.1:9", connect_timeout_s=2.0):
            pass


def test_local_cluster_is_loopback_only_and_leaves_nothing() -> None:
    from hybrid_sitl.campaign.cluster import open_client

    me = psutil.Process()
    before = {p.pid for p in me.children(recursive=True)}
    with open_client(workers=2) as client:
        # new children: the two worker processes (and multiprocessing's resource tracker,
        # which lives as long as this process and is not the cluster's)
        workers = [p for p in me.children(recursive=True) if p.pid not in before
                   and "resource_tracker" not in " ".join(p.cmdline())]
        assert len(workers) == 2
        assert len(client.scheduler_info()["workers"]) == 2
        assert _listening([me.pid, *(w.pid for w in workers)]) == {"127.0.0.1"}
    _, alive = psutil.wait_procs(workers, timeout=15)
    assert alive == []


@pytest.mark.slow
def test_graph_engine_campaign_matches_the_batch_rows(tmp_path: Path, graph_env,
                                                      monkeypatch) -> None:
    """Two short runs (2 s of sim) in the ROS graph, each worker on its own ROS_DOMAIN_ID:
    the same rows as the batch engine gives (graph == batch)."""
    for key in ("FASTRTPS_DEFAULT_PROFILES_FILE", "PYTHONPATH", "ROS_LOG_DIR"):
        monkeypatch.setenv(key, graph_env[key])
    base = int(graph_env["ROS_DOMAIN_ID"])
    graph = _campaign(tmp_path / "g", 2, engine="graph", t_end_s=2.0)
    batch = _campaign(tmp_path / "b", 2, t_end_s=2.0)
    rows_g = montecarlo.run(graph, tmp_path / "g" / "out", workers=2, domain_base=base)
    rows_b = montecarlo.run(batch, tmp_path / "b" / "out", workers=2)
    assert [r["status"] for r in rows_g] == ["ok", "ok"], [r["error"] for r in rows_g]
    for g, b in zip(rows_g, rows_b, strict=True):
        for key in ("apogee_m", "max_q_pa", "max_acceleration_m_s2", "steps", "events"):
            assert g[key] == b[key], key
