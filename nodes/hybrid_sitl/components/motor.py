"""Motor node: ignition, injector, grain regression, 0-D chamber, nozzle, thrust; ACS bank.

Subscribes
- ``/feed/state`` (hybrid_msgs/FeedState, per step): the feed's outlet held over the step
  (``components/feed_link.py``): ``flow_law``, ``injector_model``, ``injector_cda_m2`` [m^2],
  ``tank_pressure_pa`` and ``injector_upstream_pressure_pa`` [Pa], ``tank_temperature_k``
  [K], ``liquid_density_kg_m3`` and ``ullage_density_kg_m3`` [kg/m^3],
  ``vapour_pressure_pa`` [Pa], ``ullage_gamma`` [1], ``outlet_n2o_mass_fraction`` [1],
  ``prescribed_mass_flow_kg_s`` [kg/s], ``valve_position`` / ``valve_command`` [1] and the
  valve's stroke times [s], the tank's N2O [kg]. No /feed/state: no oxidiser flows.
- ``/fc/valve_cmd`` (hybrid_msgs/ValveCommand, sporadic): ``position`` [1], the command the
  feed applies over the same step (``models/valve.command_position``), so the motor moves
  its copy of the valve exactly as the feed moves the valve.
- ``/fc/igniter_cmd`` (hybrid_msgs/IgniterCommand, sporadic): ``fire`` [bool].
- ``/vehicle/environment`` (hybrid_msgs/Environment, per step when a vehicle runs):
  ``ambient_pressure_pa`` [Pa]; ``default_ambient_pressure_pa`` (101325) without it.
- ``/acs/thruster_cmd`` (hybrid_msgs/ThrusterCommand, sporadic): ``on`` [bool[]].
Publishes
- ``/motor/state`` (hybrid_msgs/MotorState) every step; in chamber mode ``feed_coupled``
  with ``oxidiser_drawn_kg`` / ``helium_drawn_kg`` [kg], what the feed must remove.
- ``/acs/thruster_state`` (hybrid_msgs/ThrusterState) every step (empty arrays with no
  thrusters).
- ``/sensors/chamber_pressure`` (sensor_msgs/FluidPressure [Pa], frame ``chamber``) at
  ``chamber_pressure_sensor.rate_hz`` on the schedule every sensor uses (models/sampling.py:
  each sample stamped at its own time, several a step when the rate is above the bus
  rate): models/pressure_transducer.py (second-order lag, bias, seeded Gaussian noise
  ``noise_std_pa``) on the chamber pressure interpolated between the motor's substeps.
Parameters (``Motor.Params``: ``components/motor_params.py``)
- ``mode``: ``chamber`` (physics) or ``thrust_curve`` (``thrust_curve.file`` .eng/.csv; no
  oxidiser model: it draws nothing and the feed, if any, computes its own flow).
- ``grain`` (models/grain.py), ``nozzle`` (models/nozzle.py), ``chamber``
  (models/chamber.py), ``ignition`` (models/ignition.py), ``thermo`` (source ``cea``
  with ``propellant`` and ``nozzle_flow``, or ``table`` with c*/k over O/F).
- ``acs``: ``count`` identical thrusters with the models/acs_thruster.py parameters.
- ``max_substep_s``, ``min_substep_s`` [s], ``substep_tolerance`` [1]: the chamber is
  integrated in substeps sized by a local error estimate (relative pressure change between
  predictor and corrector <= tolerance); tolerance 0 gives fixed substeps of at most
  ``max_substep_s``. ``step_s`` [s]: the bus period.

Inside a step the injector flow m_ox(Pc) is integrated against the chamber's own pressure
(``models/chamber.substep`` with ``models/injector.InjectorInflow``), the valve following its
stroke. Substeps are cut where the valve takes the flow across the ignition threshold and at
the ignition instant, so ignition timing does not depend on the bus step. Unlit with the
chamber at the ambient pressure (before ignition, long after burnout) the chamber is not
integrated and the cold flow through it is drawn in closed form.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, ClassVar

from hybrid_sitl import topics
from hybrid_sitl.components.base import (
    Component,
    Inputs,
    Outputs,
    component_rng,
    fluid_pressure,
    header,
)
from hybrid_sitl.components.feed_link import OutletReader
from hybrid_sitl.components.motor_params import (
    AcsBankParams,
    MotorParams,
    ThermoParams,
    ThrustCurveParams,
    build_table,
)
from hybrid_sitl.models import acs_thruster as acs
from hybrid_sitl.models import chamber as chamber_model
from hybrid_sitl.models import grain as grain_model
from hybrid_sitl.models import ignition as ign
from hybrid_sitl.models import nozzle as nozzle_model
from hybrid_sitl.models import pressure_transducer as pt
from hybrid_sitl.models import thermochem
from hybrid_sitl.models import thrust_curve as curve_model
from hybrid_sitl.models import valve as valve_model
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.injector import NO_FLOW, FlowLaw, InjectorInflow, upstream_mass_flow
from hybrid_sitl.timebase import ns_to_s

__all__ = ["Motor", "MotorParams", "ThermoParams", "ThrustCurveParams", "AcsBankParams",
           "build_table"]


class Motor(Component):
    """The hybrid motor and the ACS thruster bank (see the module docstring)."""

    name: ClassVar[str] = "motor"
    subscribes: ClassVar[tuple[str, ...]] = (topics.FEED_STATE, topics.VALVE_CMD,
                                             topics.IGNITER_CMD, topics.ENVIRONMENT,
                                             topics.THRUSTER_CMD)
    publishes: ClassVar[tuple[str, ...]] = (topics.MOTOR_STATE, topics.THRUSTER_STATE,
                                            topics.CHAMBER_PRESSURE)
    Params: ClassVar[type] = MotorParams
    # Every message is built with all its fields, in .msg order, as Python scalars and
    # lists (tests/unit/motor/test_motor_component.py checks it against canonical()).
    canonical_outputs: ClassVar[bool] = True
    path_parameters: ClassVar[tuple[str, ...]] = ("thrust_curve.file",)

    def __init__(self, params: MotorParams, seed: int = 0,
                 table: thermochem.ThermoTable | None = None) -> None:
        self._table = table
        self._curve: curve_model.ThrustCurve | None = None
        if params.mode == "thrust_curve":
            self._curve = curve_model.load(Path(params.thrust_curve.file),
                                           params.thrust_curve.propellant_mass_kg or None)
        elif self._table is None:
            self._table = build_table(params)
        super().__init__(params, seed)

    @classmethod
    def check(cls, params: MotorParams) -> None:
        """The thrust curve file reads (thrust-curve mode; the CEA table is built by the
        run, cached on disk)."""
        if params.mode == "thrust_curve":
            curve_model.load(Path(params.thrust_curve.file),
                             params.thrust_curve.propellant_mass_kg or None)

    # --- state -----------------------------------------------------------------------------
    def reset(self) -> None:
        p: MotorParams = self.params
        self._t_s = 0.0
        self._ignition = ign.IgnitionState()
        self._ambient_pa = p.default_ambient_pressure_pa
        self._ox_flow = 0.0             # injector N2O flow at the end of the step
        self._upstream = NO_FLOW        # the feed's outlet, held over the step
        self._valve_pos = 0.0           # the motor's copy of the feed's valve
        self._valve_cmd = 0.0
        self._valve = valve_model.ValveParams(0.0, 0.0, 0.0)
        self._read_outlet = OutletReader()
        self._n2o_total_kg = math.inf   # N2O the feed has had to give (cap on the draw)
        self._drawn_n2o = 0.0           # drawn through the injector since t = 0
        self._drawn_he = 0.0
        self._impulse = 0.0
        self._fuel_burned = 0.0
        self._ox_burned = 0.0
        self._ignition_t_s: float | None = None
        self._sensor_rng = component_rng(self.seed, "motor.chamber_pressure")
        self._acs_rng = component_rng(self.seed, "motor.acs")
        self._sensor = pt.PressureTransducer(p.chamber_pressure_sensor, self._sensor_rng,
                                             p.default_ambient_pressure_pa)
        # (time [s], chamber pressure [Pa]) at the start and each substep end of a step: the
        # transducer's true pressure at its sample times
        self._trace: list[tuple[float, float]] = []
        self._thrusters = [acs.ThrusterState() for _ in range(p.acs.count)]
        self._burnt_through = False
        self._was_lit = False
        self._h = p.min_substep_s
        if p.mode == "chamber":
            assert p.grain is not None
            r0 = 0.5 * p.grain.port_diameter_m
            self._chamber = chamber_model.ChamberState(p.default_ambient_pressure_pa, r0)
            self._props: thermochem.ThermoProps | None = None
            self._last: chamber_model.ChamberOutputs | None = None
            self._at_ambient = True     # unlit and emptied to the ambient pressure
            self._grain_memo = (math.nan, 0.0)   # (port radius, fuel left) last reported
        self._thrust = 0.0

    # --- step ------------------------------------------------------------------------------
    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        t_s = ns_to_s(t_ns)
        dt = t_s - self._t_s
        self._trace = [(self._t_s, self.chamber_pressure_pa())]   # before the new inputs
        env = inputs.get(topics.ENVIRONMENT)           # the latest message of each topic
        if env:
            self._ambient_pa = float(env[-1]["ambient_pressure_pa"])
        feed = inputs.get(topics.FEED_STATE)
        if feed:
            outlet = self._read_outlet(feed[-1])
            self._upstream, self._valve = outlet.upstream, outlet.valve
            self._valve_pos, self._valve_cmd = outlet.valve_position, outlet.valve_command
            self._n2o_total_kg = outlet.n2o_total_kg
        valve_cmds = inputs.get(topics.VALVE_CMD)
        if valve_cmds:
            self._valve_cmd = valve_model.command_position(valve_cmds[-1]["position"],
                                                           self._valve_cmd)
        for cmd in inputs.get(topics.IGNITER_CMD, ()):
            self._ignition = ign.command(self._ignition, bool(cmd["fire"]))
        for cmd in inputs.get(topics.THRUSTER_CMD, ()):
            self._command_thrusters(list(cmd["on"]), self._t_s)
        if dt > 0.0:
            if self._curve is None:
                self._advance_chamber(dt)
            else:
                self._advance_curve(dt)
        if self._trace[-1][0] < t_s:
            self._trace.append((t_s, self.chamber_pressure_pa()))
        self._t_s = t_s
        motor_msg = self._chamber_msg(t_ns) if self._curve is None else self._curve_msg(t_ns)
        out: Outputs = {topics.MOTOR_STATE: [motor_msg],
                        topics.THRUSTER_STATE: [self._thruster_msg(t_ns)]}
        samples = self._sensor.samples(t_ns, self._pressure_at)
        if samples:
            variance = self._sensor.variance_pa2
            out[topics.CHAMBER_PRESSURE] = [fluid_pressure(stamp, value, variance, "chamber")
                                            for stamp, value in samples]
        return out

    def _pressure_at(self, t_ns: int) -> float:
        """The true chamber pressure [Pa] at ``t_ns`` within the step just computed, linear
        between its substeps (``_trace``)."""
        t = ns_to_s(t_ns)
        trace = self._trace
        if t >= trace[-1][0]:
            return trace[-1][1]
        for (t0, p0), (t1, p1) in zip(trace, trace[1:], strict=False):
            if t <= t1:
                return p0 if t1 <= t0 else p0 + (p1 - p0) * (t - t0) / (t1 - t0)
        return trace[-1][1]

    def _advance_chamber(self, dt: float) -> None:
        p: MotorParams = self.params
        assert p.grain is not None and p.nozzle is not None and self._table is not None
        n_sub = max(1, math.ceil(dt / p.max_substep_s - 1e-9))
        h_max = dt / n_sub
        r_lim = grain_model.burnout_port_radius_m(p.grain)
        u, valve, cmd = self._upstream, self._valve, self._valve_cmd
        threshold = p.ignition.min_oxidiser_flow_kg_s
        remaining = dt
        if not self._ignition.lit and self._at_ambient:
            self._settle_at_ambient()
            if u.law is FlowLaw.NONE or (self._valve_pos == 0.0 and cmd == 0.0) \
                    or upstream_mass_flow(u, self._ambient_pa, 1.0)[0] == 0.0:
                # Quiescent: nothing flows, nothing burns, the chamber follows the ambient.
                self._ignition = ign.advance(self._ignition, 0.0, not self._burnt_through,
                                             dt, p.ignition)
                self._valve_pos = valve_model.slew(self._valve_pos, cmd, dt, valve)
                self._ox_flow = 0.0
                return
        while remaining > 1e-12 * dt:
            can_burn = not self._burnt_through
            pos = self._valve_pos
            full = upstream_mass_flow(u, self._chamber.pressure_pa, 1.0)[0] \
                * u.n2o_mass_fraction
            flow = pos * full
            # Instantaneous transitions first (flameout, ignition due now) ...
            self._ignition = ign.advance(self._ignition, flow, can_burn, 0.0, p.ignition)
            lit = self._ignition.lit
            if lit and not self._was_lit:
                if self._ignition_t_s is None:
                    self._ignition_t_s = self._t_s + dt - remaining
                self._chamber = chamber_model.ignition_state(
                    self._chamber.port_radius_m, self._ambient_pa, flow, p.grain, p.chamber,
                    self._table)
                self._at_ambient = False
                self._h = p.min_substep_s
            was_lit, self._was_lit = self._was_lit, lit
            # ... and a substep cut exactly at the ignition instant and where the moving
            # valve takes the flow across the ignition threshold.
            active = not self._at_ambient
            if not active:               # the cold flow is drawn in closed form
                hh = remaining
            elif p.substep_tolerance > 0.0:
                hh = min(self._h, h_max, remaining)
            else:
                hh = min(h_max, remaining)
            tti = ign.time_to_ignition_s(self._ignition, flow, can_burn, p.ignition)
            if 0.0 < tti < hh:
                hh = tti
            if full > 0.0 and pos != cmd:
                t_x = valve_model.time_to_reach(pos, cmd, threshold / full, valve)
                if 1e-9 < t_x < hh:
                    hh = t_x
            if active:
                hh, drawn = self._chamber_piece(hh, lit, was_lit, pos)
                if self._chamber.port_radius_m >= r_lim:
                    self._burnt_through = True
                if not lit and self._chamber.pressure_pa <= self._ambient_pa:
                    self._at_ambient = True
            else:
                self._settle_at_ambient()
                drawn = valve_model.mean_position(pos, cmd, hh, valve) * full * hh
            drawn = min(drawn, max(self._n2o_total_kg - self._drawn_n2o, 0.0))
            self._draw(drawn)
            self._ignition = ign.advance(self._ignition, drawn / hh, can_burn, hh, p.ignition)
            self._valve_pos = valve_model.slew(pos, cmd, hh, valve)
            remaining -= hh
            self._trace.append((self._t_s + dt - remaining, self._chamber.pressure_pa))
        self._ox_flow = self._valve_pos * u.n2o_mass_fraction * upstream_mass_flow(
            u, self._chamber.pressure_pa, 1.0)[0]

    def _draw(self, n2o_kg: float) -> None:
        """Account N2O drawn through the injector, and the helium that comes with it."""
        self._drawn_n2o += n2o_kg
        w = self._upstream.n2o_mass_fraction
        if w < 1.0 and n2o_kg > 0.0:
            self._drawn_he += n2o_kg * (1.0 - w) / w

    def _settle_at_ambient(self) -> None:
        """The unlit, emptied chamber at the current ambient pressure."""
        pa = self._ambient_pa
        if self._last is None:                  # never lit: no gas, no nozzle state
            st = self._chamber
            if st.pressure_pa != pa:
                self._chamber = chamber_model.ChamberState(pa, st.port_radius_m,
                                                           st.oxidiser_gas_kg, st.fuel_gas_kg,
                                                           st.gamma, st.gamma_rate_1_s)
            return
        if self._chamber.pressure_pa != pa or self._last.nozzle.exit_pressure_pa != pa:
            frozen = self._props if self._props is not None else self._table_props()
            self._chamber, self._last = chamber_model.at_ambient(self._chamber, pa, frozen)
            self._thrust = 0.0

    def _table_props(self) -> thermochem.ThermoProps:
        assert self._table is not None
        return self._table.props(
            self._chamber.oxidiser_gas_kg / max(self._chamber.fuel_gas_kg, 1e-30),
            self._chamber.pressure_pa)

    def _chamber_piece(self, h: float, lit: bool, was_lit: bool,
                       valve_pos: float) -> tuple[float, float]:
        """Advance the chamber by ``h`` or less (error control); return the time advanced
        and the N2O drawn."""
        p: MotorParams = self.params
        assert p.grain is not None and p.nozzle is not None and self._table is not None
        frozen = self._props if self._props is not None else self._table_props()
        thrust_before = self._thrust
        fuel_before = self._last.fuel_mass_flow_kg_s if (self._last is not None and was_lit) \
            else 0.0
        tol = p.substep_tolerance
        while True:
            inflow = InjectorInflow(self._upstream, valve_model.mean_position(
                valve_pos, self._valve_cmd, h, self._valve))
            state, last = chamber_model.substep(
                self._chamber, inflow, lit, self._ambient_pa, h, p.grain, p.chamber,
                p.nozzle, self._table, frozen, self._last)
            if tol <= 0.0 or last.error_estimate <= tol or h <= p.min_substep_s:
                break
            h = max(0.5 * h, p.min_substep_s)
        if tol > 0.0:
            grow = 2.0 if last.error_estimate < 0.25 * tol else 1.0
            self._h = min(grow * h, p.max_substep_s)
        self._chamber, self._last = state, last
        self._props = last.props
        self._thrust = last.nozzle.thrust_n
        self._impulse += 0.5 * (thrust_before + self._thrust) * h
        if lit:
            self._ox_burned += last.oxidiser_drawn_kg
            self._fuel_burned += 0.5 * (fuel_before + last.fuel_mass_flow_kg_s) * h
        return h, last.oxidiser_drawn_kg

    def _advance_curve(self, dt: float) -> None:
        """The curve from its ignition: the grain counts as fed (no oxidiser model) and
        can burn until the curve ends, so ``burning`` falls at its end and the igniter is
        spent after ``igniter_burn_time_s``, as in chamber mode."""
        assert self._curve is not None
        p: MotorParams = self.params
        t_end = self._t_s + dt
        can_burn = (self._ignition_t_s is None
                    or t_end - self._ignition_t_s < self._curve.burn_time_s)
        self._ignition = ign.advance(self._ignition, math.inf, can_burn, dt, p.ignition)
        if self._ignition_t_s is None and self._ignition.lit:
            self._ignition_t_s = t_end
        if self._ignition_t_s is not None:
            t_rel = self._t_s + dt - self._ignition_t_s
            self._thrust, self._impulse, left_kg = self._curve.state_at(t_rel)
            self._fuel_burned = self._curve.propellant_mass_kg - left_kg

    # --- thrusters -------------------------------------------------------------------------
    def _command_thrusters(self, on: list[Any], t_s: float) -> None:
        p: MotorParams = self.params
        if len(on) != p.acs.count:
            raise ParameterError("acs.count", p.acs.count,
                                 f"thruster command has {len(on)} entries")
        self._thrusters = [acs.command(s, bool(v), t_s, self._ambient_pa, p.acs.thruster,
                                       self._acs_rng)
                           for s, v in zip(self._thrusters, on, strict=True)]

    def _thruster_msg(self, t_ns: int) -> dict[str, Any]:
        if not self._thrusters:
            return {"header": header(t_ns, "base_link"), "on": [], "thrust_n": [],
                    "chamber_pressure_pa": [], "mass_flow_kg_s": []}
        p: MotorParams = self.params
        outs = [acs.output(acs.chamber_pressure_pa(s, self._t_s, self._ambient_pa),
                           self._ambient_pa, s.steady_pressure_pa, p.acs.thruster)
                for s in self._thrusters]
        return {"header": header(t_ns, "base_link"),
                "on": [bool(s.on) for s in self._thrusters],
                "thrust_n": [float(o.thrust_n) for o in outs],
                "chamber_pressure_pa": [float(o.chamber_pressure_pa) for o in outs],
                "mass_flow_kg_s": [float(o.mass_flow_kg_s) for o in outs]}

    # --- messages --------------------------------------------------------------------------
    def chamber_pressure_pa(self) -> float:
        """True chamber pressure [Pa] now."""
        if self.params.mode == "chamber":
            return self._chamber.pressure_pa
        return self._ambient_pa

    def _curve_msg(self, t_ns: int) -> dict[str, Any]:
        """/motor/state in thrust-curve mode: no chamber (its pressure is the ambient's)."""
        assert self._curve is not None
        ambient_pa, ignition = self._ambient_pa, self._ignition
        msg = _CURVE_MOTOR_STATE.copy()
        msg["header"] = header(t_ns)
        msg["ignited"] = self._ignition_t_s is not None
        msg["burning"] = ignition.lit
        msg["igniter_burning"] = ignition.igniter_burning(self.params.ignition)
        msg["burnt_through"] = self._burnt_through
        msg["chamber_pressure_pa"] = msg["ambient_pressure_pa"] = ambient_pa
        msg["exit_pressure_pa"] = ambient_pa
        msg["thrust_n"] = self._thrust
        msg["total_impulse_n_s"] = self._impulse
        msg["propellant_mass_kg"] = self._curve.propellant_mass_kg - self._fuel_burned
        msg["fuel_burned_kg"] = self._fuel_burned
        msg["oxidiser_burned_kg"] = self._ox_burned
        return msg

    def _chamber_msg(self, t_ns: int) -> dict[str, Any]:
        """/motor/state in chamber mode; the gas and nozzle fields stay 0 (exit pressure the
        ambient's) until the chamber has first been integrated, the fuel flow and
        regression rate are 0 while not lit."""
        p: MotorParams = self.params
        assert p.grain is not None
        st, last = self._chamber, self._last
        if self._grain_memo[0] != st.port_radius_m:
            self._grain_memo = (st.port_radius_m,
                                float(grain_model.fuel_mass_kg(p.grain, st.port_radius_m)))
        grain_kg = self._grain_memo[1]
        msg = _CHAMBER_MOTOR_STATE.copy()
        msg.update(header=header(t_ns), ignited=self._ignition_t_s is not None,
                   burning=self._ignition.lit, burnt_through=self._burnt_through,
                   igniter_burning=self._ignition.igniter_burning(p.ignition),
                   ambient_pressure_pa=self._ambient_pa,
                   chamber_pressure_pa=float(st.pressure_pa),
                   exit_pressure_pa=self._ambient_pa, thrust_n=float(self._thrust),
                   total_impulse_n_s=float(self._impulse),
                   fuel_burned_kg=float(self._fuel_burned),
                   oxidiser_mass_flow_kg_s=float(self._ox_flow),
                   oxidiser_burned_kg=float(self._ox_burned),
                   oxidiser_drawn_kg=float(self._drawn_n2o),
                   helium_drawn_kg=float(self._drawn_he),
                   port_diameter_m=float(2.0 * st.port_radius_m), grain_mass_kg=grain_kg,
                   propellant_mass_kg=grain_kg)
        if last is not None:
            props, nozzle = last.props, last.nozzle
            eta = p.chamber.combustion_efficiency
            msg.update(nozzle_mass_flow_kg_s=float(nozzle.mass_flow_kg_s),
                       of_ratio=float(last.of_ratio) if math.isfinite(last.of_ratio) else 0.0,
                       chamber_temperature_k=float(props.temperature_k),
                       gamma=float(props.gamma),
                       molar_mass_kg_mol=float(props.molar_mass_kg_mol),
                       c_star_m_s=float(eta * props.c_star_m_s),
                       thrust_coefficient=float(nozzle.thrust_coefficient),
                       exit_pressure_pa=float(nozzle.exit_pressure_pa),
                       exit_mach=float(nozzle.exit_mach), nozzle_regime=int(nozzle.regime))
            if self._ignition.lit:
                msg.update(fuel_mass_flow_kg_s=float(last.fuel_mass_flow_kg_s),
                           regression_rate_m_s=float(last.regression_rate_m_s))
        return msg




# hybrid_msgs/MotorState: every field in .msg order with the value of an idle motor (the
# header is replaced in every message). Messages are copies, so they come out complete and
# in the order hybrid_sitl.messages.canonical() gives.
_IDLE_MOTOR_STATE: dict[str, Any] = {
    "header": header(0), "ignited": False, "burning": False, "igniter_burning": False,
    "burnt_through": False, "thrust_curve_mode": False, "feed_coupled": False,
    "nozzle_regime": nozzle_model.REGIME_NO_FLOW, "chamber_pressure_pa": 0.0,
    "chamber_temperature_k": 0.0, "ambient_pressure_pa": 0.0, "exit_pressure_pa": 0.0,
    "exit_mach": 0.0, "thrust_n": 0.0, "thrust_coefficient": 0.0, "total_impulse_n_s": 0.0,
    "oxidiser_mass_flow_kg_s": 0.0, "fuel_mass_flow_kg_s": 0.0, "nozzle_mass_flow_kg_s": 0.0,
    "of_ratio": 0.0, "regression_rate_m_s": 0.0, "port_diameter_m": 0.0, "grain_mass_kg": 0.0,
    "propellant_mass_kg": 0.0, "fuel_burned_kg": 0.0, "oxidiser_burned_kg": 0.0,
    "oxidiser_drawn_kg": 0.0, "helium_drawn_kg": 0.0,
    "c_star_m_s": 0.0, "gamma": 0.0, "molar_mass_kg_mol": 0.0,
}
_CHAMBER_MOTOR_STATE: dict[str, Any] = {**_IDLE_MOTOR_STATE, "feed_coupled": True}
_CURVE_MOTOR_STATE: dict[str, Any] = {**_IDLE_MOTOR_STATE, "thrust_curve_mode": True}
