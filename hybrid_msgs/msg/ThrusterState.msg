# ThrusterState: output of each ACS thruster (USU burn profile, eqs 4.1-4.15).
# Published by motor on /acs/thruster_state every step (empty arrays when no thrusters are
# configured); consumed by vehicle (forces and moments, propellant use) and the bridge.
# Thruster positions and directions are vehicle parameters; index i matches ThrusterCommand.
std_msgs/Header header
bool[] on                           # true: thruster i commanded on
float64[] thrust_n                  # [N] thrust of thruster i along its axis
float64[] chamber_pressure_pa       # [Pa] chamber pressure of thruster i
float64[] mass_flow_kg_s            # [kg/s] propellant flow of thruster i
