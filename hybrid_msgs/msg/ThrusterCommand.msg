# ThrusterCommand: on/off command of each ACS thruster.
# Published by acs_controller on /acs/thruster_cmd when a command changes; consumed by motor
# (thruster bank). The array length equals the configured thruster count (motor acs.count).
std_msgs/Header header
bool[] on                           # true: thruster i fires
