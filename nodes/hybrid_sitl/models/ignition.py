"""Grain ignition: the grain lights only with the igniter burning and oxidiser flowing.

Model (Stanford paper Table 1 ignition sequence: igniter first, then the main valve; HRPC
section 4 notes a hard start risk): the igniter burns from the moment it is energised for at
most ``igniter_burn_time_s`` (a pyrotechnic charge is spent once burnt). The grain lights once
the igniter has been burning *and* the oxidiser mass flow has exceeded
``min_oxidiser_flow_kg_s`` together for ``ignition_delay_s`` without interruption. A lit grain
stays lit while the oxidiser flows; it goes out (flameout) when the flow drops below the
threshold or the grain burns through, and it can be relit only by a burning igniter.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from hybrid_sitl.models.errors import require_non_negative, require_positive

__all__ = ["GrainIgnitionParams", "IgnitionState", "advance", "command", "time_to_ignition_s"]


@dataclass(frozen=True, slots=True)
class GrainIgnitionParams:
    """The physical ignition of the grain: thresholds and timing (the motor's ``ignition.*``;
    the flight computer's ignition *sequence* is ``IgnitionSequenceParams``)."""

    ignition_delay_s: float = 0.1
    min_oxidiser_flow_kg_s: float = 0.01
    igniter_burn_time_s: float = 5.0

    def __post_init__(self) -> None:
        require_non_negative("ignition_delay_s", self.ignition_delay_s)
        require_positive("min_oxidiser_flow_kg_s", self.min_oxidiser_flow_kg_s)
        require_positive("igniter_burn_time_s", self.igniter_burn_time_s)


@dataclass(frozen=True, slots=True)
class IgnitionState:
    """Igniter and flame state."""

    igniter_energised: bool = False
    igniter_used_s: float = 0.0        # time the igniter has burned so far
    exposure_s: float = 0.0            # igniter burning and oxidiser flowing, uninterrupted
    lit: bool = False
    ignition_count: int = 0

    def igniter_burning(self, params: GrainIgnitionParams) -> bool:
        """True while the igniter is energised and not yet spent."""
        return self.igniter_energised and self.igniter_used_s < params.igniter_burn_time_s


def command(state: IgnitionState, fire: bool) -> IgnitionState:
    """Apply an /fc/igniter_cmd ``fire`` value."""
    return replace(state, igniter_energised=bool(fire))


def advance(state: IgnitionState, oxidiser_mass_flow_kg_s: float, can_burn: bool, dt_s: float,
            params: GrainIgnitionParams) -> IgnitionState:
    """Advance the ignition state by ``dt_s`` with constant oxidiser flow.

    ``can_burn`` is False once the grain is burnt through (no fuel: no flame).
    """
    flowing = oxidiser_mass_flow_kg_s >= params.min_oxidiser_flow_kg_s
    burning = state.igniter_burning(params)
    used = state.igniter_used_s + (dt_s if state.igniter_energised else 0.0)
    lit, count, exposure = state.lit, state.ignition_count, state.exposure_s
    if lit and (not flowing or not can_burn):
        lit, exposure = False, 0.0
    elif not lit:
        exposure = exposure + dt_s if (burning and flowing and can_burn) else 0.0
        if burning and flowing and can_burn and exposure >= params.ignition_delay_s - 1e-12:
            lit, count = True, count + 1
    return IgnitionState(state.igniter_energised, used, exposure, lit, count)


def time_to_ignition_s(state: IgnitionState, oxidiser_mass_flow_kg_s: float, can_burn: bool,
                       params: GrainIgnitionParams) -> float:
    """Time [s] until the grain lights if nothing changes (inf if it will not)."""
    if state.lit or not can_burn or not state.igniter_burning(params) \
            or oxidiser_mass_flow_kg_s < params.min_oxidiser_flow_kg_s:
        return float("inf")
    left = params.ignition_delay_s - state.exposure_s
    if state.igniter_used_s + left > params.igniter_burn_time_s:
        return float("inf")
    return max(left, 0.0)
