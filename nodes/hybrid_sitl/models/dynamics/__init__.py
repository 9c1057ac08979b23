"""Flight dynamics, one object per mode behind one interface (``base.Dynamics``).

- ``six_dof.RigidBody6``: 6-DOF, quaternion attitude, rail-constrained at first;
- ``one_dof.Vertical1``: 1-DOF vertical (VT paper section 1.4);
- ``attitude.AttitudeOnly``: 3-DOF attitude only, translation frozen (USU thesis ch. 2).

:func:`make_dynamics` builds the one a vehicle's ``mode`` names.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from hybrid_sitl.models.dynamics.attitude import Attitude, AttitudeOnly
from hybrid_sitl.models.dynamics.base import Dynamics, InternalLoad, Pose
from hybrid_sitl.models.dynamics.one_dof import Vertical, Vertical1
from hybrid_sitl.models.dynamics.six_dof import RigidBody6
from hybrid_sitl.models.loads import VehicleLoads
from hybrid_sitl.models.rail import RailParams

__all__ = ["Attitude", "AttitudeOnly", "Dynamics", "InternalLoad", "Pose", "RigidBody6",
           "Vertical", "Vertical1", "dynamics_class", "make_dynamics"]

MODES: dict[str, type[Dynamics[Any]]] = {"6dof": RigidBody6, "1dof": Vertical1,
                                         "3dof_attitude": AttitudeOnly}


def dynamics_class(mode: str) -> type[Dynamics[Any]]:
    """The dynamics class of a vehicle ``mode`` ("6dof", "1dof" or "3dof_attitude")."""
    try:
        return MODES[mode]
    except KeyError:
        raise ValueError(f"unknown vehicle mode {mode!r} (one of {', '.join(MODES)})") \
            from None


def make_dynamics(mode: str, loads: VehicleLoads, rail: RailParams,
                  omega0_flu_rad_s: Sequence[float], internal: Sequence[InternalLoad] = (),
                  attitude_wxyz: Sequence[float] | np.ndarray | None = None,
                  position_enu_m: Sequence[float] = (0.0, 0.0, 0.0)) -> Dynamics[Any]:
    """The dynamics of ``mode``, starting at the rail's attitude (1-DOF: vertical) at rest
    on the pad (3-DOF attitude: turning at ``omega0``, from ``attitude_wxyz`` when given,
    its CG held at ``position_enu_m``). ``internal`` loads (fuel slosh) need the 6-DOF or
    the 3-DOF attitude mode."""
    cls = dynamics_class(mode)
    if internal and cls is Vertical1:
        raise ValueError("internal loads (fuel slosh) need the 6dof or 3dof_attitude mode")
    if cls is RigidBody6:
        return RigidBody6(loads, rail, rail.attitude_wxyz, internal)
    if cls is Vertical1:
        return Vertical1(loads)
    q = rail.attitude_wxyz if attitude_wxyz is None else attitude_wxyz
    return AttitudeOnly(loads, q, omega0_flu_rad_s, internal, position_enu_m)
