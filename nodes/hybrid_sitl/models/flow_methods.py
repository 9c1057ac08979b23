"""HRPC's oxidiser flow methods (HRPC section 3.2, list of five) other than the tank itself.

1. ``constant_mass_flow``: mdot = mass_flow_kg_s throughout the burn;
2. ``throttled_mass_flow``: mdot = mass_flow_kg_s * fraction(t), a piecewise-constant
   throttle schedule (``throttle_time_s[i]`` is when ``throttle_fraction[i]`` starts);
3. ``tank``: the self-pressurising tank (``tank_ideal`` / ``tank_real``), not here;
4. ``constant_tank_pressure``: P_T = tank_pressure_pa, mdot from the injector;
5. ``polynomial_tank_pressure``: P_T(t) = sum_i c_i t^i (``pressure_poly_pa[i]`` = c_i in
   Pa/s^i), mdot from the injector.

Times are burn times: seconds since the main valve first started to open. Prescribed mass
flows are scaled by the valve position (a closed valve stops them).
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from typing import Literal

from hybrid_sitl.models.errors import ParameterError, require, require_non_negative

__all__ = ["FlowMethodParams", "Method", "prescribed_mass_flow", "prescribed_pressure"]

Method = Literal["tank", "constant_mass_flow", "throttled_mass_flow", "constant_tank_pressure",
                 "polynomial_tank_pressure"]


@dataclass(frozen=True, slots=True)
class FlowMethodParams:
    """Parameters of the prescribed methods (unused fields are ignored)."""

    mass_flow_kg_s: float = 1.0
    throttle_time_s: tuple[float, ...] = (0.0,)
    throttle_fraction: tuple[float, ...] = (1.0,)
    tank_pressure_pa: float = 50.0e5
    pressure_poly_pa: tuple[float, ...] = (50.0e5,)

    def __post_init__(self) -> None:
        require_non_negative("mass_flow_kg_s", self.mass_flow_kg_s)
        require(len(self.throttle_time_s) == len(self.throttle_fraction) >= 1,
                "throttle_fraction", self.throttle_fraction,
                "must have one entry per throttle_time_s entry (at least one)")
        times = self.throttle_time_s
        require(all(b > a for a, b in zip(times[:-1], times[1:], strict=True)),
                "throttle_time_s", times, "must be strictly increasing")
        for i, f in enumerate(self.throttle_fraction):
            if not 0.0 <= f <= 1.0:
                raise ParameterError(f"throttle_fraction[{i}]", f, "must be in [0, 1]")
        require(self.tank_pressure_pa > 0.0, "tank_pressure_pa", self.tank_pressure_pa,
                "must be > 0")
        require(len(self.pressure_poly_pa) >= 1, "pressure_poly_pa", self.pressure_poly_pa,
                "must have at least one coefficient")


def throttle_fraction(p: FlowMethodParams, burn_time_s: float) -> float:
    """Schedule value at ``burn_time_s`` (0 before the first entry)."""
    i = bisect.bisect_right(p.throttle_time_s, burn_time_s) - 1
    return p.throttle_fraction[i] if i >= 0 else 0.0


def prescribed_mass_flow(method: Method, p: FlowMethodParams, burn_time_s: float) -> float:
    """Mass flow of methods 1 and 2 at ``burn_time_s`` [kg/s] (before the valve scaling)."""
    if method == "constant_mass_flow":
        return p.mass_flow_kg_s
    if method == "throttled_mass_flow":
        return p.mass_flow_kg_s * throttle_fraction(p, burn_time_s)
    raise ValueError(f"{method} does not prescribe a mass flow")


def prescribed_pressure(method: Method, p: FlowMethodParams, burn_time_s: float) -> float:
    """Tank pressure of methods 4 and 5 at ``burn_time_s`` [Pa] (Horner), floored at 0."""
    if method == "constant_tank_pressure":
        return p.tank_pressure_pa
    if method == "polynomial_tank_pressure":
        acc = 0.0
        for c in reversed(p.pressure_poly_pa):
            acc = acc * burn_time_s + c
        return max(acc, 0.0)
    raise ValueError(f"{method} does not prescribe a tank pressure")
