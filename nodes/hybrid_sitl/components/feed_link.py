"""The feed-motor link: the outlet on /feed/state and the draw on /motor/state.

The oxidiser feed and the motor split their coupling where the physics is slow (issue 10):

- the feed publishes, every step, what its outlet passes (:func:`outlet_fields`: the flow
  law, the injector model and its full-open Cd A, the ullage gas exponent, the N2O share of
  the outflow, a prescribed flow, the valve's stroke times) next to the tank state already
  on /feed/state (tank and upstream pressure, temperature, liquid density, vapour pressure,
  ullage density, valve position and command);
- the motor rebuilds it (:class:`OutletReader`), integrates ``models/injector`` against its
  own chamber pressure inside its substeps and publishes the cumulative N2O and helium it
  drew (``oxidiser_drawn_kg``, ``helium_drawn_kg``) with ``feed_coupled`` true;
- the feed removes exactly that (:func:`read_draw`).

This module is the only place that maps those fields to the models' types, so the two
components cannot disagree on them.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Mapping
from typing import Any

from hybrid_sitl.models.feed_system import Drawn
from hybrid_sitl.models.injector import INJECTOR_MODELS, FlowLaw, Upstream
from hybrid_sitl.models.valve import ValveParams

__all__ = ["FeedOutlet", "OutletReader", "outlet_fields", "read_draw"]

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


_OUTLET_FIELDS = ("flow_law", "injector_model", "injector_cda_m2", "tank_pressure_pa",
                  "injector_upstream_pressure_pa", "tank_temperature_k",
                  "liquid_density_kg_m3", "vapour_pressure_pa", "ullage_density_kg_m3",
                  "ullage_gamma", "prescribed_mass_flow_kg_s", "outlet_n2o_mass_fraction",
                  "valve_opening_time_s", "valve_closing_time_s", "valve_position",
                  "valve_command", "liquid_mass_kg", "vapour_mass_kg", "n2o_expelled_kg")
_DEFAULTS = {"tank_temperature_k": 293.15, "ullage_gamma": 1.4,
             "outlet_n2o_mass_fraction": 1.0}
_GET_OUTLET = operator.itemgetter(*_OUTLET_FIELDS)


class OutletReader:
    """Reads the outlet of /feed/state messages; a message with the same values as the last
    one gives the same :class:`FeedOutlet` (a quiet feed publishes the same tank state)."""

    def __init__(self) -> None:
        self.valves: dict[tuple[float, float], ValveParams] = {}
        self.last: tuple[tuple[Any, ...], FeedOutlet] | None = None

    def __call__(self, msg: Mapping[str, Any]) -> FeedOutlet:
        """The outlet of ``msg`` (missing fields: the message type's defaults, i.e. no flow;
        without the tank masses no cap on the draw)."""
        try:
            values = _GET_OUTLET(msg)           # a whole FeedState: every field is there
        except KeyError:
            g = msg.get
            values = tuple(g(f, _DEFAULTS.get(f, 0)) for f in _OUTLET_FIELDS)
        last = self.last
        if last is not None and last[0] == values:
            return last[1]
        out = self._read(values, "liquid_mass_kg" in msg)
        self.last = (values, out)
        return out

    def _read(self, v: tuple[Any, ...], has_tank: bool) -> FeedOutlet:
        law = _LAWS.get(int(v[0]), FlowLaw.NONE)
        code = int(v[1])
        model = INJECTOR_MODELS[code] if 0 <= code < len(INJECTOR_MODELS) else "spi"
        u = Upstream(law, model, *(float(x) for x in v[2:12]))
        strokes = (float(v[12]), float(v[13]))
        valve = self.valves.get(strokes)
        if valve is None:
            valve = self.valves[strokes] = ValveParams(*strokes)
        total = float(v[18]) + float(v[16]) + float(v[17]) if has_tank else math.inf
        return FeedOutlet(u, float(v[14]), float(v[15]), valve, total)


def read_draw(msg: Mapping[str, Any]) -> Drawn | None:
    """What a coupled motor has drawn (None: the motor does not integrate the injector)."""
    if not msg.get("feed_coupled", False):
        return None
    return Drawn(float(msg["oxidiser_drawn_kg"]), float(msg["helium_drawn_kg"]))
