"""Input/output of the simulator: rosbag2 bags (rosbags + mcap), message definitions, CDR.

ROS-free: nothing here imports rclpy or a message package.
"""

from hybrid_sitl.io.bag_recover import (
    RecoverReport,
    VerifyReport,
    format_recover_report,
    recover,
    verify,
)
from hybrid_sitl.io.bags import (
    BagError,
    BagInfo,
    BagWriter,
    QosProfile,
    RawRecord,
    TopicInfo,
    bag_definitions,
    bag_info,
    contract_topics,
    exit_on_sigterm,
    format_info,
    per_step_problems,
    read_bag,
    read_raw,
)

__all__ = [
    "BagError", "BagInfo", "BagWriter", "QosProfile", "RawRecord", "RecoverReport",
    "TopicInfo", "VerifyReport", "bag_definitions", "bag_info", "contract_topics",
    "exit_on_sigterm", "format_info", "format_recover_report", "per_step_problems",
    "read_bag", "read_raw",
    "recover", "verify",
]
