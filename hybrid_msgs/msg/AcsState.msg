# AcsState: the attitude controller's internal state at one control tick (USU thesis ch. 3:
# phase-plane bang-bang law with a hysteresis band, eqs 3.5-3.11).
# Published by acs_controller on /acs/state once per control tick (its control_rate_hz),
# stamped at the tick; consumed by the recorder, the run report (phase plane) and the
# summary (attitude deviation, envelope held). Per-axis arrays have 3 entries: rotations
# about the body FLU x (roll), y and z axes (REP-103; the thesis' FRD pitch and yaw errors
# with the opposite sign). A disabled axis still reports its errors and lines.
uint8 MESSAGE_VERSION=1
std_msgs/Header header
uint8 attitude_source               # [1] where the attitude came from
uint8 SOURCE_NONE=0
uint8 SOURCE_TRUTH=1
uint8 SOURCE_ESTIMATE=2
int64 measurement_stamp_ns          # [ns] stamp of the attitude measurement used (0: none yet)
float64[] angle_error_rad           # [rad] body-axis angle error per axis (eq 3.5 or 3.6)
float64[] rate_error_rad_s          # [rad/s] body rate minus target rate per axis
float64[] upper_switching_rad_s     # [rad/s] rate on the upper switching line at the error (eq 3.10a)
float64[] lower_switching_rad_s     # [rad/s] rate on the lower switching line at the error (eq 3.10b)
float64[] envelope_rate_rad_s       # [rad/s] target envelope half-height per axis (eq 3.11)
float64[] envelope_angle_rad        # [rad] target envelope half-width per axis
float64 min_activation_time_s       # [s] shortest burn the controller commands (MTAT)
int8[] torque_direction             # [1] commanded torque sign per axis: -1, 0 (coast), +1
bool[] axis_enabled                 # true: the axis is controlled
bool[] thruster_on                  # true: thruster i commanded on (index as ThrusterCommand)
float64 target_bank_rad             # [rad] target bank about the nose (right side down +)
float64 target_elevation_rad        # [rad] target nose elevation above the horizon
float64 target_azimuth_rad          # [rad] target nose compass azimuth (0 north, pi/2 east)
