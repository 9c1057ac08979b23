"""The component contract shared by the ROS graph and the batch engine.

Messages inside the core are plain dicts whose keys are the ROS field names of the message
type the topic carries (see ``hybrid_sitl.topics``); nested messages are nested dicts, arrays
are lists. A ``std_msgs/Header`` is ``{"stamp": t_ns, "frame_id": str}`` with ``stamp`` in
integer nanoseconds of sim time. ``hybrid_sitl.nodes.convert`` maps these to and from ROS
messages; ``hybrid_sitl.io.bags`` serialises them.

Lockstep semantics (docs/design.md "Time and lockstep"): at step k (time t_k = k * step_ns) a
component receives every message its inputs carried with a stamp in (t_{k-2}, t_{k-1}]
(i.e. everything published during step k-1), ordered by (stamp, arrival within one
publisher), and returns its step-k outputs. At k = 0 every input list is empty.
"""

from __future__ import annotations

import zlib
from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import numpy as np

Msg = dict[str, Any]
Inputs = Mapping[str, Sequence[Msg]]
Outputs = dict[str, list[Msg]]


def header(t_ns: int, frame_id: str = "") -> dict[str, Any]:
    """A std_msgs/Header dict stamped at ``t_ns``."""
    return {"stamp": int(t_ns), "frame_id": frame_id}


def fluid_pressure(stamp_ns: int, pressure_pa: float, variance_pa2: float, frame_id: str
                   ) -> Msg:
    """A sensor_msgs/FluidPressure dict: one pressure reading [Pa] stamped at its sample
    time (barometer, tank and chamber transducers)."""
    return {"header": {"stamp": stamp_ns, "frame_id": frame_id},
            "fluid_pressure": float(pressure_pa), "variance": float(variance_pa2)}


def latest(inputs: Inputs, topic: str) -> Msg | None:
    """The last message on ``topic`` this step, or None if none arrived."""
    msgs = inputs.get(topic, ())
    return msgs[-1] if msgs else None


def component_rng(seed: int, name: str) -> np.random.Generator:
    """A generator seeded from the run seed and the component name (stable across runs)."""
    return np.random.default_rng([int(seed) & 0xFFFFFFFF, zlib.crc32(name.encode())])


class Component(ABC):
    """One lockstep participant's logic, free of ROS.

    Subclasses set ``name`` (the node name), ``subscribes`` and ``publishes`` (topic names
    from ``hybrid_sitl.topics``) and ``Params`` (a frozen dataclass built from the node's
    ``ros__parameters`` by ``hybrid_sitl.params.build``).
    """

    name: ClassVar[str]
    subscribes: ClassVar[tuple[str, ...]] = ()
    publishes: ClassVar[tuple[str, ...]] = ()
    Params: ClassVar[type]
    #: True when every message ``step`` returns is already what
    #: ``hybrid_sitl.messages.canonical`` makes of it (all fields, Python scalars, lists):
    #: the batch engine then records and delivers it as it is instead of copying it.
    canonical_outputs: ClassVar[bool] = False
    #: parameters (dotted names) that are file paths: a relative one in a scenario file is
    #: relative to that file's directory (``hybrid_sitl.scenario.resolve_paths``)
    path_parameters: ClassVar[tuple[str, ...]] = ()
    #: std_srvs/Trigger services the node offers: service name -> the name of a method
    #: ``method(t_ns) -> (success, message)`` called with the current step's time.
    services: ClassVar[dict[str, str]] = {}

    def __init__(self, params: Any, seed: int = 0) -> None:
        self.params = params
        self.seed = int(seed)
        self.reset()

    @classmethod
    def check(cls, params: Any) -> None:
        """Checks of ``params`` that need the component's models (ParameterError), run when
        a scenario is validated, before anything is built; the parameters' own range checks
        are in their ``__post_init__``. Default: none."""
        return None

    @abstractmethod
    def reset(self) -> None:
        """Return to the initial state (t = 0). Called by ``__init__``."""

    @abstractmethod
    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        """Advance to ``t_ns`` using last step's inputs; return this step's outputs."""

    def finished(self) -> bool:
        """True once this component has nothing more to do (never ends the run by itself)."""
        return False
