# FlightEvent: something happened once.
# Published by the flight computer on /fc/events (what the avionics detected or did) and by
# the vehicle on /sim/events (truth, from the simulated state); consumed by sim_clock (end
# conditions), the MAVLink bridge and the recorder.
#
# Names on /fc/events (a third-party flight computer publishes the same names):
#   ARMED                arm accepted (countdown or /fc/arm), on the pad
#   DISARMED             /fc/disarm accepted
#   LAUNCH_COMMANDED     ignition sequence started (countdown or /fc/launch)
#   IGNITER_FIRED        igniter commanded on
#   VALVE_OPENED         main valve commanded open
#   VALVE_CLOSED         main valve commanded closed (abort, burn end, landed)
#   IGNITION             chamber pressure held above the ignition threshold (grain lit)
#   LAUNCH_DETECTED      lift-off: axial specific force held above a threshold, or the
#                        estimated altitude above one
#   BURNOUT              the end of the burn as the sensors show it: chamber pressure below
#                        a fraction of its peak, or a low axial specific force, or inferred
#                        at apogee (detail says which); with N2O the end of the liquid
#                        phase: the vapour burns on, so it is NOT the end of thrust (the
#                        vehicle's BURNOUT)
#   APOGEE               estimated vertical velocity held at or below zero
#   DROGUE_DEPLOYED      drogue commanded (at apogee plus its delay)
#   MAIN_DEPLOYED        main commanded (estimated altitude below its height, descending)
#   LANDED               at rest: specific force of 1 g and a flat barometric altitude
#   ABORT                aborted; detail is the reason (FlightState.abort_reason)
#   COUNTDOWN_HOLD       a countdown step (arm or launch) was refused; detail says why
#   STATIC_FIRE_COMPLETE test stand: valve closed at the end of the burn, disarmed
# Their detail: what was detected, in words, then the figures it was detected with as
# key=value pairs (SI, the unit in the key: altitude_m=1834.3 chamber_pressure_pa=4.2e+05).
#
# Names on /sim/events (truth; detail only key=value pairs: t_s, the exact time inside the
# integration substep, altitude_m of the CG above the pad, speed_m_s, and for TOUCHDOWN
# east_m, north_m, distance_m):
#   RAIL_EXIT            the vehicle left the launch rail
#   BURNOUT              main-motor thrust fell to burnout_thrust_fraction of its peak
#   APOGEE               the vertical velocity of the CG crossed zero
#   DROGUE_DEPLOYED      the drogue deployed on its command
#   MAIN_DEPLOYED        the main deployed on its command
#   TOUCHDOWN            the CG came back to the pad's height after lift-off
std_msgs/Header header
string name                 # one of the names above (upper case)
string detail               # for people, then key=value figures for programs
