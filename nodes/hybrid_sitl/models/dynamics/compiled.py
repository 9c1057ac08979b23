"""The compiled 6-DOF kernel (``_kernel6.c``), when it is built and can fly the vehicle.

``make setup`` compiles ``_kernel6.c`` next to this file (``make kernel``; -O2
-ffp-contract=off, no -ffast-math). It evaluates the loads (``models.loads``) and the
6-DOF or rail-constrained rates (``models.rigid_body.rates_6dof``, ``models.rail``) and
takes whole RK4 substeps (``models.integrator.Rk4``) in the same operation order, so the
results are the same bits as the interpreted path's
(``tests/unit/vehicle/test_compiled_kernel.py``); the grid rows of the aero tables and the
sums above the grid still come from ``TabulatedAero`` (the kernel calls back).

:func:`kernel6` returns None, and the vehicle runs the interpreted path, when the module is
not built, when ``HYBRID_SITL_INTERPRETED=1`` is set, or for a vehicle in wind (the gusts'
generator is shared with the sensors, so the wind stays in Python).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from hybrid_sitl.models.aero_tables import alpha_total_rad
from hybrid_sitl.models.atmosphere import MAX_ALTITUDE_M, AtmosphereState
from hybrid_sitl.models.loads import Environment, HeldInputs, VehicleLoads

try:
    from hybrid_sitl.models.dynamics._kernel6 import Kernel
except ImportError:   # not built: the interpreted path
    Kernel = None

__all__ = ["INTERPRETED_ENV", "Kernel6", "available", "kernel6"]

INTERPRETED_ENV = "HYBRID_SITL_INTERPRETED"


def available() -> bool:
    """True when the C kernel is built and not switched off."""
    return Kernel is not None and os.environ.get(INTERPRETED_ENV) != "1"


class Kernel6:
    """One vehicle's C kernel: ``rates(t, y)``, ``rk4(t, y, dt, k1)`` and ``environment(t,
    pose)`` as the interpreted ``RigidBody6`` rates, ``Rk4.step`` and
    ``VehicleLoads.environment``, after ``hold``."""

    def __init__(self, loads: VehicleLoads) -> None:
        air = loads.air
        atmosphere = (air.site, air.r_earth, air.gas, air.g_over_r, air.gamma_r,
                      MAX_ALTITUDE_M, air.top.speed_of_sound_m_s, air.top.temperature_k,
                      air.bases, air.lapse, air.t_base, air.p_base)
        g = loads.gravity
        gravity = (g.model == "constant", g.g0_m_s2, g.earth_radius_m)
        aero = None
        if loads.aero is not None:
            a = loads.aero
            aero = (a.grid, a.table_mode, a.cd_mach, a.cd_on, a.cd_off, a.s_ref, a.d,
                    a.pitch_term, a.roll_term, a.row, a.exact_sums)
        self._c = Kernel(atmosphere, gravity, aero, loads.moments)
        self.rates = self._c.rates
        self.rk4 = self._c.rk4
        self._environment = self._c.environment

    def hold(self, held: HeldInputs, on_rail: bool, rail_dir: tuple[float, float, float]
             ) -> None:
        """Bind one bus step's held inputs and the rail constraint."""
        body = held.body
        inertia = [x for row in body.inertia_rows for x in row]
        inverse = [x for row in body.inverse_rows for x in row]
        chutes = [(p.cd_s_m2, p.deploy_lag_s, p.inflation_time_s, t0) for p, t0 in held.chutes]
        self._c.hold(body.mass_kg, inertia, inverse, held.force_flu_n, held.acs_moment_flu_nm,
                     held.mass.cg_from_nose_m, held.motor_on, chutes, on_rail, rail_dir)

    def environment(self, t_s: float, pose: Sequence[float]) -> Environment:
        """``VehicleLoads.environment`` at a pose with the held inputs (still air)."""
        (p, rho, temp, sound, g, r0, r1, r2, r3, r4, r5, r6, r7, r8, bx, by, bz, speed, mach,
         cd, cp, margin, area) = self._environment(t_s, pose)
        coeffs = None
        if speed is not None:
            coeffs = (mach, alpha_total_rad(bx, by, bz, speed), cd, cp, margin)
        return Environment(AtmosphereState(p, rho, temp, sound), g, (0.0, 0.0, 0.0),
                           (pose[3], pose[4], pose[5]), coeffs, area,
                           (r0, r1, r2, r3, r4, r5, r6, r7, r8))


def kernel6(loads: VehicleLoads) -> Kernel6 | None:
    """The C kernel for ``loads``, or None for the interpreted path (module docstring)."""
    if not available() or loads.wind is not None:
        return None
    return Kernel6(loads)
