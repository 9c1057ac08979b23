"""3-DOF attitude only (USU thesis chapter 2): rotation under the ACS and any aero moment,
the translation frozen at the pad.

The state is the attitude quaternion (body->world) and the FLU body rates
(:class:`Attitude`): quaternion kinematics and Euler's equations (USU eqs 2.5-2.9,
``models.rigid_body``) under the moment of the total load (``models.loads``) about the CG.
RK4 with the chained combination (``models.integrator.Rk4``), the quaternion re-normalised
once per substep. Internal loads (fuel slosh) plug in as in ``six_dof`` once this mode
takes an ``internal`` sequence (their force is carried by the frozen translation).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar, NamedTuple

from hybrid_sitl.models.dynamics.base import Dynamics, Pose, Vec3
from hybrid_sitl.models.integrator import Rk4
from hybrid_sitl.models.loads import HeldInputs, VehicleLoads
from hybrid_sitl.models.rigid_body import (
    _angular_acceleration,
    _quaternion_rate,
    _unit_quaternion,
)

__all__ = ["Attitude", "AttitudeOnly"]


class Attitude(NamedTuple):
    """Attitude quaternion (w, x, y, z) body->world and body rates FLU [rad/s]."""

    qw: float
    qx: float
    qy: float
    qz: float
    wx_rad_s: float
    wy_rad_s: float
    wz_rad_s: float


class AttitudeOnly(Dynamics[Attitude]):
    """3-DOF attitude dynamics (module docstring)."""

    translates: ClassVar[bool] = False

    def __init__(self, loads: VehicleLoads, attitude_wxyz: Sequence[float],
                 omega_flu_rad_s: Sequence[float]) -> None:
        super().__init__(loads)
        self.state = Attitude(*(float(x) for x in attitude_wxyz),
                              *(float(x) for x in omega_flu_rad_s))
        self._rk4 = Rk4(7, chained=True)

    def pose(self, state: Attitude) -> Pose:
        return Pose(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, *state)

    def bind(self, held: HeldInputs, on_rail: bool, launched: bool) -> None:
        key = (held,)
        if key == self._key:
            return
        self._key = key
        loads = self.loads.bind(held)
        body = held.body
        pose = self.pose

        def rates(t: float, y: list[float]) -> tuple[float, ...]:
            _, _, _, mx, my, mz = loads(t, pose(Attitude._make(y)))
            w = (y[4], y[5], y[6])
            return (*_quaternion_rate((y[0], y[1], y[2], y[3]), w),
                    *_angular_acceleration(w, (mx, my, mz), body))

        self._rk4.bind(rates)

    def step(self, t_s: float, dt_s: float) -> Attitude:
        y = self._rk4.step(t_s, self.state, dt_s)
        return Attitude(*_unit_quaternion(y[0], y[1], y[2], y[3]), y[4], y[5], y[6])

    def acceleration_enu(self, t_s: float) -> Vec3:
        self._rk4.rate(t_s, self.state)
        return 0.0, 0.0, 0.0
