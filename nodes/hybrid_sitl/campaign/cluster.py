"""Where campaign runs execute: Dask (``dask.distributed``), on a LocalCluster of worker
processes on this machine by default or on a running scheduler's cluster.

The LocalCluster binds every server to 127.0.0.1 (scheduler, nannies, workers and their
HTTP endpoints, on free ports); it has one single-threaded worker process per requested
worker, so W workers fly W runs at a time. For the graph engine each worker is given its
own ROS_DOMAIN_ID (``domain_base + i``) before any run, so concurrent graph runs on one
machine never hear each other; a worker of a real cluster that joins later uses the
ROS_DOMAIN_ID of its own environment.

:func:`evaluate` submits run specs and hands back each row as its run finishes, with the
progress line; a run whose worker fails (a killed process) is a failed row too.
Ctrl-C cancels what has not finished and re-raises. The LocalCluster's worker processes
start with SIGINT ignored (a disposition that survives their exec), so a Ctrl-C on the
terminal, which reaches the whole process group, stops the campaign through the client
alone, which then closes the cluster, instead of killing each worker mid-run with a
traceback. Dask's own logging is silenced below CRITICAL: closing a cluster under pending
work makes it log connection tracebacks that say nothing to a user, while a run's failure,
a killed worker's included, reaches its row.
"""

from __future__ import annotations

import logging
import signal
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager, nullcontext
from typing import Any

from hybrid_sitl.campaign.progress import Progress
from hybrid_sitl.campaign.runner import RunSpec, fly, set_domains
from hybrid_sitl.params import ScenarioError

__all__ = ["DOMAIN_BASE", "evaluate", "open_client"]

DOMAIN_BASE = 40
CONNECT_TIMEOUT_S = 15.0


@contextmanager
def _sigint_ignored() -> Iterator[None]:
    """SIGINT ignored in the block (processes started in it inherit that)."""
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@contextmanager
def open_client(workers: int | None = None, scheduler: str | None = None, *,
                engine: str = "batch", domain_base: int = DOMAIN_BASE,
                connect_timeout_s: float = CONNECT_TIMEOUT_S) -> Iterator[Any]:
    """A Dask client on a loopback LocalCluster of ``workers`` processes, or on
    ``scheduler`` (an address such as ``tcp://127.0.0.1:8786``); closed on exit."""
    from dask.distributed import Client, LocalCluster

    cluster = None
    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=connect_timeout_s)
        except (OSError, TimeoutError, ValueError) as exc:
            raise ScenarioError(f"--scheduler {scheduler}: cannot connect "
                                f"({type(exc).__name__}: {str(exc).splitlines()[0]})") from None
    else:
        if workers is None or workers < 1:
            raise ScenarioError(f"--workers {workers}: must be at least 1")
        main = threading.current_thread() is threading.main_thread()
        with _sigint_ignored() if main else nullcontext():
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address="127.0.0.1:0",
                                   worker_dashboard_address=None, silence_logs=logging.CRITICAL)
        client = Client(cluster)
    try:
        if engine == "graph":
            addresses = sorted(client.scheduler_info()["workers"])
            client.run(set_domains, {a: domain_base + i for i, a in enumerate(addresses)})
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _failed(spec: RunSpec, exc: BaseException) -> dict[str, Any]:
    text = str(exc).strip().splitlines()
    return {"run": spec.run, "seed": spec.seed, "status": "failed",
            "error": f"{type(exc).__name__}: {text[0] if text else ''}".strip(": "),
            **spec.inputs, "wall_s": None}


def _error(fut: Any) -> BaseException:
    try:
        return fut.exception() or RuntimeError(f"run ended as {fut.status}")
    except BaseException as exc:  # noqa: BLE001 - a cancelled future raises its reason
        return exc


def evaluate(client: Any, specs: Sequence[RunSpec], *,
             on_row: Callable[[dict[str, Any]], None] | None = None,
             progress: Progress | None = None) -> list[dict[str, Any]]:
    """Fly ``specs`` on the cluster; rows in the order the runs finish (each also given to
    ``on_row`` at once)."""
    from dask.distributed import as_completed

    by_key = {}
    futures = []
    for spec in specs:
        fut = client.submit(fly, spec, pure=False, key=f"hybrid-sitl-run-{spec.run}-"
                                                       f"{time.monotonic_ns()}")
        by_key[fut.key] = spec
        futures.append(fut)
    rows = []
    pending = as_completed(futures)
    try:
        while not pending.is_empty():
            batch = pending.next_batch(block=False)
            if not batch:
                if progress is not None:
                    progress.update(None)
                time.sleep(0.1)
                continue
            for fut in batch:
                spec = by_key[fut.key]
                row = fut.result() if fut.status == "finished" else _failed(spec, _error(fut))
                fut.release()
                rows.append(row)
                if on_row is not None:
                    on_row(row)
                if progress is not None:
                    if row["status"] != "ok":
                        progress.message(f"  run {row['run']} (seed {row['seed']}) failed: "
                                         f"{row['error']}")
                    progress.update(row["status"] == "ok")
    except KeyboardInterrupt:
        client.cancel(futures)
        raise
    return rows
