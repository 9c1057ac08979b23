"""Oxidiser injector: N orifices of one diameter and discharge coefficient behind a feed line.

Liquid flow, three models (REFERENCES.md, "Nitrous oxide"):

- SPI, single-phase incompressible (HRPC eq. 2; Stanford eq. 6):
  mdot = Cd A sqrt(2 rho_l dP), dP = P_T - P_loss - P_c;
- HEM, homogeneous equilibrium: isentropic expansion of the upstream saturated liquid to the
  downstream pressure P_2, mdot = Cd A rho_2 sqrt(2 (h_1 - h_2)), maximised over
  P_2 in [P_c, P_1] (the critical, choked HEM flow when P_c is low);
- Dyer et al. (AIAA 2007-5702) non-homogeneous non-equilibrium blend:
  mdot = Cd A [k/(1+k) G_SPI + 1/(1+k) G_HEM], k = sqrt((P_1 - P_2)/(P_v - P_2)); k -> inf
  (pure SPI) when the vapour pressure P_v is at or below the chamber pressure.

The feed-line loss is HRPC's constant pressure drop P_loss between tank and injector
(upstream pressure P_1 = P_T - P_loss). No backflow: zero flow whenever P_1 <= P_c. With a
constant loss the tank cannot drain below P_c + P_loss (HRPC's model; a flow-dependent line
resistance would let it vent further): that is the feed's EMPTY state.
HEM/Dyer use the CoolProp saturation table (``n2o_properties``) whatever the tank model.

Gas flow (vapour phase): isentropic ideal-gas orifice flow of the ullage mixture, choked
when P_c / P_1 is below the critical ratio (2/(g+1))^(g/(g-1)).

The coupled feed and motor share one description of what the outlet passes,
:class:`Upstream` (the feed publishes it on /feed/state, the motor integrates it against its
own chamber pressure): a flow law (:class:`FlowLaw`: liquid injector, gas orifice, a
prescribed flow or nothing), the effective area Cd A and the upstream state.
:func:`upstream_mass_flow` is the one function both call; it also returns dmdot/dP_c, the
sensitivity the chamber integrator folds into its implicit pressure update.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum
from typing import Literal

import numpy as np

from hybrid_sitl.models.errors import require, require_non_negative, require_positive
from hybrid_sitl.models.n2o_properties import (
    H_L,
    H_V,
    RHO_L,
    RHO_V,
    S_L,
    S_V,
    saturation_table,
)

__all__ = [
    "FlowLaw",
    "INJECTOR_MODELS",
    "InjectorInflow",
    "InjectorParams",
    "NO_FLOW",
    "Upstream",
    "dyer_mass_flux",
    "gas_mass_flow",
    "gas_mass_flux",
    "hem_mass_flux",
    "liquid_mass_flow",
    "orifice_diameter_m",
    "size_injector_area",
    "spi_mass_flux",
    "upstream_mass_flow",
]

Model = Literal["spi", "hem", "dyer"]
_HEM_POINTS = 48


@dataclass(frozen=True, slots=True)
class InjectorParams:
    """Orifice count, diameter, discharge coefficient, model and feed-line loss."""

    model: Model = "spi"
    orifice_count: int = 15
    orifice_diameter_m: float = 0.002
    discharge_coefficient: float = 0.8
    feed_loss_pa: float = 8.0e5

    def __post_init__(self) -> None:
        require(self.orifice_count >= 1, "orifice_count", self.orifice_count, "must be >= 1")
        require_positive("orifice_diameter_m", self.orifice_diameter_m)
        require(0.0 < self.discharge_coefficient <= 1.0, "discharge_coefficient",
                self.discharge_coefficient, "must be in (0, 1]")
        require_non_negative("feed_loss_pa", self.feed_loss_pa)

    @property
    def area_m2(self) -> float:
        """Total geometric orifice area N pi d^2 / 4 [m2]."""
        return self.orifice_count * math.pi * 0.25 * self.orifice_diameter_m ** 2


def size_injector_area(mass_flow_kg_s: float, pressure_drop_pa: float,
                       liquid_density_kg_m3: float, discharge_coefficient: float) -> float:
    """Total orifice area giving ``mass_flow_kg_s`` across the injector drop (SPI, HRPC eq. 2).

    A = mdot / (Cd sqrt(2 rho dP)). The drop is across the injector only:
    dP = P_tank - P_loss - P_chamber at the design point.
    """
    require_positive("mass_flow_kg_s", mass_flow_kg_s)
    require_positive("pressure_drop_pa", pressure_drop_pa)
    require_positive("liquid_density_kg_m3", liquid_density_kg_m3)
    require(0.0 < discharge_coefficient <= 1.0, "discharge_coefficient",
            discharge_coefficient, "must be in (0, 1]")
    return mass_flow_kg_s / (discharge_coefficient
                             * math.sqrt(2.0 * liquid_density_kg_m3 * pressure_drop_pa))


def orifice_diameter_m(area_m2: float, orifice_count: int) -> float:
    """Diameter of each of ``orifice_count`` equal orifices with total area ``area_m2``."""
    require_positive("area_m2", area_m2)
    require(orifice_count >= 1, "orifice_count", orifice_count, "must be >= 1")
    return math.sqrt(4.0 * area_m2 / (math.pi * orifice_count))


def spi_mass_flux(rho_l_kg_m3: float, p1_pa: float, p2_pa: float) -> float:
    """SPI mass flux sqrt(2 rho dP) without Cd [kg/(m2 s)]; 0 for dP <= 0."""
    dp = p1_pa - p2_pa
    return math.sqrt(2.0 * rho_l_kg_m3 * dp) if dp > 0.0 else 0.0


def hem_mass_flux(t1_k: float, p1_pa: float, p2_pa: float) -> float:
    """HEM mass flux rho_2 sqrt(2 (h_1 - h_2)) without Cd, maximised over P_2 >= p2_pa.

    Upstream: saturated liquid at T_1 (entropy s_l(T_1); enthalpy h_l(T_1) plus the
    incompressible compression work (P_1 - P_sat)/rho_l when the liquid is supercharged).
    Downstream at P_2 < P_sat(T_1): two-phase at T_sat(P_2) with the upstream entropy;
    at P_2 >= P_sat the liquid stays liquid and the flux is the SPI one.
    """
    if p1_pa <= p2_pa:
        return 0.0
    tab = saturation_table()
    r1 = tab.row(t1_k)
    p_sat1, rho_l1 = r1[0], r1[RHO_L]
    s1 = r1[S_L]
    h1 = r1[H_L] + max(p1_pa - p_sat1, 0.0) / rho_l1
    best = 0.0
    p_flash = min(p_sat1, p1_pa)
    if p2_pa >= p_flash:   # no flashing in the orifice
        return spi_mass_flux(rho_l1, p1_pa, p2_pa)
    # Liquid part of the expansion (P_1 -> P_sat) then two-phase (P_sat -> P_2).
    p_lo = max(p2_pa, tab.columns[0][0] * 1.0001)
    pp = np.linspace(p_lo, p_flash, _HEM_POINTS)
    t2 = tab.temperature_at_pressure(pp)
    s_l = np.interp(t2, tab.temperature_k, tab.columns[S_L])
    s_v = np.interp(t2, tab.temperature_k, tab.columns[S_V])
    h_l = np.interp(t2, tab.temperature_k, tab.columns[H_L])
    h_v = np.interp(t2, tab.temperature_k, tab.columns[H_V])
    r_l = np.interp(t2, tab.temperature_k, tab.columns[RHO_L])
    r_v = np.interp(t2, tab.temperature_k, tab.columns[RHO_V])
    x = np.clip((s1 - s_l) / (s_v - s_l), 0.0, 1.0)
    h2 = h_l + x * (h_v - h_l)
    rho2 = 1.0 / ((1.0 - x) / r_l + x / r_v)
    g = rho2 * np.sqrt(np.maximum(2.0 * (h1 - h2), 0.0))
    i = int(np.argmax(g))
    best = float(g[i])
    if 0 < i < _HEM_POINTS - 1:   # parabolic refinement of the maximum
        g0, g1, g2 = g[i - 1], g[i], g[i + 1]
        den = g0 - 2.0 * g1 + g2
        if den < 0.0:
            best = float(g1 - 0.125 * (g2 - g0) ** 2 / den)
    return best


def dyer_mass_flux(t1_k: float, rho_l_kg_m3: float, p1_pa: float, p2_pa: float,
                   p_vap_pa: float) -> float:
    """Dyer blend k/(1+k) G_SPI + 1/(1+k) G_HEM without Cd, k = sqrt((P1-P2)/(Pv-P2))."""
    if p1_pa <= p2_pa:
        return 0.0
    g_spi = spi_mass_flux(rho_l_kg_m3, p1_pa, p2_pa)
    if p_vap_pa <= p2_pa:
        return g_spi
    k = math.sqrt((p1_pa - p2_pa) / (p_vap_pa - p2_pa))
    return k / (1.0 + k) * g_spi + 1.0 / (1.0 + k) * hem_mass_flux(t1_k, p1_pa, p2_pa)


def liquid_mass_flow(p: InjectorParams, tank_pressure_pa: float, temperature_k: float,
                     liquid_density_kg_m3: float, vapour_pressure_pa: float,
                     chamber_pressure_pa: float, open_fraction: float = 1.0) -> float:
    """Liquid N2O mass flow into the chamber [kg/s]; 0 if P_T - P_loss <= P_c (no backflow).

    ``open_fraction`` (the main valve position) scales the effective flow area.
    """
    u = Upstream(FlowLaw.LIQUID, p.model, p.discharge_coefficient * p.area_m2,
                 tank_pressure_pa, tank_pressure_pa - p.feed_loss_pa, temperature_k,
                 liquid_density_kg_m3, vapour_pressure_pa)
    return upstream_mass_flow(u, chamber_pressure_pa, open_fraction)[0]


def gas_mass_flux(p1_pa: float, rho1_kg_m3: float, gamma: float, p2_pa: float) -> float:
    """Isentropic ideal-gas orifice mass flux without Cd [kg/(m2 s)], choked when critical."""
    if p1_pa <= p2_pa or rho1_kg_m3 <= 0.0:
        return 0.0
    g = gamma
    r_crit = (2.0 / (g + 1.0)) ** (g / (g - 1.0))
    r = max(p2_pa / p1_pa, r_crit)
    term = r ** (2.0 / g) - r ** ((g + 1.0) / g)
    return math.sqrt(2.0 * g / (g - 1.0) * p1_pa * rho1_kg_m3 * max(term, 0.0))


def gas_mass_flow(p: InjectorParams, tank_pressure_pa: float, gas_density_kg_m3: float,
                  gamma: float, chamber_pressure_pa: float, open_fraction: float = 1.0) -> float:
    """Vapour-phase mass flow of the ullage gas [kg/s] (upstream density scaled to P_T - P_loss
    isentropically); 0 if P_T - P_loss <= P_c."""
    u = Upstream(FlowLaw.GAS, p.model, p.discharge_coefficient * p.area_m2, tank_pressure_pa,
                 tank_pressure_pa - p.feed_loss_pa, gas_density_kg_m3=gas_density_kg_m3,
                 gas_gamma=gamma)
    return upstream_mass_flow(u, chamber_pressure_pa, open_fraction)[0]


# ---- the outlet as the motor sees it (/feed/state) ------------------------------------------

class FlowLaw(IntEnum):
    """What the feed's outlet passes; the numbers of hybrid_msgs/FeedState ``flow_law``."""

    NONE = 0          # nothing (tank empty, regulated tank without liquid)
    LIQUID = 1        # liquid N2O through the injector (SPI / HEM / Dyer)
    GAS = 2           # the ullage gas through the orifice (vapour phase)
    PRESCRIBED = 3    # a prescribed flow at full valve opening (HRPC flow methods 1-2)


#: Injector model codes of hybrid_msgs/FeedState ``injector_model``.
INJECTOR_MODELS: tuple[Model, ...] = ("spi", "hem", "dyer")


@dataclass(frozen=True, slots=True)
class Upstream:
    """The outlet's flow law and upstream state, held over a bus step.

    ``upstream_pressure_pa`` is P_1 = P_T - P_loss; ``cda_m2`` the full-open Cd A;
    ``n2o_mass_fraction`` the share of N2O in what leaves (1 with liquid over the outlet).
    """

    law: FlowLaw = FlowLaw.NONE
    model: Model = "spi"
    cda_m2: float = 0.0
    tank_pressure_pa: float = 0.0
    upstream_pressure_pa: float = 0.0
    temperature_k: float = 293.15
    liquid_density_kg_m3: float = 0.0
    vapour_pressure_pa: float = 0.0
    gas_density_kg_m3: float = 0.0
    gas_gamma: float = 1.4
    prescribed_mass_flow_kg_s: float = 0.0
    n2o_mass_fraction: float = 1.0


NO_FLOW = Upstream()


def _liquid_flux(u: Upstream, p2_pa: float) -> float:
    p1 = u.upstream_pressure_pa
    if u.model == "spi":
        return spi_mass_flux(u.liquid_density_kg_m3, p1, p2_pa)
    if u.model == "hem":
        return hem_mass_flux(u.temperature_k, p1, p2_pa)
    return dyer_mass_flux(u.temperature_k, u.liquid_density_kg_m3, p1, p2_pa,
                          u.vapour_pressure_pa)


def _gas_flux(u: Upstream, p2_pa: float) -> float:
    p1, p_t = u.upstream_pressure_pa, u.tank_pressure_pa
    if p1 <= p2_pa or p_t <= 0.0:
        return 0.0
    rho1 = u.gas_density_kg_m3 * (p1 / p_t) ** (1.0 / u.gas_gamma)
    return gas_mass_flux(p1, rho1, u.gas_gamma, p2_pa)


def upstream_mass_flow(u: Upstream, chamber_pressure_pa: float,
                       open_fraction: float) -> tuple[float, float]:
    """(mdot [kg/s], dmdot/dP_c [kg/(s Pa)]) of the outlet into ``chamber_pressure_pa`` with
    the valve at ``open_fraction`` (the open-area fraction). Zero without flow or backflow.

    SPI's slope is analytic, -mdot / (2 (P_1 - P_c)); HEM, Dyer and the gas orifice take a
    one-sided difference (zero once choked).
    """
    if open_fraction <= 0.0 or u.law is FlowLaw.NONE:
        return 0.0, 0.0
    if u.law is FlowLaw.PRESCRIBED:
        return open_fraction * u.prescribed_mass_flow_kg_s, 0.0
    p1 = u.upstream_pressure_pa
    dp = p1 - chamber_pressure_pa
    if dp <= 0.0:
        return 0.0, 0.0
    cda = u.cda_m2 * open_fraction
    if u.law is FlowLaw.LIQUID:
        g = _liquid_flux(u, chamber_pressure_pa)
        if u.model == "spi":
            return cda * g, -0.5 * cda * g / dp
        flux = _liquid_flux
    else:
        g = _gas_flux(u, chamber_pressure_pa)
        flux = _gas_flux
    dpc = 1e-4 * dp
    return cda * g, cda * (flux(u, chamber_pressure_pa + dpc) - g) / dpc


@dataclass(frozen=True, slots=True)
class InjectorInflow:
    """The N2O the outlet passes into a chamber (``models/chamber.Inflow``) with the valve at
    ``open_fraction``: the N2O share of :func:`upstream_mass_flow` (helium, in the vapour
    phase, is drawn alongside and does not take part in the combustion)."""

    upstream: Upstream
    open_fraction: float

    @property
    def key(self) -> object:
        return (self.upstream, self.open_fraction)

    def at(self, chamber_pressure_pa: float) -> tuple[float, float]:
        mdot, slope = upstream_mass_flow(self.upstream, chamber_pressure_pa, self.open_fraction)
        w = self.upstream.n2o_mass_fraction
        return w * mdot, w * slope
