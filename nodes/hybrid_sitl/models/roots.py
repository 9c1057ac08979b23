"""Scalar root finding on a bracket, without scipy (its import costs the run about a second).

:func:`bracketed_root` is the Illinois variant of false position (Dowell and Jarratt, BIT
11, 1971): a secant through the bracket's ends, halving the function value kept at an end
that stays twice in a row, which gives superlinear convergence on smooth functions; a
bisection whenever the bracket has not halved over the last two iterations keeps the worst
case within three times that of bisection. The result is within ``xtol + rtol |x|`` of a
sign change of ``f``.
"""

from __future__ import annotations

import math
from collections.abc import Callable

__all__ = ["bracketed_root"]


def bracketed_root(f: Callable[[float], float], lo: float, hi: float, xtol: float = 1e-12,
                   rtol: float = 4.0 * 2.0 ** -52, maxiter: int = 200) -> float:
    """A root of ``f`` in [lo, hi]; ``f(lo)`` and ``f(hi)`` must differ in sign (ValueError
    otherwise, or if ``f`` is not finite at an end)."""
    f_lo, f_hi = f(lo), f(hi)
    if not (math.isfinite(f_lo) and math.isfinite(f_hi)):
        raise ValueError(f"f is not finite at the bracket [{lo!r}, {hi!r}]")
    if f_lo == 0.0:
        return lo
    if f_hi == 0.0:
        return hi
    if (f_lo > 0.0) == (f_hi > 0.0):
        raise ValueError(f"f({lo!r}) and f({hi!r}) have the same sign")
    kept = 0                      # -1: lo kept last step, +1: hi kept last step
    widths = [math.inf, hi - lo]  # the bracket two iterations ago and one iteration ago
    x = lo
    for _ in range(maxiter):
        x = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        if not lo < x < hi or hi - lo > 0.5 * widths[0]:
            x = 0.5 * (lo + hi)
        widths = [widths[1], hi - lo]
        f_x = f(x)
        if f_x == 0.0:
            return x
        if (f_x > 0.0) == (f_hi > 0.0):
            hi, f_hi = x, f_x
            if kept == -1:
                f_lo *= 0.5
            kept = -1
        else:
            lo, f_lo = x, f_x
            if kept == 1:
                f_hi *= 0.5
            kept = 1
        if hi - lo <= xtol + rtol * abs(x):
            break
    return x
