"""Pressure transducer behind a pneumatic tube: second-order lag plus noise (USU section 4.2).

Whitmore and Fox (via the USU thesis, section 4.2-4.3) model the tube/transducer as a linear
second-order system; the sensed pressure y follows the true pressure u as

    y'' + 2 zeta w_n y' + w_n^2 y = w_n^2 u,

over-damped in the USU data: zeta = 1.7025, w_n = 31.12 rad/s (Table 4.1 means). Its response
to a step from P_0ss down to P_inf is USU eq. 4.5,

    y(t) = P_inf + (P_0ss - P_inf) e^(-zeta w_n t) [zeta / sqrt(zeta^2 - 1)
           sinh(sqrt(zeta^2 - 1) w_n t) + cosh(sqrt(zeta^2 - 1) w_n t)],

which the unit test checks. The filter is discretised exactly for an input held constant
over each interval (zero-order hold: matrix exponential), so the response does not depend
on the sample rate. Readings add seeded Gaussian noise and a constant bias.

:class:`PressureTransducer` samples one channel on the schedule every sensor uses
(``models.sampling.SampleClock``: sample k at k * round(1e9 / rate_hz) ns, stamped at its
own time): over a bus step it advances the filter to each sample time with the true
pressure held at its value at the end of each interval (the component gives the pressure
along the step, e.g. interpolated between its substeps), reads, and ends at the step's end.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from hybrid_sitl.models.errors import require, require_non_negative, require_positive
from hybrid_sitl.models.sampling import SampleClock
from hybrid_sitl.timebase import ns_to_s

__all__ = ["PressureTransducer", "TransducerParams", "TransducerState", "advance",
           "initial_state", "reading", "step_response_pa"]


@dataclass(frozen=True, slots=True)
class TransducerParams:
    """Lag, noise and sample rate of one pressure channel."""

    damping_ratio: float = 1.7025            # USU Table 4.1 mean
    natural_frequency_rad_s: float = 31.12   # USU Table 4.1 mean
    noise_std_pa: float = 0.0
    bias_pa: float = 0.0
    rate_hz: float = 100.0

    def __post_init__(self) -> None:
        require_positive("damping_ratio", self.damping_ratio)
        require_positive("natural_frequency_rad_s", self.natural_frequency_rad_s)
        require_non_negative("noise_std_pa", self.noise_std_pa)
        require(math.isfinite(self.bias_pa), "bias_pa", self.bias_pa, "must be finite")
        require_positive("rate_hz", self.rate_hz)


@dataclass(frozen=True, slots=True)
class TransducerState:
    """Sensed pressure and its rate (the filter state)."""

    pressure_pa: float
    rate_pa_s: float = 0.0


def initial_state(pressure_pa: float) -> TransducerState:
    """At rest at ``pressure_pa``."""
    return TransducerState(pressure_pa, 0.0)


def _expm(m: np.ndarray) -> np.ndarray:
    """Matrix exponential by scaling and squaring of a Taylor series (the 3 x 3 of the ZOH;
    scipy.linalg.expm would cost the run its import). Scaled to a norm below 0.5, 20 terms
    leave a truncation error below 1e-17 relative; tests check it against scipy."""
    norm = float(np.max(np.sum(np.abs(m), axis=1)))
    squarings = max(0, math.ceil(math.log2(norm / 0.5))) if norm > 0.5 else 0
    x = m / 2.0 ** squarings
    term = np.eye(len(m))
    out = term.copy()
    for n in range(1, 21):
        term = term @ x / n
        out = out + term
    for _ in range(squarings):
        out = out @ out
    return out


@lru_cache(maxsize=64)
def _zoh(zeta: float, wn: float, dt_s: float) -> tuple[float, float, float, float, float, float]:
    """The zero-order-hold discretisation over ``dt_s`` as floats (a_yy, a_yv, b_y, a_vy,
    a_vv, b_v), computed once per step size: the matrix exponential of [[A, B], [0, 0]] dt."""
    a = np.array([[0.0, 1.0], [-wn * wn, -2.0 * zeta * wn]])
    b = np.array([[0.0], [wn * wn]])
    m = np.zeros((3, 3))
    m[:2, :2] = a * dt_s
    m[:2, 2:] = b * dt_s
    e = _expm(m)
    return (float(e[0, 0]), float(e[0, 1]), float(e[0, 2]),
            float(e[1, 0]), float(e[1, 1]), float(e[1, 2]))


def advance(s: TransducerState, true_pressure_pa: float, dt_s: float,
            p: TransducerParams) -> TransducerState:
    """The filter state ``dt_s`` later with the true pressure held at ``true_pressure_pa``."""
    if dt_s <= 0.0:
        return s
    a_yy, a_yv, b_y, a_vy, a_vv, b_v = _zoh(p.damping_ratio, p.natural_frequency_rad_s, dt_s)
    y, v = s.pressure_pa, s.rate_pa_s
    return TransducerState(a_yy * y + a_yv * v + b_y * true_pressure_pa,
                           a_vy * y + a_vv * v + b_v * true_pressure_pa)


def reading(s: TransducerState, p: TransducerParams, rng: np.random.Generator) -> float:
    """One sample: lagged pressure + bias + N(0, noise_std_pa^2)."""
    noise = rng.normal(0.0, p.noise_std_pa) if p.noise_std_pa > 0.0 else 0.0
    return s.pressure_pa + p.bias_pa + noise


def step_response_pa(t_s: float, p0_pa: float, p_inf_pa: float, zeta: float,
                     wn: float) -> float:
    """USU eq. 4.5 (over-damped, zeta > 1): the analytic decay from p0 to p_inf."""
    q = math.sqrt(zeta * zeta - 1.0)
    return p_inf_pa + (p0_pa - p_inf_pa) * math.exp(-zeta * wn * t_s) * (
        zeta / q * math.sinh(q * wn * t_s) + math.cosh(q * wn * t_s))


class PressureTransducer:
    """One pressure channel: the lag filter, its sample schedule and its noise."""

    def __init__(self, params: TransducerParams, rng: np.random.Generator,
                 pressure_pa: float) -> None:
        self.params = params
        self.clock = SampleClock(params.rate_hz)
        self.state = initial_state(pressure_pa)
        self.t_ns = 0
        self._rng = rng
        self.variance_pa2 = params.noise_std_pa ** 2

    def samples(self, t_ns: int, pressure_pa: Callable[[int], float] | float
                ) -> list[tuple[int, float]]:
        """(stamp [ns], reading [Pa]) of every sample due by ``t_ns``; the filter ends at
        ``t_ns``. ``pressure_pa``: the true pressure, constant or as a function of time
        [ns] over the step (each interval holds its end value)."""
        at = pressure_pa if callable(pressure_pa) else (lambda _t, p=pressure_pa: p)
        out = []
        p = self.params
        for stamp in self.clock.stamps(t_ns):
            self.state = advance(self.state, at(stamp), ns_to_s(stamp - self.t_ns), p)
            self.t_ns = stamp
            out.append((stamp, float(reading(self.state, p, self._rng))))
        self.state = advance(self.state, at(t_ns), ns_to_s(t_ns - self.t_ns), p)
        self.t_ns = t_ns
        return out
