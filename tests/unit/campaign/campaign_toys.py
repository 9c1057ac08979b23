"""A component that fails on purpose, for the campaign's failure reporting: it raises
``RuntimeError`` at ``crash_at_s`` of sim time (never, when negative)."""

from __future__ import annotations

from dataclasses import dataclass

from hybrid_sitl.components.base import Component, Inputs, Outputs


@dataclass(frozen=True, slots=True)
class CrasherParams:
    step_s: float = 0.01
    crash_at_s: float = -1.0


class Crasher(Component):
    name = "crasher"
    Params = CrasherParams

    def reset(self) -> None:
        pass

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        if 0.0 <= self.params.crash_at_s <= t_ns * 1e-9:
            raise RuntimeError(f"crasher: crashed at {t_ns * 1e-9:.2f} s as asked")
        return {}
