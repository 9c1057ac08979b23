"""``hybrid-sitl replay`` on the graph, and the determinism of graph bags.

- Two graph runs of the toy scenario with the same seed, one recorded as MCAP and one as
  sqlite3, and a batch run hold the same serialized payloads at the same log times, topic
  by topic.
- A plain rclpy subscriber (``data/replay_listener.py``, nothing of hybrid_sitl) sees every
  recorded ``/clock`` tick and every recorded ``/vehicle/odom`` stamp: at ``--rate 1`` on
  time (each tick within 0.1 s of its due wall time: a loaded 2-core machine; about 10 ms
  measured; a timed replay does not wait for its readers, so 2 % may be lost), at ``--rate
  0`` in lockstep as a participant (all of them; tick k+1 is published only after its
  StepDone k, and everything logged up to step k is in its reader at tick k+1); from graph
  bags of both storages and a batch bag.
- Replay into the flight computer of a Phoenix-1A graph bag: in-process (the CDR bytes of
  every output message equal), and with our flight-computer node as the participant over
  DDS (every field of every message equal, the sign of zero included).
- A chunk that fails its CRC stops the player with one line naming the chunk, exit 2.
- A process started next to the player (the hook ``--mavlink`` uses) hears the replay and
  is stopped with it.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.replay_into import plan_into, run_open_loop
from hybrid_sitl.io import cdr
from hybrid_sitl.io.bags import read_bag, read_raw

from cli_checks import corrupt_chunk
from conftest_graph import DATA, REPO, assert_no_orphans, cli, make_graph_env, stop_user_node

TOY = DATA / "toy.yaml"
PHOENIX = REPO / "params" / "phoenix_1a_flight.yaml"
LISTENER = DATA / "replay_listener.py"
ODOM_TYPE = "nav_msgs/msg/Odometry"
STEP_NS = 5_000_000          # toy.yaml's step_s
TAG = "HYBRID_SITL_TEST_TAG"


@pytest.fixture(scope="module")
def env(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    return make_graph_env(tmp_path_factory.mktemp("replay_graph"))


@pytest.fixture(scope="module")
def toy_bags(env: dict[str, str], tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Two graph runs of toy.yaml (seed 7), one MCAP bag and one sqlite3 bag, and a batch
    run (MCAP)."""
    base = tmp_path_factory.mktemp("toy")
    bags = {}
    for name, extra in (("mcap", ["--storage", "mcap"]), ("sqlite3", ["--storage", "sqlite3"]),
                        ("batch", ["--engine", "batch"])):
        bags[name] = base / name
        res = cli(["run", str(TOY), "--record", str(bags[name]), "--no-report", *extra], env,
                  timeout=120)
        assert res.returncode == 0, res.stdout + res.stderr
    assert_no_orphans(env[TAG])
    return bags


@pytest.fixture(scope="module")
def phoenix_bag(env: dict[str, str], tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A graph run of Phoenix-1A to 2.6 s (countdown, ignition, lift-off), MCAP."""
    bag = tmp_path_factory.mktemp("phoenix") / "bag"
    res = cli(["run", str(PHOENIX), "--t-end", "2.6", "--record", str(bag), "--no-report",
               "--quiet"], env, timeout=240)
    assert res.returncode == 0, res.stdout + res.stderr
    assert_no_orphans(env[TAG])
    return bag


def raw_by_topic(bag: Path) -> dict[str, list[tuple[int, bytes]]]:
    out: dict[str, list[tuple[int, bytes]]] = defaultdict(list)
    for rec in read_raw(bag):
        out[rec.topic].append((rec.t_ns, rec.data))
    return dict(out)


def test_two_graph_runs_give_identical_bags(toy_bags: dict[str, Path]) -> None:
    """Graph run 1 (MCAP), graph run 2 (sqlite3) and the batch engine: the same payloads
    at the same log times on every topic."""
    a, b, c = (raw_by_topic(toy_bags[name]) for name in ("mcap", "sqlite3", "batch"))
    assert sorted(a) == sorted(b) == sorted(c)
    assert {topics.CLOCK_TOPIC, topics.ODOM, topics.BARO, topics.VALVE_CMD, topics.FC_EVENTS,
            topics.STEP_DONE} <= set(a)
    for name in a:
        assert a[name] == b[name], name
        assert a[name] == c[name], name
    assert len(a[topics.CLOCK_TOPIC]) == 201 and len(a[topics.VALVE_CMD]) >= 3


def listen(env: dict[str, str], mode: str, out: Path, name: str) -> subprocess.Popen:
    """Start the listener as node ``name`` (each test its own: a node gone a moment ago may
    still be in the graph); return once it has subscribed."""
    proc = subprocess.Popen([sys.executable, str(LISTENER), mode, str(out), topics.ODOM,
                             ODOM_TYPE, name], env=env, stdout=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "READY"
    return proc


def recorded(bag: Path) -> tuple[list[int], list[int], list[int]]:
    """Recorded /clock times, /vehicle/odom stamps and /vehicle/odom log times."""
    clock = [r.t_ns for r in read_bag(bag, [topics.CLOCK_TOPIC])]
    odom = list(read_bag(bag, [topics.ODOM]))
    return clock, [r.msg["header"]["stamp"] for r in odom], [r.t_ns for r in odom]


def heard(proc: subprocess.Popen, out: Path, env: dict[str, str]) -> dict:
    proc.wait(timeout=60)
    assert_no_orphans(env[TAG])
    return json.loads(out.read_text())


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_rate_1_a_plain_subscriber_hears_the_flight_on_time(
        storage: str, toy_bags: dict[str, Path], env: dict[str, str], tmp_path: Path) -> None:
    bag = toy_bags[storage]
    clock, stamps, _ = recorded(bag)
    name = f"listener_{storage}"
    proc = listen(env, "listen", tmp_path / "heard.json", name)
    res = cli(["replay", str(bag), "--wait-for", name], env, timeout=120)
    assert res.returncode == 0, res.stdout + res.stderr
    got = heard(proc, tmp_path / "heard.json", env)
    # Timed playback does not wait for its readers: a writer with the recorded QoS (keep
    # last 10) may drop a sample a starved reader has not acknowledged within 10 ticks
    # (seen once in a few runs on the loaded test machine). Everything heard is recorded
    # data, in order; at most 2 % may be missing.
    for heard_values, recorded_values in (([t for t, _, _ in got["ticks"]], clock),
                                          ([s for s, _ in got["messages"]], stamps)):
        assert heard_values == sorted(set(heard_values))
        assert set(heard_values) <= set(recorded_values)
        assert len(heard_values) >= 0.98 * len(recorded_values)
    (s0, _, w0), (s1, _, w1) = got["ticks"][0], got["ticks"][-1]
    late = [(w - w0) / 1e9 - (s - s0) / 1e9 for s, _, w in got["ticks"]]
    assert max(map(abs, late)) < 0.1, max(map(abs, late))
    assert (w1 - w0) / 1e9 > 0.9 * (s1 - s0) / 1e9      # paced: 1 s of flight in ~1 s
    received = dict((t, w) for t, _, w in got["ticks"])
    for stamp, w in got["messages"]:                     # each odometry with its tick
        assert stamp not in received or abs(w - received[stamp]) < 0.05e9


@pytest.mark.parametrize("storage", ["mcap", "sqlite3", "batch"])
def test_rate_0_lockstep_with_a_participant(storage: str, toy_bags: dict[str, Path],
                                            env: dict[str, str], tmp_path: Path) -> None:
    bag = toy_bags[storage]
    clock, stamps, logged = recorded(bag)
    name = f"participant_{storage}"
    proc = listen(env, "participant", tmp_path / "heard.json", name)
    res = cli(["replay", str(bag), "--rate", "0", "--participant", name], env, timeout=120)
    assert res.returncode == 0, res.stdout + res.stderr
    got = heard(proc, tmp_path / "heard.json", env)
    assert [t for t, _, _ in got["ticks"]] == clock
    assert [s for s, _ in got["messages"]] == stamps
    done = dict(got["done_at"])
    for (_, published, _), (previous, _, _) in zip(got["ticks"][1:], got["ticks"], strict=False):
        assert published > done[previous]     # tick k+1 went out after our StepDone k
    for tick, seen in got["seen_at_tick"]:    # the fence: step k's messages before tick k+1
        assert seen >= sum(1 for t in logged if t <= tick - STEP_NS)
    slow = [k for k in range(25, len(clock), 25)]   # we slept 20 ms before these StepDones
    assert all(got["ticks"][k][1] - got["ticks"][k - 1][1] > 15_000_000 for k in slow)


def test_replay_into_a_graph_bag_in_process(phoenix_bag: Path) -> None:
    plan = plan_into(phoenix_bag, "flight_computer")
    new, _ = run_open_loop(plan)
    events = [r.msg["name"] for r in new if r.topic == topics.FC_EVENTS]
    assert events[-2:] == ["IGNITION", "LAUNCH_DETECTED"]
    stored = raw_by_topic(phoenix_bag)
    for name in plan.outputs:
        encode = cdr.encoder(plan.types[name])
        assert [(r.t_ns, encode(r.msg)) for r in new if r.topic == name] == \
            stored.get(name, []), name


def test_replay_into_our_flight_computer_node_over_dds(phoenix_bag: Path, env: dict[str, str],
                                                       tmp_path: Path) -> None:
    """Our flight-computer node, started by hand, as the participant: bit for bit too."""
    node = subprocess.Popen([sys.executable, "-m", "hybrid_sitl.nodes.flight_computer",
                             "--ros-args", "--params-file", str(PHOENIX), "-p",
                             "use_sim_time:=true"], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT)
    try:
        out = tmp_path / "outputs"
        res = cli(["replay", str(phoenix_bag), "--into", "flight_computer", "--participant",
                   "/flight_computer", "--json", str(tmp_path / "cmp.json"), "--record",
                   str(out)], env, timeout=180)
    finally:
        stop_user_node(node)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "result: identical" in res.stdout
    cmp = json.loads((tmp_path / "cmp.json").read_text())
    assert cmp["identical"] and [e["name"] for e in cmp["events"]][-1] == "LAUNCH_DETECTED"
    # Decoded, not as bytes: rclpy's serializer leaves padding bytes uninitialised
    # (tests/unit/bags/test_cdr_vs_rclpy.py), our encoder zeroes them.
    mine = [(r.topic, r.t_ns, r.msg) for r in read_bag(out)]
    outputs = sorted({t for t, _, _ in mine})
    theirs = [(r.topic, r.t_ns, r.msg) for r in read_bag(phoenix_bag, outputs)]
    # one state per 20 ms bus step (the scenario's step_s) over 0 ... 2.6 s
    assert sum(1 for t, _, _ in mine if t == topics.FC_STATE) == 131
    assert sorted(mine, key=lambda m: (m[0], m[1])) == sorted(theirs, key=lambda m: (m[0], m[1]))
    assert_no_orphans(env[TAG])


def test_a_corrupt_chunk_stops_the_player(toy_bags: dict[str, Path], env: dict[str, str],
                                          tmp_path: Path) -> None:
    bag = tmp_path / "bad"
    shutil.copytree(toy_bags["mcap"], bag)
    file = bag / f"{toy_bags['mcap'].name}_0.mcap"
    at = corrupt_chunk(file, 1)
    res = cli(["replay", str(bag), "--rate", "0"], env, timeout=60)
    assert res.returncode == 2, res.stdout + res.stderr
    err = res.stderr.strip().splitlines()
    assert len(err) == 1 and f"chunk 1 (at byte {at}) is corrupt" in err[0], res.stderr
    assert_no_orphans(env[TAG])


def test_a_process_next_to_the_player(toy_bags: dict[str, Path], env: dict[str, str],
                                      tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """``cli.replay.play`` with one extra process (what ``--mavlink URL`` adds): it runs on
    the replay's /clock and is stopped (SIGINT) when the replay ends."""
    from hybrid_sitl.cli.replay import play
    from hybrid_sitl.engine.replay import MAX_TIME_S

    for key, value in env.items():
        monkeypatch.setenv(key, value)
    out = tmp_path / "heard.json"
    clock, _, _ = recorded(toy_bags["mcap"])
    code = play({"bag": str(toy_bags["mcap"]), "rate": 0.0, "end_s": MAX_TIME_S,
                 "wait_for": ("/sidecar",)},
                lambda tmp: {"sidecar": [sys.executable, str(LISTENER), "listen", str(out),
                                         topics.ODOM, ODOM_TYPE, "sidecar"]})
    assert code == 0
    assert [t for t, _, _ in json.loads(out.read_text())["ticks"]] == clock
    assert_no_orphans(env[TAG])
