"""Solid-fuel grain with up to 10 circular ports: regression, burning area, fuel mass.

HRPC eq. 13: r_dot = a G^n x^m, reduced to eq. 14 r_dot = a G_ox^n (m = 0, oxidiser flux). The
axial term is space-averaged over the grain length under HRPC's assumption 3 (uniform
regression): mean(x^m) over [0, L] = L^m / (m + 1). With ``flux = "total"`` the mass flux is
the port-averaged total flux G = (m_dot_ox + m_dot_f / 2) / A_port (the fuel added along the
port, half of it on average), solved implicitly with r_dot by Newton iteration.

Burning area and fuel flow (HRPC section 2.3): A_b = 2 pi N R_p L, m_dot_f = A_b rho_f r_dot;
port radius dR_p/dt = r_dot (HRPC eq. 18). Port area A_p = N pi R_p^2 (VT paper section 2.2).

Layout: one port is centred; N >= 2 ports sit equally spaced on a pitch circle of diameter
``port_ring_diameter_m``, optionally with one more port in the centre (``central_port``, e.g.
the VT paper's seven-port grain as 1 + 6). The ports must fit inside the outer diameter and
must not overlap. The web is the smallest wall between a port and the outer surface or its
neighbour; when it is consumed the grain is burnt through and fuel flow ends (the remaining
webs and corners are the sliver, left unburned).

Fuel mass: rho_f L (pi R_o^2 - N pi R_p^2), so fuel burned equals the port-volume change times
the density exactly. ``initial_fuel_mass_kg`` > 0 replaces the geometry's initial mass (the
ports, burning area and web stay geometric) and the fuel left is that mass minus the fuel
burned, rho_f N pi L (R_p^2 - R_p0^2): the VT paper tracks its fuel as a mass state that
starts at its own mf0 = rho_f N L pi ((db0 + R0)^2 - db0^2) (Appendix A, "main HRFS.m"),
which is not the mass of its port geometry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from hybrid_sitl.models.errors import (
    ParameterError,
    require,
    require_non_negative,
    require_positive,
)

__all__ = ["GrainParams", "MAX_PORTS", "initial_web_m", "burnout_port_radius_m", "fuel_mass_kg",
           "port_area_m2", "burning_area_m2", "port_volume_m3", "regression_rate_m_s",
           "fuel_mass_flow_kg_s"]

MAX_PORTS = 10
FluxKind = Literal["oxidiser", "total"]


@dataclass(frozen=True, slots=True)
class GrainParams:
    """Grain geometry and regression law (SI; ``regression_a`` in m/s per (kg/m^2/s)^n m^m)."""

    length_m: float
    outer_diameter_m: float
    port_diameter_m: float
    density_kg_m3: float
    regression_a: float
    regression_n: float
    regression_m: float = 0.0
    flux: FluxKind = "oxidiser"
    port_count: int = 1
    port_ring_diameter_m: float = 0.0
    central_port: bool = False
    initial_fuel_mass_kg: float = 0.0    # 0: the geometry's (see the module docstring)

    def __post_init__(self) -> None:
        require_positive("length_m", self.length_m)
        require_positive("outer_diameter_m", self.outer_diameter_m)
        require_positive("port_diameter_m", self.port_diameter_m)
        require_positive("density_kg_m3", self.density_kg_m3)
        require_positive("regression_a", self.regression_a)
        require(0.0 < self.regression_n < 1.5, "regression_n", self.regression_n,
                "must be in (0, 1.5)")
        require(-1.0 < self.regression_m < 1.0, "regression_m", self.regression_m,
                "must be in (-1, 1)")
        require(1 <= self.port_count <= MAX_PORTS, "port_count", self.port_count,
                f"must be in [1, {MAX_PORTS}]")
        require_non_negative("port_ring_diameter_m", self.port_ring_diameter_m)
        if self.port_count == 1:
            require(self.port_ring_diameter_m == 0.0, "port_ring_diameter_m",
                    self.port_ring_diameter_m, "must be 0 for a single (centred) port")
            require(not self.central_port, "central_port", self.central_port,
                    "must be false for a single port (it is centred anyway)")
        else:
            require(self.port_ring_diameter_m > 0.0, "port_ring_diameter_m",
                    self.port_ring_diameter_m, "must be > 0 with two or more ports")
            require(not (self.central_port and self.port_count < 3), "central_port",
                    self.central_port, "needs port_count >= 3 (one centre + a ring of >= 2)")
        web = initial_web_m(self)
        if web <= 0.0:
            rp = 0.5 * self.port_diameter_m
            rr = 0.5 * self.port_ring_diameter_m
            ro = 0.5 * self.outer_diameter_m
            if rr + rp >= ro:
                raise ParameterError("port_diameter_m", self.port_diameter_m,
                                     f"ports must fit inside the grain: ring radius {rr:g} m + "
                                     f"port radius must be < outer radius {ro:g} m")
            raise ParameterError("port_diameter_m", self.port_diameter_m,
                                 "ports overlap: port diameter must be smaller than the "
                                 "spacing between port centres")
        require_non_negative("initial_fuel_mass_kg", self.initial_fuel_mass_kg)
        if self.initial_fuel_mass_kg > 0.0:
            web_kg = _burned_kg(self, burnout_port_radius_m(self))
            require(self.initial_fuel_mass_kg >= web_kg, "initial_fuel_mass_kg",
                    self.initial_fuel_mass_kg,
                    f"must be at least the fuel burned before burn-through ({web_kg:.6g} kg)"
                    " or 0 (the geometry's mass)")

    @property
    def ring_port_count(self) -> int:
        return self.port_count - (1 if self.central_port else 0)


def _limits_m(p: GrainParams) -> float:
    """Largest port radius before the grain burns through (first wall to vanish)."""
    ro = 0.5 * p.outer_diameter_m
    if p.port_count == 1:
        return ro
    rr = 0.5 * p.port_ring_diameter_m
    n = p.ring_port_count
    limits = [ro - rr]                                  # to the outer surface
    if n >= 2:
        limits.append(rr * math.sin(math.pi / n))       # half the chord between neighbours
    if p.central_port:
        limits.append(0.5 * rr)                         # half the centre-to-ring distance
    return min(limits)


def initial_web_m(p: GrainParams) -> float:
    """Initial web thickness [m]: wall burned before burn-through."""
    return _limits_m(p) - 0.5 * p.port_diameter_m


def burnout_port_radius_m(p: GrainParams) -> float:
    """Port radius [m] at which the grain is burnt through."""
    return _limits_m(p)


def _burned_kg(p: GrainParams, port_radius_m: float) -> float:
    """Fuel burned [kg] opening the ports from their initial radius to ``port_radius_m``."""
    r0 = 0.5 * p.port_diameter_m
    return p.density_kg_m3 * p.length_m * math.pi * p.port_count * (port_radius_m ** 2 - r0 * r0)


def fuel_mass_kg(p: GrainParams, port_radius_m: float) -> float:
    """Fuel left [kg] with ports of radius ``port_radius_m`` (sliver included; or
    ``initial_fuel_mass_kg`` minus the fuel burned when that is given)."""
    if p.initial_fuel_mass_kg > 0.0:
        return p.initial_fuel_mass_kg - _burned_kg(p, port_radius_m)
    ro = 0.5 * p.outer_diameter_m
    return p.density_kg_m3 * p.length_m * math.pi * (ro * ro - p.port_count * port_radius_m ** 2)


def port_area_m2(p: GrainParams, port_radius_m: float) -> float:
    """Total port cross-section [m^2] (VT paper: A_p = N pi R^2)."""
    return p.port_count * math.pi * port_radius_m ** 2


def burning_area_m2(p: GrainParams, port_radius_m: float) -> float:
    """Burning surface [m^2] (HRPC section 2.3: A_b = 2 pi N R_p L)."""
    return 2.0 * math.pi * p.port_count * port_radius_m * p.length_m


def port_volume_m3(p: GrainParams, port_radius_m: float) -> float:
    """Volume of the ports [m^3] (part of the chamber free volume)."""
    return port_area_m2(p, port_radius_m) * p.length_m


def regression_rate_m_s(p: GrainParams, port_radius_m: float,
                        oxidiser_mass_flow_kg_s: float) -> float:
    """Regression rate [m/s], HRPC eq. 13 (space-averaged) or eq. 14.

    Zero without oxidiser flow or once burnt through (``port_radius_m`` at the limit).
    """
    if oxidiser_mass_flow_kg_s <= 0.0 or port_radius_m >= burnout_port_radius_m(p):
        return 0.0
    area = port_area_m2(p, port_radius_m)
    coeff = p.regression_a
    if p.regression_m != 0.0:
        coeff *= p.length_m ** p.regression_m / (p.regression_m + 1.0)
    g_ox = oxidiser_mass_flow_kg_s / area
    r = coeff * g_ox ** p.regression_n
    if p.flux == "oxidiser":
        return r
    # Total flux: r = c (G_ox + k r)^n with k = rho_f A_b / (2 A_p); Newton on f(r) = 0.
    k = 0.5 * p.density_kg_m3 * burning_area_m2(p, port_radius_m) / area
    for _ in range(20):
        g = g_ox + k * r
        f = r - coeff * g ** p.regression_n
        df = 1.0 - coeff * p.regression_n * g ** (p.regression_n - 1.0) * k
        step = f / df
        r -= step
        if abs(step) <= 1e-12 * r:
            break
    return r


def fuel_mass_flow_kg_s(p: GrainParams, port_radius_m: float, regression_m_s: float) -> float:
    """m_dot_f = A_b rho_f r_dot (HRPC section 2.3)."""
    return burning_area_m2(p, port_radius_m) * p.density_kg_m3 * regression_m_s
