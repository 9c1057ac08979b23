"""Shared fixtures of the motor tests: a small CEA table built once per session."""

from __future__ import annotations

import pytest

from hybrid_sitl.models import propellants, thermochem

SMALL_GRID = thermochem.GridSpec(of_min=2.0, of_max=12.0, of_points=21, pc_min_pa=0.5e5,
                                 pc_max_pa=80.0e5, pc_points=8)


@pytest.fixture(scope="session")
def cache_root(tmp_path_factory: pytest.TempPathFactory):
    return tmp_path_factory.mktemp("cea_cache")


@pytest.fixture(scope="session")
def n2o_table(cache_root) -> thermochem.CeaTable:
    """N2O(l)/paraffin+3 % C, equilibrium, eps 5.99, on a small grid (about 0.5 s)."""
    return thermochem.build_cea_table(propellants.pair("n2o_paraffin"), 5.99, "equilibrium",
                                      SMALL_GRID, directory=cache_root)


PHOENIX = {
    "grain": {"length_m": 0.4, "outer_diameter_m": 0.156, "port_diameter_m": 0.05,
              "density_kg_m3": 930.0, "regression_a": 0.155e-3, "regression_n": 0.5},
    "nozzle": {"throat_diameter_m": 0.0298, "expansion_ratio": 5.99,
               "divergence_factor": 0.985},
    "chamber": {"free_volume_m3": 0.0005, "combustion_efficiency": 0.9},
}


def prescribed_feed(flow_kg_s: float) -> dict:
    """A /feed/state that prescribes ``flow_kg_s`` of N2O with the valve fully open
    (FeedState ``flow_law`` FLOW_PRESCRIBED, a feed running HRPC's flow method 1)."""
    return {"flow_law": 3, "prescribed_mass_flow_kg_s": flow_kg_s, "valve_position": 1.0,
            "valve_command": 1.0}


def static_fire(motor, flow, t_end_s: float, step_s: float, fire_at_s: float = 0.0,
                environment=None):
    """Drive a Motor alone: oxidiser flow ``flow(t)`` prescribed by a feed node publishing at
    t_{k-1} (:func:`prescribed_feed`).

    Returns the list of /motor/state messages (one per step).
    """
    from hybrid_sitl import topics
    from hybrid_sitl.timebase import s_to_ns

    n = round(t_end_s / step_s)
    states, inputs = [], {}
    for k in range(n + 1):
        t = k * step_s
        out = motor.step(s_to_ns(t), inputs)
        states.append(out[topics.MOTOR_STATE][0])
        inputs = {topics.FEED_STATE: [prescribed_feed(flow(t))]}
        if abs(t - fire_at_s) < 0.5 * step_s:
            inputs[topics.IGNITER_CMD] = [{"fire": True}]
        if environment is not None:
            inputs[topics.ENVIRONMENT] = [{"ambient_pressure_pa": environment(t)}]
    return states
