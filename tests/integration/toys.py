"""Toy components for lockstep tests: tiny, noisy, and sensitive to every input's timing.

``ToyPlant`` integrates a random walk pushed by the valve command it hears; ``ToyFc`` opens
and closes the valve from the plant's state and its baro samples. Any input delivered one
step early or late changes every number after it, so equal runs prove the barrier works.
"""

from __future__ import annotations

from dataclasses import dataclass

from hybrid_sitl import topics
from hybrid_sitl.components.base import Component, Inputs, Outputs, component_rng, header


@dataclass(frozen=True, slots=True)
class ToyPlantParams:
    step_s: float = 0.005
    noise: float = 0.1
    baro_every: int = 3
    delay_s: float = 0.0     # wall time to sleep per step (stall tests)
    stall_at_step: int = -1  # never report this step (stall tests)


class ToyPlant(Component):
    name = "toy_plant"
    subscribes = (topics.VALVE_CMD,)
    publishes = (topics.ODOM, topics.BARO)
    Params = ToyPlantParams

    def reset(self) -> None:
        self.rng = component_rng(self.seed, self.name)
        self.z = 0.0
        self.v = 0.0
        self.valve = 0.0
        self.k = 0

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        import time

        for msg in inputs.get(topics.VALVE_CMD, ()):
            self.valve = msg["position"]
        if self.params.stall_at_step == self.k:
            time.sleep(3600)
        if self.params.delay_s:
            time.sleep(self.params.delay_s)
        dt = self.params.step_s
        self.v += (self.valve - 0.5) * dt + self.params.noise * self.rng.normal() * dt
        self.z += self.v * dt
        out: Outputs = {topics.ODOM: [{"header": header(t_ns, "world"),
                                       "child_frame_id": "base_link",
                                       "pose": {"pose": {"position": {"z": self.z}}},
                                       "twist": {"twist": {"linear": {"z": self.v}}}}]}
        if self.k % self.params.baro_every == 1:
            # Two samples in one step (half a step apart), as a fast sensor on a slow bus
            # gives: a consumer must take both before it steps.
            half = int(dt * 5e8)
            out[topics.BARO] = [{"header": header(t_ns - half),
                                 "fluid_pressure": 101325.0 - 12 * (self.z - self.v * dt / 2),
                                 "variance": 1.0},
                                {"header": header(t_ns), "fluid_pressure": 101325.0 - 12 * self.z,
                                 "variance": 1.0}]
        self.k += 1
        return out


@dataclass(frozen=True, slots=True)
class ToyFcParams:
    step_s: float = 0.005
    land_after_s: float = 1.0


class ToyFc(Component):
    name = "toy_fc"
    subscribes = (topics.ODOM, topics.BARO)
    publishes = (topics.VALVE_CMD, topics.FC_EVENTS)
    Params = ToyFcParams

    def reset(self) -> None:
        self.valve = 0.0
        self.acc = 0.0
        self.landed = False

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        out: Outputs = {}
        for msg in inputs.get(topics.ODOM, ()):
            self.acc = 0.9 * self.acc + msg["pose"]["pose"]["position"]["z"]
        for msg in inputs.get(topics.BARO, ()):
            self.acc += 1e-6 * (101325.0 - msg["fluid_pressure"])
        want = 1.0 if self.acc < 0.0 else 0.0
        if want != self.valve or t_ns == 0:
            self.valve = want
            out[topics.VALVE_CMD] = [{"header": header(t_ns), "position": want}]
        if not self.landed and t_ns >= self.params.land_after_s * 1e9:
            self.landed = True
            out[topics.FC_EVENTS] = [{"header": header(t_ns), "name": "LANDED",
                                      "detail": f"acc={self.acc:.6f}"}]
        return out


@dataclass(frozen=True, slots=True)
class ToyRaiseParams:
    step_s: float = 0.005
    raise_at_step: int = 10


class ToyRaise(Component):
    """Raises in its step ``raise_at_step`` (a failing component, for the crash tests)."""

    name = "toy_raise"
    subscribes = ()
    publishes = ()
    Params = ToyRaiseParams

    def reset(self) -> None:
        self.k = 0

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        if self.k == self.params.raise_at_step:
            raise RuntimeError(f"toy failure at step {self.k}")
        self.k += 1
        return {}
