# StepDone: a lockstep participant has published all its outputs for this step.
# Published by every lockstep participant (our plant and controller nodes, the recorder and
# any user node started with --participant) on /sim/step_done after each /clock tick;
# consumed by sim_clock, which publishes the next tick only when all have reported, and by
# every consumer of the participant's sporadic topics, which waits for the counted messages.
#
# Version 2 added `topics` and `counts` (version 1: header, node, step). A participant that
# lists a topic here has its messages of the step waited for by every consumer, so it needs
# no acknowledgement wait of its own; leaving both empty is allowed (version-1 behaviour):
# then the participant must have waited for its readers' acknowledgements before sending
# StepDone, or a consumer may take a message one step late (reported as a late message).
uint8 MESSAGE_VERSION=2
std_msgs/Header header      # stamp = the step's sim time
string node                 # fully qualified node name
uint64 step                 # [1] step index, 0 at t = 0
string[] topics             # topics this participant published on during this step
uint32[] counts             # [1] messages published on each of `topics` this step
