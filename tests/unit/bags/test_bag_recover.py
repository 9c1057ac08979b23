"""Recovery after a killed recorder, and finalisation on Ctrl-C / SIGTERM."""

from __future__ import annotations

import os
import shutil
import signal
import struct
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from hybrid_sitl.io.bags import BagError, BagWriter, bag_info, read_bag, verify
from hybrid_sitl.io.bags.definitions import definition
from hybrid_sitl.io.bags.recover import format_recover_report, recover

NODES = Path(__file__).resolve().parents[3] / "nodes"
TOPICS = {"/clock": "rosgraph_msgs/msg/Clock", "/sim/step_done": "hybrid_msgs/msg/StepDone"}
STEP_NS = 5_000_000
BIG = {"chunk_size_bytes": 1 << 30, "chunk_interval_s": 1e9}  # chunks only on flush()


def write_steps(w: BagWriter, first: int, last: int) -> None:
    for k in range(first, last):
        t = k * STEP_NS
        w.write_msg("/clock", t, {"clock": t})
        w.write_msg("/sim/step_done", t, {"header": {"stamp": t}, "node": "/motor", "step": k})


def snapshot(src: Path, dst_bag: Path, length: int | None = None) -> Path:
    """Copy a storage file as a killed recorder would have left it (no metadata.yaml)."""
    dst_bag.mkdir()
    data = src.read_bytes()
    dst = dst_bag / f"{dst_bag.name}_0.mcap"
    dst.write_bytes(data if length is None else data[:length])
    return dst


def steps_in(bag: Path) -> list[int]:
    return [r.msg["step"] for r in read_bag(bag, topics=["/sim/step_done"])]


def test_unflushed_chunk_is_lost_flushed_ones_recovered(tmp_path: Path, library) -> None:
    w = BagWriter(tmp_path / "live", "mcap", TOPICS, library=library, **BIG)
    write_steps(w, 0, 50)
    w.flush()
    write_steps(w, 50, 80)
    w.flush()
    write_steps(w, 80, 90)              # still in the open chunk: not on disk
    killed = tmp_path / "killed"
    snapshot(w.path / w.file_name, killed)
    w.close()
    with pytest.raises(BagError, match="recover"):
        bag_info(killed)
    report = recover(killed)
    assert (report.action, report.messages_recovered, report.chunks_recovered,
            report.bytes_dropped) == ("rewritten", 160, 2, 0)
    assert report.counts == {"/clock": 80, "/sim/step_done": 80}
    assert steps_in(killed) == list(range(80))
    assert verify(killed).ok
    info = bag_info(killed)
    assert (info.message_count, info.start_ns, info.end_ns) == (160, 0, 79 * STEP_NS)
    assert info.topic("/sim/step_done").type_description_hash == \
        definition(library, "hybrid_msgs/msg/StepDone").type_hash
    assert (killed / "killed_0.mcap.unrecovered").is_file()
    assert "messages recovered: 160" in format_recover_report(report)
    assert recover(killed).action == "none"       # idempotent


def test_truncated_mid_chunk(tmp_path: Path, library) -> None:
    """Cut inside the second chunk record: its bytes up to the cut are dropped."""
    w = BagWriter(tmp_path / "live", "mcap", TOPICS, library=library, **BIG)
    file = w.path / w.file_name
    write_steps(w, 0, 50)
    w.flush()
    end_of_first = file.stat().st_size
    write_steps(w, 50, 80)
    w.flush()
    data = file.read_bytes()
    assert data[end_of_first] == 0x06               # MCAP opcode of a Chunk record
    (chunk_len,) = struct.unpack_from("<Q", data, end_of_first + 1)
    cut = end_of_first + 9 + chunk_len // 2
    killed = tmp_path / "cut"
    snapshot(file, killed, cut)
    w.close()
    report = recover(killed)
    assert (report.messages_recovered, report.chunks_recovered) == (100, 1)
    assert report.bytes_dropped == cut - end_of_first
    assert steps_in(killed) == list(range(50))


def test_corrupt_chunk_skipped_later_chunks_kept(tmp_path: Path, library) -> None:
    w = BagWriter(tmp_path / "live", "mcap", TOPICS, library=library, **BIG)
    file = w.path / w.file_name
    sizes = []
    for first in (0, 20, 40):
        write_steps(w, first, first + 20)
        w.flush()
        sizes.append(file.stat().st_size)
    data = bytearray(file.read_bytes())
    w.close()
    (chunk_len,) = struct.unpack_from("<Q", data, sizes[0] + 1)
    data[sizes[0] + 9 + chunk_len - 10] ^= 0x55       # inside chunk 2's compressed records
    bag = tmp_path / "bad"
    bag.mkdir()
    (bag / "bad_0.mcap").write_bytes(bytes(data))
    report = recover(bag)
    assert report.chunks_recovered == 2 and report.messages_recovered == 80
    assert report.bytes_dropped == 9 + chunk_len
    assert steps_in(bag) == list(range(20)) + list(range(40, 60))
    assert any("dropped" in p for p in report.problems)


def test_complete_mcap_without_metadata_gets_metadata_only(tmp_path: Path, library) -> None:
    with BagWriter(tmp_path / "b", "mcap", TOPICS, library=library) as w:
        write_steps(w, 0, 10)
    (tmp_path / "b" / "metadata.yaml").unlink()
    report = recover(tmp_path / "b")
    assert (report.action, report.messages_recovered, report.bytes_dropped) == ("metadata", 20, 0)
    assert verify(tmp_path / "b").ok


CHILD = textwrap.dedent("""
    import sys, time
    from hybrid_sitl.io.bags import BagWriter, finalise_on_signals
    path, storage, mode = sys.argv[1:4]
    topics = {"/clock": "rosgraph_msgs/msg/Clock",
              "/sim/step_done": "hybrid_msgs/msg/StepDone"}
    def steps(w, a, b):
        for k in range(a, b):
            t = k * 5_000_000
            w.write_msg("/clock", t, {"clock": t})
            w.write_msg("/sim/step_done", t, {"header": {"stamp": t}, "step": k})
    with BagWriter(path, storage, topics, chunk_size_bytes=1 << 30,
                   chunk_interval_s=1e9) as w:
        if mode in ("int", "term", "busy"):
            finalise_on_signals(w)
        steps(w, 0, 100)
        w.flush()
        steps(w, 100, 120)
        print("ready", flush=True)
        if mode == "busy":
            k = 120
            while True:                   # the signal lands in the middle of writes
                steps(w, k, k + 1)
                k += 1
        time.sleep(60)
""")


def run_child(tmp_path: Path, msg_dir: Path, storage: str, mode: str,
              sig: signal.Signals) -> tuple[Path, int]:
    bag = tmp_path / f"{storage}_{mode}"
    env = dict(os.environ, PYTHONPATH=str(NODES), HYBRID_SITL_MSG_DIR=str(msg_dir))
    proc = subprocess.Popen([sys.executable, "-c", CHILD, str(bag), storage, mode],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, text=True)
    try:
        line = proc.stdout.readline()
        assert line.strip() == "ready", proc.stderr.read()
        proc.send_signal(sig)
        proc.wait(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return bag, proc.returncode


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_sigkill_then_recover(tmp_path: Path, msg_dir: Path, storage: str) -> None:
    bag, rc = run_child(tmp_path, msg_dir, storage, "kill", signal.SIGKILL)
    assert rc == -signal.SIGKILL
    assert not (bag / "metadata.yaml").exists()
    report = recover(bag)
    assert report.messages_recovered == 200   # the 20 unflushed steps are lost
    assert report.counts == {"/clock": 100, "/sim/step_done": 100}
    assert steps_in(bag) == list(range(100))
    assert verify(bag).ok
    assert bag_info(bag).files == (f"{bag.name}_0.{'mcap' if storage == 'mcap' else 'db3'}",)


@pytest.mark.parametrize(("mode", "sig", "rc"), [("int", signal.SIGINT, -signal.SIGINT),
                                                ("term", signal.SIGTERM, 128 + 15)])
def test_ctrl_c_and_sigterm_finalise(tmp_path: Path, msg_dir: Path, mode: str,
                                     sig: signal.Signals, rc: int) -> None:
    """Python ends a KeyboardInterrupt by re-raising SIGINT (rc -2), after the with block
    closed the bag; SIGTERM with finalise_on_signals() exits 143 the same way."""
    bag, code = run_child(tmp_path, msg_dir, "mcap", mode, sig)
    assert code == rc
    info = bag_info(bag)                          # metadata.yaml written by close()
    assert info.message_count == 240
    assert verify(bag).ok
    assert steps_in(bag) == list(range(120))
    assert recover(bag).action == "none"


def test_recover_errors(tmp_path: Path) -> None:
    with pytest.raises(BagError, match="not a bag directory"):
        recover(tmp_path / "missing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(BagError, match="no .mcap or .db3"):
        recover(tmp_path / "empty")
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "junk_0.mcap").write_bytes(b"not an mcap file")
    with pytest.raises(BagError, match="bad magic"):
        recover(tmp_path / "junk")
    shutil.rmtree(tmp_path / "junk")


def test_killed_before_first_chunk(tmp_path: Path, library) -> None:
    """Only the MCAP magic and header reached the disk: an empty but valid bag results."""
    w = BagWriter(tmp_path / "live", "mcap", TOPICS, library=library, **BIG)
    write_steps(w, 0, 5)                           # all still in the open chunk
    killed = tmp_path / "early"
    snapshot(w.path / w.file_name, killed)
    w.close()
    report = recover(killed)
    assert (report.messages_recovered, report.chunks_recovered, report.bytes_dropped) == (0, 0, 0)
    assert bag_info(killed).message_count == 0 and list(read_bag(killed)) == []
    assert verify(killed).ok


def test_rosbags_mcap_without_crcs_is_rewritten_with_crcs(tmp_path: Path) -> None:
    """rosbags writes every chunk CRC as 0: verify flags it, recover rewrites with CRCs."""
    from rosbags.rosbag2 import StoragePlugin
    from rosbags.rosbag2 import Writer as RosbagsWriter
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    bag = tmp_path / "rb"
    with RosbagsWriter(bag, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        conn = w.add_connection("/clock", "rosgraph_msgs/msg/Clock", typestore=store)
        for k in range(30):
            msg = store.types["rosgraph_msgs/msg/Clock"](
                store.types["builtin_interfaces/msg/Time"](k, 0))
            w.write(conn, k * 10**9, store.serialize_cdr(msg, "rosgraph_msgs/msg/Clock"))
    before = verify(bag)
    assert not before.ok and any("no CRC" in p for p in before.problems)
    report = recover(bag)
    assert (report.action, report.messages_recovered) == ("rewritten", 30)
    assert verify(bag).ok
    assert [r.msg["clock"] for r in read_bag(bag)] == [k * 10**9 for k in range(30)]


def test_timer_flushes_an_idle_writer(tmp_path: Path, library) -> None:
    """Messages written before the writer went idle reach the file within
    chunk_interval_s, without another write: a kill then loses nothing of them."""
    w = BagWriter(tmp_path / "idle", "mcap", TOPICS, library=library,
                  chunk_size_bytes=1 << 30, chunk_interval_s=0.2)
    write_steps(w, 0, 30)
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline and (w.path / w.file_name).stat().st_size < 2000:
        time.sleep(0.05)
    killed = tmp_path / "killed"
    snapshot(w.path / w.file_name, killed)
    w.close()
    assert recover(killed).messages_recovered == 60
    assert steps_in(killed) == list(range(30))


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_close_from_inside_a_write_waits_for_it(tmp_path: Path, library, storage: str) -> None:
    """A signal handler that closes the bag while this thread is inside a write: the write
    completes, then the bag is finalised; close_then_raise raises only after that."""
    w = BagWriter(tmp_path / "b", storage, TOPICS, library=library)
    write_steps(w, 0, 10)
    sink_message = w._sink.message
    calls = []

    def interrupted(channel: int, t_ns: int, data: bytes) -> None:
        calls.append(w.close())                  # what a signal handler would do here
        sink_message(channel, t_ns, data)        # the interrupted write goes on
        assert not w.closed

    w._sink.message = interrupted
    w.write_msg("/clock", 10 * STEP_NS, {"clock": 10 * STEP_NS})
    assert calls == [False] and w.closed
    info = bag_info(w.path)
    assert info.message_count == 21 and verify(w.path).ok
    with pytest.raises(BagError, match="closed"):
        w.write_msg("/clock", 0, {"clock": 0})

    w2 = BagWriter(tmp_path / "c", storage, TOPICS, library=library)
    inner = w2._sink.message

    def interrupted_then_raise(channel: int, t_ns: int, data: bytes) -> None:
        w2.close_then_raise(KeyboardInterrupt())
        inner(channel, t_ns, data)

    w2._sink.message = interrupted_then_raise
    with pytest.raises(KeyboardInterrupt):
        w2.write_msg("/clock", 0, {"clock": 0})
    assert w2.closed and bag_info(w2.path).message_count == 1 and verify(w2.path).ok


def test_sigterm_while_writing_finalises_a_valid_bag(tmp_path: Path, msg_dir: Path) -> None:
    """SIGTERM lands while the recorder writes as fast as it can: the handler waits for the
    write in progress, finalises the bag and exits 143; every count matches."""
    bag, code = run_child(tmp_path, msg_dir, "mcap", "busy", signal.SIGTERM)
    assert code == 128 + 15
    report = verify(bag)
    assert report.ok, report.problems
    steps = steps_in(bag)
    assert steps == list(range(len(steps))) and len(steps) >= 120
    n = bag_info(bag).message_count
    assert n == report.messages and n - 2 * len(steps) in (0, 1)   # /clock, then step_done
