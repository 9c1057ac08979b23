"""Pure numpy/scipy physics of the plant. Never imports rclpy, message packages or matplotlib.

Every module here is one physical subsystem. Parameters and states are frozen dataclasses;
range checks live in ``__post_init__`` and raise :class:`ParameterError`.
"""

from hybrid_sitl.models.errors import ParameterError

__all__ = ["ParameterError"]
