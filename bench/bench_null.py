"""A trivial lockstep component for bench/lockstep.py: publishes nothing, computes nothing."""

from __future__ import annotations

from dataclasses import dataclass

from hybrid_sitl.components.base import Component, Inputs, Outputs


@dataclass(frozen=True, slots=True)
class NullParams:
    step_s: float = 0.005


class Null(Component):
    name = "null"
    Params = NullParams

    def reset(self) -> None:
        pass

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        return {}
