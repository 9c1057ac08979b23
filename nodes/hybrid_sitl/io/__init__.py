"""Input/output of the simulator: rosbag2 bags (:mod:`hybrid_sitl.io.bags`), CDR
(:mod:`hybrid_sitl.io.cdr`), CSV export, run reports and validation plots (matplotlib
lives only here).

ROS-free: nothing here imports rclpy or a message package.
"""

from hybrid_sitl.io.bags import (
    BagError,
    BagInfo,
    BagWriter,
    QosProfile,
    RawRecord,
    TopicInfo,
    bag_info,
    finalise_on_signals,
    format_info,
    read_bag,
    read_raw,
    recover,
    verify,
)

__all__ = ["BagError", "BagInfo", "BagWriter", "QosProfile", "RawRecord", "TopicInfo",
           "bag_info", "finalise_on_signals", "format_info", "read_bag", "read_raw",
           "recover", "verify"]
