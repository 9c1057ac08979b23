"""QoS profiles of the lockstep graph (docs/design.md: everything RELIABLE in lockstep)."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from hybrid_sitl import topics


def _profile(kind: str) -> QoSProfile:
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=topics.QOS_DEPTH[kind],
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


# Depths: topics.QOS_DEPTH (also what the recorders record as each topic's offered QoS).
DATA = _profile(topics.PER_STEP)
CLOCK = _profile(topics.CLOCK)
CONTROL = _profile(topics.CONTROL)


def for_topic(name: str) -> QoSProfile:
    """The QoS a topic of the registry uses, for publishers and subscribers alike."""
    kind = topics.topic(name).kind
    if kind == topics.CLOCK:
        return CLOCK
    if kind == topics.CONTROL:
        return CONTROL
    return DATA
