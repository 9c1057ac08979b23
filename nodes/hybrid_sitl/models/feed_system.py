"""The oxidiser feed: tank (or a prescribed flow method) + main valve + injector.

:func:`step` advances the feed over one bus period with the valve command held, in RK4
substeps no longer than ``max_substep_s``; per substep the valve position is its exact time
average over the substep (constant slew rate). What leaves the tank comes from one of two
sources:

- **Coupled** (``drawn`` given): a motor integrates the injector flow against its own
  chamber pressure inside its substeps (``models/injector.upstream_mass_flow`` on the
  :func:`outlet` this feed published) and reports the cumulative N2O and helium it drew.
  The step removes exactly what was drawn since the tank's last state, at a constant rate
  over the step (one bus step after the motor drew it: the tank is slow, the injector and
  chamber are not). Nothing drawn: the tank does not change and is not integrated.
- **Alone** (no motor, or one that does not model the injector): the feed evaluates the
  same injector against ``chamber_pressure_pa`` held over the step (HRPC's blowdown).

For the ideal-gas tank the liquid-depletion instant is located inside the substep (linear
in the liquid moles) and the rest of the substep runs in the vapour phase; the real-fluid
tank changes phase by itself (``tank_real``; after the first substep that ends without
liquid, re-condensed N2O is mist that leaves with the vapour).

Methods (``flow_methods``): ``tank`` (mdot from the injector and the tank pressure),
``constant_mass_flow`` / ``throttled_mass_flow`` (mdot prescribed while liquid remains, the
tank model then gives pressure and temperature; the vapour tail follows the injector), and
``constant_tank_pressure`` / ``polynomial_tank_pressure`` (a regulated tank: P_T prescribed,
the liquid at the fill temperature, mdot from the injector; EMPTY once the liquid is gone).
:func:`outlet` describes the method's outlet at a burn time (flow law, Cd A, upstream
state); a prescribed schedule is held over a coupled motor's step from its value at the
step's start.

The reported N2O and helium flows are step averages (expelled mass over the step), so the
consumer integrates exactly the mass that left the tank.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal

from hybrid_sitl.models import tank_ideal, tank_real
from hybrid_sitl.models.errors import ParameterError, require_positive
from hybrid_sitl.models.flow_methods import (
    FlowMethodParams,
    Method,
    prescribed_mass_flow,
    prescribed_pressure,
)
from hybrid_sitl.models.injector import (
    FlowLaw,
    InjectorParams,
    Upstream,
    upstream_mass_flow,
)
from hybrid_sitl.models.integrator import rk4_step
from hybrid_sitl.models.n2o_properties import (
    N2O_MOLAR_MASS_KG_MOL,
    perry_liquid_molar_volume_m3_mol,
    perry_vapour_pressure_pa,
    saturation_table,
)
from hybrid_sitl.models.tank_common import Phase, TankOutflow, TankParams, TankProperties
from hybrid_sitl.models.valve import ValveParams, mean_position, slew

__all__ = ["Drawn", "FeedParams", "FeedReport", "FeedState", "PropertyMemo",
           "RegulatedTankState", "initial_state", "outlet", "report", "step"]

Mode = Literal["ideal", "real"]
REGULATED = ("constant_tank_pressure", "polynomial_tank_pressure")
PRESCRIBED = ("constant_mass_flow", "throttled_mass_flow")
REGULATED_EMPTY = 1e-12   # a regulated tank with less liquid than this fraction of the load
DRAWN_TOLERANCE = 1e-12   # a coupled draw below this fraction of the load waits a step



@dataclass(frozen=True, slots=True)
class FeedParams:
    """Everything physical about the feed."""

    mode: Mode = "real"
    method: Method = "tank"
    tank: TankParams = field(default_factory=TankParams)
    injector: InjectorParams = field(default_factory=InjectorParams)
    valve: ValveParams = field(default_factory=ValveParams)
    flow: FlowMethodParams = field(default_factory=FlowMethodParams)
    max_substep_s: float = 0.005

    def __post_init__(self) -> None:
        require_positive("max_substep_s", self.max_substep_s)


@dataclass(frozen=True, slots=True)
class RegulatedTankState:
    """Liquid N2O under a regulated (prescribed) pressure: mass bookkeeping only."""

    liquid_kg: float
    n2o_out_kg: float = 0.0

    def advanced(self, rate: RegulatedTankState, dt_s: float) -> RegulatedTankState:
        """``self + dt_s * rate`` (a rate is a RegulatedTankState of kg/s)."""
        return RegulatedTankState(self.liquid_kg + dt_s * rate.liquid_kg,
                                  self.n2o_out_kg + dt_s * rate.n2o_out_kg)

    def projected(self) -> RegulatedTankState:
        """Identity."""
        return self


TankState = tank_ideal.IdealTankState | tank_real.RealTankState | RegulatedTankState


@dataclass(frozen=True, slots=True)
class FeedState:
    """Tank contents, valve position and burn clock (seconds since the valve first moved)."""

    tank: TankState
    valve_position: float
    burn_time_s: float = 0.0
    valve_started: bool = False


@dataclass(frozen=True, slots=True)
class FeedReport:
    """The feed after a step: tank properties plus flows and valve."""

    tank: TankProperties
    phase: Phase
    n2o_mass_flow_kg_s: float          # step average
    helium_mass_flow_kg_s: float       # step average
    valve_position: float
    injector_upstream_pressure_pa: float
    chamber_pressure_pa: float
    outlet: Upstream                   # what the outlet passes over the next step


@dataclass(frozen=True, slots=True)
class Drawn:
    """What a coupled motor has drawn through the injector since t = 0 [kg]."""

    n2o_kg: float
    helium_kg: float = 0.0


def initial_state(p: FeedParams) -> FeedState:
    """The loaded feed at t = 0 (ParameterError for an impossible load)."""
    try:
        if p.method in REGULATED:
            tank: TankState = RegulatedTankState(p.tank.n2o_mass_kg)
        elif p.mode == "ideal":
            tank = tank_ideal.initial_state(p.tank)
        else:
            tank = tank_real.initial_state(p.tank)
    except ParameterError as exc:
        raise exc.prefixed("tank") from None
    return FeedState(tank, p.valve.initial_position)


def _regulated_props(s: RegulatedTankState, p: FeedParams, burn_time_s: float) -> TankProperties:
    t = p.tank.temperature_k
    if p.mode == "ideal":
        rho_l = N2O_MOLAR_MASS_KG_MOL / perry_liquid_molar_volume_m3_mol(t)
        p_v = perry_vapour_pressure_pa(t)
    else:
        sat = saturation_table().at(t)
        rho_l, p_v = sat.liquid_density_kg_m3, sat.pressure_pa
    m_l = max(s.liquid_kg, 0.0)
    liquid = m_l > REGULATED_EMPTY * p.tank.n2o_mass_kg
    return TankProperties(
        pressure_pa=prescribed_pressure(p.method, p.flow, burn_time_s), temperature_k=t,
        phase=Phase.LIQUID if liquid else Phase.EMPTY, liquid_mass_kg=m_l,
        vapour_mass_kg=0.0, helium_mass_kg=p.tank.helium_mass_kg, liquid_density_kg_m3=rho_l,
        gas_density_kg_m3=0.0, gas_gamma=1.4, vapour_pressure_pa=p_v,
        helium_partial_pressure_pa=0.0,
        liquid_volume_m3=m_l / rho_l, n2o_expelled_kg=s.n2o_out_kg, helium_expelled_kg=0.0)


class PropertyMemo:
    """Tank properties with a one-entry memo: RK4's k1 re-uses the last stage's state, and a
    tank that did not change (nothing drawn) is not solved again. Regulated tanks depend on
    the burn time as well."""

    def __init__(self, p: FeedParams) -> None:
        self.p = p
        self.timed = p.method in REGULATED
        self.last: tuple[object, float, TankProperties] | None = None
        self.last_outlet: tuple[TankProperties, float, Upstream] | None = None

    def outlet(self, pr: TankProperties, burn_time_s: float) -> Upstream:
        """:func:`outlet`, the same object while neither the tank nor (for a prescribed
        schedule) the burn time changed."""
        t = burn_time_s if self.p.method in PRESCRIBED else 0.0
        last = self.last_outlet
        if last is not None and last[0] is pr and last[1] == t:
            return last[2]
        up = outlet(pr, self.p, burn_time_s)
        self.last_outlet = (pr, t, up)
        return up

    def __call__(self, s: TankState, burn_time_s: float) -> TankProperties:
        last = self.last
        if last is not None and last[0] is s and (not self.timed or last[1] == burn_time_s):
            return last[2]
        if isinstance(s, RegulatedTankState):
            pr = _regulated_props(s, self.p, burn_time_s)
        elif isinstance(s, tank_ideal.IdealTankState):
            pr = tank_ideal.properties(s, self.p.tank)
        else:
            pr = tank_real.properties(s, self.p.tank)
        self.last = (s, burn_time_s, pr)
        return pr


def outlet(pr: TankProperties, p: FeedParams, burn_time_s: float) -> Upstream:
    """What the outlet passes at ``burn_time_s`` with the tank in state ``pr``: the flow law
    of the method and phase, the full-open Cd A and the upstream state."""
    inj = p.injector
    if pr.phase is Phase.LIQUID:
        if p.method in PRESCRIBED:
            law = FlowLaw.PRESCRIBED
            rate = prescribed_mass_flow(p.method, p.flow, burn_time_s)
        else:
            law, rate = FlowLaw.LIQUID, 0.0
    elif pr.phase is Phase.EMPTY:
        law, rate = FlowLaw.NONE, 0.0
    else:
        law, rate = FlowLaw.GAS, 0.0
    return Upstream(law, inj.model, inj.discharge_coefficient * inj.area_m2, pr.pressure_pa,
                    pr.pressure_pa - inj.feed_loss_pa, pr.temperature_k,
                    pr.liquid_density_kg_m3, pr.vapour_pressure_pa, pr.gas_density_kg_m3,
                    pr.gas_gamma, rate, pr.outlet_n2o_mass_fraction)


def _own_outflow(p: FeedParams, pr: TankProperties, pc_pa: float, valve: float,
                 burn_time_s: float) -> TankOutflow:
    """The feed alone: the injector (the motor's code) against the held chamber pressure."""
    mdot = upstream_mass_flow(outlet(pr, p, burn_time_s), pc_pa, valve)[0]
    return TankOutflow.of_mixture(mdot, pr)


def _substep(p: FeedParams, props: PropertyMemo, s: TankState, t_burn: float, h: float,
             pc_pa: float, valve: float, drawn: TankOutflow | None) -> TankState:
    t_mid = t_burn + 0.5 * h   # schedules are held over a substep (steps at boundaries)

    def rate(t: float, x: TankState) -> object:
        if drawn is not None and not isinstance(x, RegulatedTankState):
            # A coupled draw: the rates need no report (nor, ideal-gas, even the solve).
            if isinstance(x, tank_ideal.IdealTankState):
                return tank_ideal.derivative(t, x, drawn, p.tank)
            last = props.last
            return tank_real.derivative(t, x, drawn, p.tank,
                                        last[2] if last is not None and last[0] is x else None)
        pr = props(x, t)
        out = drawn if drawn is not None else _own_outflow(p, pr, pc_pa, valve, t_mid)
        if isinstance(x, RegulatedTankState):
            return RegulatedTankState(-out.n2o_kg_s, out.n2o_kg_s)
        if isinstance(x, tank_ideal.IdealTankState):
            return tank_ideal.derivative(t, x, out, p.tank)
        return tank_real.derivative(t, x, out, p.tank, pr)

    new = rk4_step(rate, t_burn, s, h)   # of the type of s (both tested, for the checker)
    if (isinstance(s, tank_ideal.IdealTankState) and isinstance(new, tank_ideal.IdealTankState)
            and s.liquid and new.liquid_mol <= 0.0):
        frac = s.liquid_mol / (s.liquid_mol - new.liquid_mol) if s.liquid_mol > 0 else 0.0
        part = rk4_step(rate, t_burn, s, frac * h).without_liquid() if frac > 0 else \
            s.without_liquid()
        if frac < 1.0:
            part = rk4_step(rate, t_burn + frac * h, part, (1.0 - frac) * h)
        return part
    if (isinstance(s, RegulatedTankState) and isinstance(new, RegulatedTankState)
            and new.liquid_kg < 0.0 and drawn is None):
        # Expel exactly the remaining liquid (the flow stops when the tank runs dry).
        return RegulatedTankState(0.0, s.n2o_out_kg + s.liquid_kg)
    if isinstance(new, tank_real.RealTankState):
        pr = props(new, t_burn + h)
        hinted = tank_real.with_hint(new, pr.temperature_k, pr.liquid_mass_kg > 0.0)
        if hinted.liquid_depleted != new.liquid_depleted:
            pr = tank_real.properties(hinted, p.tank)   # any liquid left is now mist
        props.last = (hinted, t_burn + h, pr)
        return hinted
    return new


def _expelled(pr: TankProperties) -> tuple[float, float]:
    return pr.n2o_expelled_kg, pr.helium_expelled_kg


def step(s: FeedState, p: FeedParams, dt_s: float, chamber_pressure_pa: float,
         valve_command: float, drawn: Drawn | None = None,
         props: PropertyMemo | None = None) -> tuple[FeedState, FeedReport]:
    """Advance the feed by ``dt_s`` with the valve command held.

    ``drawn`` (coupled): the motor's cumulative draw; the tank gives up exactly what it
    has not yet given. None: the feed's own injector against ``chamber_pressure_pa``.
    ``props``: a :class:`PropertyMemo` kept across steps (optional).
    """
    props = props if props is not None and props.p is p else PropertyMemo(p)
    before = _expelled(props(s.tank, s.burn_time_s))
    out = None
    if drawn is not None:
        # What is owed below a 1e-12 share of the load is rounding (the tank's expelled
        # totals are sums of RK4 increments): it stays owed, so nothing is lost.
        owed_n2o, owed_he = drawn.n2o_kg - before[0], drawn.helium_kg - before[1]
        tiny = DRAWN_TOLERANCE * (p.tank.n2o_mass_kg + p.tank.helium_mass_kg)
        out = TankOutflow(owed_n2o / dt_s if abs(owed_n2o) > tiny else 0.0,
                          owed_he / dt_s if abs(owed_he) > tiny else 0.0)
    n = max(1, math.ceil(dt_s / p.max_substep_s - 1e-9))
    h = dt_s / n
    tank, pos, t_burn, started = s.tank, s.valve_position, s.burn_time_s, s.valve_started
    still = out is not None and out.n2o_kg_s == 0.0 and out.helium_kg_s == 0.0
    if still and pos == valve_command and (started or pos == 0.0):
        # Nothing drawn and the valve at rest: only the burn clock moves.
        for _ in range(n if started else 0):
            t_burn += h
        new_state = FeedState(tank, pos, t_burn, started)
        return new_state, report(new_state, p, chamber_pressure_pa, dt_s, before, props)
    for _ in range(n):
        valve = mean_position(pos, valve_command, h, p.valve)
        new_pos = slew(pos, valve_command, h, p.valve)
        if not started and (new_pos > 0.0 or pos > 0.0):
            started = True
        # A coupled draw leaves the tank whatever the valve says now (the motor drew it
        # through the valve a step ago); the feed's own flow needs the valve open.
        if (started or out is not None) and not still:
            tank = _substep(p, props, tank, t_burn, h, chamber_pressure_pa, valve, out)
        if started:
            t_burn += h
        pos = new_pos
    new_state = FeedState(tank, pos, t_burn, started)
    return new_state, report(new_state, p, chamber_pressure_pa, dt_s, before, props)


def report(s: FeedState, p: FeedParams, chamber_pressure_pa: float, dt_s: float = 0.0,
           expelled_before: tuple[float, float] | None = None,
           props: PropertyMemo | None = None) -> FeedReport:
    """The reported feed state; flows are averages since ``expelled_before`` over ``dt_s``."""
    memo = props or PropertyMemo(p)
    pr = memo(s.tank, s.burn_time_s)
    phase = pr.phase
    p1 = pr.pressure_pa - p.injector.feed_loss_pa
    if phase is Phase.VAPOUR and (p1 <= chamber_pressure_pa or pr.vapour_mass_kg <= 0.0):
        phase = Phase.EMPTY
    n2o_rate = he_rate = 0.0
    if expelled_before is not None and dt_s > 0.0:
        n2o_rate = (pr.n2o_expelled_kg - expelled_before[0]) / dt_s
        he_rate = (pr.helium_expelled_kg - expelled_before[1]) / dt_s
    return FeedReport(pr, phase, n2o_rate, he_rate, s.valve_position, p1, chamber_pressure_pa,
                      memo.outlet(pr, s.burn_time_s))


def with_valve(s: FeedState, position: float) -> FeedState:
    """The same feed with the valve at ``position`` (tests and resets)."""
    return replace(s, valve_position=position)
