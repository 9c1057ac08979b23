# usu_acs_case1: the USU upper stage under its hybrid ACS at the nominal thrust (30.12 N) and
# the nominal post-burn decay of Table 4.1, the thesis' case 1: S. R. Bennett, "Control and
# Stability of Upper Stage Launch Vehicle with Hybrid Arc-Ignition Attitude Control System",
# MSc thesis, Utah State University, 2019
# (the USU ACS thesis), section 6.1.
# Targets (docs/validation.md): does not stabilise (not within the +/-3 deg envelope
# over its last 20 s), largest elevation/azimuth deviation within a factor 1.5 of the
# reported 82 deg (minimum impulse bit reported: 39 N s, section 6.1.1).
#
# The same stage, thrusters, controller and slosh in all five USU files; what differs is
# marked "CASE:". Sources: "Table 2.1" (vehicle), "Table 4.1/4.2" (thruster), "Table 6.1"
# (tank), "6.x" (thesis section), "assumed" (not in the thesis, the reason given).
#
# Frames. The thesis' body frame is x forward, y right, z down, origin at the main nozzle
# throat; ours is FLU (x out of the nose, y left, z up) with positions from the nose tip, the
# nose L = 197.36 cm forward of the throat (Table 2.1 length; assumed: the nozzle's exit cone
# aft of the throat is not counted). A thesis position (x, y, z) is ours at
# (1.9736 - x, -y, -z) m; only positions relative to the CG matter.
# Stage: held at 450 km in free fall (2.0: "inserted into a 450-km orbit"), vacuum, no
# gravity torque: the 3-DOF attitude mode with the CG frozen and zero gravity.
# Initial state (6.0, eq. 6.1): zero Euler angles, pitch and yaw rates 5 deg/s. The thesis'
# inertial x axis is ours toward the east (azimuth 90 deg, level, no bank): the stage's
# attitude quaternion is then the identity (any heading would do; east keeps the flight
# computer's levelled attitude equal to the truth in the estimate variant of acs-study).
# Mass properties: Table 2.1's GLOM values, held for the run (assumed: eqs 2.1-2.2 move the
# CG toward the dry CG during burns; the thrusters burn at most a few grams here).
# Controller (ch. 3, 6.0): envelope +/-3 deg, tau 2.5 s (the thesis prints "2.5 sec^-1"; as a
# slope of -2.5 1/s this case would start inside the band, where 6.4 says it starts outside:
# models/phase_plane.py), minimum thruster activation time 1 s (the 1 s burns of the vacuum
# tests, 6.1.1/4.5, the thesis' MTAT: its J = F t_min of eq. 6.4 are 1.0-1.04 F for cases
# 2-5), control at 200 Hz on a 5 ms bus (6.1), pitch and yaw only (ch. 3: "control about
# the roll axis is not considered").

/**:
  ros__parameters:
    step_s: 0.005                # CASE: 200 Hz (6.1: "200 frames per second")
    seed: 0                      # per-burn thruster variability (4.4) draws from it

sim_clock:
  ros__parameters:
    t_end_s: 60.0                # 6.1: "simulated for 60 seconds" (no event ends the run)

motor:
  ros__parameters:
    # The main engine does not fire (ch. 6 is attitude only): a zero-thrust curve; the
    # motor node runs for its ACS thruster bank. Path relative to the repository root.
    mode: thrust_curve
    thrust_curve:
      file: data/usu_main_engine_off.eng
    default_ambient_pressure_pa: 0.0001   # vacuum until the first /vehicle/environment
    acs:
      count: 6                   # 2.2: six GOX-ABS thrusters, a +/- pair per axis
      thruster:
        steady_chamber_pressure_pa: 1300470.0                # Table 4.2
        steady_chamber_pressure_uncertainty_pa: 29090.0      # Table 4.2, drawn per burn (4.4)
        chamber_temperature_k: 3224.10                       # Table 4.2
        gas_constant_j_kg_k: 333.40                          # Table 4.2
        gamma: 1.13                                          # Table 4.2
        throat_diameter_m: 0.0042                            # Table 4.2
        expansion_ratio: 9.44                                # Table 4.2
        exit_half_angle_deg: 8.50                            # Table 4.2
        damping_ratio: 1.7025                                 # CASE: Table 4.1 mean
        damping_ratio_uncertainty: 0.1382                    # Table 4.1, drawn per burn
        natural_frequency_rad_s: 31.12                       # CASE: Table 4.1 mean
        natural_frequency_uncertainty_rad_s: 0.858           # Table 4.1, drawn per burn
        # CASE: 30.12 N (6.1.1, the nominal thrust): our eq. 4.13 gives 31.891 N in vacuum at
        # P0ss, so 30.12 / 31.891.
        thrust_scale: 0.944469

vehicle:
  ros__parameters:
    mode: 3dof_attitude          # 2.0: "3-DOF attitude simulation"
    substep_s: 0.005             # RK4 step (2.5) = the bus step
    initial_omega_flu_rad_s: [0.0, -0.0872664626, -0.0872664626]  # eq. 6.1: q = r = 5 deg/s
    #                              (FRD pitch and yaw rates; FLU y and z are their negatives)
    attitude_only:
      altitude_m: 450000.0       # 2.0: 450 km orbit (our atmosphere: vacuum there)
      elevation_deg: 0.0         # eq. 6.1: zero Euler angles (inertial x toward the east)
      azimuth_deg: 90.0
      bank_deg: 0.0
    gravity:
      g0_m_s2: 0.0               # free fall in orbit: no support force, no gravity torque
    mass:
      dry_mass_kg: 74.61         # Table 2.1 GLOM (held, see header)
      dry_cg_from_nose_m: 1.3001 # Table 2.1 GLOM CG x 67.35 cm from the throat; its y 0.079
      #                            and z 0.045 cm are not modelled (the CG is on our axis)
      dry_ixx_kg_m2: 0.785       # Table 2.1 GLOM inertia
      dry_iyy_kg_m2: 14.787
      dry_izz_kg_m2: 14.794
      dry_ixy_kg_m2: -0.048      # Table 2.1 Ixy 0.048, Ixz 0.013, Iyz -0.002 read as tensor
      dry_ixz_kg_m2: -0.013      # entries in x-fwd/y-right/z-down; FLU flips y and z, so xy
      dry_iyz_kg_m2: -0.002      # and xz change sign, yz does not (assumed convention)
      body_length_m: 1.9736      # Table 2.1 L 197.36 cm
      tank_top_from_nose_m: 0.9221     # Table 2.1 liquid tank: CG 72.64 cm, L 65.02 cm
      tank_inner_diameter_m: 0.3048    # Table 2.1 tank D 30.48 cm
      tank_length_m: 0.6502
      grain_centre_from_nose_m: 1.85   # placeholder (assumed): no main-engine grain here,
      grain_outer_diameter_m: 0.10     # the motor reports none, so these carry no mass
      grain_length_m: 0.20
    slosh:                       # ch. 5 with Table 6.1: the liquid tank's fuel
      fluid_mass_kg: 43.73       # Table 6.1
      # Table 6.1 prints 47.53 kg/m3: 43.73 kg of it would need 0.92 m3, 19 times the
      # 0.0474 m3 tank of Table 2.1. Read as 947.53 kg/m3 (a lost leading digit, assumed):
      # the fuel then stands 0.6325 m high in the 0.6502 m tank (h/R = 4.15).
      fluid_density_kg_m3: 947.53
      tank_radius_m: 0.1524      # Table 2.1 tank D / 2
      tank_length_m: 0.6502      # Table 2.1 tank L
      fluid_cg_from_nose_m: 1.2561   # settled aft: tank bottom 1.5723 m - h/2 (assumed)
      damping_ratio: 0.7         # Table 6.1
      modes: 10                  # Table 6.1
      # The g of eqs 5.5 and 5.10 is not given for the orbit; 1 g assumed (the thesis'
      # equations are written for a settled fluid).
      longitudinal_acceleration_m_s2: 9.80665
    thrusters:
      # 0/1: pitch +/- (FLU y torque), 2/3: yaw +/- (FLU z), 4/5: roll +/- (FLU x).
      # Table 2.1: pitch at (40.1, 0, 15.24) cm pointing +/-z, yaw at (40.1, 15.24, 0) cm
      # pointing +/-y, roll at (72.6, 15.24, 0) cm pointing +/-z (thesis frame, from the
      # throat); 27.25 cm aft of the CG for pitch and yaw, 15.24 cm off the axis for roll.
      position_from_nose_m: [1.5726, 1.5726, 1.5726, 1.5726, 1.2476, 1.2476]
      position_y_m: [0.0, 0.0, -0.1524, -0.1524, -0.1524, -0.1524]
      position_z_m: [-0.1524, -0.1524, 0.0, 0.0, 0.0, 0.0]
      direction_x: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      direction_y: [0.0, 0.0, -1.0, 1.0, 0.0, 0.0]
      direction_z: [1.0, -1.0, 0.0, 0.0, -1.0, 1.0]

acs_controller:
  ros__parameters:
    thruster_count: 6            # = motor acs.count = the vehicle's layout
    attitude_source: truth       # ch. 2-3: the controller reads the simulated state
    error_model: euler           # eq. 3.5 (small_angle: eq. 3.6)
    control_rate_hz: 200.0       # CASE: 6.1 (200 Hz)
    time_constant_s: 2.5         # 6.0 (see header)
    angle_limit_deg: 3.0         # 6.0: "envelope width was set to +/- 3 degrees"
    min_activation_time_s: 1.0   # MTAT (see header)
    target:                      # eq. 6.1: hold the initial (zero) attitude
      elevation_deg: 0.0
      azimuth_deg: 90.0
      bank_deg: 0.0
    # Eq. 3.11 torque N: one thruster's thrust times its arm (27.25 cm pitch and yaw,
    # 15.24 cm roll); inertia: Table 2.1.
    pitch:
      positive_thruster: 0
      negative_thruster: 1
      torque_nm: 8.2077              # CASE: 30.12 N x 0.2725 m
      inertia_kg_m2: 14.787
    yaw:
      positive_thruster: 2
      negative_thruster: 3
      torque_nm: 8.2077              # CASE: 30.12 N x 0.2725 m
      inertia_kg_m2: 14.794
    roll:
      enabled: false             # ch. 3: not controlled
      positive_thruster: 4
      negative_thruster: 5
      torque_nm: 4.5903              # CASE: 30.12 N x 0.1524 m
      inertia_kg_m2: 0.785
