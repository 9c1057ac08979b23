"""A user's flight-computer component for the replay tests (``--component user_fc:...``).

Subscribes ``/sensors/baro``; publishes ``/fc/events``: ``BARO_APOGEE`` once the barometric
altitude (standard-atmosphere formula, zeroed on the first sample) has fallen
``apogee_drop_m`` [m] below its maximum.
"""

from __future__ import annotations

from dataclasses import dataclass

from hybrid_sitl import topics
from hybrid_sitl.components.base import Component, Inputs, Outputs, header


@dataclass(frozen=True, slots=True)
class BaroApogeeParams:
    step_s: float = 0.01           # [s]
    apogee_drop_m: float = 10.0    # [m]


class BaroApogeeFc(Component):
    name = "flight_computer"
    subscribes = (topics.BARO,)
    publishes = (topics.FC_EVENTS,)
    Params = BaroApogeeParams

    def reset(self) -> None:
        self.p0: float | None = None
        self.max_m = 0.0
        self.done = False

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        out: Outputs = {}
        for msg in inputs.get(topics.BARO, ()):
            p = msg["fluid_pressure"]
            self.p0 = p if self.p0 is None else self.p0
            alt = 44330.8 * (1.0 - (p / self.p0) ** 0.190263)
            self.max_m = max(self.max_m, alt)
            if not self.done and self.max_m > 100.0 and \
                    alt < self.max_m - self.params.apogee_drop_m:
                self.done = True
                out[topics.FC_EVENTS] = [{"header": header(t_ns), "name": "BARO_APOGEE",
                                          "detail": f"{self.max_m:.1f} m"}]
        return out
