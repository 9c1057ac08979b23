"""Thrust-curve motor: a measured or commercial curve (RASP .eng or CSV), no chamber model.

RASP .eng format: ';' comment lines, one header line
``name diameter_mm length_mm delays propellant_mass_kg total_mass_kg manufacturer``, then
``time_s thrust_n`` pairs. CSV: ``time_s,thrust_n`` rows (a non-numeric header row is
skipped); the propellant mass then comes from the caller. The thrust is linearly interpolated
and zero outside the curve (a point at t = 0 with zero thrust is implied). Propellant is
consumed in proportion to impulse delivered (the usual convention for RASP curves).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hybrid_sitl.models.errors import ParameterError, require

__all__ = ["ThrustCurve", "load"]


@dataclass(frozen=True, slots=True)
class ThrustCurve:
    """A thrust curve: times [s] from ignition, thrusts [N], propellant mass [kg].

    The knots (with the implied zero-thrust point at t = 0), the slope of every segment and
    the impulse delivered up to every knot are computed once at construction, so a query
    costs one bisection: :meth:`thrust_at` is the same arithmetic as ``numpy.interp``
    and :meth:`impulse_to` the same as ``numpy.trapezoid`` over the knots up to the query
    time (bit for bit while that is fewer than 8 segments; numpy sums longer arrays
    pairwise, which differs in the last digits).
    """

    time_s: tuple[float, ...]
    thrust_n: tuple[float, ...]
    propellant_mass_kg: float
    name: str = ""
    # Derived in __post_init__ (not parameters): knots, segment slopes [N/s], impulse
    # [N s] from ignition to each knot.
    _knot_time_s: tuple[float, ...] = field(init=False, repr=False, compare=False)
    _knot_thrust_n: tuple[float, ...] = field(init=False, repr=False, compare=False)
    _slope_n_s: tuple[float, ...] = field(init=False, repr=False, compare=False)
    _knot_impulse_ns: tuple[float, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        require(len(self.time_s) >= 2, "time_s", self.time_s, "needs at least 2 points")
        require(len(self.thrust_n) == len(self.time_s), "thrust_n", self.thrust_n,
                "needs one value per time")
        require(bool(np.all(np.isfinite(self.time_s))), "time_s", self.time_s,
                "must all be finite")
        require(bool(np.all(np.isfinite(self.thrust_n))), "thrust_n", self.thrust_n,
                "must all be finite")
        require(bool(np.all(np.diff(self.time_s) > 0)), "time_s", self.time_s,
                "must increase strictly")
        require(self.time_s[0] >= 0.0, "time_s", self.time_s[0], "must start at >= 0")
        require(bool(np.all(np.asarray(self.thrust_n) >= 0)), "thrust_n", self.thrust_n,
                "must all be >= 0")
        require(math.isfinite(self.propellant_mass_kg) and self.propellant_mass_kg >= 0.0,
                "propellant_mass_kg", self.propellant_mass_kg, "must be finite and >= 0")
        t = [float(x) for x in self.time_s]
        f = [float(x) for x in self.thrust_n]
        if t[0] > 0.0:
            t, f = [0.0, *t], [0.0, *f]
        # The expressions of numpy.interp and numpy.trapezoid, segment by segment.
        slopes = [(f[k + 1] - f[k]) / (t[k + 1] - t[k]) for k in range(len(t) - 1)]
        impulse = [0.0]
        for k in range(len(t) - 1):
            impulse.append(impulse[-1] + (t[k + 1] - t[k]) * (f[k + 1] + f[k]) / 2.0)
        object.__setattr__(self, "_knot_time_s", tuple(t))
        object.__setattr__(self, "_knot_thrust_n", tuple(f))
        object.__setattr__(self, "_slope_n_s", tuple(slopes))
        object.__setattr__(self, "_knot_impulse_ns", tuple(impulse))

    @property
    def burn_time_s(self) -> float:
        return float(self.time_s[-1])

    def state_at(self, t_s: float) -> tuple[float, float, float]:
        """(thrust [N], impulse delivered [N s], propellant left [kg]) at ``t_s`` after
        ignition, with one bisection: :meth:`thrust_at`, :meth:`impulse_to` and
        :meth:`propellant_left_kg` together."""
        knots, thrusts = self._knot_time_s, self._knot_thrust_n
        total = self._knot_impulse_ns[-1]
        if t_s >= knots[-1]:
            thrust = thrusts[-1] if t_s == knots[-1] else 0.0
            impulse = total
        else:
            j = bisect_right(knots, t_s) - 1     # knot j <= t_s < knot j + 1 (knot 0 is t = 0)
            if j < 0:
                thrust = impulse = 0.0
            else:
                t_j, thrust_j = knots[j], thrusts[j]
                # numpy.interp's expression, then the trapezoid of the segment's part
                thrust = thrust_j if t_j == t_s else self._slope_n_s[j] * (t_s - t_j) + thrust_j
                impulse = self._knot_impulse_ns[j] + (t_s - t_j) * (thrust + thrust_j) / 2.0
        if total <= 0.0:
            return thrust, impulse, self.propellant_mass_kg
        return thrust, impulse, self.propellant_mass_kg * (1.0 - impulse / total)

    def thrust_at(self, t_s: float) -> float:
        """Thrust [N] at ``t_s`` after ignition (0 before and after the curve)."""
        return self.state_at(t_s)[0]

    def impulse_to(self, t_s: float) -> float:
        """Impulse [N s] delivered from ignition to ``t_s`` (exact for the linear curve)."""
        return self.state_at(t_s)[1]

    @property
    def total_impulse_n_s(self) -> float:
        return self._knot_impulse_ns[-1]

    def propellant_left_kg(self, t_s: float) -> float:
        """Propellant mass [kg] left at ``t_s`` (consumed in proportion to impulse)."""
        return self.state_at(t_s)[2]


def _pairs(lines: list[str], path: Path) -> tuple[list[float], list[float]]:
    times, thrusts = [], []
    for n, line in enumerate(lines):
        parts = line.replace(",", " ").split()
        if not parts:
            continue
        try:
            t, f = float(parts[0]), float(parts[1])
        except (ValueError, IndexError):
            if n == 0:
                continue           # CSV header row
            raise ParameterError("thrust_curve.file", str(path),
                                 f"line {n + 1}: expected 'time thrust'") from None
        if not (math.isfinite(t) and math.isfinite(f)):
            raise ParameterError("thrust_curve.file", str(path),
                                 f"line {n + 1}: time and thrust must be finite numbers")
        times.append(t)
        thrusts.append(f)
    return times, thrusts


def load(path: Path, propellant_mass_kg: float | None = None) -> ThrustCurve:
    """Read a .eng (propellant mass from its header) or .csv curve (mass must be given).

    A positive ``propellant_mass_kg`` overrides the .eng header.
    """
    try:
        text = Path(path).read_text()
    except OSError as exc:
        raise ParameterError("thrust_curve.file", str(path),
                             f"cannot read ({exc.strerror})") from None
    lines = [ln.strip() for ln in text.splitlines()
             if ln.strip() and not ln.strip().startswith(";")]
    if Path(path).suffix.lower() == ".eng":
        require(len(lines) >= 3, "thrust_curve.file", str(path), "needs a header and points")
        header = lines[0].split()
        require(len(header) >= 7, "thrust_curve.file", str(path),
                "RASP header needs 7 fields: name dia len delays prop_kg total_kg mfr")
        try:
            mass = float(header[4])
        except ValueError:
            raise ParameterError("thrust_curve.file", str(path),
                                 "RASP header: propellant mass (5th field) must be a number"
                                 ) from None
        if propellant_mass_kg is not None and propellant_mass_kg > 0.0:
            mass = propellant_mass_kg
        times, thrusts = _pairs(lines[1:], path)
        return ThrustCurve(tuple(times), tuple(thrusts), mass, header[0])
    if propellant_mass_kg is None or not propellant_mass_kg > 0.0:
        raise ParameterError("thrust_curve.propellant_mass_kg", propellant_mass_kg,
                             "must be > 0 for a CSV curve (it carries no mass)")
    times, thrusts = _pairs(lines, path)
    return ThrustCurve(tuple(times), tuple(thrusts), float(propellant_mass_kg),
                       Path(path).stem)
