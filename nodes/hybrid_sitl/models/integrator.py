"""Fixed-step explicit Runge-Kutta integration over typed states.

A state is any object that knows how to move along a rate (:class:`OdeState`): it never has
to be flattened to a bare array. The classical RK4 step

    k1 = f(t, y)
    k2 = f(t + h/2, y + h/2 k1)
    k3 = f(t + h/2, y + h/2 k2)
    k4 = f(t + h, y + h k3)
    y(t + h) = y + h/6 (k1 + 2 k2 + 2 k3 + k4)

is written with ``advanced(rate, dt)`` only (the last line as four chained advances, which
is the same linear combination), so a state class needs just two methods. ``projected()``
restores invariants once per step (e.g. a unit quaternion); it is not applied to the
intermediate stages, which keeps the scheme exactly RK4 (fourth-order) for smooth problems.

:class:`Rk4` is the same scheme on a state packed as floats (the vehicle's hot path), as an
object that owns its rate function and its first stage: ``rate(t, y)`` evaluates the rate
(for the caller's own use, e.g. the acceleration an IMU measures) and keeps it as the first
stage of the next ``step`` from that same ``(t, y)``. The combination of the four stages is
either the sum ``y + h/6 (k1 + 2 (k2 + k3) + k4)`` or, ``chained``, the four advances of
:func:`rk4_step` (the same linear combination, rounded differently in the last bit: each
vehicle mode keeps the one its validation flights were recorded with).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import cache
from typing import Any, Protocol, Self, TypeVar

from hybrid_sitl.models.errors import require_positive

__all__ = ["OdeState", "Rk4", "euler_step", "integrate", "rk4_step", "rk4_step_floats"]

R_contra = TypeVar("R_contra", contravariant=True)
S = TypeVar("S", bound="OdeState")
R = TypeVar("R")


class OdeState(Protocol[R_contra]):
    """What the integrator needs from a state type."""

    def advanced(self, rate: R_contra, dt_s: float) -> Self:
        """The state ``self + dt_s * rate`` (no projection)."""
        ...

    def projected(self) -> Self:
        """The state with its invariants restored (identity if it has none)."""
        ...


def rk4_step(derivative: Callable[[float, S], R], t_s: float, state: S, dt_s: float) -> S:
    """One classical fourth-order Runge-Kutta step of size ``dt_s`` from ``(t_s, state)``."""
    half = 0.5 * dt_s
    k1 = derivative(t_s, state)
    k2 = derivative(t_s + half, state.advanced(k1, half))
    k3 = derivative(t_s + half, state.advanced(k2, half))
    k4 = derivative(t_s + dt_s, state.advanced(k3, dt_s))
    sixth = dt_s / 6.0
    out = (state.advanced(k1, sixth).advanced(k2, 2.0 * sixth)
           .advanced(k3, 2.0 * sixth).advanced(k4, sixth))
    return out.projected()


def rk4_step_floats(derivative: Callable[[float, list[float]], Sequence[float]], t_s: float,
                    state: list[float], dt_s: float, k1: Sequence[float] | None = None
                    ) -> list[float]:
    """:func:`rk4_step` on a state packed as floats (a typed state's ``packed`` list): the
    same scheme, for the hot paths where building typed stages costs more than the
    arithmetic. ``k1``, if given, is ``derivative(t_s, state)`` already evaluated (by the
    caller, for its own use). No projection: the caller applies its state type's (e.g.
    ``rigid_body.projected_packed``)."""
    stage, combine, _ = _kernels(len(state))
    half = 0.5 * dt_s
    if k1 is None:
        k1 = derivative(t_s, state)
    k2 = derivative(t_s + half, stage(state, k1, half))
    k3 = derivative(t_s + half, stage(state, k2, half))
    k4 = derivative(t_s + dt_s, stage(state, k3, dt_s))
    return combine(state, k1, k2, k3, k4, dt_s / 6.0)


Kernels = tuple[Callable[..., list[float]], Callable[..., list[float]],
                Callable[..., list[float]]]


@cache
def _kernels(n: int) -> Kernels:
    """For states of ``n`` floats: ``stage(y, k, h) = y + h k``, ``combine(y, k1, k2, k3,
    k4, h6) = y + h6 (k1 + 2 (k2 + k3) + k4)`` and ``chained(...)`` = ``((((y + h6 k1) +
    2 h6 k2) + 2 h6 k3) + h6 k4)`` (:func:`rk4_step`'s four advances), compiled once with the
    loop written out (three times faster than a comprehension over ``zip`` on 13 floats)."""
    ys, ks = [f"y{i}" for i in range(n)], [f"k{i}" for i in range(n)]
    unpack = f"    {', '.join(ys)}, = y\n"
    unpack4 = "".join(f"    {', '.join(f'{v}{i}' for i in range(n))}, = {v}\n" for v in "abcd")
    src = ("def stage(y, k, h):\n" + unpack + f"    {', '.join(ks)}, = k\n"
           f"    return [{', '.join(f'y{i} + h * k{i}' for i in range(n))}]\n"
           "def combine(y, a, b, c, d, h6):\n" + unpack + unpack4
           + "    return [" + ", ".join(f"y{i} + h6 * (a{i} + 2.0 * (b{i} + c{i}) + d{i})"
                                       for i in range(n)) + "]\n"
           "def chained(y, a, b, c, d, h6):\n" + unpack + unpack4 + "    h3 = 2.0 * h6\n"
           + "    return [" + ", ".join(f"y{i} + h6 * a{i} + h3 * b{i} + h3 * c{i} + h6 * d{i}"
                                       for i in range(n)) + "]\n")
    env: dict[str, Any] = {}
    exec(compile(src, f"<rk4 kernels n={n}>", "exec"), env)  # noqa: S102 - our own source
    return env["stage"], env["combine"], env["chained"]


def _unbound(t_s: float, y: Any) -> Sequence[float]:
    """The rate function of an :class:`Rk4` before its first ``bind``."""
    raise RuntimeError("Rk4: bind() a rate function before rate() or step()")


#: a compiled RK4 step ``step(t, y, dt, k1 or None) -> y(t + dt)`` (same scheme, same order)
CompiledStep = Callable[[float, Any, float, Any], list[float]]


class Rk4:
    """RK4 on a packed float state of ``n`` floats with an explicit first stage (module
    docstring). ``bind`` sets the rate function ``f(t, y)`` (and optionally a compiled step
    doing the same arithmetic) and forgets a kept stage; a kept stage is used once."""

    __slots__ = ("_chained", "_combine", "_f", "_first", "_stage", "_step")

    def __init__(self, n: int, chained: bool = False) -> None:
        stage, combine, chain = _kernels(n)
        self._stage = stage
        self._combine = chain if chained else combine
        self._chained = chained
        self._f: Callable[[float, Any], Sequence[float]] = _unbound
        self._step: CompiledStep | None = None
        self._first: tuple[float, Any, Sequence[float]] | None = None

    def bind(self, derivative: Callable[[float, Any], Sequence[float]],
             compiled: CompiledStep | None = None) -> None:
        """Integrate ``derivative`` from now on (``compiled``: its compiled step)."""
        self._f = derivative
        self._step = compiled
        self._first = None

    def rate(self, t_s: float, y: Any) -> Sequence[float]:
        """``f(t, y)``, kept as the first stage of the next step from ``(t, y)``."""
        k = self._f(t_s, y)
        self._first = (t_s, y, k)
        return k

    def step(self, t_s: float, y: Any, dt_s: float) -> list[float]:
        """The state at ``t_s + dt_s`` from ``(t_s, y)`` (no projection)."""
        first = self._first
        self._first = None
        k1 = first[2] if first is not None and first[0] == t_s and first[1] == y else None
        if self._step is not None:
            return self._step(t_s, y, dt_s, k1)
        f = self._f
        stage = self._stage
        half = 0.5 * dt_s
        if k1 is None:
            k1 = f(t_s, y)
        k2 = f(t_s + half, stage(y, k1, half))
        k3 = f(t_s + half, stage(y, k2, half))
        k4 = f(t_s + dt_s, stage(y, k3, dt_s))
        return self._combine(y, k1, k2, k3, k4, dt_s / 6.0)


def euler_step(derivative: Callable[[float, S], R], t_s: float, state: S, dt_s: float) -> S:
    """One explicit Euler step (first order; for convergence tests and debugging)."""
    return state.advanced(derivative(t_s, state), dt_s).projected()


def integrate(derivative: Callable[[float, S], R], t0_s: float, state: S, t1_s: float,
              max_step_s: float, step: Callable[..., S] = rk4_step) -> S:
    """Integrate from ``t0_s`` to ``t1_s`` in equal steps no longer than ``max_step_s``."""
    require_positive("max_step_s", max_step_s)
    span = t1_s - t0_s
    if span <= 0.0:
        return state
    n = max(1, math.ceil(span / max_step_s - 1e-9))
    h = span / n
    for i in range(n):
        state = step(derivative, t0_s + i * h, state, h)
    return state
