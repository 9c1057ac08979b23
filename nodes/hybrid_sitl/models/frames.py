"""Frame transforms between the world (ENU) and the body (FLU), in floats: the one place.

REP-103: the world frame is ENU with its origin at the pad, the body frame FLU (x out of the
nose). The attitude is the unit quaternion ``q = (w, x, y, z)`` (scalar first) that rotates
body vectors into the world: ``v_enu = R(q) v_flu`` and ``v_flu = R(q)^T v_enu``. ``R`` is
passed as its nine entries row by row (:func:`rotation_entries`), so one rotation computed
per state serves every vector transformed at that state. Floats throughout: this is the
vehicle's hot path, where numpy on 3-vectors costs more than the arithmetic (the numpy forms
for tests and plots are ``rigid_body.quat_to_matrix``, ``rotate_to_world``,
``rotate_to_body``). ``models/dynamics/_kernel6.c`` writes the same three functions in C
with the same operation order (``tests/unit/vehicle/test_compiled_kernel.py``).
"""

from __future__ import annotations

__all__ = ["Rotation", "rotation_entries", "to_body", "to_world"]

#: R(q) row by row: (r00, r01, r02, r10, r11, r12, r20, r21, r22)
Rotation = tuple[float, float, float, float, float, float, float, float, float]


def rotation_entries(w: float, x: float, y: float, z: float) -> Rotation:
    """The nine entries of R(q) (body -> world), row by row, for a unit quaternion."""
    return (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
            2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
            2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y))


def to_world(r: Rotation, x: float, y: float, z: float) -> tuple[float, float, float]:
    """A body (FLU) vector in the world (ENU): ``R v``."""
    return (r[0] * x + r[1] * y + r[2] * z, r[3] * x + r[4] * y + r[5] * z,
            r[6] * x + r[7] * y + r[8] * z)


def to_body(r: Rotation, x: float, y: float, z: float) -> tuple[float, float, float]:
    """A world (ENU) vector in the body (FLU): ``R^T v``."""
    return (r[0] * x + r[3] * y + r[6] * z, r[1] * x + r[4] * y + r[7] * z,
            r[2] * x + r[5] * y + r[8] * z)
