"""3-DOF attitude only (USU thesis chapter 2): rotation under the ACS and any aero moment,
the translation frozen (at the pad, or where ``position_enu_m`` holds the CG).

The state is the attitude quaternion (body->world) and the FLU body rates
(:class:`Attitude`): quaternion kinematics and Euler's equations (USU eqs 2.5-2.9,
``models.rigid_body``) under the moment of the total load (``models.loads``) about the CG.
RK4 with the chained combination (``models.integrator.Rk4``), the quaternion re-normalised
once per substep. Without aerodynamics the loads' moment is the held ACS moment whatever the
pose, so the rates use it directly (the same floats, without evaluating the air and
gravity four times a substep).

Internal loads (``base.InternalLoad``; fuel slosh, ``models.slosh``) plug in through
``internal`` as in ``six_dof``: their states follow the 7 attitude floats in the integrated
vector, their moments are added to the external ones at every stage and their own rates
get that stage's angular acceleration and a zero CG acceleration (the translation is
frozen: whatever holds the CG carries their force).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import ClassVar, NamedTuple

import numpy as np

from hybrid_sitl.models.dynamics.base import Dynamics, InternalLoad, Pose, Vec3
from hybrid_sitl.models.integrator import Rk4
from hybrid_sitl.models.loads import HeldInputs, VehicleLoads
from hybrid_sitl.models.rigid_body import (
    _angular_acceleration,
    _quaternion_rate,
    _unit_quaternion,
)

__all__ = ["Attitude", "AttitudeOnly"]

_FROZEN: Vec3 = (0.0, 0.0, 0.0)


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

    def __init__(self, loads: VehicleLoads, attitude_wxyz: Sequence[float] | np.ndarray,
                 omega_flu_rad_s: Sequence[float], internal: Sequence[InternalLoad] = (),
                 position_enu_m: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        super().__init__(loads)
        self.state = Attitude(*(float(x) for x in attitude_wxyz),
                              *(float(x) for x in omega_flu_rad_s))
        east_m, north_m, up_m = position_enu_m
        self.position_enu_m: Vec3 = (float(east_m), float(north_m), float(up_m))
        self.internal = tuple(internal)
        self.internal_state: list[float] = [x for load in self.internal for x in load.initial()]
        self._rk4 = Rk4(7 + len(self.internal_state), chained=True)
        self._next_internal: list[float] = self.internal_state

    def pose(self, state: Attitude) -> Pose:
        return Pose(*self.position_enu_m, 0.0, 0.0, 0.0, *state[:7])

    def bind(self, held: HeldInputs, on_rail: bool, launched: bool) -> None:
        key = (held,)
        if key == self._key:
            return
        self._key = key
        loads = self.loads.bind(held)
        body = held.body
        pose = self.pose
        if self.loads.aero is None:
            m0 = held.acs_moment_flu_nm

            def moment(t: float, y: Sequence[float]) -> Vec3:
                return m0
        else:
            def moment(t: float, y: Sequence[float]) -> Vec3:
                _, _, _, mx, my, mz = loads(t, pose(Attitude._make(y[:7])))
                return mx, my, mz

        if self.internal:
            self._rk4.bind(self._with_internal(moment, held))
            return

        def rates(t: float, y: list[float]) -> tuple[float, ...]:
            w = (y[4], y[5], y[6])
            return (*_quaternion_rate((y[0], y[1], y[2], y[3]), w),
                    *_angular_acceleration(w, moment(t, y), body))

        self._rk4.bind(rates)

    def _with_internal(self, moment: Callable[[float, Sequence[float]], Vec3],
                       held: HeldInputs) -> Callable[[float, list[float]], list[float]]:
        """The rates of the attitude and the internal loads' states (module docstring)."""
        body = held.body
        spans, i = [], 7
        for load in self.internal:
            spans.append((load, i, i + load.size))
            i += load.size
        x0, y0, z0 = self.position_enu_m

        def rates(t: float, y: list[float]) -> list[float]:
            # the stage's pose (a plain tuple in Pose order: the loads only index it)
            p = (x0, y0, z0, 0.0, 0.0, 0.0, y[0], y[1], y[2], y[3], y[4], y[5], y[6])
            mx, my, mz = moment(t, y)
            for load, a, b in spans:
                _, (nx, ny, nz) = load.force_moment(t, p, y[a:b], held)
                mx, my, mz = mx + nx, my + ny, mz + nz
            w = (y[4], y[5], y[6])
            alpha = _angular_acceleration(w, (mx, my, mz), body)
            r = [*_quaternion_rate((y[0], y[1], y[2], y[3]), w), *alpha]
            for load, a, b in spans:
                r += load.rates(t, p, y[a:b], _FROZEN, alpha, held)
            return r

        return rates

    def step(self, t_s: float, dt_s: float) -> Attitude:
        if not self.internal:
            y = self._rk4.step(t_s, self.state, dt_s)
        else:
            y = self._rk4.step(t_s, [*self.state, *self.internal_state], dt_s)
            self._next_internal = y[7:]
        return Attitude(*_unit_quaternion(y[0], y[1], y[2], y[3]), y[4], y[5], y[6])

    def commit(self, state: Attitude) -> None:
        self.state = state
        if self.internal:
            self.internal_state = self._next_internal

    def acceleration_enu(self, t_s: float) -> Vec3:
        self._rk4.rate(t_s, self.state if not self.internal
                       else [*self.state, *self.internal_state])
        return 0.0, 0.0, 0.0
