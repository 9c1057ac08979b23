"""Toys of the campaign tests.

- ``toy_data``: a small, fast flight: the flight computer, a thrust-curve motor and a 6-DOF
  vehicle (bench/vs_rocketpy.py's finned rocket with a weak 0.9 s burn and a drogue), about
  33 m up and down again in 9 s of sim time (about 1 s of wall time in the batch engine).
- ``Crasher``: a component that fails on purpose, for the failure reporting: it raises
  ``RuntimeError`` at ``crash_at_s`` of sim time (never, when negative).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hybrid_sitl.components.base import Component, Inputs, Outputs

THRUST_CURVE = "time_s,thrust_n\n0.0,0.0\n0.05,600.0\n0.8,500.0\n0.9,0.0\n"


def toy_data(curve: Path) -> dict[str, Any]:
    """The toy scenario (``Scenario.data`` form)."""
    return {
        "/**": {"step_s": 0.01, "seed": 0},
        "sim_clock": {"t_end_s": 60.0, "end_on_events": ["LANDED"]},
        "flight_computer": {"countdown": {"arm_time_s": 0.2, "launch_time_s": 0.5}},
        "motor": {"mode": "thrust_curve",
                  "thrust_curve": {"file": str(curve), "propellant_mass_kg": 0.25}},
        "vehicle": {
            "mode": "6dof", "substep_s": 0.01,
            "rail": {"length_m": 3.0, "elevation_deg": 85.0, "azimuth_deg": 30.0},
            "gravity": {"model": "constant", "g0_m_s2": 9.80665},
            "atmosphere": {"model": "us76"},
            "mass": {"dry_mass_kg": 15.0, "dry_cg_from_nose_m": 1.35, "dry_ixx_kg_m2": 0.04,
                     "dry_iyy_kg_m2": 7.5, "dry_izz_kg_m2": 7.5, "body_length_m": 2.5,
                     "tank_top_from_nose_m": 0.9, "tank_inner_diameter_m": 0.1,
                     "tank_length_m": 0.6, "grain_centre_from_nose_m": 2.2,
                     "grain_outer_diameter_m": 0.1, "grain_length_m": 0.4},
            "aero": {"body_diameter_m": 0.127, "body_length_m": 2.5, "nose_length_m": 0.5,
                     "nose_shape": "ogive", "fin_count": 4, "fin_root_chord_m": 0.25,
                     "fin_tip_chord_m": 0.1, "fin_span_m": 0.12, "fin_sweep_m": 0.1,
                     "fin_leading_edge_from_nose_m": 2.2, "mach": [0.0, 0.5, 0.9, 1.1, 2.0],
                     "cd_power_off": [0.45, 0.47, 0.55, 0.7, 0.5],
                     "cd_power_on": [0.4, 0.42, 0.5, 0.65, 0.45]},
            "drogue": {"cd_s_m2": 1.5},
            "imu": {"rate_hz": 100.0}, "baro": {"rate_hz": 50.0},
        },
    }


@dataclass(frozen=True, slots=True)
class CrasherParams:
    step_s: float = 0.01
    crash_at_s: float = -1.0


class Crasher(Component):
    name = "crasher"
    Params = CrasherParams

    def reset(self) -> None:
        pass

    def step(self, t_ns: int, inputs: Inputs) -> Outputs:
        if 0.0 <= self.params.crash_at_s <= t_ns * 1e-9:
            raise RuntimeError(f"crasher: crashed at {t_ns * 1e-9:.2f} s as asked")
        return {}
