# FlightEvent: something happened once.
# Published by the flight computer on /fc/events (what the avionics detected) and by plant
# nodes on /sim/events (truth: RAIL_EXIT, TOUCHDOWN, ...); consumed by sim_clock (end
# conditions), the MAVLink bridge and the recorder.
std_msgs/Header header
string name                 # LAUNCH_DETECTED, BURNOUT, APOGEE, DROGUE_DEPLOYED, MAIN_DEPLOYED,
                            # LANDED, ABORT, IGNITION, ... (upper case)
string detail               # free text for people
