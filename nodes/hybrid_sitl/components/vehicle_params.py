"""The vehicle's parameters (``components.vehicle``): the whole set (``VehicleParams``), the
ACS thruster layout and the 3-DOF attitude mode's placement, frozen dataclasses checked in
``__post_init__`` (SI units)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from hybrid_sitl.models import rail
from hybrid_sitl.models.aero import AeroParams
from hybrid_sitl.models.atmosphere import AtmosphereParams
from hybrid_sitl.models.errors import require, require_range
from hybrid_sitl.models.frames import EulerAttitude
from hybrid_sitl.models.gravity import GravityParams
from hybrid_sitl.models.mass_properties import MassParams
from hybrid_sitl.models.parachute import ParachuteParams
from hybrid_sitl.models.sensors import BaroParams, GpsParams, ImuParams
from hybrid_sitl.models.slosh import SloshParams
from hybrid_sitl.models.wind import WindParams

__all__ = ["AttitudeOnlyParams", "ThrusterLayout", "VehicleParams"]

#: how far a thrust direction's length may be from 1
UNIT_TOLERANCE = 1e-6


@dataclass(frozen=True, slots=True)
class ThrusterLayout:
    """ACS thrusters: position (x from the nose, y, z in FLU) and thrust direction (FLU unit
    vector), one entry per thruster in each list, in the order of ThrusterState's
    ``thrust_n``."""

    position_from_nose_m: tuple[float, ...] = ()
    position_y_m: tuple[float, ...] = ()
    position_z_m: tuple[float, ...] = ()
    direction_x: tuple[float, ...] = ()
    direction_y: tuple[float, ...] = ()
    direction_z: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        n = len(self.position_from_nose_m)
        for name in ("position_y_m", "position_z_m", "direction_x", "direction_y",
                     "direction_z"):
            require(len(getattr(self, name)) == n, name, getattr(self, name),
                    f"must have one entry per thruster ({n})")
        for i in range(n):
            d = math.sqrt(self.direction_x[i] ** 2 + self.direction_y[i] ** 2
                          + self.direction_z[i] ** 2)
            require(abs(d - 1.0) <= UNIT_TOLERANCE, f"direction_x[{i}]",
                    (self.direction_x[i], self.direction_y[i], self.direction_z[i]),
                    f"thrust direction of thruster {i} must be a unit vector (its length is "
                    f"{d:.6g})")

    @property
    def count(self) -> int:
        """Number of thrusters."""
        return len(self.position_from_nose_m)

    def directions_flu(self) -> np.ndarray:
        """Unit thrust directions, shape (n, 3)."""
        d = np.array([self.direction_x, self.direction_y, self.direction_z], float).T
        return d / np.linalg.norm(d, axis=1, keepdims=True) if self.count else d.reshape(0, 3)


@dataclass(frozen=True, slots=True)
class AttitudeOnlyParams(EulerAttitude):
    """Where the 3-DOF attitude mode holds the CG, its height above the pad [m] (e.g. an
    orbit), and the attitude at t = 0 (``models.frames.EulerAttitude``; default vertical)."""

    elevation_deg: float = 90.0
    altitude_m: float = 0.0

    def __post_init__(self) -> None:
        EulerAttitude.__post_init__(self)
        require_range("altitude_m", self.altitude_m, 0.0, 1.0e7)


@dataclass(frozen=True, slots=True)
class VehicleParams:
    """Everything the vehicle node needs (see the module docstring)."""

    mass: MassParams
    aero: AeroParams | None = None
    mode: Literal["6dof", "1dof", "3dof_attitude"] = "6dof"
    step_s: float = 0.005   # [s] the bus period, from ``/**``: checked once, by RunParams
    substep_s: float = 0.005
    rail: rail.RailParams = field(default_factory=rail.RailParams)
    gravity: GravityParams = field(default_factory=GravityParams)
    atmosphere: AtmosphereParams = field(default_factory=AtmosphereParams)
    wind: WindParams = field(default_factory=WindParams)
    drogue: ParachuteParams | None = None
    main: ParachuteParams | None = None
    thrusters: ThrusterLayout = field(default_factory=ThrusterLayout)
    imu: ImuParams | None = None
    baro: BaroParams | None = None
    gps: GpsParams | None = None
    initial_omega_flu_rad_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    burnout_thrust_fraction: float = 0.01
    slosh: SloshParams | None = None
    attitude_only: AttitudeOnlyParams | None = None

    def __post_init__(self) -> None:
        require(self.mode in ("6dof", "1dof", "3dof_attitude"), "mode", self.mode,
                "must be '6dof', '1dof' or '3dof_attitude'")
        require_range("substep_s", self.substep_s, 1e-6, 1.0)
        require_range("burnout_thrust_fraction", self.burnout_thrust_fraction, 0.0, 0.5)
        if self.aero is not None:
            require(abs(self.aero.body_length_m - self.mass.body_length_m)
                    <= 1e-6 * self.mass.body_length_m, "aero.body_length_m",
                    self.aero.body_length_m,
                    f"must equal mass.body_length_m = {self.mass.body_length_m:g}")
        if self.slosh is not None:
            require(self.mode in ("6dof", "3dof_attitude"), "slosh", "on",
                    f"fuel slosh needs mode '6dof' or '3dof_attitude' (mode is {self.mode!r})")
            require(0.0 <= self.slosh.fluid_cg_from_nose_m <= self.mass.body_length_m,
                    "slosh.fluid_cg_from_nose_m", self.slosh.fluid_cg_from_nose_m,
                    f"must be inside the body, in [0, {self.mass.body_length_m:g}] m")
        if self.attitude_only is not None:
            require(self.mode == "3dof_attitude", "attitude_only", "given",
                    f"only used in mode '3dof_attitude' (mode is {self.mode!r})")
