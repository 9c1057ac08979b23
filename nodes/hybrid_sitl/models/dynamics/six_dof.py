"""6-DOF rigid body: quaternion attitude, rail-constrained until the CG has left the rail.

Equations: ``models.rigid_body.rates_6dof`` (Newton for the CG, quaternion kinematics and
Euler's equations, USU thesis eqs 2.5-2.9); on the rail ``models.rail.constrained_rates``
(motion along the rail only, the pad carries the weight). The state is the :class:`Pose`
itself (13 floats); RK4 (``models.integrator.Rk4``, the summed combination) moves it and the
quaternion is re-normalised once per substep (``rigid_body.projected_packed``).

When ``models.dynamics.compiled`` has the C kernel (built by ``make setup``) and the
vehicle flies in still air without internal loads, each substep is one call into it (the
same loads and rates, the same operation order: bit for bit the interpreted path,
``tests/unit/vehicle/test_compiled_kernel.py``). ``HYBRID_SITL_INTERPRETED=1`` turns it off.

Internal loads (``base.InternalLoad``; fuel slosh, USU chapter 5, in pitch and yaw) plug in
through ``internal``: their states follow the 13 pose floats in the integrated vector (the
same RK4 moves them); at each stage their force and moment are added to the external loads
before the rigid-body rates, and their own rates are given the rigid body's accelerations of
that stage. On the rail they stay at rest with the vehicle's attitude. Such a vehicle runs
the interpreted path. Nothing else changes: the other modes, the loads and the component
are untouched by them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import ClassVar

import numpy as np

from hybrid_sitl.models import rail
from hybrid_sitl.models.dynamics import compiled
from hybrid_sitl.models.dynamics.base import Dynamics, InternalLoad, Pose, Vec3
from hybrid_sitl.models.integrator import Rk4
from hybrid_sitl.models.loads import Environment, HeldInputs, VehicleLoads
from hybrid_sitl.models.rigid_body import RigidBodyState, projected_packed, rates_6dof

__all__ = ["RigidBody6"]


class RigidBody6(Dynamics[Pose]):
    """6-DOF flight from the rail (module docstring)."""

    feels_wind: ClassVar[bool] = True

    def __init__(self, loads: VehicleLoads, rail_params: rail.RailParams,
                 attitude_wxyz: Sequence[float] | np.ndarray,
                 internal: Sequence[InternalLoad] = ()) -> None:
        super().__init__(loads)
        self.rail_dir = rail.rail_direction_enu(rail_params)
        self._rail_dir = tuple(self.rail_dir.tolist())
        q = [float(x) for x in attitude_wxyz]
        self.state = Pose(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, q[0], q[1], q[2], q[3], 0.0, 0.0, 0.0)
        self.internal = tuple(internal)
        self.internal_state: list[float] = [x for load in self.internal for x in load.initial()]
        self._rk4 = Rk4(13 + len(self.internal_state))
        self._kernel = compiled.kernel6(loads) if not self.internal else None

    def pose(self, state: Pose) -> Pose:
        return state

    def bind(self, held: HeldInputs, on_rail: bool, launched: bool) -> None:
        key = (held, on_rail)
        if key == self._key:
            return
        self._key = key
        if self._kernel is not None:
            self._kernel.hold(held, on_rail, self._rail_dir)
            self._rk4.bind(self._kernel.rates, self._kernel.rk4)
            return
        loads = self.loads.bind(held)
        if self.internal:
            self._rk4.bind(self._with_internal(loads, held, on_rail))
        elif on_rail:
            m = held.body.mass_kg
            d = self._rail_dir

            def on_rail_rates(t: float, y: list[float]) -> tuple[float, ...]:
                ex, ey, ez, _, _, _ = loads(t, y)
                return rail.constrained_rates(y, ex, ey, ez, m, d)

            self._rk4.bind(on_rail_rates)
        else:
            body = held.body

            def free(t: float, y: list[float]) -> tuple[float, ...]:
                return rates_6dof(y, *loads(t, y), body)

            self._rk4.bind(free)

    def _with_internal(self, loads: Callable[..., tuple[float, ...]], held: HeldInputs,
                       on_rail: bool) -> Callable[[float, list[float]], list[float]]:
        """The rates of the pose and the internal loads' states (module docstring)."""
        body, m, d = held.body, held.body.mass_kg, self._rail_dir
        spans, i = [], 13
        for load in self.internal:
            spans.append((load, i, i + load.size))
            i += load.size

        def rates(t: float, y: list[float]) -> list[float]:
            pose = y[:13]
            ex, ey, ez, mx, my, mz = loads(t, pose)
            for load, a, b in spans:
                (fx, fy, fz), (nx, ny, nz) = load.force_moment(t, pose, y[a:b], held)
                ex, ey, ez, mx, my, mz = ex + fx, ey + fy, ez + fz, mx + nx, my + ny, mz + nz
            if on_rail:
                r = list(rail.constrained_rates(pose, ex, ey, ez, m, d))
                return r + [0.0] * (len(y) - 13)
            r = list(rates_6dof(pose, ex, ey, ez, mx, my, mz, body))
            acc, alpha = (r[3], r[4], r[5]), (r[10], r[11], r[12])
            for load, a, b in spans:
                r += load.rates(t, pose, y[a:b], acc, alpha, held)
            return r

        return rates

    def step(self, t_s: float, dt_s: float) -> Pose:
        if not self.internal:
            return Pose._make(projected_packed(self._rk4.step(t_s, self.state, dt_s)))
        y = projected_packed(self._rk4.step(t_s, [*self.state, *self.internal_state], dt_s))
        self._next_internal = y[13:]
        return Pose._make(y[:13])

    def commit(self, state: Pose) -> None:
        self.state = state
        if self.internal:
            self.internal_state = self._next_internal

    def acceleration_enu(self, t_s: float) -> Vec3:
        y = self.state if not self.internal else [*self.state, *self.internal_state]
        r = self._rk4.rate(t_s, y)
        return r[3], r[4], r[5]

    def environment(self, t_s: float, pose: Pose, held: HeldInputs) -> Environment:
        if self._kernel is not None:
            return self._kernel.environment(t_s, pose)
        return self.loads.environment(t_s, pose, held)

    def rail_exit(self, before: Pose, after: Pose, length_m: float, dt_s: float
                  ) -> float | None:
        return rail.rail_exit_crossing(RigidBodyState.from_packed(before),
                                       RigidBodyState.from_packed(after), self.rail_dir,
                                       length_m, dt_s)

    def rail_travel_m(self, pose: Pose) -> float:
        dx, dy, dz = self._rail_dir
        return pose[0] * dx + pose[1] * dy + pose[2] * dz   # rail.distance_along_m

    def landed(self, position_enu_m: Vec3, last: Pose) -> Pose:
        x, y, z = position_enu_m
        return Pose(x, y, z, 0.0, 0.0, 0.0, last.qw, last.qx, last.qy, last.qz, 0.0, 0.0, 0.0)
