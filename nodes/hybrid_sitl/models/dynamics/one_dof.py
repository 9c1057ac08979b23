"""1-DOF vertical flight (VT paper section 1.4; the Stanford paper's 1-DOF flight).

The state is the CG's height above the pad and its vertical velocity (:class:`Vertical`):
``dh/dt = v``, ``dv/dt = F_up / m`` with ``F_up`` the vertical component of the total load
(``models.loads``) at the vertical attitude: thrust, drag and parachutes along the vertical;
wind and the rail's elevation are ignored, aero moments do not act. On the pad (not yet
launched, or still on the rail) a downward net force with the vehicle at rest at the bottom
does not move it. RK4 with the chained combination (``models.integrator.Rk4``).
"""

from __future__ import annotations

import math
from typing import ClassVar, NamedTuple

import numpy as np

from hybrid_sitl.models.dynamics.base import Dynamics, Pose, Vec3
from hybrid_sitl.models.ground import crossing_fraction
from hybrid_sitl.models.integrator import Rk4
from hybrid_sitl.models.loads import HeldInputs, VehicleLoads
from hybrid_sitl.models.rigid_body import quat_from_elevation_azimuth

__all__ = ["Vertical", "Vertical1"]


class Vertical(NamedTuple):
    """Height of the CG above the pad and its vertical velocity (VT paper's h, v)."""

    height_m: float
    velocity_up_m_s: float


class Vertical1(Dynamics[Vertical]):
    """1-DOF vertical flight (module docstring)."""

    aero_moments: ClassVar[bool] = False

    def __init__(self, loads: VehicleLoads) -> None:
        super().__init__(loads)
        q = quat_from_elevation_azimuth(0.5 * math.pi, 0.0)
        self._q: tuple[float, float, float, float] = tuple(np.asarray(q).tolist())
        self.state = Vertical(0.0, 0.0)
        self._rk4 = Rk4(2, chained=True)

    def pose(self, state: Vertical) -> Pose:
        qw, qx, qy, qz = self._q
        return Pose(0.0, 0.0, state.height_m, 0.0, 0.0, state.velocity_up_m_s, qw, qx, qy, qz,
                    0.0, 0.0, 0.0)

    def bind(self, held: HeldInputs, on_rail: bool, launched: bool) -> None:
        on_pad = not launched or on_rail
        key = (held, on_pad)
        if key == self._key:
            return
        self._key = key
        loads = self.loads.bind(held)
        m = held.body.mass_kg
        pose = self.pose

        def rates(t: float, y: list[float]) -> tuple[float, float]:
            h, v = y
            f_up = loads(t, pose(Vertical(h, v)))[2]
            if h <= 0.0 and v <= 0.0 and f_up < 0.0 and on_pad:
                return 0.0, 0.0
            return v, f_up / m

        self._rk4.bind(rates)

    def step(self, t_s: float, dt_s: float) -> Vertical:
        return Vertical._make(self._rk4.step(t_s, self.state, dt_s))

    def acceleration_enu(self, t_s: float) -> Vec3:
        return 0.0, 0.0, self._rk4.rate(t_s, self.state)[1]

    def rail_exit(self, before: Vertical, after: Vertical, length_m: float, dt_s: float
                  ) -> float | None:
        z0, z1 = before.height_m, after.height_m
        if z0 <= length_m <= z1 and z1 > z0:
            return crossing_fraction(-z0, -z1, -before.velocity_up_m_s,
                                     -after.velocity_up_m_s, dt_s, -length_m)
        return None

    def landed(self, position_enu_m: Vec3, last: Vertical) -> Vertical:
        return Vertical(0.0, 0.0)
