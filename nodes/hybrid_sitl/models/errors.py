"""Errors raised by the models. One class per failure kind; no model prints or exits."""

from __future__ import annotations

from typing import Any


class ParameterError(ValueError):
    """A parameter is outside its allowed range.

    ``param`` is the dotted parameter name relative to the object that raised it; callers
    that know more context (the node, the file) prefix it with :meth:`prefixed`.
    """

    def __init__(self, param: str, value: Any, allowed: str) -> None:
        self.param = param
        self.value = value
        self.allowed = allowed
        super().__init__(f"{param} = {value!r}: {allowed}")

    def prefixed(self, prefix: str) -> ParameterError:
        """Return the same error with ``prefix.`` in front of the parameter name."""
        return ParameterError(f"{prefix}.{self.param}" if prefix else self.param,
                              self.value, self.allowed)


class ModelWarning(UserWarning):
    """A model left its validated envelope (e.g. thermochemistry table clamped). The text
    is one line saying what it means for the result (the run shows it as a warning)."""


class ModelNotice(ModelWarning):
    """A note known to be harmless (e.g. a table's unconverged points filled from their
    neighbours): the run puts it in the debug log."""


def require(ok: bool, param: str, value: Any, allowed: str) -> None:
    """Raise :class:`ParameterError` unless ``ok``. ``allowed`` says what would be valid."""
    if not ok:
        raise ParameterError(param, value, allowed)


def require_positive(param: str, value: float) -> None:
    """Raise unless ``value`` > 0."""
    require(value > 0.0, param, value, "must be > 0")


def require_non_negative(param: str, value: float) -> None:
    """Raise unless ``value`` >= 0."""
    require(value >= 0.0, param, value, "must be >= 0")


def require_range(param: str, value: float, lo: float, hi: float) -> None:
    """Raise unless lo <= value <= hi."""
    require(lo <= value <= hi, param, value, f"must be in [{lo:g}, {hi:g}]")
