"""One of our components as an rclpy node inside a container process (``nodes/container.py``).

The node has its own name, its parameters (from the run's parameter files, by node name,
as every ROS node) and its publishers; it subscribes over DDS only to the topics that no
node of the same container publishes: those come from outside (a user's participant, a
node isolated in its own process). Topics between nodes of one container are delivered
inside the process (the container's stepper), as a ROS 2 component container with
intra-process communication does, and reach DDS only when a reader outside the container
is matched (:meth:`HostedNode.publish_external`).

Subscribes: the component's ``subscribes`` topics that are produced outside the container.
Publishes: the component's ``publishes`` topics (to DDS while an outside reader exists).
Parameters: the component's ``Params`` (its section of the scenario file), ``step_s`` and
``seed`` (``/**``); ``component_class`` (``module:Class``, user components).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import Any

from rclpy.node import Node

from hybrid_sitl import topics
from hybrid_sitl.components.base import Component
from hybrid_sitl.components.registry import component_class
from hybrid_sitl.engine.conductor import RunParams
from hybrid_sitl.nodes import qos
from hybrid_sitl.nodes.convert import message_class, to_ros
from hybrid_sitl.nodes.lockstep import adopt_time_source
from hybrid_sitl.nodes.runtime import node_parameters
from hybrid_sitl.params import build

Inbox = Callable[[str, Any], None]   # (topic, rclpy message)


def serve_triggers(node: Node, component: Component, now_ns: Callable[[], int]) -> None:
    """The component's std_srvs/Trigger services (``Component.services``) on ``node``; a
    request is answered between steps with the method's (success, message)."""
    from std_srvs.srv import Trigger

    for service, method_name in type(component).services.items():
        method = getattr(component, method_name)

        def serve(request: Any, response: Any, service: str = service,
                  method: Callable[[int], tuple[bool, str]] = method) -> Any:
            response.success, response.message = method(now_ns())
            node.get_logger().info(f"{service}: {response.message}")
            return response

        node.create_service(Trigger, service, serve)


def build_component(node: Node) -> tuple[Component, RunParams]:
    """The component a node runs, from the node's parameters (ParameterError if bad)."""
    mapping = node_parameters(node)
    mapping.pop("lockstep_graph", None)
    run = build(RunParams, {k: mapping[k] for k in ("step_s", "seed") if k in mapping})
    cls = component_class(node.get_name(), mapping.pop("component_class", None))
    mapping["step_s"] = run.step_s
    mapping.pop("seed", None)
    return cls(build(cls.Params, mapping), seed=run.seed), run


class HostedNode(Node):
    """A component hosted in a container; see the module docstring."""

    def __init__(self, name: str, internal_topics: frozenset[str], inbox: Inbox,
                 claimed: set[str]) -> None:
        """``claimed``: outside topics another node of the container already subscribes to
        for the container (one subscription per topic feeds the container's inbox)."""
        super().__init__(name, automatically_declare_parameters_from_overrides=True)
        self.component, self.run = build_component(self)
        self.set_ros_time = adopt_time_source(self)
        self.step_now_ns = 0    # the step being or last computed (services act at it)
        serve_triggers(self, self.component, lambda: self.step_now_ns)
        cls = type(self.component)
        self.pubs = {t: self.create_publisher(message_class(topics.topic(t).type), t,
                                              qos.for_topic(t)) for t in cls.publishes}
        self.external_readers = dict.fromkeys(cls.publishes, 0)
        self.subs = []
        for t in cls.subscribes:
            if t in internal_topics or t in claimed:
                continue
            claimed.add(t)
            self.subs.append(self.create_subscription(
                message_class(topics.topic(t).type), t,
                partial(inbox, t), qos.for_topic(t)))

    def refresh_readers(self) -> None:
        """Count the readers of each of our topics (all outside the container)."""
        for t, pub in self.pubs.items():
            self.external_readers[t] = pub.get_subscription_count()

    def publish_external(self, bus: dict[str, list[dict[str, Any]]]) -> list[Any]:
        """Publish this step's messages on the topics an outside reader has matched; return
        their publishers (the container fences them: an outside participant has everything
        of step k in its reader before tick k+1, per-step topics too)."""
        fence = []
        for t, pub in self.pubs.items():
            msgs = bus.get(t)
            if not msgs or not self.external_readers[t]:
                continue
            typename = topics.topic(t).type
            for msg in msgs:
                pub.publish(to_ros(typename, msg))
            fence.append(pub)
        return fence
