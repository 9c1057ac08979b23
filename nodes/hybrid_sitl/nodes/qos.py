"""QoS profiles of the lockstep graph (docs/design.md: everything RELIABLE in lockstep)."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from hybrid_sitl import topics

# Depth covers every message a consumer can hold unconsumed: at most two steps of one topic
# (the step being computed and the next), sensors at up to 10 samples per step.
DATA = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                  reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
CLOCK = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                   reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
CONTROL = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.VOLATILE)


def for_topic(name: str) -> QoSProfile:
    """The QoS a topic of the registry uses, for publishers and subscribers alike."""
    kind = topics.topic(name).kind
    if kind == topics.CLOCK:
        return CLOCK
    if kind == topics.CONTROL:
        return CONTROL
    return DATA
