# phoenix_1a_static_fire: UKZN Phoenix-1A's PV-1 flight motor on the test stand (no vehicle),
# HRPC paper (Genevieve, Pitot de la Beaujardiere, Brooks, "A Computational Tool for
# Predicting Hybrid Rocket Motor Performance", 2017) section 4, Table 2; targets in the
# project's validation cases (docs/validation.md). Hot-fire test (August 2013): peak thrust 3156.9 N
# at 2.2 s with 36.8 bar chamber pressure, steady about 10 s until the liquid N2O ran out.
#
# Sources: "HRPC" = the paper's list of model inputs i)-x) (section 4); "Table 2" = PV-1
# design specification; "assumed" = not in the paper, with the reason next to it.
#
# Injector design point (the paper gives no orifice area). HRPC section 4: the feed system
# was designed with a "designed/calculated" feed-line loss of 6.5 bar and the theoretical
# injector Cd 0.8; for the hot-fire comparison HRPC ran the same hardware with 10 bar and
# Cd 0.6 "to account for the higher pressure drop in the hot-fire test" (its inputs v, vi).
# So the orifice is sized AS DESIGNED and then run AS TESTED:
#   design: Cd 0.8, loss 6.5 bar, full tank 65 bar, design chamber pressure 36.8 bar (the
#   only PV-1 chamber pressure the paper gives), drop 65 - 6.5 - 36.8 = 21.7 bar, design
#   oxidiser flow mdot_d = Pc A_t / (eta c*) OF/(1+OF) = 36.8e5 x 6.9746e-4 / (0.9 x 1603.8)
#   x 7/8 = 1.5559 kg/s (c* 1603.8 m/s: CEA N2O/paraffin 30 bar O/F 7, REFERENCES.md; design
#   O/F 7 assumed near the c* peak at 6.5; eta 0.9 HRPC vii). Area A = mdot_d / (0.8 sqrt(2
#   rho 21.7 bar)).
#   run: Cd 0.6 and 10 bar (HRPC v, vi). injector_sizing always uses the run's Cd and loss,
#   so the same area is requested as 0.75 mdot_d = 1.1669 kg/s across the same 21.7 bar
#   drop, i.e. into 65 - 10 - 21.7 = 33.3 bar: A = 1.1669 / (0.6 sqrt(2 rho 21.7 bar)),
#   identical: one 6.60 mm (ideal) / 6.63 mm (real) orifice, 3.42e-5 / 3.45e-5 m2 (rho is
#   each tank model's fill liquid density, 743.4 / 730.5 kg/m3).
# Consequence, not a tuning: the as-tested feed delivers about 1.25 kg/s, so our chamber
# pressure is below the test's 36.8 bar, as HRPC's own prediction was (docs/validation.md).
#
# Time zero of the paper's curves is taken as the main-valve opening (FC event
# VALVE_OPENED); the validation runner shifts our times by it.

/**:
  ros__parameters:
    step_s: 0.005                # bus period (docs/design.md default)
    seed: 0

sim_clock:
  ros__parameters:
    t_end_s: 40.0                # backstop: countdown 2.3 s + about 15 s of burn + tail
    end_on_events: [STATIC_FIRE_COMPLETE]   # flight_computer, mission.kind static_fire
    # Wall time a node may take for one step before the run halts as stalled. CoolProp (the
    # real-fluid tank) now loads at start-up (tank_real.warm_up), so the default would do;
    # 20 s leaves room for a heavily loaded CI machine.
    stall_timeout_s: 20.0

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
    mission:
      kind: static_fire          # test stand: same countdown and ignition sequence
      static_fire_burn_s: 0.0    # 0: close the valve at burnout (chamber pressure fell)
      # Burnout at 10 % of the peak chamber pressure, so the vapour-phase tail after the
      # liquid runs out (the test's "sharp drop") is recorded before the valve closes.
      burnout_pressure_fraction: 0.1
      burnout_hold_s: 0.1
      min_burn_s: 0.5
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
      chamber_pressure_limit_pa: 6.0e+6   # assumed stand limit above the 36.8 bar test peak
      tank_pressure_limit_pa: 8.0e+6      # assumed, above the 65 bar fill
