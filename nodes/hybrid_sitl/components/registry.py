"""Node name -> component class, imported lazily so one broken subsystem does not stop others."""

from __future__ import annotations

import importlib

from hybrid_sitl.components.base import Component

COMPONENTS: dict[str, str] = {
    "oxidiser_feed": "hybrid_sitl.components.oxidiser_feed:OxidiserFeed",
    "motor": "hybrid_sitl.components.motor:Motor",
    "vehicle": "hybrid_sitl.components.vehicle:Vehicle",
    "acs_controller": "hybrid_sitl.components.acs_controller:AcsController",
    "flight_computer": "hybrid_sitl.components.flight_computer:FlightComputer",
}
# Fixed stepping order of the batch engine (the graph steps in parallel; the order does not
# change results because every step reads only the previous step's outputs).
ORDER = ("flight_computer", "acs_controller", "oxidiser_feed", "motor", "vehicle")


def component_class(node: str, override: str | None = None) -> type[Component]:
    """The component class run by ``node``; ``override`` ('module:Class') brings your own."""
    spec = override or COMPONENTS[node]
    module, _, cls = spec.partition(":")
    return getattr(importlib.import_module(module), cls)


def node_component(node: str, section: dict) -> type[Component] | None:
    """The component class a scenario section runs: ours by name, or its ``component_class``."""
    override = section.get("component_class")
    if override is None and node not in COMPONENTS:
        return None
    return component_class(node, override)
