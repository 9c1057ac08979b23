"""Cost of one oxidiser-feed step (models/feed_system.step) in microseconds.

PV-1 load (20.8 kg N2O, 22 g He to 65 bar, 0.043 m3), 5 ms bus step with the default 5 ms
substep, valve open; for each tank model and injector model the liquid phase is timed over
1 s of simulated time into a 36 bar chamber, and the vapour phase over 0.5 s after depletion
into 1 bar.

Run: ``PYTHONPATH=nodes python bench/feed_step.py``
"""

from __future__ import annotations

import time
from dataclasses import replace

from hybrid_sitl.models import feed_system as fs
from hybrid_sitl.models import tank_ideal, tank_real
from hybrid_sitl.models.injector import InjectorParams
from hybrid_sitl.models.n2o_properties import saturation_table
from hybrid_sitl.models.tank_common import Phase, TankParams
from hybrid_sitl.models.valve import ValveParams

STEP_S = 0.005


def _params(mode: str, model: str) -> fs.FeedParams:
    tank = TankParams(0.043, 20.8, 0.022, 293.15, 12.0)
    fill = (tank_ideal if mode == "ideal" else tank_real).fill_temperature_k(tank, 65e5)
    return fs.FeedParams(mode=mode, tank=replace(tank, temperature_k=fill),
                         injector=InjectorParams(model, 1, 0.0078, 0.6, 10e5),
                         valve=ValveParams(0.0, 0.0, 1.0))


def _time_steps(s: fs.FeedState, p: fs.FeedParams, n: int, pc: float) -> tuple[float,
                                                                                 fs.FeedState]:
    t0 = time.perf_counter()
    for _ in range(n):
        s, _ = fs.step(s, p, STEP_S, pc, 1.0)
    return (time.perf_counter() - t0) / n * 1e6, s


def main() -> None:
    saturation_table()
    print(f"feed step cost, {STEP_S * 1e3:g} ms bus step (microseconds per step)")
    print(f"{'tank':6s} {'injector':8s} {'liquid':>9s} {'vapour':>9s}")
    for mode in ("ideal", "real"):
        for model in ("spi", "hem", "dyer"):
            p = _params(mode, model)
            s = fs.initial_state(p)
            liquid_us, s = _time_steps(s, p, 200, 36e5)
            while fs.report(s, p, 1e5).phase is Phase.LIQUID:   # drain fast into 1 bar
                s, _ = fs.step(s, p, 0.05, 1e5, 1.0)
            _time_steps(s, p, 2, 1e5)    # warm-up (CoolProp import in the real model)
            vapour_us, s = _time_steps(s, p, 100, 1e5)
            print(f"{mode:6s} {model:8s} {liquid_us:9.1f} {vapour_us:9.1f}")


if __name__ == "__main__":
    main()
