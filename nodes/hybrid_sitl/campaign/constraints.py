"""The optimiser's command-line expressions, parsed by regular expressions (nothing is
evaluated as code).

- ``--vary NAME=LO:HI``: a design parameter by its dotted path (``campaign.paths``) and its
  range, ``LO < HI``, both finite numbers.
- ``--constraint FIGURE OP LIMIT``: a summary figure (``max_acceleration_m_s2``), one of
  ``<``, ``<=``, ``>``, ``>=``, and a finite number: ``max_acceleration_m_s2<150``,
  ``rail_exit_speed_m_s >= 20``. ``<`` and ``<=`` mean the same (a continuous figure: an
  optimum lies on an active constraint's limit): a constraint is satisfied when the figure
  is inside its limit or on it, within ``TOLERANCE`` of the limit's size.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from hybrid_sitl.params import ScenarioError

__all__ = ["Constraint", "parse_constraint", "parse_number", "parse_vary"]

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_CONSTRAINT = re.compile(rf"^\s*([a-z_][a-z0-9_]*)\s*(<=|>=|<|>)\s*({_NUMBER})\s*$")
_VARY = re.compile(rf"^\s*([a-z_][a-z0-9_.\[\]]*)\s*=\s*({_NUMBER})\s*:\s*({_NUMBER})\s*$")
TOLERANCE = 1e-6


def parse_number(text: str, what: str) -> float:
    """A finite number written as a decimal literal, or a one-line ScenarioError."""
    if re.fullmatch(_NUMBER, text.strip()) is None:
        raise ScenarioError(f"{what} {text!r}: not a number")
    value = float(text)
    if not math.isfinite(value):
        raise ScenarioError(f"{what} {text!r}: must be finite")
    return value


@dataclass(frozen=True, slots=True)
class Constraint:
    """``figure op limit``."""

    figure: str
    op: str
    limit: float

    @property
    def text(self) -> str:
        """As written (normalised spacing)."""
        return f"{self.figure} {self.op} {self.limit:g}"

    def margin(self, value: float) -> float:
        """How far ``value`` is inside the constraint (negative: violated by that much)."""
        return self.limit - value if self.op in ("<", "<=") else value - self.limit

    def satisfied(self, value: float | None) -> bool:
        """``value`` inside the limit or on it (module docstring); a missing figure
        satisfies nothing."""
        return (value is not None and math.isfinite(value)
                and self.margin(value) >= -TOLERANCE * max(abs(self.limit), 1.0))


def parse_constraint(text: str) -> Constraint:
    """``FIGURE OP LIMIT`` (module docstring), or a one-line ScenarioError."""
    m = _CONSTRAINT.match(text)
    if m is None:
        raise ScenarioError(f"--constraint {text!r}: expected FIGURE OP NUMBER with OP one of "
                            "<, <=, >, >= (e.g. max_acceleration_m_s2<150)")
    figure, op, number = m.groups()
    return Constraint(figure, op, parse_number(number, f"--constraint {figure} {op}"))


def parse_vary(text: str) -> tuple[str, float, float]:
    """``NAME=LO:HI`` (module docstring) as (path, lo, hi), or a one-line ScenarioError."""
    m = _VARY.match(text)
    if m is None:
        raise ScenarioError(f"--vary {text!r}: expected NAME=LO:HI "
                            "(e.g. motor.grain.port_diameter_m=0.03:0.045)")
    name, lo_text, hi_text = m.groups()
    lo = parse_number(lo_text, f"--vary {name} low")
    hi = parse_number(hi_text, f"--vary {name} high")
    if not lo < hi:
        raise ScenarioError(f"--vary {text}: the range must have LO < HI")
    return name, lo, hi
