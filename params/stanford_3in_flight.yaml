# stanford_3in_flight: the Stanford 3-inch N2O / 40 % Al-paraffin sounding rocket (Mojave,
# November 2004) flown from the pad through drogue and main to landing, in 6-DOF.
# Source: the Stanford 3-inch rocket paper ("Stanford") and
# docs/validation.md. Reported flight: apogee 2871 m above ground (G-Wiz, barometric),
# 2723 m from integrated acceleration (Stanford section V). Target: within 15 % of 2871 m
# (tests/validation/test_flights.py). Result (batch, seed 0): 3032 m, +5.6 %.
#
# Given by the paper (each line below says where): wet 10.8 kg, dry 8.0 kg (Table 2); 3 in
# airframe, aluminium pressure vessels with 1/8 in walls (III.E); N2O at 72 % fill, 1.66 kg
# (Table 2); 13-hole injector, 0.067 in holes (III.B), Cd 0.42 (IV.A cold flow, 0.68 kg/s);
# grain initial port 35.2 mm, final port 67.85 mm, length 300.2 mm (III.B); 40 % Al
# paraffin at 1250 kg/m^3 (II.A); expansion ratio about 5.3 (III.B); impulse efficiency
# 0.77 (II.B, eq. 10); ignition sequence of Table 1 (matches at 0, valve at 0.3 s);
# ground 1190 m above sea level (V); drogue at apogee, main at 1500 ft above ground (III.D).
#
# Assumed (the paper does not give them), and why:
# - Tank volume: "72 % fill" read as the liquid volume fraction at a 293.15 K fill, the
#   rest saturated vapour: V = 1.66 kg / (0.72 * 785.1 + 0.28 * 158.0 kg/m^3) = 2.7235e-3
#   m^3 (CoolProp densities at 293.15 K, REFERENCES.md; the paper's 1222 kg/m^3 is not
#   saturated N2O at any launch temperature). Inner diameter 3 in - 2 * 1/8 in = 69.85 mm,
#   so an inner length of 0.711 m.
# - Fill temperature 293.15 K (Mojave, November; vapour pressure 50.5 bar). No helium.
# - Injector: Cd 0.42 with the SPI model (the paper's eq. 6 is SPI); the feed loss is 0
#   because eq. 12 measured Cd across the whole tank-to-chamber drop (valve included).
# - Throat: 21 mm diameter (not given), chosen so that the chamber pressure is 60-65 %
#   of the tank pressure at the start of the burn (the cold-flow 0.68 kg/s then needs an
#   injector drop of ~19 bar, eq. 6) - the usual hybrid design rule of a 20-40 % injector
#   drop.
# - Regression: a = 0.194e-3 (SI), n = 0.5: the paraffin/N2O 0.155 mm/s (eq. 1 text) raised
#   by the 25 % that Stanford's own aluminised-paraffin data gave (section I); the paper
#   saw a still faster burn but could not quantify it (IV.B).
# - Impulse efficiency 0.77 (eq. 10) split into a conical-nozzle divergence factor
#   (1 + cos 15 deg) / 2 = 0.983 and a combustion efficiency 0.77 / 0.983 = 0.783, so that
#   thrust = 0.77 * ideal thrust, as eq. 10.
# - Dry mass 8.15 kg: Table 2's wet mass 10.8 kg minus the 1.66 kg of N2O and our grain's
#   0.99 kg of fuel (1250 kg/m^3, 35.2/67.85 mm, 300.2 mm); the 0.15 kg of igniters and
#   liner that Table 2 books as consumed stays on board (lift-off mass exactly 10.8 kg).
# - Airframe (Stanford Fig. 10; lengths not given): 2.65 m overall (under the 40-caliber
#   limit of II.C), 0.33 m ogive nose, three trapezoidal fins (root 0.12, tip 0.05, span
#   0.06, sweep 0.07 m) at the aft end, sized so that Barrowman gives about 3-4.5 calibers,
#   the paper's "10 % static margin" of the 2.65 m length. Dry CG from the Table 2 mass
#   budget placed along that layout: 1.49 m from the nose.
# - Drag: Fig. 2 is a plot only. The table below is a component build-up for this airframe
#   (not Aerolab): turbulent flat-plate skin friction 0.455 / (log10 Re)^2.58 (Re over the
#   2.65 m length at 1.5 km, compressibility factor (1 + 0.144 M^2)^-0.65) on the body and
#   fin wetted areas (143 S_ref), base drag 0.12 + 0.13 M^2 power-off and 60 % of it
#   power-on (the 48 mm nozzle exit covers 40 % of the base), a transonic wave-drag rise of
#   0.25 at M 1.05, and 0.03 for the external ball-valve protuberance (III.A.2). Its shape is
#   Fig. 2's (low-Mach skin-friction peak, transonic peak, power-off above power-on).
#   drag_multiplier beta = 2 is the paper's eq. 14 factor, "roughly equal to 2", fitted to
#   this flight's acceleration record (section V); without it the apogee is ~3990 m (+39 %),
#   the paper's own "substantially over-predicted" apogee (II.C).
# - Launch stand: vertical (the 1-DOF design assumption of II.C), guide wheels 3 ft apart in
#   three sets (III.A.1): 1.8 m of guided travel. No wind (not reported).
# - Parachutes (III.D): 48 in circular drogue, Cd 0.75 -> CdS = 0.75 pi (0.6096 m)^2 =
#   0.876 m^2 (about 13 m/s at 8.45 kg); 86 in main, Cd 0.8 -> CdS = 0.8 pi (1.0922 m)^2 =
#   3.0 m^2 (about 7 m/s; the paper's "roughly 5 m/s" would need Cd 1.5). In the real flight
#   the main did not open (packing error); this scenario flies the nominal sequence.
/**:
  ros__parameters:
    # Bus period 20 ms (graph speed), as params/phoenix_1a_flight.yaml: the motor
    # integrates the injector against its own chamber pressure, so the bus does not
    # enter the propulsion. Apogee 2930.9 / 2928.9 / 2926.5 m at 20 / 10 / 5 ms (0.15 %);
    # flight computer APOGEE +0.09 / +0.07 / +0.06 s after the true apogee (target 1 s),
    # estimate 0.003 % off (target 2 %), main deployed 0.46 / 0.23 / 0.10 m below 457.2 m
    # (target 40 m).
    step_s: 0.02
    seed: 0

sim_clock:
  ros__parameters:
    t_end_s: 600.0        # backstop; the run ends on the FC's LANDED event
    end_on_events: [LANDED]
    # Wall time a node may take for one step before the run halts as stalled. CoolProp (the
    # real-fluid tank) loads at start-up (tank_real.warm_up), so the default would do;
    # 20 s leaves room for a heavily loaded machine (as the static fires).
    stall_timeout_s: 20.0

vehicle:
  ros__parameters:
    mode: 6dof
    substep_s: 0.005      # RK4 substep inside the bus step
    burnout_thrust_fraction: 0.05
    rail:
      length_m: 1.8       # three guide-wheel sets about 3 ft apart (III.A.1)
      elevation_deg: 90.0 # vertical launch stand (assumed, II.C "flight path was vertical")
      azimuth_deg: 0.0
    gravity:
      model: inverse_square
    atmosphere:
      model: us76
      launch_altitude_m: 1190.0   # Mojave test range ground level (section V)
    mass:
      dry_mass_kg: 8.15           # see header: 10.8 - 1.66 N2O - 0.99 fuel
      dry_cg_from_nose_m: 1.49    # Table 2 masses placed along the assumed layout
      dry_ixx_kg_m2: 0.008        # ~ m r^2 / 2 with r = 35 mm (thin-walled tubes)
      dry_iyy_kg_m2: 3.5          # ~ m (0.65 m)^2: radius of gyration of the Table 2 layout
      dry_izz_kg_m2: 3.5
      body_length_m: 2.65         # assumed overall length
      tank_top_from_nose_m: 1.24  # after nose (0.33 m) and 36 in phenolic tube (Table 2)
      tank_inner_diameter_m: 0.06985   # 3 in minus two 1/8 in walls (III.E)
      tank_length_m: 0.711        # 2.7235e-3 m^3 / (pi 0.06985^2 / 4)
      grain_centre_from_nose_m: 2.32
      grain_outer_diameter_m: 0.06785  # = final port diameter (III.B)
      grain_length_m: 0.3002
    aero:
      body_diameter_m: 0.0762     # 3 in
      body_length_m: 2.65
      nose_length_m: 0.33
      nose_shape: ogive
      fin_count: 3                # carbon-fibre 3-fin can (III.E)
      fin_root_chord_m: 0.12
      fin_tip_chord_m: 0.05
      fin_span_m: 0.06
      fin_sweep_m: 0.07
      fin_leading_edge_from_nose_m: 2.53
      mach: [0.0, 0.1, 0.3, 0.6, 0.8, 0.95, 1.05, 1.2, 1.5, 2.0]
      cd_power_off: [0.69, 0.63, 0.56, 0.55, 0.56, 0.67, 0.82, 0.73, 0.61, 0.48]  # build-up
      cd_power_on: [0.64, 0.58, 0.51, 0.48, 0.48, 0.58, 0.73, 0.65, 0.54, 0.43]   # (header)
      drag_multiplier: 2.0        # beta of Stanford eq. 14, "roughly equal to 2"
    drogue:
      cd_s_m2: 0.876              # 48 in circular, Cd 0.75
      deploy_lag_s: 1.0           # CO2 ejection and line stretch (assumed)
      inflation_time_s: 0.5
    main:
      cd_s_m2: 3.0                # 86 in, Cd 0.8
      deploy_lag_s: 1.0           # tether cutter releases the bag (assumed)
      inflation_time_s: 1.0
    imu:
      rate_hz: 200.0
      accel_range_m_s2: 500.0     # a 50 g accelerometer: the boost peaks near 20 g
    baro:
      rate_hz: 50.0
    gps:
      rate_hz: 5.0
      latitude_deg: 35.05         # Mojave (the paper names only the desert)
      longitude_deg: -117.82
      ellipsoid_height_m: 1190.0

oxidiser_feed:
  ros__parameters:
    method: tank
    mode: real                    # CoolProp equilibrium tank
    max_substep_s: 0.02           # the tank's RK4 substep: the motor integrates the
                                  # injector against its chamber, the tank only gives up
                                  # what the motor drew (see phoenix_1a_flight.yaml)
    tank:
      volume_m3: 2.7235e-3        # 72 % liquid fill at 293.15 K (see header)
      n2o_mass_kg: 1.66           # Table 2
      helium_mass_kg: 0.0         # self-pressurised, no supercharge
      temperature_k: 293.15       # assumed fill temperature
      wall_mass_kg: 0.0
    tank_length_m: 0.711
    injector:
      model: spi                  # Stanford eq. 6
      orifice_count: 13           # III.B
      orifice_diameter_m: 1.7018e-3   # 0.067 in
      discharge_coefficient: 0.42 # IV.A cold flow
      feed_loss_pa: 0.0           # Cd measured across the whole drop (eq. 12)
    valve:
      opening_time_s: 0.15        # the actuator's 90 deg turn "within 0.15 seconds" (III.A.2)
      closing_time_s: 0.15
      initial_position: 0.0

motor:
  ros__parameters:
    mode: chamber
    grain:
      length_m: 0.3002            # III.B
      outer_diameter_m: 0.06785   # burn-out at the final port diameter (III.B)
      port_diameter_m: 0.0352     # III.B
      density_kg_m3: 1250.0       # II.A
      regression_a: 1.94e-4       # 0.155e-3 x 1.25 (section I)
      regression_n: 0.5
    nozzle:
      throat_diameter_m: 0.021    # assumed (see header)
      expansion_ratio: 5.3        # III.B
      divergence_factor: 0.983    # conical, 15 deg half angle assumed
      cf_model: cea
    chamber:
      combustion_efficiency: 0.783   # 0.77 / 0.983 (eq. 10 impulse efficiency)
      free_volume_m3: 1.5e-4      # pre-combustion chamber and nozzle entry (assumed)
    thermo:
      source: cea
      propellant: n2o_al_paraffin
      nozzle_flow: equilibrium    # eqs. 8-9 assume frozen flow, but CEA does not converge
                                  # frozen with condensed Al2O3 (thermochem.py)
    chamber_pressure_sensor:
      rate_hz: 100.0

flight_computer:
  ros__parameters:
    countdown:
      manual: false
      arm_time_s: 1.0
      launch_time_s: 3.0
    ignition:
      valve_delay_s: 0.3          # Table 1: valve actuation 0.3 s after the matches
    recovery:
      main_altitude_m: 457.2      # 1500 ft above ground (III.D)
