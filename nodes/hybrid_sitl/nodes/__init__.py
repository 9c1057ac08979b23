"""Thin rclpy wrappers: messages <-> component calls, nothing else. One Node class per file."""
