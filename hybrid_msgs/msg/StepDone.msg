# StepDone: a lockstep participant has published all its outputs for this step.
# Published by every lockstep participant (our plant and controller nodes, the recorder and
# any user node started with --participant) on /sim/step_done after each /clock tick;
# consumed by sim_clock, which publishes the next tick only when all have reported.
std_msgs/Header header      # stamp = the step's sim time
string node                 # fully qualified node name
uint64 step                 # [1] step index, 0 at t = 0
