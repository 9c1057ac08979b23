"""The time series a run report plots, taken once out of a run's records.

Times are header stamps in seconds (a message without a header: its log time). Truth
comes from the vehicle: ``/vehicle/odom`` (pose of the CG in ENU ``world``, attitude body
FLU -> world, twist in ``base_link``, so the world velocity is R(q) v_body) and
``/vehicle/environment``; the flight computer's estimate from ``/fc/state``; the attitude
controller's phase plane from ``/acs/state`` fields ``angle_error_rad`` and
``rate_error_rad_s`` (one entry per axis).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from hybrid_sitl import topics
from hybrid_sitl.engine.record import Record
from hybrid_sitl.summary import column, float_column, group_by_topic
from hybrid_sitl.timebase import NS_PER_S

__all__ = ["ACS_STATE", "Attitude", "RunData"]

ACS_STATE = topics.ACS_STATE


@dataclass(frozen=True, slots=True)
class Attitude:
    """The vehicle's true attitude and rates at the odometry times."""

    t_s: np.ndarray
    tilt_deg: np.ndarray          # angle between the nose (body +x) and world up
    azimuth_deg: np.ndarray       # compass direction the nose leans to (0 north, 90 east)
    rates_deg_s: np.ndarray       # (n, 3) body rates about x (roll), y, z
    vertical_velocity_m_s: np.ndarray  # world up component of the CG velocity
    speed_m_s: np.ndarray


class RunData:
    """A run's records grouped by topic, with the columns the report's figures plot."""

    def __init__(self, records: Sequence[Record]) -> None:
        self.by_topic = group_by_topic(records)
        self._attitude: Attitude | Literal[False] | None = None   # False: no odometry
        self._msg_cache: dict[str, list[dict]] = {}

    def has(self, topic: str) -> bool:
        """The run recorded at least one message on ``topic``."""
        return bool(self.by_topic.get(topic))

    def _msgs(self, topic: str) -> list[dict]:
        if topic not in self._msg_cache:
            self._msg_cache[topic] = [r.msg for r in self.by_topic.get(topic, ())]
        return self._msg_cache[topic]

    def times(self, topic: str) -> np.ndarray:
        """Header stamps [s] of ``topic`` (log times where a message has no header)."""
        recs = self.by_topic.get(topic, ())
        if recs and isinstance(recs[0].msg.get("header"), dict):
            stamps = float_column([r.msg for r in recs], "header", "stamp")
        else:
            stamps = [float(r.t_ns) for r in recs]
        return np.asarray(stamps, float) / NS_PER_S

    def col(self, topic: str, *keys: str) -> np.ndarray:
        """One numeric field of every message of ``topic`` (nested keys in order)."""
        return np.asarray(float_column(self._msgs(topic), *keys), float)

    def events(self, names: Sequence[str]) -> list[tuple[float, str]]:
        """(time [s], name) of the flight computer's events named in ``names``."""
        msgs = self._msgs(topics.FC_EVENTS)
        t = self.times(topics.FC_EVENTS)
        return sorted((float(ti), str(m["name"])) for ti, m in zip(t, msgs, strict=True)
                      if m["name"] in names)

    def span_s(self) -> tuple[float, float]:
        """First and last stamp of the plant's per-step topics (or of anything recorded)."""
        for topic in (topics.ODOM, topics.MOTOR_STATE, topics.FEED_STATE):
            if self.has(topic):
                t = self.times(topic)
                return float(t[0]), float(t[-1])
        ts = [self.times(name) for name in self.by_topic]
        ts = [t for t in ts if len(t)]
        return (min(float(t[0]) for t in ts), max(float(t[-1]) for t in ts)) if ts else (0, 1)

    def attitude(self) -> Attitude | None:
        """True attitude, body rates and world velocity from ``/vehicle/odom`` (computed
        once: several figures use it)."""
        if self._attitude is None:
            self._attitude = self._compute_attitude()
        return self._attitude or None

    def _compute_attitude(self) -> Attitude | Literal[False]:
        if not self._msgs(topics.ODOM):
            return False
        col = self.col
        w, x, y, z = (col(topics.ODOM, "pose", "pose", "orientation", k) for k in "wxyz")
        v = np.stack([col(topics.ODOM, "twist", "twist", "linear", k) for k in "xyz"], axis=1)
        rates = np.stack([col(topics.ODOM, "twist", "twist", "angular", k) for k in "xyz"],
                         axis=1)
        nose = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)])
        up_row = np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)])
        tilt = np.degrees(np.arccos(np.clip(nose[2], -1.0, 1.0)))
        azimuth = np.degrees(np.arctan2(nose[0], nose[1])) % 360.0
        return Attitude(self.times(topics.ODOM), tilt, azimuth, np.degrees(rates),
                        np.einsum("ij,ji->i", v, up_row), np.linalg.norm(v, axis=1))

    def acs_phase_plane(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(angle error [deg], rate error [deg/s]), each (n, axes), from ``/acs/state``."""
        msgs = self._msgs(ACS_STATE)
        if not msgs or "angle_error_rad" not in msgs[0] or "rate_error_rad_s" not in msgs[0]:
            return None
        out = []
        for key in ("angle_error_rad", "rate_error_rad_s"):
            rows = column(msgs, key)
            width = max((len(r) for r in rows), default=0)
            arr = np.full((len(rows), width), math.nan)
            for i, row in enumerate(rows):
                arr[i, :len(row)] = row
            out.append(np.degrees(arr))
        return (out[0], out[1]) if out[0].shape[1] else None
