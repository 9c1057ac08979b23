"""rosbag2 bags of a run, ROS-free, in rosbags' shape: ``errors``, ``definitions`` (schema
text and type hashes), ``metadata`` (``metadata.yaml``, ``bag info``), ``storage_mcap``,
``storage_sqlite3``, ``writer``, ``reader``, ``verify``, ``recover``.

A bag is a directory ``<bag>/`` holding ``metadata.yaml`` (rosbag2 version 9, what
``ros2 bag info`` reads) and one storage file, ``<bag>_0.mcap`` (default) or
``<bag>_0.db3``, with the message definitions embedded, so rosbags, Foxglove and the
``mcap`` tools read it without this package.
"""

from hybrid_sitl.io.bags.errors import BagError
from hybrid_sitl.io.bags.metadata import BagInfo, QosProfile, TopicInfo, bag_info, format_info
from hybrid_sitl.io.bags.reader import RawRecord, read_bag, read_raw
from hybrid_sitl.io.bags.recover import recover
from hybrid_sitl.io.bags.verify import verify
from hybrid_sitl.io.bags.writer import BagWriter, finalise_on_signals

__all__ = ["BagError", "BagInfo", "BagWriter", "QosProfile", "RawRecord", "TopicInfo",
           "bag_info", "finalise_on_signals", "format_info", "read_bag", "read_raw",
           "recover", "verify"]
