# ValveCommand: main oxidiser valve set-point.
# Published by the flight computer on /fc/valve_cmd when the set-point changes;
# consumed by oxidiser_feed, which moves the valve at its finite opening/closing rate.
std_msgs/Header header
float64 position            # [1] 0 closed .. 1 fully open
