"""The batch engine's ``canonical_outputs`` contract (engine/batch.py module docstring).

A component that declares ``canonical_outputs`` has its messages recorded and delivered as
they are; under ``HYBRID_SITL_CHECK_MESSAGES=1`` (set for the whole suite by
tests/conftest.py) each one is compared with ``canonical()`` and a difference stops the run.
Components that do not declare it are canonicalised (fields filled in, types coerced).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Any, ClassVar

import pytest

from hybrid_sitl import topics
from hybrid_sitl.components.base import Component, Inputs, Outputs
from hybrid_sitl.engine.batch import CHECK_ENV, NonCanonicalMessage, run_batch


@dataclass(frozen=True, slots=True)
class _Params:
    step_s: float = 0.01
    position: Any = 1.0


class _Valve(Component):
    """Publishes one ValveCommand per step with ``position`` as given (maybe not a float)."""

    name: ClassVar[str] = "valve_toy"
    publishes: ClassVar[tuple[str, ...]] = (topics.VALVE_CMD,)
    Params: ClassVar[type] = _Params

    def reset(self) -> None:
        pass

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        return {topics.VALVE_CMD: [{"header": {"stamp": t_ns, "frame_id": ""},
                                    "position": self.params.position}]}


class _TrustedValve(_Valve):
    canonical_outputs: ClassVar[bool] = True


class _PartialValve(_Valve):
    """Leaves the header out: canonical() fills it in."""

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        return {topics.VALVE_CMD: [{"position": 0.5}]}


sys.modules.setdefault("canonical_toys", sys.modules[__name__])


def _scenario(cls: str, position: Any = 1.0) -> dict[str, Any]:
    return {"/**": {"step_s": 0.01, "seed": 0}, "sim_clock": {"t_end_s": 0.05},
            "valve_toy": {"component_class": f"canonical_toys:{cls}", "position": position}}


def _valve_msgs(result) -> list[dict[str, Any]]:
    return [r.msg for r in result.records if r.topic == topics.VALVE_CMD]


def test_declared_canonical_passes_and_is_delivered_as_is(monkeypatch) -> None:
    monkeypatch.setenv(CHECK_ENV, "1")
    msgs = _valve_msgs(run_batch(_scenario("_TrustedValve", 0.25)))
    assert [m["position"] for m in msgs] == [0.25] * 6


def test_declared_but_not_canonical_is_caught(monkeypatch) -> None:
    monkeypatch.setenv(CHECK_ENV, "1")
    with pytest.raises(NonCanonicalMessage, match=r"/valve_toy .*/fc/valve_cmd.*position"):
        run_batch(_scenario("_TrustedValve", 1))   # an int where the type has a float64
    with pytest.raises(NonCanonicalMessage, match=r"/valve_toy .*/fc/valve_cmd.*float"):
        run_batch(_scenario("_TrustedValve", (1.0,)))


def test_without_the_check_a_declared_component_is_trusted(monkeypatch) -> None:
    monkeypatch.setenv(CHECK_ENV, "0")
    msgs = _valve_msgs(run_batch(_scenario("_TrustedValve", 1)))
    assert msgs[0]["position"] == 1 and type(msgs[0]["position"]) is int   # as published


def test_undeclared_components_are_canonicalised(monkeypatch) -> None:
    monkeypatch.setenv(CHECK_ENV, "0")
    msgs = _valve_msgs(run_batch(_scenario("_PartialValve")))
    assert msgs[0] == {"header": {"stamp": 0, "frame_id": ""}, "position": 0.5}
    ints = _valve_msgs(run_batch(_scenario("_Valve", 1)))
    assert type(ints[0]["position"]) is float
