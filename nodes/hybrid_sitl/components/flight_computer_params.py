"""The flight computer's parameters (``components.flight_computer``): countdown, ignition
sequence, aborts, recovery, estimator noise model and mission, each a frozen dataclass with
its ranges checked in ``__post_init__`` (SI units; ``Params`` is the node's whole set)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from hybrid_sitl.models import estimator as est
from hybrid_sitl.models.errors import require, require_non_negative, require_positive

__all__ = ["AbortParams", "CountdownParams", "EstimatorParams", "IgnitionSequenceParams",
           "MissionParams", "Params", "RecoveryParams"]


@dataclass(frozen=True, slots=True)
class CountdownParams:
    """Automatic countdown (``manual`` false) or wait for /fc/arm and /fc/launch."""

    manual: bool = False
    arm_time_s: float = 1.0
    launch_time_s: float = 3.0

    def __post_init__(self) -> None:
        require_non_negative("arm_time_s", self.arm_time_s)
        require(self.launch_time_s > self.arm_time_s, "launch_time_s", self.launch_time_s,
                f"must be > arm_time_s ({self.arm_time_s:g} s)")


@dataclass(frozen=True, slots=True)
class IgnitionSequenceParams:
    """The flight computer's ignition sequence (Stanford Table 1: matches at 0.0 s, valve
    at 0.3 s) and lift-off detection (``ignition.*``; the grain's physical ignition is the
    motor's ``models.ignition.GrainIgnitionParams``).

    ``timeout_s`` counts from the valve opening; ``confirm_s`` is how long the chamber
    pressure must stay above the threshold. Liftoff: axial specific force above
    ``launch_accel_m_s2`` for ``launch_hold_s``, or estimated altitude above
    ``launch_altitude_m``.
    """

    valve_delay_s: float = 0.3
    igniter_on_s: float = 2.0
    timeout_s: float = 1.0
    chamber_pressure_threshold_pa: float = 5.0e5
    confirm_s: float = 0.02
    valve_open_position: float = 1.0
    launch_accel_m_s2: float = 14.0
    launch_hold_s: float = 0.05
    launch_altitude_m: float = 10.0

    def __post_init__(self) -> None:
        for name in ("valve_delay_s", "confirm_s", "launch_hold_s"):
            require_non_negative(name, getattr(self, name))
        for name in ("igniter_on_s", "timeout_s", "chamber_pressure_threshold_pa",
                     "launch_altitude_m"):
            require_positive(name, getattr(self, name))
        require(0.0 < self.valve_open_position <= 1.0, "valve_open_position",
                self.valve_open_position, "must be in (0, 1]")
        require(self.launch_accel_m_s2 > est.G0_M_S2, "launch_accel_m_s2",
                self.launch_accel_m_s2, f"must be > {est.G0_M_S2} (1 g is read at rest)")


@dataclass(frozen=True, slots=True)
class AbortParams:
    """Abort limits: over-pressure (any phase from ARMED on) and tilt (powered flight)."""

    chamber_pressure_limit_pa: float = 60.0e5
    tank_pressure_limit_pa: float = 80.0e5
    overpressure_hold_s: float = 0.02
    tilt_limit_rad: float = math.radians(30.0)
    tilt_hold_s: float = 0.05

    def __post_init__(self) -> None:
        require_positive("chamber_pressure_limit_pa", self.chamber_pressure_limit_pa)
        require_positive("tank_pressure_limit_pa", self.tank_pressure_limit_pa)
        require_non_negative("overpressure_hold_s", self.overpressure_hold_s)
        require_non_negative("tilt_hold_s", self.tilt_hold_s)
        require(0.0 < self.tilt_limit_rad < math.pi, "tilt_limit_rad", self.tilt_limit_rad,
                "must be in (0, pi)")


@dataclass(frozen=True, slots=True)
class RecoveryParams:
    """Drogue at apogee, main at ``main_altitude_m`` above the pad, landing detection.

    Apogee: estimated vertical velocity <= 0 for ``apogee_hold_s``. Main: estimated
    altitude <= ``main_altitude_m`` while descending, at least ``main_min_delay_s`` after
    the drogue. Landed: the least-squares slope of the barometric altitude over the last
    ``landed_hold_s`` below ``landed_speed_m_s`` in magnitude, and |specific force| within
    ``landed_accel_tolerance_m_s2`` of g for ``landed_hold_s`` (at rest, not free fall).
    """

    main_altitude_m: float = 457.2
    drogue_delay_s: float = 0.0
    main_min_delay_s: float = 1.0
    apogee_hold_s: float = 0.05
    landed_speed_m_s: float = 1.0
    landed_accel_tolerance_m_s2: float = 1.5
    landed_hold_s: float = 2.0

    def __post_init__(self) -> None:
        require_positive("main_altitude_m", self.main_altitude_m)
        for name in ("drogue_delay_s", "main_min_delay_s", "apogee_hold_s"):
            require_non_negative(name, getattr(self, name))
        for name in ("landed_speed_m_s", "landed_accel_tolerance_m_s2", "landed_hold_s"):
            require_positive(name, getattr(self, name))


@dataclass(frozen=True, slots=True)
class EstimatorParams:
    """Vertical Kalman filter noise model and the gravity the FC assumes.

    Up to apogee the filter input is the specific force rotated to ENU by the gyro attitude.
    From apogee on it is ``|f| - g``: under a parachute (or tumbling) the non-gravitational
    force is drag along the nearly vertical velocity, so its magnitude gives the vertical
    acceleration without trusting an attitude that chute opening and tumbling (gyro
    saturation) may have spoiled. ``descent_accel_noise_density_m_s2_rthz`` replaces the
    input noise density then, to cover the horizontal part of the drag.
    ``pad_calibration`` false skips the pad calibration (an upper stage whose estimator ran
    before separation): the gyros are integrated from the first IMU sample on, from
    ``initial_attitude_wxyz`` (body FLU -> world ENU) with no bias estimate and no
    barometric zero. ``gravity_m_s2`` is the gravity on the pad [m/s^2]. With ``gravity_model``
    "inverse_square" the filter subtracts it falling with the square of the distance from
    the Earth's centre at the estimated height (``models.estimator.gravity_at_height_m_s2``),
    which an accelerometer-only coast above the barometer's range needs; "constant" keeps
    it (for a plant flown with constant gravity, as the VT paper's booster).
    """

    kalman: est.KalmanParams = field(default_factory=est.KalmanParams)
    descent_accel_noise_density_m_s2_rthz: float = 1.0
    gravity_m_s2: float = est.G0_M_S2
    gravity_model: Literal["inverse_square", "constant"] = "inverse_square"
    pad_calibration: bool = True
    initial_attitude_wxyz: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        require_positive("descent_accel_noise_density_m_s2_rthz",
                         self.descent_accel_noise_density_m_s2_rthz)
        norm = math.sqrt(sum(x * x for x in self.initial_attitude_wxyz))
        require(abs(norm - 1.0) <= 1e-6, "initial_attitude_wxyz", self.initial_attitude_wxyz,
                "must be a unit quaternion (w, x, y, z)")
        require(9.7 <= self.gravity_m_s2 <= 9.9, "gravity_m_s2", self.gravity_m_s2,
                "must be in [9.7, 9.9]")


@dataclass(frozen=True, slots=True)
class MissionParams:
    """Flight or static fire, and burnout detection (both missions).

    Burnout: chamber pressure below ``burnout_pressure_fraction`` of its peak, or (flight)
    axial specific force below ``burnout_accel_m_s2``, for ``burnout_hold_s``, at least
    ``min_burn_s`` after ignition. Static fire: ``static_fire_burn_s`` > 0 closes the valve
    that long after it opened; 0 closes it at burnout.
    """

    kind: Literal["flight", "static_fire"] = "flight"
    static_fire_burn_s: float = 0.0
    burnout_pressure_fraction: float = 0.4
    burnout_accel_m_s2: float = 2.0
    burnout_hold_s: float = 0.1
    min_burn_s: float = 0.5

    def __post_init__(self) -> None:
        require_non_negative("static_fire_burn_s", self.static_fire_burn_s)
        require(0.0 < self.burnout_pressure_fraction < 1.0, "burnout_pressure_fraction",
                self.burnout_pressure_fraction, "must be in (0, 1)")
        require(self.burnout_accel_m_s2 < est.G0_M_S2, "burnout_accel_m_s2",
                self.burnout_accel_m_s2, f"must be < {est.G0_M_S2}")
        require_non_negative("burnout_hold_s", self.burnout_hold_s)
        require_non_negative("min_burn_s", self.min_burn_s)


@dataclass(frozen=True, slots=True)
class Params:
    """All flight-computer parameters (nested groups map to nested YAML)."""

    countdown: CountdownParams = field(default_factory=CountdownParams)
    ignition: IgnitionSequenceParams = field(default_factory=IgnitionSequenceParams)
    aborts: AbortParams = field(default_factory=AbortParams)
    recovery: RecoveryParams = field(default_factory=RecoveryParams)
    estimator: EstimatorParams = field(default_factory=EstimatorParams)
    mission: MissionParams = field(default_factory=MissionParams)

    def __post_init__(self) -> None:
        require(self.aborts.chamber_pressure_limit_pa
                > self.ignition.chamber_pressure_threshold_pa,
                "aborts.chamber_pressure_limit_pa", self.aborts.chamber_pressure_limit_pa,
                "must be > ignition.chamber_pressure_threshold_pa "
                f"({self.ignition.chamber_pressure_threshold_pa:g} Pa)")
