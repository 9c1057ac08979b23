"""The VT paper's Sutton-class LOX/HTPB booster in 1-DOF (params/sutton_booster_1d.yaml).

The paper's numerical results are withheld in our copy, so this test checks what its text
states and what must hold by construction, and reports our figures (run with ``-s``), for
the paper's case and for a variant with the fuel mass of our port geometry
(params/sutton_booster_1d_geometric.yaml). Times below are from the valve opening (our t =
0 is the countdown's; the valve opens at 3.3 s), heights above the pad unless marked ASL.
Measured on this machine (paper's case / geometric variant):

  lift-off mass         576.9 t (the paper's m0 = me + mo0 + mf0, mf0 = 200.2 t) / 611.3 t
  max q                 59.55 kPa at 36.45 s, 9.39 km above the pad / 54.33 kPa at 38.38 s,
                        9.43 km (10.8 km ASL: just below the 11 km gradient/isothermal
                        boundary, where the paper says its max q lies, Figure 4.11)
  thrust end (5 %)      120.30 s, 206.1 km, 6452 m/s / 120.30 s, 173.2 km, 4849 m/s
  apogee                2331 km at 778.6 s / 1373 km at 614.9 s
  peak thrust           13.14 MN (Sutton Example 16.4: 3.1 Mlbf = 13.79 MN in vacuum)

Before the fuel mass was the paper's (issue 11) the scenario flew the geometric grain: the
variant's figures are the old case's (54.34 kPa at 38.39 s, 9.43 km; burnout 120.28 s,
173.1 km, 4849 m/s; apogee 1373 km at 614.9 s), so the paper's mf0 moves max q +9.6 %
(1.9 s earlier), the burnout speed +33 % and the apogee +70 %.

Checks (paper statement or construction -> tolerance), both files:
- all 371 590 kg of oxidiser leave at 3096.56 kg/s: expelled >= 99.5 % of the load;
- the burn lasts 120 s (paper section 2.2 "total burn time of 120 seconds"): +-1.5 s;
- peak thrust within 10 % of Sutton's 3.1 million lbf vacuum thrust;
- max q altitude within 1.5 km of the 11 km (geopotential) layer boundary (paper 4.2);
- the ascent's largest acceleration comes at burnout (paper 4.2): within 1 s of it;
- mass: the vehicle's mass is dry + what feed and motor hold (1e-12); lift-off mass -
  expelled oxidiser - burned fuel = final mass to 2e-6 of the load (measured -0.008 kg:
  the feed removes exactly what the motor drew).
Each run takes ~100-150 s (more on a loaded machine): slow.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from hybrid_sitl import topics
from hybrid_sitl.engine.batch import run_batch
from hybrid_sitl.params import load_yaml
from hybrid_sitl.summary.vehicle import summarize
from hybrid_sitl.timebase import ns_to_s

pytestmark = pytest.mark.slow
PARAMS = Path(__file__).resolve().parents[2] / "params"
SCENARIOS = {"sutton_booster_1d": 800.0, "sutton_booster_1d_geometric": 640.0}   # t_end
LOX_KG = 3.7159e5
SUTTON_VACUUM_THRUST_N = 3.1e6 * 4.4482216152605
R0_M = 6.356766e6


@pytest.fixture(scope="module", params=list(SCENARIOS))
def run(request):
    res = run_batch(load_yaml(PARAMS / f"{request.param}.yaml"),
                    t_end_s=SCENARIOS[request.param])
    return res.records, summarize(res.records)


def _t_valve(records) -> float:
    return next(ns_to_s(r.t_ns) for r in records
                if r.topic == topics.FEED_STATE and r.msg["valve_position"] > 0.0)


def test_report_and_burn(run) -> None:
    records, s = run
    t_v = _t_valve(records)
    feed = [r.msg for r in records if r.topic == topics.FEED_STATE]
    motor = [r.msg for r in records if r.topic == topics.MOTOR_STATE]
    print(f"\nmax q {s['max_q_pa'] / 1e3:.2f} kPa at {s['max_q_time_s'] - t_v:.2f} s after "
          f"valve opening, {s['max_q_altitude_m'] / 1e3:.2f} km above the pad")
    print(f"thrust end {s['thrust_end_time_s'] - t_v:.2f} s, "
          f"{s['thrust_end_altitude_m'] / 1e3:.1f} km, {s['thrust_end_speed_m_s']:.0f} m/s; "
          f"apogee {s['apogee_m'] / 1e3:.0f} km at "
          f"{s['apogee_time_s'] - t_v:.1f} s; max Mach {s['max_mach']:.1f}")
    assert feed[-1]["n2o_expelled_kg"] >= 0.995 * LOX_KG
    assert s["thrust_end_time_s"] - t_v == pytest.approx(120.0, abs=1.5)
    peak = max(m["thrust_n"] for m in motor)
    assert peak == pytest.approx(SUTTON_VACUUM_THRUST_N, rel=0.10)


def test_max_q_near_the_11_km_layer_boundary(run) -> None:
    _, s = run
    z_asl = s["launch_altitude_m"] + s["max_q_altitude_m"]
    boundary = R0_M * 11_000.0 / (R0_M - 11_000.0)   # 11 km geopotential, geometric
    assert abs(z_asl - boundary) < 1500.0
    assert s["max_q_time_s"] < s["thrust_end_time_s"]


def test_peak_ascent_acceleration_at_burnout(run) -> None:
    records, s = run
    env = [r for r in records if r.topic == topics.ENVIRONMENT
           and ns_to_s(r.t_ns) <= s["apogee_time_s"]]
    i = max(range(len(env)), key=lambda k: math.hypot(
        env[k].msg["acceleration_up_m_s2"], env[k].msg["acceleration_east_m_s2"]))
    assert ns_to_s(env[i].t_ns) == pytest.approx(s["thrust_end_time_s"], abs=1.0)


def test_mass_closure(run) -> None:
    """The vehicle's mass is exactly the dry mass plus what the feed and motor report they
    hold (one step earlier); and lift-off mass minus everything expelled and burned is the
    final mass to 2e-6 of the load (the feed's own bookkeeping tolerance)."""
    records, _ = run
    mass = [r.msg for r in records if r.topic == topics.MASS]
    feed = [r.msg for r in records if r.topic == topics.FEED_STATE]
    motor = [r.msg for r in records if r.topic == topics.MOTOR_STATE]
    # at step 0 the vehicle has no feed/motor state yet and publishes the dry mass
    assert mass[0]["mass_kg"] == pytest.approx(5100.0)
    for k in (1, len(mass) // 2, len(mass) - 1):
        held = (feed[k - 1]["liquid_mass_kg"] + feed[k - 1]["vapour_mass_kg"]
                + feed[k - 1]["helium_mass_kg"] + motor[k - 1]["propellant_mass_kg"])
        assert mass[k]["mass_kg"] == pytest.approx(5100.0 + held, rel=1e-12)

    def spent(k: int) -> float:
        return (feed[k]["n2o_expelled_kg"] + feed[k]["helium_expelled_kg"]
                + motor[k]["fuel_burned_kg"])

    expected = mass[1]["mass_kg"] - (spent(-2) - spent(0))
    assert mass[-1]["mass_kg"] == pytest.approx(expected, abs=2e-6 * LOX_KG)
    print(f"lift-off mass {mass[1]['mass_kg'] / 1e3:.1f} t, "
          f"final {mass[-1]['mass_kg'] / 1e3:.1f} t, closure "
          f"{mass[-1]['mass_kg'] - expected:+.3f} kg")
