"""The ``oxidiser_feed`` node: N2O tank with helium supercharge, main valve, injector.

Subscribes
- ``/motor/state`` (hybrid_msgs/MotorState, per step). With ``feed_coupled`` (a motor that
  integrates the injector, ``components/feed_link.py``): ``oxidiser_drawn_kg`` and
  ``helium_drawn_kg`` [kg], the cumulative draw; the step removes exactly what was drawn
  since the tank's last state, at a constant rate over the step. Otherwise (no motor, or a
  thrust-curve motor) the feed computes its own injector flow against
  ``chamber_pressure_pa`` [Pa] held over the step: before the first message (or without a
  motor) ``default_chamber_pressure_pa`` (101325 Pa, a cold flow into the atmosphere); a
  step without a message keeps the last value.
- ``/fc/valve_cmd`` (hybrid_msgs/ValveCommand, sporadic): ``position`` [1] 0..1 (clamped,
  ``models/valve.command_position``); the last command holds until the next. Initial
  command = ``valve.initial_position``.

Publishes
- ``/feed/state`` (hybrid_msgs/FeedState) every step, stamped at the step time, with the
  outlet the motor integrates over its next step (flow law, Cd A, upstream state, valve).
- ``/sensors/tank_pressure`` (sensor_msgs/FluidPressure, frame ``tank``): ``fluid_pressure``
  [Pa] of a transducer behind a pneumatic tube (USU section 4.2 second-order lag, seeded
  Gaussian noise, bias), ``variance`` [Pa^2] = noise_std_pa^2, at
  ``tank_pressure_sensor.rate_hz``; each sample is stamped at its sample time and published
  on the step it falls in.

Parameters (``OxidiserFeed.Params``)
- ``step_s`` [s] bus period; ``max_substep_s`` [s] longest internal RK4 substep.
- ``mode``: ``ideal`` (HRPC eqs 1-11, Perry properties) | ``real`` (CoolProp N2O + ideal
  helium). ``method``: ``tank`` | ``constant_mass_flow`` | ``throttled_mass_flow`` |
  ``constant_tank_pressure`` | ``polynomial_tank_pressure`` (models/flow_methods.py).
- ``tank`` (models/tank_common.TankParams): ``volume_m3``, ``n2o_mass_kg``,
  ``helium_mass_kg``, ``temperature_k`` (fill), ``wall_mass_kg`` (aluminium).
- ``fill_pressure_pa`` [Pa]: > 0 replaces ``tank.temperature_k`` by the fill temperature at
  which the load reaches this pressure (per tank model); 0 uses ``tank.temperature_k``.
- ``tank_length_m`` [m]: internal length for ``liquid_column_length_m`` (0: reported 0).
- ``injector_sizing``: ``mass_flow_kg_s`` > 0 sizes ``injector.orifice_diameter_m`` (for
  ``injector.orifice_count`` orifices) at t = 0 so that the full tank delivers that flow
  into ``chamber_pressure_pa`` (SPI, HRPC eq. 2: drop = P_T0 - feed loss - Pc, liquid
  density of the fill); 0 keeps the given diameter.
- ``injector`` (models/injector.py), ``valve`` (models/valve.py), ``flow``
  (models/flow_methods.py), ``tank_pressure_sensor`` (models/pressure_transducer.py).
- ``default_chamber_pressure_pa`` [Pa].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

from hybrid_sitl import topics
from hybrid_sitl.components.base import (
    Component,
    Inputs,
    Outputs,
    component_rng,
    fluid_pressure,
    header,
    latest,
)
from hybrid_sitl.components.feed_link import outlet_fields, read_draw
from hybrid_sitl.models import feed_system as fs
from hybrid_sitl.models import pressure_transducer as pt
from hybrid_sitl.models import tank_ideal, tank_real
from hybrid_sitl.models.errors import ParameterError, require_non_negative, require_positive
from hybrid_sitl.models.flow_methods import FlowMethodParams, Method
from hybrid_sitl.models.injector import InjectorParams, orifice_diameter_m, size_injector_area
from hybrid_sitl.models.tank_common import TankParams
from hybrid_sitl.models.valve import ValveParams, command_position
from hybrid_sitl.timebase import ns_to_s

__all__ = ["InjectorSizing", "OxidiserFeed", "OxidiserFeedParams", "feed_params",
           "feed_state_msg"]

AMBIENT_PA = 101325.0
_TANK_FRAME = topics.topic(topics.TANK_PRESSURE).frame_id


@dataclass(frozen=True, slots=True)
class InjectorSizing:
    """Design point for sizing the injector at t = 0 (``mass_flow_kg_s`` 0: no sizing)."""

    mass_flow_kg_s: float = 0.0
    chamber_pressure_pa: float = 0.0

    def __post_init__(self) -> None:
        require_non_negative("mass_flow_kg_s", self.mass_flow_kg_s)
        require_non_negative("chamber_pressure_pa", self.chamber_pressure_pa)


@dataclass(frozen=True, slots=True)
class OxidiserFeedParams:
    """The node's parameters (see the module docstring)."""

    step_s: float = 0.005
    max_substep_s: float = 0.005
    mode: fs.Mode = "real"
    method: Method = "tank"
    tank: TankParams = field(default_factory=TankParams)
    fill_pressure_pa: float = 0.0
    tank_length_m: float = 0.0
    injector: InjectorParams = field(default_factory=InjectorParams)
    injector_sizing: InjectorSizing = field(default_factory=InjectorSizing)
    valve: ValveParams = field(default_factory=ValveParams)
    flow: FlowMethodParams = field(default_factory=FlowMethodParams)
    tank_pressure_sensor: pt.TransducerParams = field(default_factory=pt.TransducerParams)
    default_chamber_pressure_pa: float = AMBIENT_PA

    def __post_init__(self) -> None:
        require_positive("step_s", self.step_s)
        require_positive("max_substep_s", self.max_substep_s)
        require_non_negative("fill_pressure_pa", self.fill_pressure_pa)
        require_non_negative("tank_length_m", self.tank_length_m)
        require_non_negative("default_chamber_pressure_pa", self.default_chamber_pressure_pa)


def feed_params(p: OxidiserFeedParams) -> fs.FeedParams:
    """The model parameters, with the fill temperature resolved from ``fill_pressure_pa``."""
    tank = p.tank
    if p.fill_pressure_pa > 0.0:
        tank_model = tank_ideal if p.mode == "ideal" else tank_real
        tank = replace(tank,
                       temperature_k=tank_model.fill_temperature_k(tank, p.fill_pressure_pa))
    model = fs.FeedParams(mode=p.mode, method=p.method, tank=tank, injector=p.injector,
                          valve=p.valve, flow=p.flow, max_substep_s=p.max_substep_s)
    sz = p.injector_sizing
    if sz.mass_flow_kg_s > 0.0:
        t0 = fs.report(fs.initial_state(model), model, sz.chamber_pressure_pa).tank
        drop = t0.pressure_pa - p.injector.feed_loss_pa - sz.chamber_pressure_pa
        if drop <= 0.0:
            raise ParameterError("injector_sizing.chamber_pressure_pa", sz.chamber_pressure_pa,
                                 f"must be below the initial tank pressure minus the feed loss "
                                 f"({(t0.pressure_pa - p.injector.feed_loss_pa):.6g} Pa)")
        area = size_injector_area(sz.mass_flow_kg_s, drop, t0.liquid_density_kg_m3,
                                  p.injector.discharge_coefficient)
        inj = replace(p.injector,
                      orifice_diameter_m=orifice_diameter_m(area, p.injector.orifice_count))
        model = replace(model, injector=inj)
    return model


def feed_state_msg(t_ns: int, r: fs.FeedReport, s: fs.FeedState, p: fs.FeedParams,
                   valve_command: float, tank_length_m: float,
                   template: dict[str, Any] | None = None) -> dict[str, Any]:
    """A hybrid_msgs/FeedState dict from a feed report (fields in .msg order).

    ``template``: the message of a step with the same tank properties and outlet (the
    same objects): only the fields that change without them are set.
    """
    if template is not None:
        msg = template.copy()
        msg.update(header=header(t_ns), phase=int(r.phase),
                   oxidiser_mass_flow_kg_s=float(r.n2o_mass_flow_kg_s),
                   helium_mass_flow_kg_s=float(r.helium_mass_flow_kg_s),
                   injector_pressure_drop_pa=float(r.injector_upstream_pressure_pa
                                                   - r.chamber_pressure_pa),
                   chamber_pressure_pa=float(r.chamber_pressure_pa),
                   valve_position=float(r.valve_position), valve_command=float(valve_command),
                   burn_time_s=float(s.burn_time_s))
        return msg
    tp = r.tank
    link = outlet_fields(r.outlet, p.valve)
    return {
        "header": header(t_ns),
        "phase": int(r.phase),
        "flow_law": link["flow_law"],
        "injector_model": link["injector_model"],
        "tank_pressure_pa": float(tp.pressure_pa),
        "tank_temperature_k": float(tp.temperature_k),
        "vapour_pressure_pa": float(tp.vapour_pressure_pa),
        "helium_partial_pressure_pa": float(tp.helium_partial_pressure_pa),
        "oxidiser_mass_flow_kg_s": float(r.n2o_mass_flow_kg_s),
        "helium_mass_flow_kg_s": float(r.helium_mass_flow_kg_s),
        "injector_upstream_pressure_pa": float(r.injector_upstream_pressure_pa),
        "injector_pressure_drop_pa": float(r.injector_upstream_pressure_pa
                                           - r.chamber_pressure_pa),
        "chamber_pressure_pa": float(r.chamber_pressure_pa),
        "injector_cda_m2": link["injector_cda_m2"],
        "ullage_gamma": link["ullage_gamma"],
        "outlet_n2o_mass_fraction": link["outlet_n2o_mass_fraction"],
        "prescribed_mass_flow_kg_s": link["prescribed_mass_flow_kg_s"],
        "valve_position": float(r.valve_position),
        "valve_command": float(valve_command),
        "valve_opening_time_s": link["valve_opening_time_s"],
        "valve_closing_time_s": link["valve_closing_time_s"],
        "liquid_mass_kg": float(tp.liquid_mass_kg),
        "vapour_mass_kg": float(tp.vapour_mass_kg),
        "helium_mass_kg": float(tp.helium_mass_kg),
        "liquid_density_kg_m3": float(tp.liquid_density_kg_m3),
        "ullage_density_kg_m3": float(tp.gas_density_kg_m3),
        "liquid_volume_m3": float(tp.liquid_volume_m3),
        "tank_volume_m3": float(p.tank.volume_m3),
        "liquid_column_length_m": float(tank_length_m * tp.liquid_volume_m3
                                        / p.tank.volume_m3),
        "n2o_loaded_kg": float(p.tank.n2o_mass_kg),
        "helium_loaded_kg": float(p.tank.helium_mass_kg),
        "n2o_expelled_kg": float(tp.n2o_expelled_kg),
        "helium_expelled_kg": float(tp.helium_expelled_kg),
        "burn_time_s": float(s.burn_time_s),
    }


class OxidiserFeed(Component):
    """Tank + valve + injector stepped in lockstep (models/feed_system.py)."""

    name: ClassVar[str] = "oxidiser_feed"
    subscribes: ClassVar[tuple[str, ...]] = (topics.MOTOR_STATE, topics.VALVE_CMD)
    publishes: ClassVar[tuple[str, ...]] = (topics.FEED_STATE, topics.TANK_PRESSURE)
    Params: ClassVar[type] = OxidiserFeedParams
    canonical_outputs: ClassVar[bool] = True

    @classmethod
    def check(cls, params: OxidiserFeedParams) -> None:
        """The load is possible: fill temperature, injector sizing and the tank's fill
        (ParameterError otherwise), as ``reset`` computes them."""
        fs.initial_state(feed_params(params))

    def reset(self) -> None:
        """Load the tank (ParameterError for an impossible load), valve at its initial position."""
        p: OxidiserFeedParams = self.params
        if p.mode == "real":
            tank_real.warm_up()
        self.model = feed_params(p)
        self.state = fs.initial_state(self.model)
        self.props = fs.PropertyMemo(self.model)
        self.valve_command = p.valve.initial_position
        self.chamber_pressure_pa = p.default_chamber_pressure_pa
        self.drawn: fs.Drawn | None = None
        self.t_ns: int | None = None
        self.rng = component_rng(self.seed, self.name)
        r0 = fs.report(self.state, self.model, self.chamber_pressure_pa, props=self.props)
        self.sensor = pt.PressureTransducer(p.tank_pressure_sensor, self.rng,
                                            r0.tank.pressure_pa)
        self._template: tuple[object, object, dict[str, Any]] | None = None

    def _apply_inputs(self, inputs: Inputs) -> None:
        motor = latest(inputs, topics.MOTOR_STATE)
        if motor is not None:
            if "chamber_pressure_pa" in motor:
                pc = float(motor["chamber_pressure_pa"])
                if math.isfinite(pc):
                    self.chamber_pressure_pa = max(pc, 0.0)
            self.drawn = read_draw(motor)
        cmd = latest(inputs, topics.VALVE_CMD)
        if cmd is not None:
            self.valve_command = command_position(cmd["position"], self.valve_command)

    def _samples(self, t_ns: int, true_pressure_pa: float) -> list[dict[str, Any]]:
        """The tank pressure transducer's samples due by ``t_ns`` (the step's end pressure
        held over the step: the tank changes over seconds)."""
        variance = self.sensor.variance_pa2
        return [fluid_pressure(stamp, value, variance, _TANK_FRAME)
                for stamp, value in self.sensor.samples(t_ns, true_pressure_pa)]

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        """Advance from the previous step time to ``t_ns`` with last step's inputs."""
        dt_s = 0.0 if self.t_ns is None else ns_to_s(t_ns - self.t_ns)
        self._apply_inputs(inputs)
        if dt_s > 0.0:
            self.state, rep = fs.step(self.state, self.model, dt_s, self.chamber_pressure_pa,
                                      self.valve_command, self.drawn, self.props)
        else:
            rep = fs.report(self.state, self.model, self.chamber_pressure_pa, props=self.props)
        self.t_ns = t_ns
        last = self._template
        same = last is not None and last[0] is rep.tank and last[1] is rep.outlet
        msg = feed_state_msg(t_ns, rep, self.state, self.model, self.valve_command,
                             self.params.tank_length_m, last[2] if same and last else None)
        if not same:
            self._template = (rep.tank, rep.outlet, msg)
        return {topics.FEED_STATE: [msg],
                topics.TANK_PRESSURE: self._samples(t_ns, rep.tank.pressure_pa)}
