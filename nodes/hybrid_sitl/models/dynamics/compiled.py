"""The compiled 6-DOF kernel (``_kernel6.c``), when built and usable; None otherwise.

Placeholder until the C kernel lands: always the interpreted path.
"""

from __future__ import annotations

from typing import Any

from hybrid_sitl.models.loads import VehicleLoads

__all__ = ["kernel6"]


def kernel6(loads: VehicleLoads) -> Any | None:
    """A compiled kernel for ``loads``, or None (interpreted path)."""
    del loads
    return None
