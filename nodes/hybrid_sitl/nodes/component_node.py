"""A lockstep node that runs one component (``hybrid_sitl.components``): the thin wrapper.

Each node file (``oxidiser_feed.py``, ``motor.py``, ...) subclasses :class:`ComponentNode`
with its component's name. The callbacks only buffer; ``Lockstep.poll`` converts the
buffered messages to core dicts, calls ``component.step`` and publishes the result.
"""

from __future__ import annotations

from typing import Any, ClassVar

from rclpy.executors import Executor
from rclpy.node import Node

from hybrid_sitl.nodes.hosted import build_component, serve_triggers
from hybrid_sitl.nodes.lockstep import Lockstep, load_graph
from hybrid_sitl.nodes.runtime import node_parameters, raise_if_stopped


class ComponentNode(Node):
    """One component behind the lockstep protocol."""

    component_name: ClassVar[str] = "component"

    def __init__(self) -> None:
        super().__init__(self.component_name,
                         automatically_declare_parameters_from_overrides=True)
        graph = load_graph(node_parameters(self).get("lockstep_graph", ""))
        self.component, run = build_component(self)
        cls = type(self.component)
        self.lockstep = Lockstep(self, subscribes=cls.subscribes, publishes=cls.publishes,
                                 step_fn=self.step, step_ns=run.step_ns, graph=graph)
        serve_triggers(self, self.component,
                       lambda: max(self.lockstep.last_step, 0) * self.lockstep.step_ns)
        self.exit_code = 0

    def step(self, step: int, t_ns: int, inputs: dict[str, list[dict[str, Any]]]
             ) -> dict[str, list[dict[str, Any]]]:
        """One lockstep step: core dicts in, core dicts out."""
        return self.component.step(t_ns, inputs)


def spin_lockstep(node: Any, executor: Executor) -> None:
    """Serve callbacks and run steps until shutdown (steps run outside the callbacks);
    ``node`` is a Node with a ``lockstep`` (:class:`Lockstep`)."""
    lockstep: Lockstep = node.lockstep
    while True:
        executor.spin_once(timeout_sec=0.05)
        raise_if_stopped()
        while lockstep.poll():
            pass


def main() -> None:
    """Entry point for a user component: ``-p component_class:=module:Class``."""
    from hybrid_sitl.nodes.runtime import run

    run(ComponentNode, spin_lockstep)


if __name__ == "__main__":
    main()
