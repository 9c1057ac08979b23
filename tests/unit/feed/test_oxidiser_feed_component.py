"""The oxidiser_feed component: inputs, outputs, valve timing, sensor rate, seeding, params."""

from __future__ import annotations

import pytest

from hybrid_sitl import topics
from hybrid_sitl.components.oxidiser_feed import OxidiserFeed
from hybrid_sitl.messages import canonical
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.params import build

BASE = {
    "step_s": 0.005, "mode": "ideal",
    "tank": {"volume_m3": 0.002, "n2o_mass_kg": 1.2, "helium_mass_kg": 0.0005,
             "temperature_k": 290.0, "wall_mass_kg": 1.0},
    "tank_length_m": 0.5,
    "injector": {"model": "spi", "orifice_count": 2, "orifice_diameter_m": 0.0015,
                 "discharge_coefficient": 0.7, "feed_loss_pa": 1e5},
    "valve": {"opening_time_s": 0.15, "closing_time_s": 0.15, "initial_position": 0.0},
    "tank_pressure_sensor": {"rate_hz": 100.0, "noise_std_pa": 1000.0},
}
STEP_NS = 5_000_000


def _feed(**over: object) -> OxidiserFeed:
    cfg = {**BASE, **over}
    return OxidiserFeed(build(OxidiserFeed.Params, cfg), seed=4)


def _cmd(pos: float, t_ns: int = 0) -> dict:
    return {topics.VALVE_CMD: [{"header": {"stamp": t_ns, "frame_id": ""}, "position": pos}]}


def _run(c: OxidiserFeed, n: int, first: dict | None = None, pc: float | None = None):
    outs = [c.step(0, {})]
    for k in range(1, n + 1):
        inputs = dict(first or {}) if k == 1 else {}
        if pc is not None:
            inputs[topics.MOTOR_STATE] = [{"chamber_pressure_pa": pc}]
        outs.append(c.step(k * STEP_NS, inputs))
    return outs


def test_outputs_match_the_message_schema() -> None:
    """/feed/state every step with every FeedState field (canonical() changes nothing)."""
    outs = _run(_feed(), 3)
    for o in outs:
        assert len(o[topics.FEED_STATE]) == 1
        msg = o[topics.FEED_STATE][0]
        assert canonical(topics.topic(topics.FEED_STATE).type, msg) == msg
    sample = outs[0][topics.TANK_PRESSURE][0]
    assert canonical("sensor_msgs/msg/FluidPressure", sample) == sample


def test_valve_command_opens_in_0_15_s_and_flow_follows() -> None:
    """Command 1 at t = 0 (seen at step 1): position 0 at step 0, 0.5 after 75 ms of motion,
    1 after 150 ms; no flow before the command; flow > 0 afterwards. Ambient back-pressure
    when no /motor/state arrives."""
    outs = _run(_feed(), 60, first=_cmd(1.0))
    pos = [o[topics.FEED_STATE][0]["valve_position"] for o in outs]
    flow = [o[topics.FEED_STATE][0]["oxidiser_mass_flow_kg_s"] for o in outs]
    assert pos[0] == 0.0 and flow[0] == 0.0
    assert pos[15] == pytest.approx(0.5, abs=1e-9)     # 15 steps * 5 ms = 75 ms of motion
    assert pos[29] < 1.0 and pos[30] == pytest.approx(1.0)
    assert flow[10] > 0.0
    assert outs[5][topics.FEED_STATE][0]["chamber_pressure_pa"] == 101325.0


def test_throttled_and_closed_valve() -> None:
    """Open, then command 0.5, then 0: the valve stops at 0.5, then closes and flow stops."""
    c = _feed()
    _run(c, 40, first=_cmd(1.0))
    c.step(41 * STEP_NS, _cmd(0.5, 40 * STEP_NS))
    for k in range(42, 100):
        o = c.step(k * STEP_NS, {})
    assert o[topics.FEED_STATE][0]["valve_position"] == pytest.approx(0.5)
    c.step(100 * STEP_NS, _cmd(0.0, 99 * STEP_NS))
    for k in range(101, 160):
        o = c.step(k * STEP_NS, {})
    assert o[topics.FEED_STATE][0]["valve_position"] == 0.0
    assert o[topics.FEED_STATE][0]["oxidiser_mass_flow_kg_s"] == 0.0


def test_chamber_pressure_from_motor_state_and_no_backflow() -> None:
    """The injector sees /motor/state chamber_pressure_pa; at 80 bar (above the tank) the
    flow is exactly 0 with the valve open."""
    outs = _run(_feed(valve={"initial_position": 1.0}), 20, pc=80e5)
    msg = outs[-1][topics.FEED_STATE][0]
    assert msg["chamber_pressure_pa"] == 80e5
    assert msg["oxidiser_mass_flow_kg_s"] == 0.0
    assert msg["injector_pressure_drop_pa"] < 0.0


def test_sensor_rate_and_stamps() -> None:
    """100 Hz over 1 s of 5 ms steps: 101 samples (t = 0 included), stamped every 10 ms,
    variance = noise_std^2; the reading tracks the true pressure within 5 sigma at rest."""
    outs = _run(_feed(), 200)
    samples = [s for o in outs for s in o[topics.TANK_PRESSURE]]
    assert len(samples) == 101
    assert [s["header"]["stamp"] for s in samples[:3]] == [0, 10_000_000, 20_000_000]
    assert samples[0]["variance"] == 1e6
    true_p = outs[-1][topics.FEED_STATE][0]["tank_pressure_pa"]
    assert abs(samples[-1]["fluid_pressure"] - true_p) < 5000.0


def test_seeded_runs_repeat_and_seeds_differ() -> None:
    """Same seed: identical readings; another seed: different noise."""
    a = [s["fluid_pressure"] for o in _run(_feed(), 40) for s in o[topics.TANK_PRESSURE]]
    b = [s["fluid_pressure"] for o in _run(_feed(), 40) for s in o[topics.TANK_PRESSURE]]
    c2 = OxidiserFeed(build(OxidiserFeed.Params, BASE), seed=5)
    c = [s["fluid_pressure"] for o in _run(c2, 40) for s in o[topics.TANK_PRESSURE]]
    assert a == b and a != c


def test_fill_pressure_parameter_sets_the_fill_temperature() -> None:
    """fill_pressure_pa = 55 bar: the first FeedState reports 55 bar (1e-6)."""
    for mode in ("ideal", "real"):
        out = _feed(mode=mode, fill_pressure_pa=55e5).step(0, {})
        assert out[topics.FEED_STATE][0]["tank_pressure_pa"] == pytest.approx(55e5, rel=1e-6)


def test_injector_sizing_hits_the_design_flow() -> None:
    """injector_sizing 0.5 kg/s into 20 bar: 3 orifices sized so that the first open step
    delivers 0.5 kg/s at that chamber pressure (SPI, within 0.5 % of the slow tank drift)."""
    c = _feed(injector={**BASE["injector"], "orifice_count": 3},
              injector_sizing={"mass_flow_kg_s": 0.5, "chamber_pressure_pa": 20e5},
              valve={"opening_time_s": 0.0, "closing_time_s": 0.0, "initial_position": 1.0})
    outs = _run(c, 1, pc=20e5)
    assert outs[1][topics.FEED_STATE][0]["oxidiser_mass_flow_kg_s"] == pytest.approx(0.5,
                                                                                   rel=5e-3)
    with pytest.raises(ParameterError) as exc:
        _feed(injector_sizing={"mass_flow_kg_s": 0.5, "chamber_pressure_pa": 60e5})
    assert exc.value.param == "injector_sizing.chamber_pressure_pa"


def test_liquid_column_length() -> None:
    """Column = tank_length * liquid volume / tank volume."""
    m = _feed().step(0, {})[topics.FEED_STATE][0]
    assert m["liquid_column_length_m"] == pytest.approx(0.5 * m["liquid_volume_m3"] / 0.002)


@pytest.mark.parametrize("over,param", [
    ({"tank": {**BASE["tank"], "n2o_mass_kg": 3.0}}, "tank.n2o_mass_kg"),
    ({"tank": {**BASE["tank"], "temperature_k": 312.0}}, "tank.temperature_k"),
    ({"tank": {**BASE["tank"], "volume_m3": 0.0}}, "tank.volume_m3"),
    ({"injector": {**BASE["injector"], "orifice_diameter_m": -0.001}},
     "injector.orifice_diameter_m"),
    ({"mode": "magic"}, "mode"),
    ({"method": "pumped"}, "method"),
])
def test_bad_parameters(over: dict, param: str) -> None:
    """Overfilled tank, fill above T_c, non-positive dimensions, unknown mode/method:
    ParameterError with the dotted parameter name and the allowed range."""
    with pytest.raises(ParameterError) as exc:
        _feed(**over)
    assert exc.value.param.endswith(param)
    assert exc.value.allowed
