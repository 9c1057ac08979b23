"""The FC on a flight above the barometer's range (the Sutton booster's false APOGEE).

Toy plant (constant gravity, no drag): 150 m/s^2 of specific force for 10 s at 3 deg tilt,
then a ballistic coast to an analytic apogee of 107 km at 156.4 s. The toy baro is not
clipped and its 2 Pa of noise swamps the pressure above about 60 km: with a constant
altitude noise the filter followed those readings (US76's pressure altitude of noise
around 0 Pa) and declared APOGEE 80 s early. Now samples below the part's range (1000 Pa,
~31 km) are dropped and the filter coasts on the accelerometer. Requirements as in the
nominal flight: APOGEE within 1 s of the truth, the estimate within 2 %.
"""

from __future__ import annotations

import pytest
from fc_toy_plant import ToyConfig, events, fly

from hybrid_sitl.components.flight_computer import FlightComputer, Params
from hybrid_sitl.params import build
from hybrid_sitl.summary.flight import summarize

CFG = ToyConfig(thrust_accel_m_s2=150.0, burn_s=10.0, baro_noise_pa=2.0)


@pytest.fixture(scope="module")
def high():
    fc = FlightComputer(build(Params, {"estimator": {
        "gravity_model": "constant", "gravity_m_s2": CFG.g_m_s2}}))
    plant, records = fly(fc, CFG, t_end_s=175.0,
                         stop_when=lambda f, p: f.sequence.t_apogee_s is not None and p.v < -20.0)
    return fc, plant, records


def test_truth_goes_far_above_the_barometer() -> None:
    _, h_apo = CFG.apogee_truth(3.45)
    assert 100e3 < h_apo < 110e3


def test_apogee_time_and_estimate_above_the_barometer(high) -> None:
    fc, plant, records = high
    t_apo, h_apo = CFG.apogee_truth(plant.t_ignition)
    ev = events(records)
    assert "APOGEE" in ev
    assert abs(ev["APOGEE"] - t_apo) < 1.0
    est = summarize(records)["fc_apogee_estimate_m"]
    assert abs(est - h_apo) / h_apo < 0.02


def test_inverse_square_gravity_is_the_default() -> None:
    """A real FC's default: g falls with height (25 % less at 1000 km)."""
    assert Params().estimator.gravity_model == "inverse_square"
