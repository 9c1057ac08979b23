"""The flight computer as an upper stage's estimator (``estimator.pad_calibration: false``)
and the body rates of FlightState version 2, which the attitude controller reads."""

from __future__ import annotations

import math

import pytest

from hybrid_sitl.components.base import header
from hybrid_sitl.components.flight_computer import FlightComputer
from hybrid_sitl.components.flight_computer_params import EstimatorParams, Params
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.topics import FC_STATE, IMU

MS = 1_000_000


def imu(t_ns: int, w: tuple[float, float, float], fz: float) -> dict:
    return {"header": header(t_ns, "base_link"),
            "linear_acceleration": {"x": 0.0, "y": 0.0, "z": fz},
            "angular_velocity": dict(zip("xyz", w, strict=True))}


def spin(fc: FlightComputer, w: tuple[float, float, float], seconds: float,
         fz: float = 0.0) -> dict:
    """Feed 1 kHz gyro samples of a constant rate on a 1 ms bus (specific force ``fz`` on
    body z: 0 in free fall); the last /fc/state."""
    fc.step(0, {})
    state = {}
    for k in range(1, round(seconds * 1000) + 2):
        state = fc.step(k * MS, {IMU: [imu((k - 1) * MS, w, fz)]})[FC_STATE][0]
    return state


def test_stage_estimator_integrates_from_its_initial_attitude() -> None:
    """From a given attitude (nose east, level: the identity) a pitch rate of 0.1 rad/s for
    1 s turns the estimate by 0.1 rad about body y (exact for a constant rate), and the
    state carries the rate (free fall: the accelerometer reads 0); with the pad calibration
    the same samples (at rest on a level pad) only level it."""
    est = EstimatorParams(pad_calibration=False, initial_attitude_wxyz=(1.0, 0.0, 0.0, 0.0))
    st = spin(FlightComputer(Params(estimator=est)), (0.0, 0.1, 0.0), 1.0)
    assert st["body_rate_y_rad_s"] == 0.1 and st["body_rate_x_rad_s"] == 0.0
    assert st["attitude_w"] == pytest.approx(math.cos(0.05), abs=1e-12)
    assert st["attitude_y"] == pytest.approx(math.sin(0.05), abs=1e-12)
    pad = spin(FlightComputer(Params()), (0.0, 0.1, 0.0), 1.0, fz=9.81)
    assert pad["body_rate_y_rad_s"] == 0.1          # the raw gyro: no bias known yet
    assert abs(pad["attitude_y"]) < 1e-12            # calibrating on the pad: no integration


def test_initial_attitude_must_be_a_unit_quaternion() -> None:
    with pytest.raises(ParameterError, match="initial_attitude_wxyz"):
        EstimatorParams(initial_attitude_wxyz=(1.0, 1.0, 0.0, 0.0))
