# ssrp_phase2_static_fire: the Stanford Sounding Rocket Programme phase-2 motor as HRPC
# modelled it (HRPC paper, Genevieve et al., "A Computational Tool for Predicting Hybrid
# Rocket Motor Performance", 2017: section 3.3, Table 1 and assumptions 1-5), on a test
# stand (no vehicle).
# Targets (docs/validation.md): peak thrust 4500-6500 N (reported: above 5000 N, HRPC higher
# than Karabeyoglu's 5000 N); liquid phase ends 10-15 s (Karabeyoglu 11.2 s, HRPC 13.8 s).
#
# Sources: "Table 1" / "A1".."A5" = HRPC section 3.3's table and numbered assumptions;
# "assumed" = not in the paper, reason given. The paper's reference [20] (Karabeyoglu et
# al.) holds the load and tank, which our copy does not: the feed engineer's assumption is
# kept (20 kg N2O at 293.15 K, no helium, 10 % ullage, tests/validation/test_feed_blowdown).
# The injector is fully given (A5), so nothing is sized here: at 293.15 K the tank is at
# 50.5 bar and the 15 x 2 mm, Cd 0.8 injector passes 1.60 kg/s into the design 31 bar
# (drop 50.5 - 8 - 31 = 11.5 bar), a check of A5's design point, not an input.
#
# Time zero of the paper's curves is taken as the main-valve opening (FC event
# VALVE_OPENED); the validation runner shifts our times by it.

/**:
  ros__parameters:
    step_s: 0.005                # bus period (docs/design.md default)
    seed: 0

sim_clock:
  ros__parameters:
    t_end_s: 45.0                # backstop: countdown 2.3 s + about 15 s of burn + tail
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
    fill_pressure_pa: 0.0        # 0: use tank.temperature_k (no helium to set a pressure)
    tank_length_m: 1.2           # assumed internal length (only for liquid_column_length_m)
    tank:
      volume_m3: 0.0283          # assumed: 20 kg of liquid at 293.15 K + 10 % ullage
      n2o_mass_kg: 20.0          # assumed (not in our copy of [20])
      helium_mass_kg: 0.0        # assumed: no supercharge (none mentioned in section 3.3)
      temperature_k: 293.15      # assumed room-temperature fill (50.5 bar)
      wall_mass_kg: 0.0          # assumed: no wall heat capacity (not given)
    injector:
      model: spi                 # HRPC eq. 2, as HRPC ran it
      orifice_count: 15          # A5
      orifice_diameter_m: 0.002  # A5
      discharge_coefficient: 0.8 # A5
      feed_loss_pa: 8.0e+5       # A5
    injector_sizing:
      mass_flow_kg_s: 0.0        # 0: no sizing, the injector above is the real one
      chamber_pressure_pa: 0.0
    valve:
      opening_time_s: 0.15       # assumed: Stanford's pneumatic ball valve (models/valve.py)
      closing_time_s: 0.15
      initial_position: 0.0
    tank_pressure_sensor:
      rate_hz: 100.0             # assumed stand DAQ rate
      noise_std_pa: 5000.0       # assumed

motor:
  ros__parameters:
    mode: chamber
    grain:
      length_m: 0.385            # Table 1
      outer_diameter_m: 0.151    # Table 1
      port_diameter_m: 0.069     # Table 1, one port (cylindrical, as HRPC modelled it)
      # Assumed: 40 % aluminised paraffin at 1250 kg/m3, the density the Stanford paper
      # gives for the same fuel (docs/validation.md stanford_3in_flight); HRPC does not give it.
      density_kg_m3: 1250.0
      regression_a: 0.1705e-3    # A1: paraffin/N2O 0.155e-3 raised 10 % for aluminium
      regression_n: 0.5          # A1
      port_count: 1
    nozzle:
      throat_diameter_m: 0.0375  # Table 1
      # Assumed: not in our copy. 5.3 is the optimum expansion from the 31 bar design
      # chamber pressure (A5) to sea level (A2) at k = 1.15 (area-Mach relation:
      # pc/pa = 30.6 -> Me 2.74 -> eps 5.31), and also the Stanford 3-inch N2O/40 %
      # Al-paraffin motor's ratio (Stanford paper: "approximately 5.3").
      expansion_ratio: 5.3
      divergence_factor: 0.985   # A4, bell nozzle
      cf_model: cea
    chamber:
      free_volume_m3: 0.001      # assumed pre + post chamber (same as PV-1, similar bore)
      combustion_efficiency: 0.95   # A3
    thermo:
      source: cea
      propellant: n2o_al_paraffin   # 60 % paraffin + 40 % aluminium (Table 1 caption, A1)
      nozzle_flow: equilibrium
    default_ambient_pressure_pa: 101325.0   # A2: fixed sea-level ambient (no vehicle node)
    chamber_pressure_sensor:
      rate_hz: 100.0             # assumed stand DAQ rate
      noise_std_pa: 5000.0       # assumed

flight_computer:
  ros__parameters:
    mission:
      kind: static_fire          # test stand: same countdown and ignition sequence
      static_fire_burn_s: 0.0    # 0: close the valve at burnout (chamber pressure fell)
      # Burnout at 10 % of the peak chamber pressure, so the vapour-phase tail after the
      # liquid runs out is recorded before the valve closes.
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
      chamber_pressure_limit_pa: 6.0e+6   # assumed stand limit, above the 31 bar design
      tank_pressure_limit_pa: 8.0e+6      # assumed, above the 50.5 bar fill
