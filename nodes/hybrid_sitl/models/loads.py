"""Every external load on the vehicle at a state, with one bus step's inputs held.

The loads are thrust (along body x), the ACS thrusters' force and moment about the CG
(:func:`thruster_force_moment`, from the layout and ``ThrusterState``), aerodynamics
(``models.aero_tables.TabulatedAero``: drag, normal force, CP moment and damping, against the
air velocity ``v - wind`` in the body frame), gravity (``models.gravity``, at the CG's
altitude above sea level) and the deployed parachutes' drag ``-1/2 rho CdS |v_air| v_air``
(``models.parachute``). Frames: ``models.frames`` (ENU world, FLU body).

:class:`VehicleLoads` holds what does not change in a flight (air, gravity, aero tables,
wind); :meth:`VehicleLoads.bind` takes one step's :class:`HeldInputs` and returns
``loads(t, y) -> (Fx, Fy, Fz, Mx, My, Mz)``: the total force in ENU and the moment about the
CG in FLU at a time and a pose ``y`` (the 13 floats of ``models.dynamics.Pose``: position,
velocity ENU, quaternion, FLU body rates). Floats throughout: it is evaluated four times per
RK4 substep. :meth:`VehicleLoads.environment` gives what the sensors and the published
messages see at a pose (air, gravity, wind, aero coefficients, drag area, rotation).
``models/dynamics/_kernel6.c`` evaluates the same loads in C (same operation order).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from hybrid_sitl.models.aero import AeroParams
from hybrid_sitl.models.aero_tables import TabulatedAero
from hybrid_sitl.models.atmosphere import AtmosphereParams, AtmosphereState, FastAtmosphere
from hybrid_sitl.models.frames import Rotation, rotation_entries, to_body, to_world
from hybrid_sitl.models.gravity import GravityParams, gravity_m_s2
from hybrid_sitl.models.mass_properties import MassState
from hybrid_sitl.models.parachute import ParachuteParams, drag_area_m2
from hybrid_sitl.models.rigid_body import BodyMass
from hybrid_sitl.models.wind import WindModel

__all__ = ["Environment", "HeldInputs", "Loads", "VehicleLoads", "thruster_force_moment"]

Vec3 = tuple[float, float, float]
#: ``loads(t, y)`` -> (Fx, Fy, Fz) ENU [N], (Mx, My, Mz) FLU about the CG [N m]
Loads = Callable[..., tuple[float, float, float, float, float, float]]


@dataclass(frozen=True, slots=True)
class HeldInputs:
    """What one bus step holds constant (the loads bind it; equal inputs, equal loads).

    ``mass_key`` is the feed and motor figures the mass properties were built from, so two
    steps with the same key have the same ``mass`` and ``body`` (not compared: arrays)."""

    thrust_n: float
    acs_force_flu_n: Vec3
    acs_moment_flu_nm: Vec3
    mass_key: tuple[float, ...]
    motor_on: bool
    chutes: tuple[tuple[ParachuteParams, float], ...]   # deployed: (canopy, deploy time [s])
    mass: MassState = field(compare=False)
    body: BodyMass = field(compare=False)

    @property
    def force_flu_n(self) -> Vec3:
        """Thrust plus the ACS force, FLU [N]."""
        fx, fy, fz = self.acs_force_flu_n
        return self.thrust_n + fx, fy, fz

    def chute_area_m2(self, t_s: float) -> float:
        """Total drag area of the deployed canopies at ``t_s`` [m^2]."""
        return sum(drag_area_m2(p, t0, t_s) for p, t0 in self.chutes)


class Environment(NamedTuple):
    """What the sensors and the published messages see at one (time, pose)."""

    air: AtmosphereState
    gravity_m_s2: float
    wind_enu_m_s: Vec3
    air_velocity_enu_m_s: Vec3
    aero: tuple[float, float, float, float, float] | None   # TabulatedAero.coefficients
    chute_area_m2: float
    rotation: Rotation


def thruster_force_moment(directions_flu: np.ndarray, positions: np.ndarray,
                          thrust_n: np.ndarray, cg_from_nose_m: float) -> tuple[Vec3, Vec3]:
    """Total force (FLU) and moment about the CG (FLU) of the ACS thrusters: unit directions
    (n, 3), positions (x from the nose, y, z; (n, 3)) and thrusts (n,) [N]."""
    forces = directions_flu * thrust_n[:, None]
    r = np.column_stack([cg_from_nose_m - positions[:, 0], positions[:, 1:]])
    fx, fy, fz = forces.sum(axis=0).tolist()
    mx, my, mz = np.cross(r, forces).sum(axis=0).tolist()
    return (fx, fy, fz), (mx, my, mz)


class VehicleLoads:
    """The load models of one vehicle (see the module docstring).

    ``wind``: None for still air (or a mode that ignores it); ``moments``: False when the
    aero moments do not act (1-DOF)."""

    def __init__(self, atmosphere: AtmosphereParams, gravity: GravityParams,
                 aero: AeroParams | None, wind: WindModel | None, moments: bool) -> None:
        self.air = FastAtmosphere(atmosphere)
        self.gravity = gravity
        self.site_m = atmosphere.launch_altitude_m
        self.aero = TabulatedAero(aero) if aero is not None else None
        self.wind = wind
        self.moments = moments

    def bind(self, held: HeldInputs) -> Loads:
        """``loads(t, y)`` with ``held`` bound (module docstring)."""
        m = held.body.mass_kg
        fx0, fy0, fz0 = held.force_flu_n
        mx0, my0, mz0 = held.acs_moment_flu_nm
        air = self.air.at
        grav = self.gravity
        g_const = grav.g0_m_s2 if grav.model == "constant" else None
        site = self.site_m
        wind = None if self.wind is None else self.wind.velocity_enu
        aero = None if self.aero is None else self.aero.bind(held.mass.cg_from_nose_m,
                                                            held.motor_on)
        moments = self.moments
        chutes = held.chute_area_m2 if held.chutes else None
        sqrt = math.sqrt

        def loads(t: float, y: list[float]) -> tuple[float, float, float, float, float, float]:
            _, _, z, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz = y
            rho, sound, _ = air(z)
            g = g_const if g_const is not None else gravity_m_s2(grav, site + z)
            r = rotation_entries(qw, qx, qy, qz)
            if wind is not None:
                ux, uy, uz = wind(t, max(z, 0.0)).tolist()
                vx, vy, vz = vx - ux, vy - uy, vz - uz
            fx, fy, fz, mx, my, mz = fx0, fy0, fz0, mx0, my0, mz0
            if aero is not None:
                bx, by, bz = to_body(r, vx, vy, vz)
                ax, ay, az, amx, amy, amz = aero(bx, by, bz, wx, wy, wz, rho, sound)
                fx, fy, fz = fx + ax, fy + ay, fz + az
                if moments:
                    mx, my, mz = mx + amx, my + amy, mz + amz
            ex, ey, ez = to_world(r, fx, fy, fz)
            ez = ez - m * g
            if chutes is not None:
                cds = chutes(t)
                if cds > 0.0:
                    k = 0.5 * rho * cds * sqrt(vx * vx + vy * vy + vz * vz)
                    ex, ey, ez = ex - k * vx, ey - k * vy, ez - k * vz
            return ex, ey, ez, mx, my, mz

        return loads

    def environment(self, t_s: float, y: list[float] | tuple[float, ...],
                    held: HeldInputs) -> Environment:
        """Air, gravity, wind and aero quantities at a pose (for the sensors and messages)."""
        _, _, z, vx, vy, vz, qw, qx, qy, qz, _, _, _ = y
        air = self.air.state(z)
        g = gravity_m_s2(self.gravity, self.site_m + z)
        r = rotation_entries(qw, qx, qy, qz)
        if self.wind is None:
            wind: Vec3 = (0.0, 0.0, 0.0)
            v_air = (vx, vy, vz)
        else:
            wx, wy, wz = self.wind.velocity_enu(t_s, max(z, 0.0)).tolist()
            wind = (wx, wy, wz)
            v_air = (vx - wx, vy - wy, vz - wz)
        coeffs = None
        if self.aero is not None:
            bx, by, bz = to_body(r, *v_air)
            coeffs = self.aero.coefficients(bx, by, bz, air.speed_of_sound_m_s,
                                            held.mass.cg_from_nose_m, held.motor_on)
        chutes = held.chute_area_m2(t_s) if held.chutes else 0.0
        return Environment(air, g, wind, v_air, coeffs, chutes, r)
