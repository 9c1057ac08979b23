"""``hybrid-sitl bag info|export|verify`` on a recorded batch run, the run parameters a
batch bag carries, determinism of batch bags, and bad input: one line, exit 2."""

from __future__ import annotations

import csv
import shlex
import shutil
import time
from collections import defaultdict
from pathlib import Path

import pytest
import yaml
from bag_recording import FLIGHT_ARGS, record_flight

from hybrid_sitl import scenario, topics
from hybrid_sitl.cli import main
from hybrid_sitl.io.bags import BagWriter, bag_info, read_bag, read_raw
from hybrid_sitl.io.bags.metadata import COMMAND_LINE, ENGINE, SCENARIO_FILE, SCENARIO_YAML, SEED

from cli_checks import corrupt_chunk, one_line_exit_2

PHOENIX = Path(__file__).resolve().parents[3] / "params" / "phoenix_1a_flight.yaml"
STEPS = round(20.0 / scenario.load(PHOENIX).run.step_s) + 1   # t = 0 .. 20 s


def run_cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_info_prints_ros2_bag_info(flight_bag: Path, capsys: pytest.CaptureFixture[str],
                                   monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("TZ", "UTC")
    time.tzset()
    code, out, _ = run_cli(["bag", "info", str(flight_bag)], capsys)
    assert code == 0
    lines = out.split("\n")
    info = bag_info(flight_bag)
    steps = STEPS
    assert lines[1] == f"Files:             {flight_bag.name}_0.mcap"
    assert lines[3] == "Storage id:        mcap"
    assert lines[5] == "Duration:          20.000000000s"
    assert lines[6] == "Start:             Jan  1 1970 00:00:00.000000000 (0.000000000)"
    assert lines[7] == "End:               Jan  1 1970 00:00:20.000000000 (20.000000000)"
    assert lines[8] == f"Messages:          {info.message_count}"
    assert lines[9].startswith("Topic information: Topic: ")
    assert any(line.endswith(f"Topic: /clock | Type: rosgraph_msgs/msg/Clock | Count: {steps} "
                             "| Serialization Format: cdr") for line in lines[9:])
    odom = next(line for line in lines if "Topic: /vehicle/odom |" in line)
    assert odom.endswith(f"Type: nav_msgs/msg/Odometry | Count: {steps} | "
                         "Serialization Format: cdr")
    assert sum(t.message_count for t in info.topics) == info.message_count
    assert out.endswith("Service:           0\nService information: \n")


def test_batch_bag_carries_the_run_parameters(flight_bag: Path) -> None:
    custom = bag_info(flight_bag).custom_data
    assert custom[SCENARIO_FILE] == str(PHOENIX)
    assert custom[SCENARIO_YAML] == PHOENIX.read_text()
    assert (custom[ENGINE], custom[SEED]) == ("batch", "3")
    # the command line as given to main(), not the test runner's sys.argv
    assert shlex.split(custom[COMMAND_LINE]) == [
        "hybrid-sitl", "run", str(PHOENIX), *FLIGHT_ARGS, "--record", str(flight_bag)]
    meta = yaml.safe_load((flight_bag / "metadata.yaml").read_text())
    assert meta["rosbag2_bagfile_information"]["custom_data"][SCENARIO_YAML] == \
        PHOENIX.read_text()


def test_export_csv_flattens_every_field(flight_bag: Path, tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    out_dir = tmp_path / "csv"
    code, out, _ = run_cli(["bag", "export", str(flight_bag), "--csv", str(out_dir),
                            "--topics", topics.ODOM, topics.CLOCK_TOPIC], capsys)
    assert code == 0 and sorted(p.name for p in out_dir.iterdir()) == ["clock.csv",
                                                                      "vehicle_odom.csv"]
    assert f"vehicle_odom.csv: {STEPS} rows, 91 columns (/vehicle/odom)" in out
    with open(out_dir / "vehicle_odom.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    assert header[:5] == ["log_time_ns", "log_time_s", "header.stamp_ns", "header.stamp_s",
                          "header.frame_id"]
    assert "pose.pose.position.x" in header and "twist.twist.angular.z" in header
    assert [h for h in header if h.startswith("pose.covariance.")] == \
        [f"pose.covariance.{i}" for i in range(36)]
    odom = [r.msg for r in read_bag(flight_bag, [topics.ODOM])]
    assert len(rows) - 1 == len(odom) == STEPS
    z = header.index("pose.pose.position.z")
    qw = header.index("pose.pose.orientation.w")
    for row, msg in zip(rows[1:], odom, strict=True):
        assert float(row[z]) == msg["pose"]["pose"]["position"]["z"]      # full precision
        assert float(row[qw]) == msg["pose"]["pose"]["orientation"]["w"]
    last = rows[-1]
    assert (int(last[0]), float(last[1]), int(last[2]), float(last[3])) == \
        (20 * 10**9, 20.0, 20 * 10**9, 20.0)
    with open(out_dir / "clock.csv", newline="") as fh:
        clock = list(csv.reader(fh))
    assert clock[0] == ["log_time_ns", "log_time_s", "clock_ns", "clock_s"]
    step_ns = 20 * 10**9 // (STEPS - 1)
    assert clock[2] == [str(step_ns), repr(step_ns / 1e9), str(step_ns), repr(step_ns / 1e9)]


def test_export_sequences_get_columns_of_their_longest(tmp_path: Path, library) -> None:
    from hybrid_sitl.io.export import export_csv
    bag = tmp_path / "kinds"
    with BagWriter(bag, "sqlite3", {"/k": "hybrid_msgs/msg/AllKinds"}, library=library) as w:
        w.write_msg("/k", 1, {"words": ["a"], "vectors": [{"x": 1.0}]})
        w.write_msg("/k", 2, {"words": ["b", "c", "d"], "stamps": [7]})
    [done] = export_csv(bag, tmp_path / "out")
    with open(done.path, newline="") as fh:
        header, first, second = list(csv.reader(fh))
    col = {name: i for i, name in enumerate(header)}
    assert [h for h in header if h.startswith("words.")] == ["words.0", "words.1", "words.2"]
    assert (first[col["words.0"]], first[col["words.2"]]) == ("a", "")
    assert second[col["words.2"]] == "d"
    assert first[col["vectors.0.x"]] == "1.0" and second[col["vectors.0.x"]] == ""
    assert (second[col["stamps.0_ns"]], second[col["stamps.0_s"]]) == ("7", "7e-09")
    assert [h for h in header if h.startswith("fixed_f64")] == [f"fixed_f64.{i}"
                                                               for i in range(3)]
    assert done.rows == 2 and done.columns == len(header)


def test_two_batch_runs_give_identical_bags(flight_bag: Path, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    """Same scenario, same seed: every topic holds the same payloads at the same log times
    (only the metadata's command line, which names the bag, differs)."""
    second = tmp_path / "again"
    assert record_flight(second) == 0
    capsys.readouterr()

    def by_topic(bag: Path) -> dict[str, list[tuple[int, bytes]]]:
        out: dict[str, list[tuple[int, bytes]]] = defaultdict(list)
        for r in read_raw(bag):
            out[r.topic].append((r.t_ns, r.data))
        return dict(out)

    a, b = by_topic(flight_bag), by_topic(second)
    assert sorted(a) == sorted(b) and len(a) >= 15
    for name in a:
        assert a[name] == b[name], name
    assert {t.name: t.message_count for t in bag_info(flight_bag).topics} == \
        {t.name: t.message_count for t in bag_info(second).topics}


def test_missing_bag(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    missing = tmp_path / "nope"
    for argv in (["bag", "info", str(missing)], ["bag", "verify", str(missing)],
                 ["bag", "export", str(missing), "--csv", str(tmp_path / "o")],
                 ["report", str(missing), "--out", str(tmp_path / "r")]):
        one_line_exit_2(argv, capsys, f"{missing}: no such bag")


def test_truncated_mcap(flight_bag: Path, tmp_path: Path,
                        capsys: pytest.CaptureFixture[str]) -> None:
    bag = tmp_path / "cut"
    shutil.copytree(flight_bag, bag)
    (bag / f"{flight_bag.name}_0.mcap").rename(bag / "x")
    data = (bag / "x").read_bytes()
    (bag / f"{flight_bag.name}_0.mcap").write_bytes(data[:len(data) // 2])
    (bag / "x").unlink()
    for argv in (["bag", "export", str(bag), "--csv", str(tmp_path / "o")],
                 ["report", str(bag), "--out", str(tmp_path / "r")]):
        one_line_exit_2(argv, capsys, "unreadable MCAP summary", "hybrid-sitl bag recover")


def test_corrupt_chunk_is_named(flight_bag: Path, tmp_path: Path,
                                capsys: pytest.CaptureFixture[str]) -> None:
    bag = tmp_path / "bad"
    shutil.copytree(flight_bag, bag)
    file = bag / f"{flight_bag.name}_0.mcap"
    at = corrupt_chunk(file, 2)          # inside chunk 2's compressed records
    err = one_line_exit_2(["bag", "export", str(bag), "--csv", str(tmp_path / "o")], capsys,
                          f"chunk 2 (at byte {at}) is corrupt")
    assert str(file) in err
    code, out, _ = run_cli(["bag", "verify", str(bag)], capsys)
    assert code == 1 and f"chunk 2 (at byte {at})" in out


def test_unknown_topic(flight_bag: Path, tmp_path: Path,
                       capsys: pytest.CaptureFixture[str]) -> None:
    one_line_exit_2(["bag", "export", str(flight_bag), "--csv", str(tmp_path / "o"),
                     "--topics", "/vehicle/odom", "/no/such"], capsys,
                    "no topic /no/such", "(topics: /acs/state, /acs/target, /acs/thruster_cmd, "
                    "/acs/thruster_state, /clock")
    assert not (tmp_path / "o").exists()


def test_corrupt_metadata_and_database(flight_bag: Path, tmp_path: Path, library,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    bag = tmp_path / "meta"
    shutil.copytree(flight_bag, bag)
    (bag / "metadata.yaml").write_text("rosbag2_bagfile_information: [1, 2\n")
    one_line_exit_2(["bag", "info", str(bag)], capsys,
                    "not a rosbag2 metadata file (YAML error at line 2")
    db = tmp_path / "db"
    with BagWriter(db, "sqlite3", {"/clock": "rosgraph_msgs/msg/Clock"}, library=library) as w:
        w.write_msg("/clock", 0, {"clock": 0})
    (db / "db_0.db3").write_bytes(b"this is not sqlite" * 100)
    one_line_exit_2(["bag", "export", str(db), "--csv", str(tmp_path / "o")], capsys,
                    "not a rosbag2 sqlite3 database")
    one_line_exit_2(["bag", "verify", str(db)], capsys, "not a rosbag2 sqlite3 database")

