"""Ignition logic: igniter burning and oxidiser flowing for the ignition delay."""

from __future__ import annotations

import pytest

from hybrid_sitl.models import ignition as ign
from hybrid_sitl.models.errors import ParameterError

P = ign.GrainIgnitionParams(ignition_delay_s=0.1, min_oxidiser_flow_kg_s=0.01,
                            igniter_burn_time_s=2.0)


def _run(state, flow, seconds, dt=0.001, can_burn=True):
    for _ in range(round(seconds / dt)):
        state = ign.advance(state, flow, can_burn, dt, P)
    return state


def test_lights_after_the_delay_only_with_both():
    fired = ign.command(ign.IgnitionState(), True)
    assert not _run(fired, 0.0, 1.0).lit                      # igniter, no oxidiser
    assert not _run(ign.IgnitionState(), 1.0, 1.0).lit        # oxidiser, no igniter
    assert not _run(fired, 1.0, 0.098).lit                    # before the delay
    lit = _run(fired, 1.0, 0.101)
    assert lit.lit and lit.ignition_count == 1


def test_spent_igniter_cannot_light():
    fired = _run(ign.command(ign.IgnitionState(), True), 0.0, 2.05)
    assert not fired.igniter_burning(P)
    assert not _run(fired, 1.0, 1.0).lit


def test_flameout_without_flow_and_after_burn_through():
    lit = _run(ign.command(ign.IgnitionState(), True), 1.0, 0.2)
    lit = ign.command(lit, False)
    assert lit.lit
    assert not _run(lit, 0.0, 0.001).lit
    assert not _run(lit, 1.0, 0.001, can_burn=False).lit
    assert _run(lit, 1.0, 0.5).lit                            # still lit while flowing


def test_interrupted_exposure_restarts_the_delay():
    s = _run(ign.command(ign.IgnitionState(), True), 1.0, 0.06)
    s = _run(s, 0.0, 0.01)
    s = _run(s, 1.0, 0.06)
    assert not s.lit
    assert _run(s, 1.0, 0.05).lit


def test_bad_params():
    with pytest.raises(ParameterError):
        ign.GrainIgnitionParams(ignition_delay_s=-1.0)
    with pytest.raises(ParameterError):
        ign.GrainIgnitionParams(min_oxidiser_flow_kg_s=0.0)
