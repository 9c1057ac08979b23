"""What a replay publishes when (engine/replay.py), without ROS: the groups a bag is cut
into, the recorded QoS, the window, the pacing and the player's parameters."""

from __future__ import annotations

from pathlib import Path

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.replay import (
    Pacer,
    PlayerParams,
    clock_message,
    plan_replay,
    playback_qos,
    ticks,
)
from hybrid_sitl.io import cdr
from hybrid_sitl.io.bags import BagError, BagWriter, QosProfile
from hybrid_sitl.models.errors import ParameterError

MS = 1_000_000
BARO = "sensor_msgs/msg/FluidPressure"


def baro(t_ns: int) -> bytes:
    return cdr.encode(BARO, {"header": {"stamp": t_ns, "frame_id": ""},
                             "fluid_pressure": float(t_ns)})


def synthetic_bag(path: Path, storage: str, clock: bool) -> Path:
    """/clock at 0, 10, 20 ms (if ``clock``); baro at 0, 5, 10, 20, 25 ms; one StepDone."""
    types = {topics.BARO: BARO, topics.STEP_DONE: "hybrid_msgs/msg/StepDone"}
    if clock:
        types[topics.CLOCK_TOPIC] = "rosgraph_msgs/msg/Clock"
    with BagWriter(path, storage, types,
                   qos={topics.BARO: QosProfile("best_effort", "volatile", "keep_last", 5)}
                   ) as w:
        for t in (0, 5, 10, 20, 25):
            if clock and t % 10 == 0:
                w.write(topics.CLOCK_TOPIC, t * MS, clock_message(t * MS))
            w.write(topics.BARO, t * MS, baro(t * MS))
        w.write_msg(topics.STEP_DONE, 10 * MS, {"header": {"stamp": 10 * MS}, "node": "/x"})
    return path


def shape(groups: list) -> list[tuple[int, bool, list[int]]]:
    """(time [ms], carries a /clock, baro stamps [ms]) of each group."""
    return [(g.t_ns // MS, g.clock is not None,
             [cdr.decode(BARO, d)["header"]["stamp"] // MS for _, d in g.messages])
            for g in groups]


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_groups_by_clock_and_by_time(tmp_path: Path, storage: str) -> None:
    plan = plan_replay(PlayerParams(bag=str(synthetic_bag(tmp_path / "b", storage, True))))
    assert list(plan.types) == [topics.BARO]          # /sim/step_done is not replayed
    assert plan.has_clock
    # lockstep: a tick carries what was logged after the previous tick up to itself
    assert shape(list(ticks(plan, by_clock=True))) == [
        (0, True, [0]), (10, True, [5, 10]), (20, True, [20]), (25, False, [25])]
    # timed: one group per log time, the recorded /clock where there is one
    assert shape(list(ticks(plan, by_clock=False))) == [
        (0, True, [0]), (5, False, [5]), (10, True, [10]), (20, True, [20]),
        (25, False, [25])]
    clocks = [g.clock for g in ticks(plan, by_clock=True) if g.clock is not None]
    assert clocks == [clock_message(t * MS) for t in (0, 10, 20)]


def test_a_bag_without_clock_gets_one_per_log_time(tmp_path: Path) -> None:
    plan = plan_replay(PlayerParams(bag=str(synthetic_bag(tmp_path / "b", "mcap", False))))
    assert not plan.has_clock
    groups = list(ticks(plan, by_clock=True))
    assert [g.t_ns // MS for g in groups] == [0, 5, 10, 20, 25]
    assert [cdr.decode("rosgraph_msgs/msg/Clock", g.clock)["clock"] for g in groups] == \
        [g.t_ns for g in groups]


def test_window_and_topics(tmp_path: Path) -> None:
    bag = str(synthetic_bag(tmp_path / "b", "mcap", True))
    plan = plan_replay(PlayerParams(bag=bag, start_s=0.005, end_s=0.02))
    assert shape(list(ticks(plan, by_clock=True))) == [(10, True, [5, 10]), (20, True, [20])]
    plan = plan_replay(PlayerParams(bag=bag, topics=(topics.STEP_DONE, topics.CLOCK_TOPIC)))
    assert list(plan.types) == [topics.STEP_DONE]
    with pytest.raises(BagError, match=r"no topic /no/such in the bag \(topics: /clock, "):
        plan_replay(PlayerParams(bag=bag, topics=("/no/such",)))
    with pytest.raises(BagError, match="cannot be replayed in lockstep with participants"):
        plan_replay(PlayerParams(bag=bag, topics=(topics.STEP_DONE,), participants=("/p",)))
    with pytest.raises(BagError, match="--start 5 s is after the bag's end"):
        plan_replay(PlayerParams(bag=bag, start_s=5.0))


def test_recorded_qos(tmp_path: Path) -> None:
    """rosbag2's rule: the recorded offer when all agree, else (or none) the default."""
    plan = plan_replay(PlayerParams(bag=str(synthetic_bag(tmp_path / "b", "mcap", True))))
    assert plan.qos[topics.BARO] == QosProfile("best_effort", "volatile", "keep_last", 5)
    assert plan.qos[topics.CLOCK_TOPIC] == QosProfile()     # recorded as the default
    reliable = QosProfile("reliable", "transient_local", "keep_last", 3).to_dict()
    best = QosProfile("best_effort").to_dict()
    assert playback_qos([]) == (QosProfile(), False)
    assert playback_qos([reliable, dict(reliable, depth=7)]) == (
        QosProfile("reliable", "transient_local", "keep_last", 3), False)
    assert playback_qos([reliable, best]) == (QosProfile(), True)
    assert playback_qos([dict(best, depth=0)]) == (QosProfile("best_effort"), False)
    assert playback_qos([{"reliability": "sometimes"}]) == (QosProfile(), True)


def test_pacer() -> None:
    pacer = Pacer(2.0, 10 * 10**9)
    t0 = pacer.due(10 * 10**9)
    assert pacer.due(14 * 10**9) - t0 == pytest.approx(2.0, abs=1e-12)   # 4 s of bag at 2x
    pacer.sent(10 * 10**9)
    assert pacer.groups == 1 and 0.0 <= pacer.max_lag_s < 1.0
    with pytest.raises(ParameterError):
        Pacer(0.0, 0)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"rate": -1.0}, "rate = -1.0: must be in [0, 1000]"),
    ({"rate": float("nan")}, "rate = nan"),
    ({"end_s": float("inf")}, "end_s = inf: must be in [0, 1e+06] s"),
    ({"start_s": 2.0, "end_s": 1.0}, "end_s = 1.0: must be >= start_s (2 s)"),
    ({"loop": True, "participants": ("/p",)}, "cannot loop in lockstep"),
    ({"collect_topics": ("/fc/events",)}, "needs participants"),
    ({"participants": ("p",)}, "full node names"),
    ({"stall_timeout_s": 0.0}, "stall_timeout_s = 0.0: must be > 0 s"),
])
def test_player_parameters_are_checked(kwargs: dict, message: str) -> None:
    with pytest.raises(ParameterError) as err:
        PlayerParams(bag="b", **kwargs)
    assert message in str(err.value)
