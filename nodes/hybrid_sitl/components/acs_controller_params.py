"""The attitude controller's parameters (``components.acs_controller``): the phase-plane law
shared by the axes, each axis' thrusters, torque and inertia, and the target attitude;
frozen dataclasses checked in ``__post_init__`` (SI units, angles in degrees where named
``_deg``)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from hybrid_sitl.models.errors import require, require_range
from hybrid_sitl.models.frames import EulerAttitude
from hybrid_sitl.models.phase_plane import AxisLaw, envelope_rate_rad_s

__all__ = ["AcsControllerParams", "AxisParams"]

AXES = ("roll", "pitch", "yaw")


@dataclass(frozen=True, slots=True)
class AxisParams:
    """One body axis (FLU x roll, y pitch, z yaw): whether it is controlled, the thrusters
    that make a positive and a negative torque about it (indices of ThrusterCommand's
    ``on``), the torque of one of them ``N`` [N m] and the axis' inertia ``I_a`` [kg m^2]
    (eq. 3.11: the envelope's height ``N t_min / I_a``)."""

    enabled: bool = True
    positive_thruster: int = 0
    negative_thruster: int = 1
    torque_nm: float = 1.0
    inertia_kg_m2: float = 1.0

    def __post_init__(self) -> None:
        require(self.positive_thruster >= 0, "positive_thruster", self.positive_thruster,
                "must be a thruster index >= 0")
        require(self.negative_thruster >= 0, "negative_thruster", self.negative_thruster,
                "must be a thruster index >= 0")
        require(self.negative_thruster != self.positive_thruster, "negative_thruster",
                self.negative_thruster, "must differ from positive_thruster")
        require(self.torque_nm > 0.0, "torque_nm", self.torque_nm,
                "must be > 0 (one thruster's torque sets the envelope height, eq. 3.11)")
        require(self.inertia_kg_m2 > 0.0, "inertia_kg_m2", self.inertia_kg_m2, "must be > 0")


@dataclass(frozen=True, slots=True)
class AcsControllerParams:
    """Everything ``acs_controller`` takes (see its module docstring)."""

    pitch: AxisParams
    yaw: AxisParams
    roll: AxisParams = field(default_factory=lambda: AxisParams(enabled=False))
    thruster_count: int = 6
    attitude_source: Literal["truth", "estimate"] = "truth"
    error_model: Literal["euler", "small_angle"] = "euler"
    control_rate_hz: float = 1000.0
    time_constant_s: float = 2.5
    angle_limit_deg: float = 3.0
    min_activation_time_s: float = 1.0
    #: the target attitude until one arrives on /acs/target
    target: EulerAttitude = field(default_factory=EulerAttitude)
    step_s: float = 0.005

    def __post_init__(self) -> None:
        require(1 <= self.thruster_count <= 32, "thruster_count", self.thruster_count,
                "must be in [1, 32]")
        for name in AXES:
            axis: AxisParams = getattr(self, name)
            for which in ("positive_thruster", "negative_thruster"):
                index = getattr(axis, which)
                require(index < self.thruster_count, f"{name}.{which}", index,
                        f"must be a thruster index below thruster_count "
                        f"({self.thruster_count})")
        require_range("control_rate_hz", self.control_rate_hz, 1.0, 100_000.0)
        require(self.time_constant_s > 0.0, "time_constant_s", self.time_constant_s,
                "must be > 0 (the switching lines' slope is -1/time_constant_s, eq. 3.9)")
        require(0.0 < self.angle_limit_deg < 90.0, "angle_limit_deg", self.angle_limit_deg,
                "must be in (0, 90) (the target envelope's half-width)")
        period = self.control_period_s
        require(self.min_activation_time_s >= period * (1.0 - 1e-9), "min_activation_time_s",
                self.min_activation_time_s,
                f"must be >= the control period 1/control_rate_hz = {period:g} s")
        require(self.min_activation_time_s <= 100.0, "min_activation_time_s",
                self.min_activation_time_s, "must be <= 100 s")
        require(self.step_s > 0.0, "step_s", self.step_s, "must be > 0")

    @property
    def control_period_s(self) -> float:
        """1 / ``control_rate_hz`` [s]."""
        return 1.0 / self.control_rate_hz

    @property
    def control_period_ns(self) -> int:
        """The control period in integer nanoseconds."""
        return max(round(1e9 / self.control_rate_hz), 1)

    def axes(self) -> tuple[AxisParams, AxisParams, AxisParams]:
        """Roll, pitch and yaw (FLU x, y, z)."""
        return self.roll, self.pitch, self.yaw

    def law(self, axis: AxisParams) -> AxisLaw:
        """The phase-plane law of ``axis`` (eqs 3.9-3.11)."""
        t_min = self.min_activation_time_s
        return AxisLaw(self.time_constant_s, math.radians(self.angle_limit_deg),
                       envelope_rate_rad_s(axis.torque_nm, axis.inertia_kg_m2, t_min),
                       round(t_min * 1e9))
