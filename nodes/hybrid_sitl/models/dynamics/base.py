"""The interface every flight mode's dynamics implements, and the pose they all report.

A :class:`Dynamics` object owns one mode's typed ``state`` and its integrator
(``models.integrator.Rk4``, RK4 on the state's floats, first stage explicit). Per bus step
the vehicle component ``bind``s the step's held inputs (``models.loads.HeldInputs``) and the
rail/pad constraint; then, per substep, ``step(t, dt)`` returns the state at ``t + dt`` (not
yet committed: the component first looks for rail exit, apogee and touchdown between the
two ``pose``s) and the component ``commit``s it. ``acceleration_enu(t)`` is the
acceleration at the current state (what the IMU measures); the integrator keeps that rate
evaluation as the first stage of the next step from the same ``(t, state)``.

Every mode reports its state as a :class:`Pose`, the 13 floats of a 6-DOF state (position
and velocity of the CG in ENU, attitude quaternion body->world, body rates FLU): the loads
(``models.loads``), the sensors and the published messages read poses only, so they do not
depend on the mode.

Loads with states of their own (fuel slosh: USU thesis chapter 5, n spring-mass-damper modes
per axis) implement :class:`InternalLoad` and are given to a mode that supports them
(``six_dof.RigidBody6``, ``attitude.AttitudeOnly``); see ``six_dof`` for how they are
integrated.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import ClassVar, Generic, NamedTuple, Protocol, TypeVar

from hybrid_sitl.models.loads import Environment, HeldInputs, VehicleLoads

__all__ = ["Dynamics", "InternalLoad", "Pose"]

S = TypeVar("S")
Vec3 = tuple[float, float, float]


class Pose(NamedTuple):
    """Kinematic state of the vehicle in the 6-DOF packed order (REP-103 frames)."""

    east_m: float
    north_m: float
    up_m: float
    v_east_m_s: float
    v_north_m_s: float
    v_up_m_s: float
    qw: float
    qx: float
    qy: float
    qz: float
    wx_rad_s: float
    wy_rad_s: float
    wz_rad_s: float


class InternalLoad(Protocol):
    """A load with ``size`` states of its own, integrated with the rigid body.

    ``force_moment(t, pose, x, held)`` is its force on the vehicle (ENU) [N] and moment
    about the CG (FLU) [N m] given its states ``x``; ``rates(t, pose, x, accel_enu,
    alpha_flu, held)`` their time derivatives given the rigid body's translational
    acceleration (ENU) and angular acceleration (FLU) at the same stage, every load
    included (the thesis' tank acceleration and rotation, eq. 5.10)."""

    size: int

    def initial(self) -> list[float]:
        """The states at t = 0."""
        ...

    def force_moment(self, t_s: float, pose: Sequence[float], x: Sequence[float],
                     held: HeldInputs) -> tuple[Vec3, Vec3]:
        """Force (ENU) and moment about the CG (FLU) on the vehicle."""
        ...

    def rates(self, t_s: float, pose: Sequence[float], x: Sequence[float], accel_enu: Vec3,
              alpha_flu: Vec3, held: HeldInputs) -> list[float]:
        """d x / dt."""
        ...


class Dynamics(ABC, Generic[S]):
    """One flight mode's equations of motion (module docstring)."""

    #: False for a mode whose CG does not move (no rail, no rail exit, apogee or touchdown)
    translates: ClassVar[bool] = True
    #: True for a mode that flies through the air with its attitude free (the wind acts,
    #: and an aerodynamically unstable vehicle is worth a warning)
    feels_wind: ClassVar[bool] = False
    #: False for a mode in which the aero moments do not act
    aero_moments: ClassVar[bool] = True
    state: S

    def __init__(self, loads: VehicleLoads) -> None:
        self.loads = loads
        self._key: tuple[object, ...] | None = None

    @abstractmethod
    def pose(self, state: S) -> Pose:
        """``state`` as a :class:`Pose`."""

    @abstractmethod
    def bind(self, held: HeldInputs, on_rail: bool, launched: bool) -> None:
        """Hold ``held`` (and the rail or pad constraint) for the following substeps; a
        no-op (the kept first stage stays valid) when nothing the rates read changed."""

    @abstractmethod
    def step(self, t_s: float, dt_s: float) -> S:
        """The state at ``t_s + dt_s`` from ``(t_s, self.state)`` (not committed)."""

    def commit(self, state: S) -> None:
        """Make ``state`` (from :meth:`step`) the current state."""
        self.state = state

    @abstractmethod
    def acceleration_enu(self, t_s: float) -> Vec3:
        """The CG's acceleration at ``(t_s, self.state)`` [m/s^2]."""

    def environment(self, t_s: float, pose: Pose, held: HeldInputs) -> Environment:
        """What the sensors and messages see at ``pose`` (``VehicleLoads.environment``)."""
        return self.loads.environment(t_s, pose, held)

    def rail_exit(self, before: S, after: S, length_m: float, dt_s: float) -> float | None:
        """Fraction of the substep at which the CG passed the rail's end, or None."""
        del before, after, length_m, dt_s
        return None

    def rail_travel_m(self, pose: Pose) -> float:
        """The CG's travel along the rail from its start [m] (vertical modes: height)."""
        return pose[2]

    def landed(self, position_enu_m: Vec3, last: S) -> S:
        """The state frozen on the ground at ``position_enu_m``."""
        del position_enu_m
        return last
