# sutton_booster_1d: the VT paper's Space-Shuttle-class LOX/HTPB hybrid booster (Sutton
# Example 16.4), flown in 1-DOF from its inputs (VT paper: "One Dimensional Hybrid Rocket
# Flight Simulation", AOE 4404 semester project, Virginia Tech, 2019; Appendix A "main
# HRFS.m" and Table 2.1). The paper's numerical results are withheld in our copy:
# tests/validation/test_sutton_booster.py reports ours.
#
# From the paper: launch altitude 1400 m (Spaceport America); constant oxidiser flow
# 3096.55536595829 kg/s; LOX load 3.7159e5 kg (120.0 s of flow); structural mass 5100 kg;
# HTPB density 913.436110336788 kg/m^3, r = a G^n with a = 3.045015375e-5, n = 0.680825577
# (SI); seven circular ports, L = 30.2371738789983 m, R0 = 0.363557686863076 m, web
# db0 = 0.271442313136924 m; throat 1.64750631789099 m^2, exit 12.7187487741184 m^2
# (expansion ratio 7.7200); combustion efficiency 0.95; c*/k over O/F 1.0..3.0 (Table 2.1,
# ft/s * 0.3048, cubic spline); CF with the ambient pressure (VT section 1.1); frontal area
# pi (160 in)^2 = 51.887 m^2, Cd 0.25; Anderson's layered standard atmosphere with
# g0 = 9.807 m/s^2 and RE = 6.356766e6 m (geopotential altitude).
#
# Our choices where the paper is silent or our model differs (all stated in the report):
# - Gravity: constant g0 = 9.807 m/s^2 (the paper passes g0 only to its atmosphere; the
#   1-D dynamics function is not printed).
# - Grain: the paper's model. Its seven circular ports (A_p = N pi R^2, A_b = 2 N pi R L,
#   R = R0 + db0 - db) need a layout in our grain model: 1 central + 6 on a pitch circle of
#   2.54 m (ports tangent at the burn-out radius R0 + db0 = 0.635 m) inside the smallest
#   outer diameter that keeps the web db0 to the outside, 3.81 m; the burning area, port
#   area and web are the paper's. The fuel mass is the paper's too: it flies a fuel-mass
#   state that starts at its appendix's mf0 = rhof Nt L pi ((db0 + R0)^2 - db0^2)
#   = 200 161.6 kg (grain.initial_fuel_mass_kg below) and falls by rhof A_b r_dot. That
#   expression is not the mass of a port geometry (the burnable web, rhof Nt L pi ((R0 +
#   db0)^2 - R0^2) = 164.6 t, is the same in both); the 3.81 m grain would hold 234.6 t
#   (params/sutton_booster_1d_geometric.yaml flies that). Lift-off mass 576.9 t, as the
#   paper's m0 = me + mo0 + mf0.
# - The oxidiser is fed by the feed node's "constant_mass_flow" method; its tank is an N2O
#   tank model holding the LOX load (only the mass bookkeeping matters in 1-DOF). It is
#   filled cold (190 K: liquid 1215 kg/m^3, close to LOX's 1141, vapour 4 kg/m^3) so that
#   almost nothing evaporates into the growing ullage (at 293 K 29 t of the load would
#   end up as vapour and the liquid phase would end 10 s early).
# - The flight computer runs an automatic countdown (igniter at 3 s, valve 0.3 s later);
#   the paper's t = 0 is our valve opening (reported times are shifted by it). Its filter
#   assumes the plant's constant gravity; its IMU is a high-g one (+-200 g: the booster
#   reaches 67 g at burnout, past a 16 g part's range). Its barometer saturates at
#   1000 Pa (31 km, the default part's range); above, the filter coasts on the
#   accelerometer alone.
/**:
  ros__parameters:
    step_s: 0.02
    seed: 0

sim_clock:
  ros__parameters:
    t_end_s: 1700.0
    end_on_events: [TOUCHDOWN]

vehicle:
  ros__parameters:
    mode: 1dof
    substep_s: 0.02
    burnout_thrust_fraction: 0.05
    rail:
      length_m: 0.0
      elevation_deg: 90.0
      azimuth_deg: 0.0
    gravity:
      model: constant
      g0_m_s2: 9.807
    atmosphere:
      model: anderson_vt
      launch_altitude_m: 1400.0
    mass:
      dry_mass_kg: 5100.0
      dry_cg_from_nose_m: 25.0
      dry_ixx_kg_m2: 4.2e+4
      dry_iyy_kg_m2: 1.1e+6
      dry_izz_kg_m2: 1.1e+6
      body_length_m: 50.0
      tank_top_from_nose_m: 4.0
      tank_inner_diameter_m: 8.0
      tank_length_m: 12.0
      grain_centre_from_nose_m: 31.2
      grain_outer_diameter_m: 3.81
      grain_length_m: 30.2371738789983
    aero:
      body_diameter_m: 8.128          # 2 x 160 in: reference area 51.887 m^2
      body_length_m: 50.0
      nose_length_m: 4.0
      nose_shape: ogive
      fin_count: 0
      mach: [0.0, 10.0]
      cd_power_off: [0.25, 0.25]
      cd_power_on: [0.25, 0.25]
    imu:
      rate_hz: 100.0
      accel_range_m_s2: 2000.0
    baro:
      rate_hz: 50.0
    gps:
      rate_hz: 5.0
      latitude_deg: 32.99
      longitude_deg: -106.97
      ellipsoid_height_m: 1400.0

oxidiser_feed:
  ros__parameters:
    method: constant_mass_flow
    mode: real
    tank:
      volume_m3: 307.0
      n2o_mass_kg: 371590.0
      temperature_k: 190.0
    tank_length_m: 12.0
    flow:
      mass_flow_kg_s: 3096.55536595829
    valve:
      opening_time_s: 0.0
      closing_time_s: 0.0
      initial_position: 0.0

motor:
  ros__parameters:
    mode: chamber
    max_substep_s: 0.005
    grain:
      length_m: 30.2371738789983
      outer_diameter_m: 3.81
      port_diameter_m: 0.727115373726152
      density_kg_m3: 913.436110336788
      regression_a: 3.045015375e-05
      regression_n: 0.680825577
      port_count: 7
      port_ring_diameter_m: 2.54
      central_port: true
      initial_fuel_mass_kg: 200161.61124911084   # VT Appendix A mf0 (header)
    nozzle:
      throat_diameter_m: 1.4483335921464462
      expansion_ratio: 7.72
      divergence_factor: 1.0
      cf_model: ideal
    chamber:
      combustion_efficiency: 0.95
    thermo:
      source: table
      table_of_ratio: [1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.4, 2.6, 2.8, 3.0]
      table_c_star_m_s: [1470.66, 1578.864, 1689.5064, 1757.7816, 1792.8336, 1801.9776,
                         1793.748, 1777.2888, 1758.0864, 1738.2744, 1718.7672]
      table_gamma: [1.308, 1.282, 1.239, 1.201, 1.171, 1.152, 1.143, 1.138, 1.135, 1.133,
                    1.132]

flight_computer:
  ros__parameters:
    countdown:
      manual: false
      arm_time_s: 1.0
      launch_time_s: 3.0
    aborts:
      chamber_pressure_limit_pa: 2.0e+7
      tank_pressure_limit_pa: 2.0e+7
      tilt_limit_rad: 3.0
    estimator:
      gravity_model: constant
      gravity_m_s2: 9.807
