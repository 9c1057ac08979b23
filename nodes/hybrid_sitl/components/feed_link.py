"""The feed-motor link: the outlet on /feed/state and the draw on /motor/state.

The oxidiser feed and the motor split their coupling where the physics is slow (issue 10):

- the feed publishes, every step, what its outlet passes (:func:`outlet_fields`: the flow
  law, the injector model and its full-open Cd A, the ullage gas exponent, the N2O share of
  the outflow, a prescribed flow, the valve's stroke times) next to the tank state already
  on /feed/state (tank and upstream pressure, temperature, liquid density, vapour pressure,
  ullage density, valve position and command);
- the motor rebuilds it (:func:`read_outlet`), integrates ``models/injector`` against its
  own chamber pressure inside its substeps and publishes the cumulative N2O and helium it
  drew (``oxidiser_drawn_kg``, ``helium_drawn_kg``) with ``feed_coupled`` true;
- the feed removes exactly that (:func:`read_draw`).

This module is the only place that maps those fields to the models' types, so the two
components cannot disagree on them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from hybrid_sitl.models.feed_system import Drawn
from hybrid_sitl.models.injector import INJECTOR_MODELS, FlowLaw, Upstream
from hybrid_sitl.models.valve import ValveParams

__all__ = ["FeedOutlet", "outlet_fields", "read_draw", "read_outlet"]

_LAWS = {int(law): law for law in FlowLaw}


class FeedOutlet:
    """What the motor takes from one /feed/state: the outlet, the valve, the tank's N2O."""

    __slots__ = ("upstream", "valve_position", "valve_command", "valve", "n2o_total_kg")

    def __init__(self, upstream: Upstream, valve_position: float, valve_command: float,
                 valve: ValveParams, n2o_total_kg: float) -> None:
        self.upstream = upstream
        self.valve_position = valve_position
        self.valve_command = valve_command
        self.valve = valve
        #: N2O the feed has expelled plus what it still holds: no motor draws more
        self.n2o_total_kg = n2o_total_kg


def outlet_fields(u: Upstream, valve: ValveParams) -> dict[str, Any]:
    """The /feed/state fields that describe the outlet beyond the tank state."""
    return {"flow_law": int(u.law), "injector_model": INJECTOR_MODELS.index(u.model),
            "injector_cda_m2": float(u.cda_m2), "ullage_gamma": float(u.gas_gamma),
            "outlet_n2o_mass_fraction": float(u.n2o_mass_fraction),
            "prescribed_mass_flow_kg_s": float(u.prescribed_mass_flow_kg_s),
            "valve_opening_time_s": float(valve.opening_time_s),
            "valve_closing_time_s": float(valve.closing_time_s)}


def read_outlet(msg: Mapping[str, Any], valve_cache: dict[tuple[float, float], ValveParams]
                ) -> FeedOutlet:
    """The outlet of a /feed/state message (missing fields: the message type's defaults,
    i.e. no flow). ``valve_cache`` keeps one ValveParams per pair of stroke times."""
    g = msg.get
    law = _LAWS.get(int(g("flow_law", 0)), FlowLaw.NONE)
    model_code = int(g("injector_model", 0))
    model = INJECTOR_MODELS[model_code] if 0 <= model_code < len(INJECTOR_MODELS) else "spi"
    u = Upstream(law, model, float(g("injector_cda_m2", 0.0)),
                 float(g("tank_pressure_pa", 0.0)),
                 float(g("injector_upstream_pressure_pa", 0.0)),
                 float(g("tank_temperature_k", 293.15)),
                 float(g("liquid_density_kg_m3", 0.0)), float(g("vapour_pressure_pa", 0.0)),
                 float(g("ullage_density_kg_m3", 0.0)), float(g("ullage_gamma", 1.4)),
                 float(g("prescribed_mass_flow_kg_s", 0.0)),
                 float(g("outlet_n2o_mass_fraction", 1.0)))
    strokes = (float(g("valve_opening_time_s", 0.0)), float(g("valve_closing_time_s", 0.0)))
    valve = valve_cache.get(strokes)
    if valve is None:
        valve = valve_cache[strokes] = ValveParams(*strokes)
    in_tank = float(g("liquid_mass_kg", 0.0)) + float(g("vapour_mass_kg", 0.0))
    total = float(g("n2o_expelled_kg", 0.0)) + in_tank if "liquid_mass_kg" in msg else math.inf
    return FeedOutlet(u, float(g("valve_position", 0.0)), float(g("valve_command", 0.0)),
                      valve, total)


def read_draw(msg: Mapping[str, Any]) -> Drawn | None:
    """What a coupled motor has drawn (None: the motor does not integrate the injector)."""
    if not msg.get("feed_coupled", False):
        return None
    return Drawn(float(msg["oxidiser_drawn_kg"]), float(msg["helium_drawn_kg"]))
