"""Thrust-curve motor: a measured or commercial curve (RASP .eng or CSV), no chamber model.

RASP .eng format: ';' comment lines, one header line
``name diameter_mm length_mm delays propellant_mass_kg total_mass_kg manufacturer``, then
``time_s thrust_n`` pairs. CSV: ``time_s,thrust_n`` rows (a non-numeric header row is
skipped); the propellant mass then comes from the caller. The thrust is linearly interpolated
and zero outside the curve (a point at t = 0 with zero thrust is implied). Propellant is
consumed in proportion to impulse delivered (the usual convention for RASP curves).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hybrid_sitl.models.errors import ParameterError, require

__all__ = ["ThrustCurve", "load"]


@dataclass(frozen=True, slots=True)
class ThrustCurve:
    """A thrust curve: times [s] from ignition, thrusts [N], propellant mass [kg]."""

    time_s: tuple[float, ...]
    thrust_n: tuple[float, ...]
    propellant_mass_kg: float
    name: str = ""

    def __post_init__(self) -> None:
        require(len(self.time_s) >= 2, "time_s", self.time_s, "needs at least 2 points")
        require(len(self.thrust_n) == len(self.time_s), "thrust_n", self.thrust_n,
                "needs one value per time")
        require(bool(np.all(np.diff(self.time_s) > 0)), "time_s", self.time_s,
                "must increase strictly")
        require(self.time_s[0] >= 0.0, "time_s", self.time_s[0], "must start at >= 0")
        require(bool(np.all(np.asarray(self.thrust_n) >= 0)), "thrust_n", self.thrust_n,
                "must all be >= 0")
        require(self.propellant_mass_kg >= 0.0, "propellant_mass_kg", self.propellant_mass_kg,
                "must be >= 0")

    @property
    def burn_time_s(self) -> float:
        return float(self.time_s[-1])

    def _knots(self) -> tuple[np.ndarray, np.ndarray]:
        t = np.asarray(self.time_s, float)
        f = np.asarray(self.thrust_n, float)
        if t[0] > 0.0:
            t, f = np.concatenate([[0.0], t]), np.concatenate([[0.0], f])
        return t, f

    def thrust_at(self, t_s: float) -> float:
        """Thrust [N] at ``t_s`` after ignition (0 before and after the curve)."""
        if t_s < 0.0 or t_s > self.time_s[-1]:
            return 0.0
        t, f = self._knots()
        return float(np.interp(t_s, t, f))

    def impulse_to(self, t_s: float) -> float:
        """Impulse [N s] delivered from ignition to ``t_s`` (exact for the linear curve)."""
        t, f = self._knots()
        tc = min(max(t_s, 0.0), float(t[-1]))
        mask = t < tc
        ts = np.concatenate([t[mask], [tc]])
        fs = np.concatenate([f[mask], [np.interp(tc, t, f)]])
        return float(np.trapezoid(fs, ts)) if len(ts) > 1 else 0.0

    @property
    def total_impulse_ns(self) -> float:
        return self.impulse_to(self.burn_time_s)

    def propellant_left_kg(self, t_s: float) -> float:
        """Propellant mass [kg] left at ``t_s`` (consumed in proportion to impulse)."""
        total = self.total_impulse_ns
        if total <= 0.0:
            return self.propellant_mass_kg
        return self.propellant_mass_kg * (1.0 - self.impulse_to(t_s) / total)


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
        mass = float(header[4])
        if propellant_mass_kg is not None and propellant_mass_kg > 0.0:
            mass = propellant_mass_kg
        times, thrusts = _pairs(lines[1:], path)
        return ThrustCurve(tuple(times), tuple(thrusts), mass, header[0])
    require(propellant_mass_kg is not None and propellant_mass_kg > 0.0,
            "thrust_curve.propellant_mass_kg", propellant_mass_kg,
            "must be > 0 for a CSV curve (it carries no mass)")
    times, thrusts = _pairs(lines, path)
    return ThrustCurve(tuple(times), tuple(thrusts), float(propellant_mass_kg),
                       Path(path).stem)
