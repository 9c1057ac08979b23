"""Bad flight-computer parameters raise ParameterError with the dotted name and the range."""

from __future__ import annotations

import pytest

from hybrid_sitl.components.flight_computer import Params
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.params import build, to_mapping

BAD = [
    ({"recovery": {"main_altitude_m": 0.0}}, "recovery.main_altitude_m", "> 0"),
    ({"recovery": {"main_altitude_m": -457.2}}, "recovery.main_altitude_m", "> 0"),
    ({"ignition": {"valve_delay_s": -0.3}}, "ignition.valve_delay_s", ">= 0"),
    ({"ignition": {"timeout_s": -1.0}}, "ignition.timeout_s", "> 0"),
    ({"recovery": {"drogue_delay_s": -1.0}}, "recovery.drogue_delay_s", ">= 0"),
    ({"ignition": {"chamber_pressure_threshold_pa": -5e5}},
     "ignition.chamber_pressure_threshold_pa", "> 0"),
    ({"ignition": {"launch_accel_m_s2": 5.0}}, "ignition.launch_accel_m_s2", "1 g"),
    ({"aborts": {"tilt_limit_rad": -0.5}}, "aborts.tilt_limit_rad", "(0, pi)"),
    ({"aborts": {"tank_pressure_limit_pa": -1.0}}, "aborts.tank_pressure_limit_pa", "> 0"),
    ({"aborts": {"chamber_pressure_limit_pa": 4e5}}, "aborts.chamber_pressure_limit_pa",
     "chamber_pressure_threshold_pa"),
    ({"countdown": {"arm_time_s": 5.0, "launch_time_s": 3.0}}, "countdown.launch_time_s",
     "> arm_time_s"),
    ({"countdown": {"arm_time_s": -1.0}}, "countdown.arm_time_s", ">= 0"),
    ({"mission": {"kind": "orbital"}}, "mission.kind", "static_fire"),
    ({"mission": {"burnout_pressure_fraction": 1.5}}, "mission.burnout_pressure_fraction",
     "(0, 1)"),
    ({"mission": {"static_fire_burn_s": -2.0}}, "mission.static_fire_burn_s", ">= 0"),
    ({"estimator": {"kalman": {"baro_noise_m": 0.0}}}, "estimator.kalman.baro_noise_m", "> 0"),
    ({"recovery": {"main_altitude": 400.0}}, "recovery.main_altitude", "unknown"),
]


@pytest.mark.parametrize(("mapping", "name", "allowed"), BAD)
def test_bad_parameter(mapping: dict, name: str, allowed: str) -> None:
    with pytest.raises(ParameterError) as info:
        build(Params, mapping)
    assert info.value.param == name
    assert allowed in info.value.allowed


def test_defaults_round_trip_and_documented_values() -> None:
    p = build(Params, {"step_s": 0.005, "seed": 3})
    assert p.recovery.main_altitude_m == pytest.approx(1500 * 0.3048)
    assert p.ignition.valve_delay_s == 0.3   # Stanford Table 1
    assert build(Params, to_mapping(p)) == p
    flat = build(Params, {"recovery": {"main_altitude_m": 300},
                          "mission": {"kind": "static_fire"}})
    assert flat.recovery.main_altitude_m == 300.0 and flat.mission.kind == "static_fire"
