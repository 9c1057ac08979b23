"""Replaying a recorded bag, ROS-free: what is published, when, and with which QoS.

``hybrid-sitl replay BAG`` publishes ``/clock`` from the bag and every message at its
recorded log time, as ``ros2 bag play --clock`` does; the rclpy half is
``nodes/bag_player.py``, which publishes the serialized bytes as they are stored (no
conversion per message). This module decides everything that needs no ROS:

- :class:`PlayerParams`: the player's parameters (validated; one line on bad input);
- :func:`plan_replay`: which topics of the bag are published (``--topics``, default every
  recorded topic but ``/sim/step_done``, the lockstep bookkeeping of the recorded run) with
  the QoS each was recorded with (:func:`playback_qos`, rosbag2's rule), and the time window;
- :func:`ticks`: the bag cut into what one publication carries: a ``/clock`` message and
  the messages logged with it. ``by_clock`` (lockstep: ``--rate 0`` or participants) makes
  one group per ``/clock`` tick with everything logged after the previous tick up to this
  one (the recorder logs a message at its stamp rounded up to the step grid, so group k is
  exactly what the recorded run published during step k); otherwise one group per distinct
  log time. A bag without ``/clock`` gets one made for each group;
- :class:`Pacer`: the wall time each group is due at ``rate`` (1 = as recorded).

Open-loop stepping of a component on a bag is :mod:`hybrid_sitl.engine.replay_into`; the
comparison with the recorded outputs is :mod:`hybrid_sitl.engine.replay_compare`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hybrid_sitl import topics as registry
from hybrid_sitl.io import cdr
from hybrid_sitl.io.bags import BagError, BagInfo, QosProfile, bag_info, read_raw
from hybrid_sitl.io.bags.metadata import storage_files
from hybrid_sitl.models.errors import require, require_range
from hybrid_sitl.timebase import NS_PER_S, s_to_ns

__all__ = ["CLOCK_TYPE", "MAX_TIME_S", "Pacer", "PlayerParams", "ReplayPlan", "Tick",
           "clock_message", "plan_replay", "playback_qos", "ticks"]

CLOCK_TYPE = "rosgraph_msgs/msg/Clock"
MAX_TIME_S = 1e6          # [s] the longest run (sim_clock's t_end_s bound): "to the end"
#: Topics a replay leaves out unless named with ``--topics``: the recorded run's lockstep
#: bookkeeping (a participant of the replay would take the recorded StepDones for its own).
NOT_REPLAYED = (registry.STEP_DONE,)


@dataclass(frozen=True, slots=True)
class PlayerParams:
    """The ``bag_player`` node's parameters (``nodes/bag_player.py``)."""

    bag: str                                  # bag directory (or a bare .mcap file)
    rate: float = 1.0                         # [1] 1 as recorded, 2 twice as fast; 0 lockstep
    #                                           as fast as the subscribers take it
    topics: tuple[str, ...] = ()              # topics besides /clock; () every recorded one
    #                                           but /sim/step_done
    start_s: float = 0.0                      # [s] bag time of the first message played
    end_s: float = MAX_TIME_S                 # [s] bag time of the last (default: to the end)
    loop: bool = False                        # start again at the end (until Ctrl-C)
    participants: tuple[str, ...] = ()        # lockstep participants (full node names)
    wait_for: tuple[str, ...] = ()            # nodes to wait for before the first message
    #                                           (on the graph, hearing /clock), no lockstep
    collect_topics: tuple[str, ...] = ()      # participants' outputs to record
    collect_bag: str = ""                     # where they are recorded (a new bag directory)
    stall_timeout_s: float = 10.0             # [s] wall time a participant may take per tick
    startup_timeout_s: float = 60.0           # [s] wall time to wait for the participants

    def __post_init__(self) -> None:
        require(bool(self.bag), "bag", self.bag, "must name a bag directory")
        require(math.isfinite(self.rate) and 0.0 <= self.rate <= 1000.0, "rate", self.rate,
                "must be in [0, 1000] (0: as fast as the subscribers take it)")
        for name in ("start_s", "end_s"):
            value = getattr(self, name)
            require(math.isfinite(value) and 0.0 <= value <= MAX_TIME_S, name, value,
                    f"must be in [0, {MAX_TIME_S:g}] s")
        require(self.start_s <= self.end_s, "end_s", self.end_s,
                f"must be >= start_s ({self.start_s:g} s)")
        for name in ("stall_timeout_s", "startup_timeout_s"):
            value = getattr(self, name)
            require(math.isfinite(value) and value > 0.0, name, value, "must be > 0 s")
        require(not (self.loop and self.participants), "loop", self.loop,
                "cannot loop in lockstep with participants (time would run backwards)")
        require(not self.collect_topics or bool(self.participants), "collect_topics",
                list(self.collect_topics), "needs participants (who publishes them)")
        require(not self.collect_topics or bool(self.collect_bag), "collect_bag",
                self.collect_bag, "must name a new bag directory for collect_topics")
        for field in ("participants", "wait_for"):
            for name in getattr(self, field):
                require(name.startswith("/") and len(name) > 1, field, name,
                        "full node names, e.g. /my_fc")

    @property
    def lockstep(self) -> bool:
        """Ticks wait for the participants (or, with none, for the readers' acks)."""
        return self.rate == 0.0 or bool(self.participants)


@dataclass(frozen=True, slots=True)
class ReplayPlan:
    """What a replay publishes: topic types and QoS, the window, the bag's own clock."""

    bag: Path
    info: BagInfo
    types: dict[str, str]              # published topic -> type (``/clock`` not included)
    qos: dict[str, QosProfile]         # the QoS each is published with (``/clock`` too)
    has_clock: bool                    # the bag recorded ``/clock`` (else it is made)
    start_ns: int
    end_ns: int
    warnings: tuple[str, ...] = ()     # topics whose recorded offers disagree (default QoS)


def playback_qos(offers: Sequence[Mapping[str, Any]]) -> tuple[QosProfile, bool]:
    """The QoS to publish a topic with from its recorded offers, as rosbag2's player does
    (``Rosbag2QoS::adapt_offer_to_recorded_offers``): none recorded, the default (reliable,
    volatile, keep last 10); all offers alike in reliability and durability, the first one;
    otherwise the default, and the second value is True (warn)."""
    if not offers:
        return QosProfile(), False
    try:
        profiles = [QosProfile.from_offer(o) for o in offers]
    except (ValueError, TypeError):
        return QosProfile(), True
    first = profiles[0]
    if all((p.reliability, p.durability) == (first.reliability, first.durability)
           for p in profiles):
        if first.history == "keep_last" and first.depth == 0:   # "unknown depth"
            return QosProfile(first.reliability, first.durability), False
        return first, False
    return QosProfile(), True


def _bag_ok(bag: Path) -> BagInfo:
    """The bag's info, its storage files checked to exist (BagError otherwise)."""
    info = bag_info(bag)
    storage_files(bag)
    return info


def plan_replay(params: PlayerParams) -> ReplayPlan:
    """Check the bag and the topics asked for; BagError (one line) names what is wrong."""
    bag = Path(params.bag)
    info = _bag_ok(bag)
    recorded = {t.name: t for t in info.topics}
    if params.topics:
        missing = [t for t in params.topics if t not in recorded]
        if missing:
            raise BagError(f"{bag}: no topic {', '.join(missing)} in the bag (topics: "
                           f"{', '.join(sorted(recorded)) or 'none'})")
        wanted = [t for t in dict.fromkeys(params.topics) if t != registry.CLOCK_TOPIC]
    else:
        wanted = [t for t in recorded if t not in NOT_REPLAYED and t != registry.CLOCK_TOPIC]
    if params.participants and registry.STEP_DONE in wanted:
        raise BagError(f"{bag}: {registry.STEP_DONE} cannot be replayed in lockstep with "
                       "participants (they report on it)")
    qos, warnings = {}, []
    for name in [*wanted, registry.CLOCK_TOPIC]:
        offers = recorded[name].qos if name in recorded else ()
        qos[name], mixed = playback_qos(offers)
        if mixed:
            warnings.append(f"{name}: recorded QoS offers differ; publishing with the "
                            "default (reliable, volatile, keep last 10)")
    clock = recorded.get(registry.CLOCK_TOPIC)
    has_clock = clock is not None and clock.message_count > 0
    start_ns = max(s_to_ns(params.start_s), info.start_ns)
    end_ns = min(s_to_ns(params.end_s), info.end_ns)
    if info.message_count and start_ns > end_ns:
        raise BagError(f"{bag}: --start {params.start_s:g} s is after the bag's end "
                       f"({info.end_ns / NS_PER_S:.3f} s)")
    return ReplayPlan(bag, info, {t: recorded[t].type for t in wanted}, qos, has_clock,
                      start_ns, end_ns, tuple(warnings))


def clock_message(t_ns: int) -> bytes:
    """A serialized rosgraph_msgs/Clock at ``t_ns`` (for a bag that recorded none)."""
    return cdr.encode(CLOCK_TYPE, {"clock": int(t_ns)})


@dataclass(frozen=True, slots=True)
class Tick:
    """One publication: ``clock`` (serialized /clock, or None: no tick at this time) first,
    then ``messages`` ((topic, serialized message), in the bag's order)."""

    t_ns: int
    clock: bytes | None
    messages: tuple[tuple[str, bytes], ...]


def ticks(plan: ReplayPlan, *, by_clock: bool,
          topics: Iterable[str] | None = None) -> Iterator[Tick]:
    """The bag within the plan's window as :class:`Tick` groups (see the module docstring).
    ``topics`` (default: the plan's) are the messages carried besides ``/clock``."""
    wanted = list(plan.types if topics is None else topics)
    read = [*wanted, registry.CLOCK_TOPIC] if plan.has_clock else wanted
    if not read:
        return
    pending: list[tuple[str, bytes]] = []
    current: tuple[int, bytes | None] | None = None   # the open group: time, its /clock
    last_ns = plan.start_ns
    for rec in read_raw(plan.bag, read):
        if rec.t_ns < plan.start_ns:
            continue
        if rec.t_ns > plan.end_ns:
            break
        last_ns = rec.t_ns
        if current is not None and rec.t_ns > current[0]:
            yield Tick(current[0], current[1], tuple(pending))
            current, pending = None, []
        if rec.topic == registry.CLOCK_TOPIC:
            if current is not None and current[1] is not None:   # two ticks at one time
                yield Tick(current[0], current[1], tuple(pending))
                pending = []
            current = (rec.t_ns, rec.data)
            continue
        pending.append((rec.topic, rec.data))
        if current is None and (not plan.has_clock or not by_clock):
            current = (rec.t_ns, None if plan.has_clock else clock_message(rec.t_ns))
    if current is not None:
        yield Tick(current[0], current[1], tuple(pending))
    elif pending:   # messages logged after the last recorded tick
        yield Tick(last_ns, None, tuple(pending))


class Pacer:
    """Wall time each bag time is due at, for ``rate`` > 0 (the first call starts it)."""

    def __init__(self, rate: float, start_ns: int) -> None:
        require_range("rate", rate, 1e-9, 1000.0)
        self.rate = rate
        self.start_ns = start_ns
        self.wall0: float | None = None
        self.max_lag_s = 0.0            # [s] latest a group went out after it was due
        self.total_lag_s = 0.0
        self.groups = 0

    def due(self, t_ns: int) -> float:
        """The monotonic wall time at which bag time ``t_ns`` is due."""
        if self.wall0 is None:
            self.wall0 = time.monotonic()
        return self.wall0 + (t_ns - self.start_ns) / NS_PER_S / self.rate

    def sent(self, t_ns: int) -> None:
        """Note that the group at ``t_ns`` went out now (lag statistics)."""
        lag = max(0.0, time.monotonic() - self.due(t_ns))
        self.max_lag_s = max(self.max_lag_s, lag)
        self.total_lag_s += lag
        self.groups += 1

    def restart(self, start_ns: int) -> None:
        """Start the clock again (``--loop``)."""
        self.start_ns, self.wall0 = start_ns, None
