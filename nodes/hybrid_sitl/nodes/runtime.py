"""Start-up and main loop shared by every node: parameters, errors, the Jazzy shutdown form."""

from __future__ import annotations

import array
import signal
import sys
from collections.abc import Callable
from typing import Any

import rclpy
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from hybrid_sitl import exit_codes, notices
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.params import unflatten

# Parameters rclpy declares on every node; not ours to validate.
ROS_BUILTIN = ("use_sim_time", "start_type_description_service")


def node_parameters(node: Node) -> dict[str, Any]:
    """All parameter overrides of ``node`` as a nested mapping (dotted names unflattened)."""
    flat: dict[str, Any] = {}
    params: dict[str, Any] = dict(node.get_parameters_by_prefix(""))
    for name, param in params.items():
        value = param.value
        if isinstance(value, (array.array, tuple)) or type(value).__name__ == "ndarray":
            value = list(value)
        flat[name] = value
    for name in ROS_BUILTIN:
        flat.pop(name, None)
    flat = {k: v for k, v in flat.items() if not k.startswith("qos_overrides.")}
    return unflatten(flat)


def _node_name_from_argv() -> str:
    for arg in sys.argv:
        if arg.startswith("__node:="):
            return arg.split(":=", 1)[1]
    return "node"


_stop: list[int] = []   # the signals received (SIGINT, SIGTERM)


def install_stop_handlers() -> None:
    """SIGINT and SIGTERM only note the request; the node's loop stops at its next safe point
    (:func:`raise_if_stopped`), never in the middle of writing a message to a bag."""
    def note(signum: int, frame: Any) -> None:
        _stop.append(signum)

    signal.signal(signal.SIGTERM, note)
    signal.signal(signal.SIGINT, note)


def stop_requested() -> bool:
    """True once SIGINT or SIGTERM arrived."""
    return bool(_stop)


def raise_if_stopped() -> None:
    """A safe point of a loop: KeyboardInterrupt if SIGINT or SIGTERM arrived."""
    if _stop:
        raise KeyboardInterrupt


def ignore_signals() -> None:
    """From here on (shutdown) a second Ctrl-C must not cut the finalisation."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)


def run(make_node: Callable[[], Any], spin: Callable[[Any, Executor], None]) -> None:
    """Create the node, spin it with ``spin`` and shut down cleanly (exit 2 on bad input).

    SIGINT and SIGTERM stop ``spin`` at its next safe point (:func:`raise_if_stopped`) and
    leave the ROS context alive, so a node's ``close()`` can still talk to DDS (the recorder
    drains the last step and finalises its bag there). The executor is rclpy's
    EventsExecutor: the SingleThreadedExecutor rebuilds its wait set on every spin, which
    cost a lockstep node 80 % of its time (py-spy, bench/lockstep.py).
    """
    install_stop_handlers()
    notices.install(_node_name_from_argv())
    rclpy.init(args=sys.argv, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    code = 0
    try:
        node = make_node()
        raise_if_stopped()
        executor = EventsExecutor()
        executor.add_node(node)
        spin(node, executor)
        code = getattr(node, "exit_code", 0)
    except ParameterError as exc:
        name = node.get_name() if node is not None else _node_name_from_argv()
        print(f"{name}: bad parameter {exc}", file=sys.stderr)
        code = exit_codes.BAD_INPUT
    except (KeyboardInterrupt, ExternalShutdownException):
        code = getattr(node, "exit_code", 0) if node is not None else 0
    finally:
        ignore_signals()
        if node is not None:
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
    sys.exit(code)
