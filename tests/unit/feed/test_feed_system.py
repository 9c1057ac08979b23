"""Feed system: conservation through liquid -> vapour -> empty, timing, step independence."""

from __future__ import annotations

from dataclasses import replace

import pytest

from hybrid_sitl.models import feed_system as fs
from hybrid_sitl.models.injector import InjectorParams
from hybrid_sitl.models.tank_common import Phase, TankParams
from hybrid_sitl.models.valve import ValveParams

LOAD = TankParams(0.002, 1.2, 0.0005, 290.0, 1.0)


def _params(mode: str, model: str = "spi", substep: float = 0.005) -> fs.FeedParams:
    return fs.FeedParams(mode=mode, tank=LOAD, injector=InjectorParams(model, 2, 0.0015, 0.7, 1e5),
                         valve=ValveParams(0.1, 0.1, 0.0), max_substep_s=substep)


def _blowdown(p: fs.FeedParams, dt: float = 0.005, pc: float = 20e5, t_end: float = 30.0):
    s = fs.initial_state(p)
    phases: list[tuple[Phase, float]] = []
    t = 0.0
    flow_integral = [0.0, 0.0]
    while t < t_end:
        s, r = fs.step(s, p, dt, pc, 1.0)
        t += dt
        flow_integral[0] += r.n2o_mass_flow_kg_s * dt
        flow_integral[1] += r.helium_mass_flow_kg_s * dt
        if not phases or phases[-1][0] is not r.phase:
            phases.append((r.phase, t))
        if r.phase is Phase.EMPTY:
            break
    return s, r, phases, flow_integral


@pytest.mark.parametrize("mode", ["ideal", "real"])
def test_conservation_through_all_phases(mode: str) -> None:
    """1.2 kg N2O + 0.5 g He blown down into 20 bar through LIQUID, VAPOUR and EMPTY:
    loaded = remaining + expelled to 1e-6 relative for N2O and helium (measured ~1e-14),
    and the published step-average flows integrate to the expelled totals (1e-9)."""
    _, r, phases, integral = _blowdown(_params(mode))
    assert [ph for ph, _ in phases] == [Phase.LIQUID, Phase.VAPOUR, Phase.EMPTY]
    tp = r.tank
    n2o = tp.liquid_mass_kg + tp.vapour_mass_kg + tp.n2o_expelled_kg
    he = tp.helium_mass_kg + tp.helium_expelled_kg
    assert n2o == pytest.approx(1.2, rel=1e-6)
    assert he == pytest.approx(0.0005, rel=1e-6)
    assert integral[0] == pytest.approx(tp.n2o_expelled_kg, rel=1e-9)
    assert integral[1] == pytest.approx(tp.helium_expelled_kg, rel=1e-9)
    assert tp.helium_expelled_kg > 0.0            # helium leaves in the vapour phase only
    # EMPTY: the tank can no longer push into the chamber (P_T - loss = Pc).
    assert tp.pressure_pa - 1e5 == pytest.approx(20e5, rel=1e-3)


@pytest.mark.parametrize("mode", ["ideal", "real"])
def test_no_helium_leaves_during_the_liquid_phase(mode: str) -> None:
    """While liquid covers the outlet only N2O leaves (helium expelled exactly 0)."""
    p = _params(mode)
    s = fs.initial_state(p)
    for _ in range(400):
        s, r = fs.step(s, p, 0.005, 20e5, 1.0)
    assert r.phase is Phase.LIQUID
    assert r.tank.helium_expelled_kg == 0.0
    assert r.tank.n2o_expelled_kg > 0.3


def test_ideal_depletion_time_does_not_depend_on_the_bus_step() -> None:
    """Liquid depletion with a 20 ms bus (5 ms substeps) vs 2 ms (2 ms): within one bus step."""
    _, _, a, _ = _blowdown(_params("ideal"), dt=0.02, t_end=8.0)
    _, _, b, _ = _blowdown(_params("ideal", substep=0.002), dt=0.002, t_end=8.0)
    assert a[1][1] == pytest.approx(b[1][1], abs=0.021)


def test_real_depletion_time_does_not_depend_on_the_bus_step() -> None:
    """Real model: 5 ms bus vs 20 ms bus with 5 ms substeps, depletion within one bus step."""
    _, _, a, _ = _blowdown(_params("real"), dt=0.005, t_end=8.0)
    _, _, b, _ = _blowdown(_params("real"), dt=0.02, t_end=8.0)
    assert a[1][0] is Phase.VAPOUR and b[1][0] is Phase.VAPOUR
    assert a[1][1] == pytest.approx(b[1][1], abs=0.021)


def test_closed_valve_holds_everything() -> None:
    """Valve closed (command 0): no flow, no change of state for 1 s (exact)."""
    p = _params("real")
    s0 = fs.initial_state(p)
    s = s0
    for _ in range(200):
        s, r = fs.step(s, p, 0.005, 1e5, 0.0)
    assert r.n2o_mass_flow_kg_s == 0.0 and r.valve_position == 0.0
    assert s.tank.n2o_kg == s0.tank.n2o_kg and s.tank.energy_j == s0.tank.energy_j


def test_no_backflow_when_chamber_above_tank() -> None:
    """Chamber at 80 bar, above the 52 bar tank: flow exactly 0, tank unchanged."""
    p = _params("ideal")
    s0 = fs.initial_state(p)
    s, r = fs.step(s0, p, 0.5, 80e5, 1.0)
    assert r.n2o_mass_flow_kg_s == 0.0
    assert s.tank.liquid_mol == s0.tank.liquid_mol


@pytest.mark.parametrize("model", ["hem", "dyer"])
def test_two_phase_injector_models_run_to_depletion(model: str) -> None:
    """HEM and Dyer drain the same load more slowly than SPI (lower flux for saturated
    liquid), and conserve mass to 1e-6."""
    _, _, spi, _ = _blowdown(_params("ideal", "spi", 0.02), dt=0.02, t_end=20.0)
    _, r, other, _ = _blowdown(_params("ideal", model, 0.02), dt=0.02, t_end=40.0)
    assert other[1][0] is Phase.VAPOUR
    assert other[1][1] > spi[1][1]
    tp = r.tank
    assert tp.liquid_mass_kg + tp.vapour_mass_kg + tp.n2o_expelled_kg == pytest.approx(
        1.2, rel=1e-6)


def test_real_tank_vapour_phase_flow_is_smooth() -> None:
    """After the liquid runs out, N2O vapour (a wet fluid) re-condenses grams at the dew
    point. That mist leaves with the vapour: every vapour-phase step's flow within 1 % of
    the mean of its neighbours (drawn as liquid, single steps took 3-4 times the gas flow),
    the state marked ``liquid_depleted``, and mass still conserved to 1e-9. No wall and no
    helium (as the SSRP case): nothing keeps the vapour superheated."""
    p = replace(_params("real"), tank=TankParams(0.002, 1.2, 0.0, 290.0, 0.0))
    s = fs.initial_state(p)
    assert not s.tank.liquid_depleted
    flows, vapour = [], []
    for _ in range(6000):
        s, r = fs.step(s, p, 0.005, 20e5, 1.0)
        flows.append(r.n2o_mass_flow_kg_s)
        vapour.append(r.phase is Phase.VAPOUR)
        if r.phase is Phase.EMPTY:
            break
    first = vapour.index(True)
    last = len(vapour) - 1 - vapour[::-1].index(True)
    assert last - first > 100                      # a long vapour phase was flown
    assert s.tank.liquid_depleted
    worst = max(abs(flows[k] - 0.5 * (flows[k - 1] + flows[k + 1])) / flows[k]
                for k in range(first + 3, last - 2))
    assert worst < 0.01, worst
    tp = r.tank
    assert tp.liquid_mass_kg + tp.vapour_mass_kg + tp.n2o_expelled_kg == pytest.approx(
        1.2, rel=1e-9)
