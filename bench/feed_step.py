"""Cost of one oxidiser-feed step in microseconds: the model alone and the component.

PV-1 load (20.8 kg N2O, 22 g He to 65 bar, 0.043 m3), valve open.

1. ``models/feed_system.step`` with the feed's own injector (no motor), 5 ms bus and
   substep, per tank model and injector model: the liquid phase over 1 s into a 36 bar
   chamber, the vapour phase over 0.5 s after depletion into 1 bar.
2. The same with a coupled motor's draw (1.25 kg/s of liquid, then 0.2 kg/s of vapour),
   20 ms bus with one RK4 substep (the flight scenarios' setting), per tank model.
3. The ``OxidiserFeed`` component, 20 ms bus, coupled: drawing (liquid) and quiescent
   (nothing drawn: valve closed or tank spent), messages and the tank transducer included.

Each figure is the best of five runs of consecutive steps, in process (CPU) time: on a
shared machine that is the figure that does not depend on what else runs.

Run: ``PYTHONPATH=nodes python bench/feed_step.py``
"""

from __future__ import annotations

import time
from dataclasses import replace

from hybrid_sitl import topics
from hybrid_sitl.components.oxidiser_feed import OxidiserFeed
from hybrid_sitl.models import feed_system as fs
from hybrid_sitl.models import tank_ideal, tank_real
from hybrid_sitl.models.injector import InjectorParams
from hybrid_sitl.models.n2o_properties import saturation_table
from hybrid_sitl.models.tank_common import Phase, TankParams
from hybrid_sitl.models.valve import ValveParams
from hybrid_sitl.params import build

STEP_S = 0.005
BUS_S = 0.02


def _params(mode: str, model: str, substep: float = STEP_S) -> fs.FeedParams:
    tank = TankParams(0.043, 20.8, 0.022, 293.15, 12.0)
    fill = (tank_ideal if mode == "ideal" else tank_real).fill_temperature_k(tank, 65e5)
    return fs.FeedParams(mode=mode, tank=replace(tank, temperature_k=fill),
                         injector=InjectorParams(model, 1, 0.0078, 0.6, 10e5),
                         valve=ValveParams(0.0, 0.0, 1.0), max_substep_s=substep)


REPEATS = 5


def _time_steps(s: fs.FeedState, p: fs.FeedParams, n: int, pc: float) -> tuple[float,
                                                                                 fs.FeedState]:
    best = float("inf")
    for _ in range(REPEATS):
        t0 = time.process_time()
        for _ in range(n // REPEATS):
            s, _ = fs.step(s, p, STEP_S, pc, 1.0)
        best = min(best, (time.process_time() - t0) / (n // REPEATS) * 1e6)
    return best, s


def _time_drawn(s: fs.FeedState, p: fs.FeedParams, n: int, rate_kg_s: float,
                memo: fs.PropertyMemo) -> tuple[float, fs.FeedState]:
    drawn = fs.report(s, p, 1e5, props=memo).tank.n2o_expelled_kg
    best = float("inf")
    for _ in range(REPEATS):
        t0 = time.process_time()
        for _ in range(n // REPEATS):
            drawn += rate_kg_s * BUS_S
            s, _ = fs.step(s, p, BUS_S, 1e5, 1.0, fs.Drawn(drawn), memo)
        best = min(best, (time.process_time() - t0) / (n // REPEATS) * 1e6)
    return best, s


def bench_alone() -> None:
    print(f"feed alone (own injector), {STEP_S * 1e3:g} ms bus and substep, us per step")
    print(f"  {'tank':6s} {'injector':8s} {'liquid':>9s} {'vapour':>9s}")
    for mode in ("ideal", "real"):
        for model in ("spi", "hem", "dyer"):
            p = _params(mode, model)
            s = fs.initial_state(p)
            liquid_us, s = _time_steps(s, p, 200, 36e5)
            while fs.report(s, p, 1e5).phase is Phase.LIQUID:   # drain fast into 1 bar
                s, _ = fs.step(s, p, 0.05, 1e5, 1.0)
            _time_steps(s, p, REPEATS, 1e5)    # warm-up
            vapour_us, s = _time_steps(s, p, 100, 1e5)
            print(f"  {mode:6s} {model:8s} {liquid_us:9.1f} {vapour_us:9.1f}")


def bench_coupled() -> None:
    print(f"feed coupled (a motor's draw), {BUS_S * 1e3:g} ms bus, one substep, us per step")
    print(f"  {'tank':6s} {'liquid':>9s} {'vapour':>9s}")
    for mode in ("ideal", "real"):
        p = _params(mode, "spi", BUS_S)
        memo = fs.PropertyMemo(p)
        s = fs.initial_state(p)
        liquid_us, s = _time_drawn(s, p, 200, 1.25, memo)
        while fs.report(s, p, 1e5, props=memo).phase is Phase.LIQUID:
            _, s = _time_drawn(s, p, 10, 5.0, memo)
        vapour_us, s = _time_drawn(s, p, 100, 0.2, memo)
        print(f"  {mode:6s} {liquid_us:9.1f} {vapour_us:9.1f}")


def bench_component() -> None:
    cfg = {"step_s": BUS_S, "mode": "real", "max_substep_s": BUS_S, "fill_pressure_pa": 6.5e6,
           "tank": {"volume_m3": 0.043, "n2o_mass_kg": 20.8, "helium_mass_kg": 0.022,
                    "temperature_k": 298.0, "wall_mass_kg": 12.0},
           "injector": {"model": "spi", "orifice_count": 1, "orifice_diameter_m": 0.0066,
                        "discharge_coefficient": 0.6, "feed_loss_pa": 1e6},
           "valve": {"opening_time_s": 0.15, "closing_time_s": 0.15, "initial_position": 1.0},
           "tank_pressure_sensor": {"rate_hz": 100.0, "noise_std_pa": 5000.0}}
    step_ns = round(BUS_S * 1e9)
    print(f"OxidiserFeed component, {BUS_S * 1e3:g} ms bus, real tank, us per step")
    for label, rate in (("drawing 1.25 kg/s", 1.25), ("quiescent", 0.0)):
        feed = OxidiserFeed(build(OxidiserFeed.Params, cfg))
        feed.step(0, {})
        drawn, k, n, best = 0.0, 0, 50, float("inf")
        for _ in range(REPEATS):
            t0 = time.process_time()
            for _ in range(n):
                k += 1
                drawn += rate * BUS_S
                motor = {"feed_coupled": True, "oxidiser_drawn_kg": drawn,
                         "helium_drawn_kg": 0.0, "chamber_pressure_pa": 30e5}
                feed.step(k * step_ns, {topics.MOTOR_STATE: [motor]})
            best = min(best, (time.process_time() - t0) / n * 1e6)
        print(f"  {label:20s}{best:9.1f}")


def main() -> None:
    saturation_table()
    tank_real.warm_up()
    bench_alone()
    bench_coupled()
    bench_component()


if __name__ == "__main__":
    main()
