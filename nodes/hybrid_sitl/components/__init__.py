"""One plant or controller step function per node, plain Python in and out.

A component is what a node runs. The ROS node wrapper (``hybrid_sitl.nodes``) and the batch
engine (``hybrid_sitl.engine.batch``) call the same ``reset()`` and ``step()``, so both give
the same numbers.
"""
