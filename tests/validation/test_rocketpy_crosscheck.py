"""Our vehicle against RocketPy 1.13 (independent 6-DOF code) on the same rocket.

The rocket, motor and conditions are defined once in ``bench/vs_rocketpy.py`` (finned
ogive rocket, dry 15 kg, a 3.2 s thrust curve with 1.8 kg of propellant leaving as
impulse / exhaust velocity, Cd(Mach) tables, 5 m rail at 85 deg elevation and 30 deg
azimuth, no wind, constant gravity, standard atmosphere, Earth rotation off in RocketPy).
Ours is a real batch-engine run of that scenario: our flight computer at 200 Hz (its
countdown fires the igniter), the motor in thrust-curve mode and the vehicle fed by its own
sensors; times count from ignition.

Measured (this machine, bus step 5 ms, RK4 substep 5 ms; RocketPy LSODA rtol 1e-6):
  apogee          RocketPy 1429.2 m   ours 1430.9 m   +0.11 %   tolerance 1 %
  apogee time     RocketPy 17.84 s    ours 17.86 s    +0.10 %   tolerance 1 %
  max speed       RocketPy 172.83 m/s ours 172.85 m/s +0.02 %   tolerance 1 %
  rail exit speed RocketPy 24.79 m/s  ours 24.74 m/s  -0.2 %    tolerance 1 %
  nose elevation through the burn (0-3.2 s): within 0.07 deg; azimuth equal (30 deg).
Why they differ at all: our inputs are held over each bus step (the thrust and mass of
the message at t_k act over [t_k, t_k+1], a 2.5 ms lag of the curve on average), RocketPy
evaluates the curve at every solver time; RocketPy applies drag as q S Cd along the body
axis with the full airspeed, ours (aero.py) as q S Cd cos(alpha); RocketPy's equations carry
variable-mass (thrust/jet-damping) terms ours omit; the two Barrowman implementations
differ slightly in the nose CP and fin interference (this changes the weathercocking only
through alpha, which stays below a degree here).
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rocketpy")
pytestmark = pytest.mark.slow

_BENCH = Path(__file__).resolve().parents[2] / "bench" / "vs_rocketpy.py"


def _bench():
    spec = importlib.util.spec_from_file_location("vs_rocketpy", _BENCH)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["vs_rocketpy"] = mod   # dataclasses look their module up
    assert spec.loader is not None
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def flights():
    b = _bench()
    return b.run_rocketpy(max_time_step_s=0.01), b.run_ours(), b


def test_apogee_time_and_speed_within_one_percent(flights) -> None:
    rp, ours, _ = flights
    assert ours.apogee_m == pytest.approx(rp.apogee_m, rel=0.01)
    assert ours.apogee_time_s == pytest.approx(rp.apogee_time_s, rel=0.01)
    assert ours.max_speed_m_s == pytest.approx(rp.max_speed_m_s, rel=0.01)
    assert ours.rail_exit_speed_m_s == pytest.approx(rp.rail_exit_speed_m_s, rel=0.01)


def _elevation_azimuth_deg(n: np.ndarray) -> tuple[float, float]:
    n = n / np.linalg.norm(n)
    return math.degrees(math.asin(n[2])), math.degrees(math.atan2(n[0], n[1]))


def test_attitude_through_the_burn(flights) -> None:
    """Nose direction (frame-independent) every 0.1 s from rail exit to burnout."""
    rp, ours, b = flights
    worst_el = worst_az = 0.0
    for t in np.arange(0.0, b.THRUST_T_S[-1] + 1e-9, 0.1):
        i = int(np.searchsorted(ours.t_s, t - 1e-9))
        n_rp = np.array([np.interp(t, rp.t_s, rp.nose_enu[:, j]) for j in range(3)])
        el_o, az_o = _elevation_azimuth_deg(ours.nose_enu[i])
        el_r, az_r = _elevation_azimuth_deg(n_rp)
        worst_el = max(worst_el, abs(el_o - el_r))
        worst_az = max(worst_az, abs(az_o - az_r))
    assert worst_el < 0.25
    assert worst_az < 0.05
    # and the gravity turn is real: the nose has pitched over by more than a degree
    el_end, _ = _elevation_azimuth_deg(ours.nose_enu[int(np.searchsorted(ours.t_s, 3.2))])
    assert el_end < b.ELEVATION_DEG - 1.0
