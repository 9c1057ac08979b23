# IgniterCommand: igniter power.
# Published by the flight computer on /fc/igniter_cmd when it changes; consumed by motor.
std_msgs/Header header
bool fire                   # true: igniter energised
