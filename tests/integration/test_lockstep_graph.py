"""The lockstep graph on toy components: barrier, determinism, graph == batch, bag integrity.

The toys (``toys.py``) feed a noisy integrator through a sporadic valve command and sporadic
baro samples, so an input taken one step early or late changes every later number: equal
records across runs and engines prove the barrier and the sporadic fence.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.batch import run_batch
from hybrid_sitl.io import read_bag, verify
from hybrid_sitl.params import load_yaml

from conftest_graph import DATA, assert_no_orphans, cli

TOY = DATA / "toy.yaml"
DATA_TOPICS = (topics.ODOM, topics.BARO, topics.VALVE_CMD, topics.FC_EVENTS, topics.CLOCK_TOPIC)


def by_topic(records: list, topic: str) -> list[tuple[int, dict]]:
    return [(r.t_ns, r.msg) for r in records if r.topic == topic]


def graph_run(tmp_path: Path, env: dict[str, str], name: str, *extra: str) -> list:
    bag = tmp_path / name
    res = cli(["run", str(TOY), "--record", str(bag), "--no-report", *extra], env)
    assert res.returncode == 0, res.stdout + res.stderr
    assert_no_orphans(env["HYBRID_SITL_TEST_TAG"])
    return list(read_bag(bag))


LAYOUTS = {"container": [], "mixed": ["--isolate", "toy_fc"], "isolated": ["--isolate", "all"]}


@pytest.mark.parametrize("layout", LAYOUTS)
def test_graph_repeatable_and_equal_to_batch(tmp_path: Path, graph_env: dict,
                                             layout: str) -> None:
    """Two graph runs and one batch run of the same seed record identical messages, with our
    nodes in the container, one isolated over DDS, or all isolated."""
    first = graph_run(tmp_path, graph_env, "a", *LAYOUTS[layout])
    second = graph_run(tmp_path, graph_env, "b", *LAYOUTS[layout])
    batch = run_batch(load_yaml(TOY)).records
    for topic in DATA_TOPICS:
        assert by_topic(first, topic) == by_topic(second, topic), topic
        assert by_topic(first, topic) == by_topic(batch, topic), topic
    # The run ended on the toy FC's LANDED event at 1.0 s: steps 0..200 of 5 ms.
    odom = by_topic(first, topics.ODOM)
    assert len(odom) == 201
    # The valve toggled several times: the sporadic path was exercised.
    assert len(by_topic(first, topics.VALVE_CMD)) >= 3


def test_seed_changes_result(tmp_path: Path, graph_env: dict) -> None:
    """A different seed gives a different trajectory (the equality above is not vacuous)."""
    base = by_topic(run_batch(load_yaml(TOY)).records, topics.ODOM)
    other = by_topic(run_batch(load_yaml(TOY), seed=8).records, topics.ODOM)
    assert base[-1][1]["pose"]["pose"]["position"]["z"] != \
        other[-1][1]["pose"]["pose"]["position"]["z"]


@pytest.mark.parametrize("layout", ["container", "isolated"])
@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_bag_one_message_per_step(tmp_path: Path, graph_env: dict, storage: str,
                                  layout: str) -> None:
    """Per-step topics hold exactly one message per step, stamped on sim time; CRCs valid."""
    bag = tmp_path / "bag"
    res = cli(["run", str(TOY), "--record", str(bag), "--no-report", "--storage", storage,
               *LAYOUTS[layout]], graph_env)
    assert res.returncode == 0, res.stderr
    records = list(read_bag(bag))
    clock = [t for t, _ in by_topic(records, topics.CLOCK_TOPIC)]
    odom = [t for t, _ in by_topic(records, topics.ODOM)]
    step_ns = 5_000_000
    assert clock == [k * step_ns for k in range(len(clock))]
    assert odom == clock
    baro = by_topic(records, topics.BARO)
    # Two samples per publishing step, stamped half a step apart; logged at the step.
    assert [m["header"]["stamp"] for _, m in baro] == [
        t for k in range(1, len(clock), 3) for t in (k * step_ns - step_ns // 2, k * step_ns)]
    assert [t for t, _ in baro] == [k * step_ns for k in range(1, len(clock), 3) for _ in "ab"]
    done = by_topic(records, topics.STEP_DONE)
    nodes = {"/toy_plant", "/toy_fc", "/bag_recorder"}
    for k in range(len(clock) - 1):
        assert {m["node"] for t, m in done if m["step"] == k} >= nodes - {"/bag_recorder"}
    if storage == "mcap":
        assert verify(bag).ok
