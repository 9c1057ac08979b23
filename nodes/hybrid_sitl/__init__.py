"""hybrid-sitl: software-in-the-loop simulator for hybrid rockets on a ROS 2 node graph."""

__version__ = "0.1.0"
