"""The vehicle's parameters (``components.vehicle``): the whole set (``VehicleParams``) and
the ACS thruster layout, frozen dataclasses checked in ``__post_init__`` (SI units)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from hybrid_sitl.models import rail
from hybrid_sitl.models.aero import AeroParams
from hybrid_sitl.models.atmosphere import AtmosphereParams
from hybrid_sitl.models.errors import require, require_range
from hybrid_sitl.models.gravity import GravityParams
from hybrid_sitl.models.mass_properties import MassParams
from hybrid_sitl.models.parachute import ParachuteParams
from hybrid_sitl.models.sensors import BaroParams, GpsParams, ImuParams
from hybrid_sitl.models.wind import WindParams

__all__ = ["ThrusterLayout", "VehicleParams"]


@dataclass(frozen=True, slots=True)
class ThrusterLayout:
    """ACS thrusters: position (x from the nose, y, z in FLU) and thrust direction (FLU),
    one entry per thruster in each list, in the order of ThrusterState's ``thrust_n``."""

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
            require(d > 0.0, f"direction_x[{i}]", (self.direction_x[i], self.direction_y[i],
                                                   self.direction_z[i]),
                    "thrust direction must be a non-zero vector")

    @property
    def count(self) -> int:
        """Number of thrusters."""
        return len(self.position_from_nose_m)

    def directions_flu(self) -> np.ndarray:
        """Unit thrust directions, shape (n, 3)."""
        d = np.array([self.direction_x, self.direction_y, self.direction_z], float).T
        return d / np.linalg.norm(d, axis=1, keepdims=True) if self.count else d.reshape(0, 3)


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
