"""Valve timing, the USU 4.2 transducer lag, and HRPC's prescribed flow methods."""

from __future__ import annotations

import numpy as np
import pytest

from hybrid_sitl.models import feed_system as fs
from hybrid_sitl.models import flow_methods as fm
from hybrid_sitl.models import pressure_transducer as pt
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.injector import InjectorParams
from hybrid_sitl.models.tank_common import Phase, TankParams
from hybrid_sitl.models.valve import ValveParams, mean_position, slew

VALVE = ValveParams(opening_time_s=0.15, closing_time_s=0.3)


def test_valve_opens_in_its_stroke_time() -> None:
    """From closed, command 1: position 0.5 at 75 ms, 1 at 150 ms and not before (1 ms
    steps: 149 ms -> 0.9933)."""
    pos = 0.0
    trace = []
    for _ in range(200):
        pos = slew(pos, 1.0, 0.001, VALVE)
        trace.append(pos)
    assert trace[74] == pytest.approx(0.5, abs=1e-9)
    assert trace[148] == pytest.approx(149 / 150, abs=1e-9)
    assert trace[149] == pytest.approx(1.0, abs=1e-12)
    assert trace[-1] == 1.0


def test_valve_closes_and_throttles() -> None:
    """Closing takes closing_time_s per full stroke; a command of 0.4 stops at 0.4."""
    assert slew(1.0, 0.0, 0.15, VALVE) == pytest.approx(0.5, abs=1e-12)
    assert slew(1.0, 0.4, 1.0, VALVE) == pytest.approx(0.4, abs=1e-12)
    assert slew(0.0, 0.4, 1.0, VALVE) == pytest.approx(0.4, abs=1e-12)


def test_valve_mean_position_is_the_time_average() -> None:
    """Opening from 0 over 0.2 s: moving 0.15 s (mean 0.5) then open 0.05 s ->
    (0.5 * 0.15 + 1.0 * 0.05) / 0.2 = 0.625."""
    assert mean_position(0.0, 1.0, 0.2, VALVE) == pytest.approx(0.625, rel=1e-12)
    assert mean_position(0.3, 0.3, 0.2, VALVE) == 0.3


def test_transducer_step_response_is_usu_eq_4_5() -> None:
    """Negative step 36 bar -> 1 bar through the zeta 1.7025, w_n 31.12 rad/s lag, sampled
    at 1 kHz and at 100 Hz: both match eq. 4.5 to 1e-9 relative at every sample (exact ZOH
    discretisation), e.g. 63 % of the drop reached near 0.1 s."""
    p = pt.TransducerParams()
    for dt in (0.001, 0.01):
        s = pt.initial_state(36e5)
        for k in range(1, int(0.5 / dt) + 1):
            s = pt.advance(s, 1e5, dt, p)
            ref = pt.step_response_pa(k * dt, 36e5, 1e5, 1.7025, 31.12)
            assert s.pressure_pa == pytest.approx(ref, rel=1e-9)
    at_100ms = pt.step_response_pa(0.1, 36e5, 1e5, 1.7025, 31.12)
    assert 0.30 < (at_100ms - 1e5) / 35e5 < 0.45


def test_transducer_noise_is_seeded_with_the_stated_std() -> None:
    """20000 readings at rest: mean = bias (within 4 sigma/sqrt(n)), std within 2 %; the same
    seed gives the same numbers."""
    p = pt.TransducerParams(noise_std_pa=5000.0, bias_pa=1000.0)
    s = pt.initial_state(50e5)
    r = np.array([pt.reading(s, p, np.random.default_rng(7)) for _ in range(1)])
    rng = np.random.default_rng(7)
    x = np.array([pt.reading(s, p, rng) for _ in range(20000)])
    assert abs(x.mean() - 50e5 - 1000.0) < 4 * 5000 / np.sqrt(20000)
    assert x.std() == pytest.approx(5000.0, rel=0.02)
    assert x[0] == r[0]


def _feed(method: fm.Method, flow: fm.FlowMethodParams, mode: str = "ideal") -> fs.FeedParams:
    tank = TankParams(0.010, 5.0, 0.0, 290.0)
    return fs.FeedParams(mode=mode, method=method, tank=tank,
                         injector=InjectorParams("spi", 8, 0.002, 0.7, 2e5),
                         valve=ValveParams(0.0, 0.0, 1.0), flow=flow)


def _run(p: fs.FeedParams, t_end: float, pc: float = 20e5) -> list[fs.FeedReport]:
    s = fs.initial_state(p)
    out = []
    for _ in range(round(t_end / 0.005)):
        s, r = fs.step(s, p, 0.005, pc, 1.0)
        out.append(r)
    return out


def test_constant_mass_flow_method() -> None:
    """0.4 kg/s for 2 s expels 0.8 kg (1e-9); the tank model still gives P and T (cooling)."""
    p = _feed("constant_mass_flow", fm.FlowMethodParams(mass_flow_kg_s=0.4))
    r = _run(p, 2.0)
    assert r[-1].tank.n2o_expelled_kg == pytest.approx(0.8, rel=1e-9)
    assert r[-1].n2o_mass_flow_kg_s == pytest.approx(0.4, rel=1e-9)
    assert r[-1].tank.temperature_k < 290.0


def test_throttled_mass_flow_method() -> None:
    """Schedule 100 % for 1 s then 50 %: 0.4 + 0.2 = 0.6 kg after 2 s (1e-9)."""
    p = _feed("throttled_mass_flow", fm.FlowMethodParams(
        mass_flow_kg_s=0.4, throttle_time_s=(0.0, 1.0), throttle_fraction=(1.0, 0.5)))
    r = _run(p, 2.0)
    assert r[-1].tank.n2o_expelled_kg == pytest.approx(0.6, rel=1e-9)
    assert r[-1].n2o_mass_flow_kg_s == pytest.approx(0.2, rel=1e-9)


def test_constant_tank_pressure_method() -> None:
    """P_T = 45 bar held: mdot = CdA sqrt(2 rho (45 - 2 - 20) bar) exactly, until the 5 kg of
    liquid is gone (t = 5 / mdot), then EMPTY with 5 kg expelled (1e-9)."""
    p = _feed("constant_tank_pressure", fm.FlowMethodParams(tank_pressure_pa=45e5))
    r = _run(p, 6.0)
    rho = r[0].tank.liquid_density_kg_m3
    mdot = 0.7 * p.injector.area_m2 * np.sqrt(2 * rho * 23e5)
    assert r[10].n2o_mass_flow_kg_s == pytest.approx(mdot, rel=1e-9)
    assert r[10].tank.pressure_pa == 45e5
    t_empty = 5.0 / mdot
    assert t_empty < 6.0
    assert r[-1].phase is Phase.EMPTY
    assert r[-1].tank.n2o_expelled_kg == pytest.approx(5.0, rel=1e-9)


def test_polynomial_tank_pressure_method() -> None:
    """P_T(t) = 45 bar - 2 bar/s t + 0.1 bar/s^2 t^2 evaluated at the burn time."""
    p = _feed("polynomial_tank_pressure",
              fm.FlowMethodParams(pressure_poly_pa=(45e5, -2e5, 0.1e5)))
    r = _run(p, 1.0)
    assert r[-1].tank.pressure_pa == pytest.approx(45e5 - 2e5 + 0.1e5, rel=1e-12)
    assert fm.prescribed_pressure("polynomial_tank_pressure", p.flow, 3.0) == pytest.approx(
        45e5 - 6e5 + 0.9e5, rel=1e-12)


def test_bad_flow_method_parameters() -> None:
    """Mismatched schedule lengths, non-increasing times, fraction > 1: ParameterError."""
    with pytest.raises(ParameterError):
        fm.FlowMethodParams(throttle_time_s=(0.0, 1.0), throttle_fraction=(1.0,))
    with pytest.raises(ParameterError):
        fm.FlowMethodParams(throttle_time_s=(1.0, 1.0), throttle_fraction=(1.0, 0.5))
    with pytest.raises(ParameterError) as exc:
        fm.FlowMethodParams(throttle_time_s=(0.0,), throttle_fraction=(1.5,))
    assert exc.value.param == "throttle_fraction[0]"


@pytest.mark.parametrize("dt", [1e-4, 0.005, 0.02, 0.1, 1.0])
def test_transducer_zoh_matrix_exponential_is_scipy_expm(dt: float) -> None:
    """The transducer's own matrix exponential (scaling and squaring of a Taylor series)
    against scipy.linalg.expm on its ZOH matrix, 0.1 ms to 1 s: within 1e-12 of the norm."""
    expm = pytest.importorskip("scipy.linalg").expm
    w, z = 31.12, 1.7025
    m = np.zeros((3, 3))
    m[:2, :2] = np.array([[0.0, 1.0], [-w * w, -2.0 * z * w]]) * dt
    m[:2, 2:] = np.array([[0.0], [w * w]]) * dt
    ref = expm(m)
    assert np.max(np.abs(pt._expm(m) - ref)) <= 1e-12 * np.max(np.abs(ref))


def test_valve_time_to_reach_and_command_position() -> None:
    """time_to_reach: opening 0 -> 1 in 0.15 s reaches 0.2 after 0.03 s; closing 1 -> 0 in
    0.3 s reaches 0.5 after 0.15 s; a target beyond the command is never reached, one
    behind the motion at once. command_position clamps and ignores NaN."""
    from hybrid_sitl.models.valve import command_position, time_to_reach

    assert time_to_reach(0.0, 1.0, 0.2, VALVE) == pytest.approx(0.03, rel=1e-12)
    assert time_to_reach(1.0, 0.0, 0.5, VALVE) == pytest.approx(0.15, rel=1e-12)
    assert time_to_reach(0.0, 0.4, 0.5, VALVE) == float("inf")
    assert time_to_reach(0.6, 1.0, 0.5, VALVE) == 0.0
    assert time_to_reach(0.5, 0.5, 0.7, VALVE) == float("inf")
    assert slew(0.0, 1.0, 0.03, VALVE) == pytest.approx(0.2, rel=1e-12)
    assert command_position(1.7, 0.3) == 1.0 and command_position(-2.0, 0.3) == 0.0
    assert command_position(float("nan"), 0.3) == 0.3
