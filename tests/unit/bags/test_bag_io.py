"""Writing and reading bags, parametrised over the mcap and sqlite3 storages: round trips,
decoding by independent readers, metadata, CRCs, corruption, ``bag info``."""

from __future__ import annotations

import io
import struct
import time
import zlib
from collections import Counter
from pathlib import Path

import pytest
import yaml
import zstandard
from mcap.reader import make_reader
from mcap.records import Chunk
from mcap.stream_reader import StreamReader
from rosbags.highlevel import AnyReader

from hybrid_sitl import messages
from hybrid_sitl.io.bags import (
    BagError,
    BagWriter,
    QosProfile,
    bag_info,
    format_info,
    read_bag,
    read_raw,
    verify,
)
from hybrid_sitl.io.bags.definitions import definition
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.topics import QOS_DEPTH
from hybrid_sitl.topics import TOPICS as CONTRACT
from hybrid_sitl.topics import topic as topic_entry

STORAGES = ("mcap", "sqlite3")
STEP_NS = 5_000_000
STEPS = 40
TOPICS = {
    "/clock": "rosgraph_msgs/msg/Clock",
    "/vehicle/odom": "nav_msgs/msg/Odometry",
    "/sensors/imu": "sensor_msgs/msg/Imu",
    "/sim/step_done": "hybrid_msgs/msg/StepDone",
    "/fc/recovery_cmd": "hybrid_msgs/msg/RecoveryCommand",
    "/fc/events": "hybrid_msgs/msg/FlightEvent",
    "/test/all": "hybrid_msgs/msg/AllKinds",
}
PER_STEP = ("/clock", "/vehicle/odom", "/sim/step_done")


def run_messages() -> list[tuple[str, int, dict]]:
    """A lockstep-like run: per-step topics every step, sporadic ones now and then."""
    out = []
    for k in range(STEPS):
        t = k * STEP_NS
        out.append(("/clock", t, {"clock": t}))
        out.append(("/vehicle/odom", t, {
            "header": {"stamp": t, "frame_id": "world"}, "child_frame_id": "base_link",
            "pose": {"pose": {"position": {"x": 0.0, "y": 0.0, "z": 0.5 * k * k},
                              "orientation": {"x": 0.0, "y": -0.7071, "z": 0.0, "w": 0.7071}},
                     "covariance": [0.0] * 36},
            "twist": {"twist": {"linear": {"x": 0.0, "y": 0.0, "z": float(k)},
                                "angular": {"x": 0.0, "y": 0.0, "z": 0.0}},
                      "covariance": [0.0] * 36}}))
        out.append(("/sim/step_done", t, {"header": {"stamp": t, "frame_id": ""},
                                          "node": "/vehicle", "step": k}))
        if k % 4 == 1:
            out.append(("/sensors/imu", t, {"header": {"stamp": t, "frame_id": "base_link"},
                                            "linear_acceleration": {"x": 9.81 + k}}))
    out.append(("/fc/events", 12 * STEP_NS, {"header": {"stamp": 12 * STEP_NS},
                                             "name": "APOGEE", "detail": "baro"}))
    out.append(("/fc/recovery_cmd", 13 * STEP_NS, {"stage": 1}))
    return out


def write_bag(path: Path, storage: str, library, **kw) -> list[tuple[str, int, dict]]:
    msgs = run_messages()
    with BagWriter(path, storage, TOPICS, library=library, **kw) as bag:
        for topic, t, msg in msgs:
            bag.write_msg(topic, t, msg)
    return msgs


@pytest.fixture(params=STORAGES)
def storage(request: pytest.FixtureRequest) -> str:
    return request.param


@pytest.fixture
def bag(tmp_path: Path, storage: str, library) -> tuple[Path, list]:
    path = tmp_path / "run"
    return path, write_bag(path, storage, library)


def full(library, topic: str, msg: dict) -> dict:
    from hybrid_sitl.io.cdr import decode, encode
    return decode(TOPICS[topic], encode(TOPICS[topic], msg, library), library)


def test_round_trip_exact(bag, library) -> None:
    path, msgs = bag
    records = list(read_bag(path))
    assert len(records) == len(msgs) == 3 * STEPS + STEPS // 4 + 2
    got = sorted((r.topic, r.t_ns, repr(r.msg)) for r in records)
    want = sorted((topic, t, repr(full(library, topic, m))) for topic, t, m in msgs)
    assert got == want
    assert [r.t_ns for r in records] == sorted(r.t_ns for r in records)  # log-time order
    assert records[-1].msg == full(library, "/sim/step_done", msgs[-3][2])


def test_per_step_topics_hold_one_message_per_step(bag) -> None:
    path, _ = bag
    per_topic: dict[str, Counter] = {t: Counter() for t in PER_STEP}
    for r in read_bag(path, topics=PER_STEP):
        per_topic[r.topic][r.t_ns] += 1
    for topic, counts in per_topic.items():
        assert counts == Counter({k * STEP_NS: 1 for k in range(STEPS)}), topic


def test_reading_uses_embedded_definitions_only(bag, tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    path, _ = bag
    empty = tmp_path / "no_msgs"
    empty.mkdir()
    monkeypatch.setenv(messages.MSG_DIR_ENV, str(empty))
    monkeypatch.setattr(messages, "_share_prefixes", list)
    assert not messages.default_library().knows("hybrid_msgs/msg/StepDone")
    steps = [r.msg["step"] for r in read_bag(path, topics=["/sim/step_done"])]
    assert steps == list(range(STEPS))
    events = [r.msg for r in read_bag(path, topics=["/fc/events"])]
    assert events == [{"header": {"stamp": 12 * STEP_NS, "frame_id": ""}, "name": "APOGEE",
                       "detail": "baro"}]


def test_plain_rosbags_anyreader_decodes(bag) -> None:
    """rosbags' AnyReader builds its types from the bag's own definitions."""
    path, _ = bag
    with AnyReader([path]) as reader:
        assert {c.topic: c.msgtype for c in reader.connections} == TOPICS
        steps, z = [], []
        for conn, t, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == "/sim/step_done":
                steps.append((msg.step, msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec,
                              t))
            elif conn.topic == "/vehicle/odom":
                z.append(msg.pose.pose.position.z)
    assert steps == [(k, k * STEP_NS, k * STEP_NS) for k in range(STEPS)]
    assert z == [0.5 * k * k for k in range(STEPS)]


def test_mcap_ros2_decoder_decodes(tmp_path: Path, library) -> None:
    """Foxglove's mcap_ros2 parses our embedded ros2msg text independently."""
    decoder = pytest.importorskip("mcap_ros2.decoder")
    path = tmp_path / "run"
    write_bag(path, "mcap", library)
    with open(path / "run_0.mcap", "rb") as fh:
        reader = make_reader(fh, decoder_factories=[decoder.DecoderFactory()],
                             validate_crcs=True)
        assert reader.get_header().profile == "ros2"
        seen = Counter()
        for schema, channel, message, ros in reader.iter_decoded_messages():
            assert schema.encoding == "ros2msg" and channel.message_encoding == "cdr"
            assert message.log_time == message.publish_time
            seen[channel.topic] += 1
            if channel.topic == "/fc/recovery_cmd":
                assert ros.stage == 1 and ros.header.stamp.sec == 0
            if channel.topic == "/vehicle/odom":
                assert ros.twist.twist.linear.z == message.log_time / STEP_NS
    assert seen["/clock"] == STEPS and seen["/sensors/imu"] == STEPS // 4


def test_all_kinds_via_mcap_ros2(tmp_path: Path, library) -> None:
    decoder = pytest.importorskip("mcap_ros2.decoder")
    from test_bag_cdr import full_all_kinds
    path = tmp_path / "kinds"
    msg = full_all_kinds()
    with BagWriter(path, "mcap", {"/test/all": "hybrid_msgs/msg/AllKinds"},
                   library=library) as w:
        w.write_msg("/test/all", 7, msg)
    with open(path / "kinds_0.mcap", "rb") as fh:
        [(_, _, _, ros)] = list(make_reader(fh, decoder_factories=[decoder.DecoderFactory()])
                                .iter_decoded_messages())
    assert ros.u64 == 2**64 - 1 and ros.i64 == -2**63 and ros.text == msg["text"]
    assert list(ros.fixed_f64) == msg["fixed_f64"] and list(ros.words) == msg["words"]
    assert ros.vector_pair[1].y == 5.0 and ros.span.sec == -2 and ros.span.nanosec == 5 * 10**8
    assert ros.scale == 7.0 and ros.header.stamp.sec == 12


def test_metadata_yaml(bag, storage: str, library) -> None:
    path, msgs = bag
    meta = yaml.safe_load((path / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    name = f"run_0.{'mcap' if storage == 'mcap' else 'db3'}"
    assert meta["version"] == 9 and meta["storage_identifier"] == storage
    assert meta["relative_file_paths"] == [name] and meta["files"][0]["path"] == name
    assert meta["compression_format"] == "" and meta["compression_mode"] == ""
    assert meta["message_count"] == len(msgs) == meta["files"][0]["message_count"]
    assert meta["starting_time"]["nanoseconds_since_epoch"] == 0
    assert meta["duration"]["nanoseconds"] == (STEPS - 1) * STEP_NS
    counts = Counter(topic for topic, _, _ in msgs)
    by_name = {t["topic_metadata"]["name"]: t for t in meta["topics_with_message_count"]}
    assert set(by_name) == set(TOPICS)
    for topic, entry in by_name.items():
        tm = entry["topic_metadata"]
        assert entry["message_count"] == counts[topic]
        assert tm["type"] == TOPICS[topic] and tm["serialization_format"] == "cdr"
        assert tm["type_description_hash"] == definition(library, TOPICS[topic]).type_hash
        [qos] = tm["offered_qos_profiles"]
        # the QoS our nodes offer on the topic (hybrid_sitl.topics.QOS_DEPTH by its kind)
        depth = QOS_DEPTH[topic_entry(topic).kind] if topic in CONTRACT else 10
        assert (qos["reliability"], qos["history"], qos["depth"]) == ("reliable", "keep_last",
                                                                       depth)


def test_mcap_channels_carry_rosbag2_metadata(tmp_path: Path, library) -> None:
    path = tmp_path / "run"
    msgs = run_messages()
    with BagWriter(path, "mcap", TOPICS, library=library,
                   qos={"/sensors/imu": QosProfile("best_effort", depth=5)}) as w:
        for topic, t, msg in msgs:
            w.write_msg(topic, t, msg)
    with open(path / "run_0.mcap", "rb") as fh:
        summary = make_reader(fh).get_summary()
    schemas = {s.id: s for s in summary.schemas.values()}
    for ch in summary.channels.values():
        assert schemas[ch.schema_id].name == TOPICS[ch.topic]
        assert schemas[ch.schema_id].data.decode() == definition(library, TOPICS[ch.topic]).text
        assert ch.metadata["topic_type_hash"] == definition(library, TOPICS[ch.topic]).type_hash
        [qos] = yaml.safe_load(ch.metadata["offered_qos_profiles"])
        want = ("best_effort", 5) if ch.topic == "/sensors/imu" else (
            "reliable", QOS_DEPTH[topic_entry(ch.topic).kind] if ch.topic in CONTRACT else 10)
        assert (qos["reliability"], qos["depth"]) == want
    assert summary.statistics.message_count == len(msgs)


def chunks_of(data: bytes) -> list[tuple[int, Chunk]]:
    """(offset, chunk) of every chunk, found with the mcap stream reader."""
    chunks = [rec for rec in StreamReader(io.BytesIO(data), emit_chunks=True).records
              if isinstance(rec, Chunk)]
    return [(data.index(c.data), c) for c in chunks]


def test_chunk_crcs_are_computed_and_valid(tmp_path: Path, library) -> None:
    path = tmp_path / "run"
    write_bag(path, "mcap", library, chunk_size_bytes=2048)
    data = (path / "run_0.mcap").read_bytes()
    chunks = chunks_of(data)
    assert len(chunks) >= 3
    for _, c in chunks:
        assert c.compression == "zstd"
        raw = zstandard.ZstdDecompressor().decompress(c.data,
                                                      max_output_size=c.uncompressed_size)
        assert len(raw) == c.uncompressed_size
        assert c.uncompressed_crc != 0 and c.uncompressed_crc == zlib.crc32(raw)
    report = verify(path)
    assert report.ok, report.problems
    assert report.chunks == len(chunks) and report.messages == len(run_messages())


def test_corrupt_chunk_is_detected(tmp_path: Path, library) -> None:
    path = tmp_path / "run"
    write_bag(path, "mcap", library, chunk_size_bytes=2048)
    file = path / "run_0.mcap"
    data = bytearray(file.read_bytes())
    offset, chunk = chunks_of(bytes(data))[1]
    data[offset + len(chunk.data) // 2] ^= 0xFF
    file.write_bytes(bytes(data))
    report = verify(path)
    assert not report.ok
    assert any("chunk 2" in p for p in report.problems), report.problems
    with pytest.raises(BagError, match="corrupt"):
        list(read_bag(path))


def test_count_mismatch_is_detected(bag) -> None:
    from hybrid_sitl.io import bags
    path, _ = bag
    assert bags.verify(path).ok and bags.recover(path).action == "none"  # bags.* wrappers
    meta_path = path / "metadata.yaml"
    meta = yaml.safe_load(meta_path.read_text())
    meta["rosbag2_bagfile_information"]["topics_with_message_count"][0]["message_count"] += 1
    meta_path.write_text(yaml.safe_dump(meta))
    report = verify(path)
    assert report.problems == (
        f"/clock: metadata.yaml says {STEPS + 1} messages, storage holds {STEPS}",)


def test_info_and_format(bag, storage: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """The layout of rosbag2 Jazzy's format_bag_meta_data (rosbag2_py/src/rosbag2_py/
    format_bag_metadata.cpp): labels padded to 19 columns, local time, bag size = every file
    of the bag directory (rcutils_calculate_directory_size), then the service lines."""
    monkeypatch.setenv("TZ", "UTC")
    time.tzset()
    path, msgs = bag
    info = bag_info(path)
    name = f"run_0.{'mcap' if storage == 'mcap' else 'db3'}"
    size = (path / name).stat().st_size + (path / "metadata.yaml").stat().st_size
    assert info.files == (name,) and info.bag_size_bytes == size
    assert info.storage_id == storage and info.ros_distro == "jazzy"
    assert (info.start_ns, info.end_ns) == (0, (STEPS - 1) * STEP_NS)
    assert info.message_count == len(msgs)
    assert info.topic("/sensors/imu").message_count == STEPS // 4
    with pytest.raises(BagError, match="no topic /nope"):
        info.topic("/nope")
    text = format_info(info)
    kib = f"{size / 1024:.1f} KiB"
    lines = text.split("\n")
    assert lines[:10] == [
        "",
        f"Files:             {name}",
        f"Bag size:          {kib}",
        f"Storage id:        {storage}",
        "ROS Distro:        jazzy",
        "Duration:          0.195000000s",
        "Start:             Jan  1 1970 00:00:00.000000000 (0.000000000)",
        "End:               Jan  1 1970 00:00:00.195000000 (0.195000000)",
        f"Messages:          {len(msgs)}",
        ("Topic information: Topic: /clock | Type: rosgraph_msgs/msg/Clock | Count: 40 | "
         "Serialization Format: cdr"),
    ]
    assert ("                   Topic: /fc/recovery_cmd | Type: hybrid_msgs/msg/RecoveryCommand"
            " | Count: 1 | Serialization Format: cdr") in lines
    assert len(lines) == 10 + len(TOPICS) - 1 + 2
    assert lines[-2:] == ["Service:           0", "Service information: "]


def test_read_raw_gives_cdr_bytes(bag, library) -> None:
    from hybrid_sitl.io.cdr import encode
    path, _ = bag
    raw = [r for r in read_raw(path) if r.topic == "/fc/recovery_cmd"]
    assert [(r.type, r.t_ns, r.data) for r in raw] == [(
        "hybrid_msgs/msg/RecoveryCommand", 13 * STEP_NS,
        encode("hybrid_msgs/msg/RecoveryCommand", {"stage": 1}, library))]


def test_write_raw_bytes_stored_verbatim(tmp_path: Path, storage: str, library) -> None:
    from hybrid_sitl.io.cdr import encode
    data = encode("rosgraph_msgs/msg/Clock", {"clock": 42}, library)
    with BagWriter(tmp_path / "b", storage, {"/clock": "rosgraph_msgs/msg/Clock"},
                   library=library) as w:
        w.write("/clock", 42, memoryview(data))
    assert [r.data for r in read_raw(tmp_path / "b")] == [data]


def test_writer_errors(tmp_path: Path, storage: str, library) -> None:
    with pytest.raises(ParameterError, match="storage"):
        BagWriter(tmp_path / "x", "rosbag1", {})  # type: ignore[arg-type]
    w = BagWriter(tmp_path / "b", storage, {"/clock": "rosgraph_msgs/msg/Clock"},
                  library=library)
    with pytest.raises(BagError, match="not declared"):
        w.write_msg("/nope", 0, {})
    with pytest.raises(BagError, match="negative time"):
        w.write("/clock", -1, b"")
    with pytest.raises(BagError, match="integer ns"):
        w.write("/clock", 1.5, b"")  # type: ignore[arg-type]
    with pytest.raises(BagError, match="already has type"):
        w.add_topic("/clock", "std_msgs/msg/Header")
    w.close()
    w.close()  # idempotent
    with pytest.raises(BagError, match="closed"):
        w.write_msg("/clock", 0, {"clock": 0})
    with pytest.raises(BagError, match="already exists"):
        BagWriter(tmp_path / "b", storage, {})
    assert bag_info(tmp_path / "b").message_count == 0


def test_exception_in_with_block_still_finalises(tmp_path: Path, storage: str,
                                                 library) -> None:
    path = tmp_path / "b"
    with (pytest.raises(KeyboardInterrupt),
          BagWriter(path, storage, {"/clock": "rosgraph_msgs/msg/Clock"}, library=library) as w):
        for k in range(10):
            w.write_msg("/clock", k, {"clock": k})
        raise KeyboardInterrupt
    assert bag_info(path).message_count == 10
    assert verify(path).ok


def test_per_step_problems(bag) -> None:
    from hybrid_sitl.io.bags.reader import RawRecord, per_step_problems
    path, _ = bag
    assert per_step_problems(read_raw(path), PER_STEP, STEP_NS) == []
    assert per_step_problems(read_raw(path), PER_STEP, STEP_NS, n_steps=STEPS + 2) == [
        f"{t}: 2 steps with no message (k = {STEPS}, {STEPS + 1})" for t in PER_STEP]
    records = [r for r in read_raw(path, PER_STEP) if r.topic != "/clock" or r.t_ns != STEP_NS]
    records.append(RawRecord("/vehicle/odom", "", 3 * STEP_NS, b""))
    records.append(RawRecord("/vehicle/odom", "", 3 * STEP_NS + 1, b""))
    assert per_step_problems(records, PER_STEP, STEP_NS) == [
        "/clock: 1 steps with no message (k = 1)",
        f"/vehicle/odom: 1 messages off the {STEP_NS} ns grid",
        "/vehicle/odom: 1 steps with more than one message (k = 3)"]
    imu = per_step_problems(read_raw(path), ["/sensors/imu"], STEP_NS, n_steps=STEPS)
    assert imu == ["/sensors/imu: 30 steps with no message (k = 0, 2, 3, 4, 6, 7, 8, 10, 11, "
                   "12, ...)"]  # IMU at k = 1, 5, 9, ...


def _shape(node):
    """Keys (recursively) and container kinds of a YAML tree, values left out."""
    if isinstance(node, dict):
        return {k: _shape(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_shape(node[0])] if node else []
    return None


def test_metadata_has_rosbags_v9_structure(tmp_path: Path, library) -> None:
    """Cross-check the layout with rosbags' own v9 writer (which real ros2 bag reads):
    same keys at every level; rosbags writes ros_distro 'rosbags', we write 'jazzy'."""
    from rosbags.rosbag2 import StoragePlugin
    from rosbags.rosbag2 import Writer as RosbagsWriter
    from rosbags.typesys import Stores, get_typestore

    ours = tmp_path / "ours"
    with BagWriter(ours, "mcap", {"/clock": "rosgraph_msgs/msg/Clock"}, library=library) as w:
        w.write_msg("/clock", 5, {"clock": 5})
    theirs = tmp_path / "theirs"
    store = get_typestore(Stores.ROS2_JAZZY)
    with RosbagsWriter(theirs, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        conn = w.add_connection("/clock", "rosgraph_msgs/msg/Clock", typestore=store,
                                offered_qos_profiles=[])
        clock = store.types["rosgraph_msgs/msg/Clock"](
            store.types["builtin_interfaces/msg/Time"](0, 5))
        w.write(conn, 5, store.serialize_cdr(clock, "rosgraph_msgs/msg/Clock"))
    a = yaml.safe_load((ours / "metadata.yaml").read_text())
    b = yaml.safe_load((theirs / "metadata.yaml").read_text())
    b_topic = b["rosbag2_bagfile_information"]["topics_with_message_count"][0]["topic_metadata"]
    b_topic["offered_qos_profiles"] = a["rosbag2_bagfile_information"][
        "topics_with_message_count"][0]["topic_metadata"]["offered_qos_profiles"]
    assert _shape(a) == _shape(b)
    ia, ib = a["rosbag2_bagfile_information"], b["rosbag2_bagfile_information"]
    for key in ("version", "storage_identifier", "message_count", "duration", "starting_time",
                "compression_format", "compression_mode"):
        assert ia[key] == ib[key], key
    ta, tb = ia["topics_with_message_count"][0], ib["topics_with_message_count"][0]
    assert ta["topic_metadata"]["type_description_hash"] == \
        tb["topic_metadata"]["type_description_hash"]
    assert ta["message_count"] == tb["message_count"] == 1


def test_summary_crc_mismatch_is_detected(tmp_path: Path, library) -> None:
    path = tmp_path / "run"
    write_bag(path, "mcap", library)
    file = path / "run_0.mcap"
    data = bytearray(file.read_bytes())
    (summary_start,) = struct.unpack_from("<Q", data, len(data) - 8 - 20)
    at = data.rfind(b"MSG: std_msgs/Header")   # inside a schema repeated in the summary
    assert at > summary_start > 0
    data[at] ^= 0x01                            # 'M' -> 'L': still a parseable record
    file.write_bytes(bytes(data))
    assert verify(path).problems == ("run_0.mcap: summary CRC mismatch",)
