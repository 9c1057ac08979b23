# FlightState: the flight computer's view of the flight, from its sensors only (never truth).
# Published by flight_computer on /fc/state every step; consumed by acs_controller (with
# attitude_source "estimate"), the MAVLink bridge and the recorder.
#
# Version 2 added body_rate_x/y/z_rad_s (the attitude controller needs the rates as well as
# the attitude); version 1 ended the attitude block at tilt_rad.
uint8 MESSAGE_VERSION=2
std_msgs/Header header
uint8 phase                         # [1] published flight phase
uint8 PAD=0
uint8 ARMED=1
uint8 IGNITION=2
uint8 POWERED=3
uint8 COAST=4
uint8 APOGEE=5
uint8 DROGUE=6
uint8 MAIN=7
uint8 LANDED=8
uint8 ABORT=9
uint8 track_phase                   # [1] nominal-sequence phase (phase constants); differs
                                    # from phase only after an abort in flight (recovery runs on)
bool armed                          # true from ARMED until disarm, landing or end of a static fire
string abort_reason                 # empty unless aborted
float64 flight_time_s               # [s] time since LAUNCH_DETECTED, 0 before
float64 altitude_m                  # [m] estimated height above the pad (baro + IMU Kalman)
float64 altitude_sigma_m            # [m] 1-sigma of altitude_m
float64 vertical_velocity_m_s       # [m/s] estimated, up positive
float64 vertical_acceleration_m_s2  # [m/s^2] measured vertical acceleration minus bias, up
float64 accel_bias_m_s2             # [m/s^2] estimated offset of the measured vertical accel.
float64 apogee_altitude_m           # [m] highest estimated altitude since liftoff (apogee)
float64 attitude_w                  # [1] attitude quaternion body FLU -> world ENU, scalar part
float64 attitude_x                  # [1] attitude quaternion, x
float64 attitude_y                  # [1] attitude quaternion, y
float64 attitude_z                  # [1] attitude quaternion, z (heading arbitrary: no compass)
float64 tilt_rad                    # [rad] angle between the nose (body +x) and world up
float64 body_rate_x_rad_s           # [rad/s] roll rate: last gyro sample minus its estimated bias, FLU
float64 body_rate_y_rad_s           # [rad/s] body rate about FLU y (gyro minus bias)
float64 body_rate_z_rad_s           # [rad/s] body rate about FLU z (gyro minus bias)
float64 chamber_pressure_pa         # [Pa] last chamber pressure reading
float64 tank_pressure_pa            # [Pa] last tank pressure reading
float64 valve_position              # [1] commanded main valve position, 0 closed .. 1 open
bool igniter_fire                   # true: igniter commanded on
bool drogue_deployed                # true once the drogue was commanded
bool main_deployed                  # true once the main was commanded
