"""Cost of recording a run, in microseconds per message.

The messages are those of a batch run of Phoenix-1A (``params/phoenix_1a_flight.yaml``,
first ``T_END_S`` seconds, every topic of the run). Timed, each over the whole mix:

- encode: the compiled encoder (:func:`hybrid_sitl.io.cdr.encoder`) against the reference
  path (the dict as rosbags' class, then rosbags' ``serialize_cdr``:
  :mod:`hybrid_sitl.io.cdr_reference`, what the recorder paid before), with the ratio;
- write: ``BagWriter.write_msg`` (encode and store) and ``BagWriter.write`` (bytes already
  serialised, as the graph's recorder gets them), for MCAP and sqlite3, finalisation
  included;
- read: ``read_bag`` (read and decode) of the MCAP bag.

Run: ``PYTHONPATH=nodes python bench/bag_write.py`` (a few tens of seconds).
"""

from __future__ import annotations

import shutil
import tempfile
import time
from pathlib import Path

from hybrid_sitl import scenario
from hybrid_sitl.engine.batch import run_batch
from hybrid_sitl.engine.graph_plan import plan
from hybrid_sitl.io.bags import BagWriter, read_bag
from hybrid_sitl.io.cdr import encoder
from hybrid_sitl.io.cdr_reference import rosbags_serialize
from hybrid_sitl.messages import default_library

SCENARIO = Path(__file__).resolve().parents[1] / "params" / "phoenix_1a_flight.yaml"
T_END_S = 20.0
REFERENCE_SAMPLE = 20_000     # the reference path is slow: time it on the first messages


def _us_per_msg(seconds: float, n: int) -> float:
    return seconds / n * 1e6


def main() -> None:
    scen = scenario.load(SCENARIO, t_end_s=T_END_S)
    records = run_batch(scen.data, nodes=scen.nodes, t_end_s=T_END_S).records
    topics = plan(scen.data, scen.nodes)["topics"]
    n = len(records)
    print(f"bag recording cost, {n} messages of {len(topics)} topics ({SCENARIO.name}, "
          f"first {T_END_S:g} s), microseconds per message")

    lib = default_library()
    encoders = {name: encoder(typ, lib) for name, typ in topics.items()}
    t0 = time.perf_counter()
    data = [encoders[r.topic](r.msg) for r in records]
    fast = _us_per_msg(time.perf_counter() - t0, n)
    sample = records[:REFERENCE_SAMPLE]
    t0 = time.perf_counter()
    for r in sample:
        rosbags_serialize(lib, topics[r.topic], r.msg)
    reference = _us_per_msg(time.perf_counter() - t0, len(sample))
    print(f"  encode   compiled {fast:7.2f}   rosbags reference {reference:7.2f}   "
          f"ratio {reference / fast:5.1f}x")

    tmp = Path(tempfile.mkdtemp(prefix="bench_bag_"))
    try:
        for storage in ("mcap", "sqlite3"):
            t0 = time.perf_counter()
            with BagWriter(tmp / f"msg_{storage}", storage, topics) as w:
                for r in records:
                    w.write_msg(r.topic, r.t_ns, r.msg)
            write_msg = _us_per_msg(time.perf_counter() - t0, n)
            t0 = time.perf_counter()
            with BagWriter(tmp / f"raw_{storage}", storage, topics) as w:
                for r, d in zip(records, data, strict=True):
                    w.write(r.topic, r.t_ns, d)
            write = _us_per_msg(time.perf_counter() - t0, n)
            print(f"  {storage:8s} write_msg {write_msg:7.2f}   write (bytes) {write:7.2f}")
        t0 = time.perf_counter()
        count = sum(1 for _ in read_bag(tmp / "msg_mcap"))
        print(f"  read_bag (mcap, decode) {_us_per_msg(time.perf_counter() - t0, count):7.2f}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
