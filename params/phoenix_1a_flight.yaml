# phoenix_1a_flight: the default `make run`. UKZN's Phoenix-1A demonstrator with the PV-1
# motor, from the pad through drogue and main to landing, in 6-DOF. HRPC paper
# (the HRPC motor-performance paper, 2017) section 1 (airframe) and
# section 4 / Table 2 (motor). The real flight (Overberg, 2014) reached 2.5 km after the
# nozzle was damaged shortly after ignition; the prediction for the oxidiser load on board
# was 6 km (section 4). This scenario is the NOMINAL flight: it should land near 6 km.
# Result (batch, seed 0): apogee 5172 m (-14 %); a vertical rail gives 5426 m, a 30 kg
# load (Table 2 capacity, same 95 kg lift-off) 10.4 km (docs/flights.md).
#
# Propulsion: the oxidiser_feed and motor sections are copied from
# params/phoenix_1a_static_fire.yaml (the PV-1 static fire, validated against HRPC Figs 8-9)
# and kept identical, except where a flight needs otherwise (marked "FLIGHT:"):
# - motor.default_ambient_pressure_pa is only used before the first /vehicle/environment
#   message; kept as in the static fire.
# - sim_clock: the static fire's stall_timeout_s (20 s); the run ends on LANDED instead.
#
# Airframe (HRPC section 1): ogive nose with aluminium tip, drogue and main parachute bays,
# flight-computer bay, four trapezoidal fins on the combustion chamber, a boat-tail and a
# tapered inter-stage; 4.55 m from nose tip to boat-tail, 95 kg fully fuelled. Not given,
# assumed (and why):
# - Body diameter 0.20 m: the 0.043 m^3 tank in the static fire's assumed 1.6 m internal
#   length needs a 0.185 m bore; 0.20 m outside with the composite skin.
# - Layout from the nose: ogive nose 0.80 m (4 calibers); recovery and avionics bays to
#   2.00 m; tank 2.00-3.60 m; feed inter-stage to 3.80 m; grain centre 4.05 m (0.4 m
#   grain); boat-tail 4.35-4.55 m down to 0.16 m (the motor casing around the 0.156 m
#   grain).
# - Fins (4, trapezoidal, on the chamber): root 0.30 m, tip 0.12 m, span 0.18 m, sweep
#   0.15 m, leading edge 4.05 m from the nose. Barrowman puts the CP about 1.5-2.5 calibers
#   behind the CG over the flight. The 0.5 deg fin cant (roll) is not modelled.
# - Mass: dry 67.8 kg = 95 kg - 20.8 kg N2O - 0.022 kg He - 6.38 kg of fuel (930 kg/m^3,
#   0.05/0.156 m, 0.4 m), so the lift-off mass is the paper's 95 kg. The oxidiser load is
#   the static fire's 20.8 kg (HRPC input i); the flight's own load is not given. Dry CG
#   2.75 m from the nose (heavy steel injector bulkhead, nozzle retainer and 12 kg tank aft
#   of the recovery bays); dry inertia from a slender-body estimate m L^2 / 12 x 0.8.
# - Drag: no table is published. Component build-up for this airframe: turbulent flat-plate
#   skin friction 0.455 / (log10 Re)^2.58 (Re over 4.55 m at 1.5 km, compressibility factor
#   (1 + 0.144 M^2)^-0.65) on 98 S_ref of wetted area, base drag (0.12 + 0.13 M^2) on the
#   boat-tail's 64 % base (power-on: less the 13 % nozzle exit), a transonic rise of 0.25 at
#   M 1.05 and 0.02 for the rail buttons. No multiplier (Stanford's beta = 2 was fitted to
#   their rocket; none is known for this one).
# - Launch: Overberg rail, 8 m of CG travel at 85 deg elevation toward the east (assumed: a
#   range launcher is not vertical); no wind.
# - Recovery: drogue at apogee, CdS 1.75 m^2 (about 25 m/s near the ground at 68.5 kg, a
#   1.5 m cross chute); main at 457.2 m (1500 ft, the FC default), CdS 22 m^2 (about 7 m/s,
#   a 6 m canopy at Cd 0.78). Sizes not given in the paper.
# - Sensors: the FC reads an IMU at 200 Hz (16 g), a barometer at 50 Hz and GPS at 5 Hz
#   (docs/design.md sensor models, their default noise).
/**:
  ros__parameters:
    # Bus period 20 ms (graph speed). The motor integrates the injector against its own
    # chamber pressure (issue 10), so the propulsion does not ring on the bus: against a
    # 1 ms bus the peak thrust moves +0.04 %, chamber pressure +0.04 %, impulse +0.08 %,
    # liquid depletion +0.20 % (read at the bus step) and apogee +0.21 %
    # (tests/validation/test_bus_step.py). Flight computer at 20 / 10 / 5 ms: APOGEE
    # +0.09 / +0.07 / +0.06 s after the true apogee (target 1 s), estimate 0.0004 % off
    # (target 2 %), main deployed 0.95 / 0.45 / 0.13 m below 457.2 m (target 40 m).
    step_s: 0.02
    seed: 0

sim_clock:
  ros__parameters:
    t_end_s: 900.0       # backstop; the run ends on the FC's LANDED event
    end_on_events: [LANDED]
    # Wall time a node may take for one step before the run halts as stalled. CoolProp (the
    # real-fluid tank) loads at start-up (tank_real.warm_up), so the default would do;
    # 20 s leaves room for a heavily loaded machine (as the static fires).
    stall_timeout_s: 20.0

vehicle:
  ros__parameters:
    mode: 6dof
    substep_s: 0.005
    burnout_thrust_fraction: 0.05
    rail:
      length_m: 8.0             # assumed (see header)
      elevation_deg: 85.0       # assumed
      azimuth_deg: 90.0         # toward the east (Overberg launches out to sea)
    gravity:
      model: inverse_square
    atmosphere:
      model: us76
      launch_altitude_m: 30.0   # Overberg Test Range launch site, near sea level (assumed)
    mass:
      dry_mass_kg: 67.8         # 95 - 20.8 - 0.022 - 6.38 (header)
      dry_cg_from_nose_m: 2.75  # assumed (header)
      dry_ixx_kg_m2: 0.35       # ~ 0.5 m r^2 x 0.5 (thin-walled shells)
      dry_iyy_kg_m2: 93.6       # 67.8 x 4.55^2 / 12 x 0.8
      dry_izz_kg_m2: 93.6
      body_length_m: 4.55       # HRPC section 1
      tank_top_from_nose_m: 2.0
      tank_inner_diameter_m: 0.185   # 0.043 m^3 over 1.6 m
      tank_length_m: 1.6        # as the static fire's tank_length_m
      grain_centre_from_nose_m: 4.05
      grain_outer_diameter_m: 0.156  # Table 2
      grain_length_m: 0.4            # Table 2
    aero:
      body_diameter_m: 0.20     # assumed (header)
      body_length_m: 4.55
      nose_length_m: 0.80
      nose_shape: ogive         # HRPC section 1
      fin_count: 4              # HRPC section 1
      fin_root_chord_m: 0.30
      fin_tip_chord_m: 0.12
      fin_span_m: 0.18
      fin_sweep_m: 0.15
      fin_leading_edge_from_nose_m: 4.05
      boattail_length_m: 0.20
      boattail_aft_diameter_m: 0.16
      mach: [0.0, 0.1, 0.3, 0.6, 0.8, 0.95, 1.05, 1.2, 1.5, 2.0]
      cd_power_off: [0.44, 0.40, 0.36, 0.35, 0.36, 0.46, 0.62, 0.54, 0.44, 0.34]  # build-up
      cd_power_on: [0.42, 0.39, 0.34, 0.33, 0.33, 0.43, 0.59, 0.52, 0.42, 0.32]   # (header)
      drag_multiplier: 1.0
    drogue:
      cd_s_m2: 1.75
      deploy_lag_s: 1.0         # ejection and line stretch (assumed)
      inflation_time_s: 0.5
    main:
      cd_s_m2: 22.0
      deploy_lag_s: 1.0
      inflation_time_s: 2.0
    imu:
      rate_hz: 200.0
    baro:
      rate_hz: 50.0
    gps:
      rate_hz: 5.0
      latitude_deg: -34.61      # Denel Overberg Test Range
      longitude_deg: 20.30
      ellipsoid_height_m: 30.0

oxidiser_feed:
  ros__parameters:
    mode: real                   # real (CoolProp) or ideal (HRPC eqs 1-11); validate runs both
    method: tank                 # self-pressurising blowdown (HRPC flow method 3)
    # The tank's RK4 substep. The motor integrates the injector against its chamber (the
    # stiff part); the tank only gives up what the motor drew, at a constant rate over the
    # step, and changes over seconds: one substep per bus step up to 20 ms (the 1/5/10/20 ms
    # buses agree within 0.2 %, tests/validation/test_bus_step.py).
    max_substep_s: 0.02
    # 20.8 kg N2O + 0.022 kg He reach 65 bar (Table 2 initial pressure) at the fill
    # temperature solved per tank model: 298.05 K (ideal) / 299.43 K (real).
    fill_pressure_pa: 6.5e+6
    tank_length_m: 1.6           # assumed internal length (only for liquid_column_length_m)
    tank:
      volume_m3: 0.043           # Table 2
      n2o_mass_kg: 20.8          # HRPC input i) (Table 2's 30 kg is the design capacity)
      helium_mass_kg: 0.022      # HRPC input ii)
      temperature_k: 298.0       # replaced by the fill temperature from fill_pressure_pa
      wall_mass_kg: 12.0         # assumed: a 0.043 m3, 65 bar aluminium 6082 tank (not given)
    injector:
      model: spi                 # HRPC eq. 2 (single-phase incompressible)
      orifice_count: 1           # assumed: one orifice (area matters, not the count, in SPI)
      orifice_diameter_m: 0.008  # replaced at t = 0 by injector_sizing
      discharge_coefficient: 0.6 # HRPC input v) (hot-fire value)
      feed_loss_pa: 1.0e+6       # HRPC input vi) (hot-fire value)
    injector_sizing:
      # The as-designed orifice (Cd 0.8, 6.5 bar loss, 1.5559 kg/s into 36.8 bar) in the
      # run's terms (Cd 0.6, 10 bar loss): 0.75 x 1.5559 kg/s into 33.3 bar. See the header.
      mass_flow_kg_s: 1.1669
      chamber_pressure_pa: 3.33e+6
    valve:
      opening_time_s: 0.15       # assumed: Stanford's pneumatic ball valve (models/valve.py)
      closing_time_s: 0.15
      initial_position: 0.0
    tank_pressure_sensor:
      rate_hz: 100.0             # assumed stand DAQ rate
      noise_std_pa: 5000.0       # assumed 0.1 % FS of a 50 bar transducer

motor:
  ros__parameters:
    mode: chamber
    grain:
      length_m: 0.4              # Table 2
      outer_diameter_m: 0.156    # Table 2
      port_diameter_m: 0.05      # Table 2, one port
      density_kg_m3: 930.0       # HRPC input iii)
      regression_a: 0.155e-3     # HRPC input iv), r in m/s, Gox in kg/(m2 s)
      regression_n: 0.5          # HRPC input iv)
      port_count: 1              # Table 2
    nozzle:
      throat_diameter_m: 0.0298  # Table 2
      expansion_ratio: 5.99      # Table 2
      divergence_factor: 0.985   # HRPC input viii), bell nozzle
      cf_model: cea
    chamber:
      free_volume_m3: 0.001      # assumed pre + post chamber: 2 x 26 mm of the 156 mm bore
      combustion_efficiency: 0.9 # HRPC input vii)
    thermo:
      source: cea
      propellant: n2o_paraffin   # 97 % paraffin wax + 3 % charcoal (Table 2)
      nozzle_flow: equilibrium   # HRPC input x)
    default_ambient_pressure_pa: 101320.0   # HRPC input ix), 1.0132 bar (no vehicle node)
    chamber_pressure_sensor:
      rate_hz: 100.0             # assumed stand DAQ rate
      noise_std_pa: 5000.0       # assumed

flight_computer:
  ros__parameters:
    # FLIGHT: mission.kind flight (default) instead of the static fire's static_fire; the
    # countdown, ignition and abort limits are the static fire's.
    countdown:
      manual: false
      arm_time_s: 1.0
      launch_time_s: 2.0         # igniter at 2.0 s
    ignition:
      valve_delay_s: 0.3         # Stanford Table 1: valve 0.3 s after the igniter
      igniter_on_s: 2.0
      timeout_s: 1.0
      chamber_pressure_threshold_pa: 5.0e+5
    aborts:
      chamber_pressure_limit_pa: 6.0e+6   # as the static fire
      tank_pressure_limit_pa: 8.0e+6      # as the static fire
    recovery:
      main_altitude_m: 457.2     # 1500 ft (assumed; the FC default)
