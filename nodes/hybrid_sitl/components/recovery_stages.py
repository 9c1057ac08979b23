"""The recovery stage numbers, read once from ``hybrid_msgs/RecoveryCommand``'s constants.

The .msg file is the one schema source (``hybrid_sitl.messages``): the flight computer
commands these stages, the vehicle deploys them and the summary reports them.
"""

from __future__ import annotations

from hybrid_sitl.components.flight_events import DROGUE_DEPLOYED, MAIN_DEPLOYED
from hybrid_sitl.messages import constants

__all__ = ["DEPLOYED_EVENT", "DROGUE", "MAIN", "STAGE_OF_EVENT"]

_STAGES = constants("hybrid_msgs/msg/RecoveryCommand")
DROGUE: int = _STAGES["DROGUE"]
MAIN: int = _STAGES["MAIN"]
#: the FlightEvent name a deployment of each stage publishes (flight computer and vehicle)
DEPLOYED_EVENT: dict[int, str] = {DROGUE: DROGUE_DEPLOYED, MAIN: MAIN_DEPLOYED}
STAGE_OF_EVENT: dict[str, int] = {name: stage for stage, name in DEPLOYED_EVENT.items()}
