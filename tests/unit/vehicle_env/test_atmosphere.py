"""US Standard Atmosphere 1976 and the Anderson (VT paper) layered atmosphere."""

from __future__ import annotations

import math

import pytest

from hybrid_sitl.models.atmosphere import (
    ANDERSON_VT,
    US76,
    AtmosphereParams,
    atmosphere,
    gravity_m_s2,
    layered_atmosphere,
    us76,
)
from hybrid_sitl.models.errors import ParameterError

R0 = 6_356_766.0


def geometric(h_m: float) -> float:
    """Geometric altitude of a geopotential altitude (inverse of US76 eq. 18)."""
    return R0 * h_m / (R0 - h_m)


# US76 Table I: layer bases in geopotential metres, base pressure (Pa) and molecular-scale
# temperature (K), as published (NOAA-S/T 76-1562, p. 3 and Table I).
US76_BASES = [
    (0.0, 101325.0, 288.15),
    (11_000.0, 22632.06, 216.65),
    (20_000.0, 5474.889, 216.65),
    (32_000.0, 868.0187, 228.65),
    (47_000.0, 110.9063, 270.65),
    (51_000.0, 66.93887, 270.65),
    (71_000.0, 3.956420, 214.65),
    (84_852.0, 0.3733836, 186.946),
]


@pytest.mark.parametrize(("h_m", "p_pa", "t_k"), US76_BASES)
def test_us76_layer_bases_match_table(h_m: float, p_pa: float, t_k: float) -> None:
    """Published US76 base values to 1e-5 relative (pressure) and 1e-3 K."""
    s = us76(geometric(h_m))
    assert s.pressure_pa == pytest.approx(p_pa, rel=1e-5)
    assert s.temperature_k == pytest.approx(t_k, abs=1e-3)


def test_us76_sea_level_and_geometric_points() -> None:
    """US76 tables (geometric altitude): sea level 1.2250 kg/m3 and 340.29 m/s;
    11 km 22700 Pa / 216.774 K / 0.36480 kg/m3; 20 km 5529.3 Pa / 0.088910 kg/m3;
    86 km 0.37338 Pa / 6.958e-6 kg/m3."""
    s = us76(0.0)
    assert s.density_kg_m3 == pytest.approx(1.2250, rel=1e-4)
    assert s.speed_of_sound_m_s == pytest.approx(340.294, abs=1e-2)
    s = us76(11_000.0)
    assert s.pressure_pa == pytest.approx(22699.9, rel=1e-4)
    assert s.temperature_k == pytest.approx(216.774, abs=1e-3)
    assert s.density_kg_m3 == pytest.approx(0.36480, rel=1e-4)
    s = us76(20_000.0)
    assert s.pressure_pa == pytest.approx(5529.3, rel=1e-4)
    assert s.density_kg_m3 == pytest.approx(0.088910, rel=1e-4)
    s = us76(86_000.0)
    assert s.pressure_pa == pytest.approx(0.37338, rel=1e-4)
    assert s.density_kg_m3 == pytest.approx(6.958e-6, rel=1e-3)


@pytest.mark.parametrize("z_m", [500.0, 9_000.0, 15_000.0, 25_000.0, 40_000.0, 49_000.0,
                                 60_000.0, 80_000.0, 95_000.0])
@pytest.mark.parametrize("offset_k", [0.0, 15.0])
def test_hydrostatic_equilibrium(z_m: float, offset_k: float) -> None:
    """dp/dz = -rho g(z) with inverse-square gravity (the geopotential definition)."""
    dz = 1.0
    up = us76(z_m + dz, offset_k).pressure_pa
    down = us76(z_m - dz, offset_k).pressure_pa
    mid = us76(z_m, offset_k)
    assert (up - down) / (2 * dz) == pytest.approx(
        -mid.density_kg_m3 * gravity_m_s2(z_m), rel=1e-5)


def test_temperature_offset_keeps_sea_level_pressure() -> None:
    """A +20 K day: same sea-level pressure, density p0 / (R (T0 + 20))."""
    s = us76(0.0, 20.0)
    assert s.pressure_pa == pytest.approx(101325.0)
    assert s.temperature_k == pytest.approx(308.15)
    assert s.density_kg_m3 == pytest.approx(101325.0 / (US76.gas_constant_j_kg_k * 308.15))
    assert us76(10_000.0, 20.0).pressure_pa > us76(10_000.0).pressure_pa


def test_extension_above_86_km_is_documented_approximation() -> None:
    """Above 86 km: isothermal extension; US76 gives 0.032011 Pa at 100 km, we stay in 5 %."""
    s = us76(100_000.0)
    assert s.pressure_pa == pytest.approx(0.032011, rel=0.05)
    assert s.temperature_k == pytest.approx(186.946, abs=1e-3)


def test_anderson_vt_layers_by_hand() -> None:
    """VT paper section 1.3 with Anderson's layers, g0 = 9.807, R = 287, T0 = 288.16 K.

    Hand calculation at h = 11 km geopotential: T = 288.16 - 6.5 * 11 = 216.66 K,
    p = 101325 (216.66 / 288.16) ** (9.807 / (0.0065 * 287)) = 22 626 Pa (ln ratio -0.285183,
    from the formula); 11-25 km isothermal; 47-53 km at 282.66 K; 79-90 km at 165.66 K.
    """
    re = 6.356766e6

    def at(h: float):
        return layered_atmosphere(ANDERSON_VT, re * h / (re - h))

    p11 = 101325.0 * (216.66 / 288.16) ** (9.807 / (0.0065 * 287.0))
    assert p11 == pytest.approx(22626, abs=1)
    assert at(11_000.0).pressure_pa == pytest.approx(p11, rel=1e-9)
    assert at(11_000.0).temperature_k == pytest.approx(216.66)
    p20 = p11 * math.exp(-9.807 * 9000.0 / (287.0 * 216.66))
    assert at(20_000.0).pressure_pa == pytest.approx(p20, rel=1e-9)
    assert at(25_000.0).temperature_k == pytest.approx(216.66)
    assert at(50_000.0).temperature_k == pytest.approx(282.66)
    assert at(85_000.0).temperature_k == pytest.approx(165.66)
    assert at(0.0).density_kg_m3 == pytest.approx(101325.0 / (287.0 * 288.16))


def test_launch_site_altitude_offsets_height() -> None:
    """VT launches from 1400 m (Spaceport America): height 0 above the pad is 1400 m MSL."""
    params = AtmosphereParams(model="anderson_vt", launch_altitude_m=1400.0)
    assert atmosphere(params, 0.0) == layered_atmosphere(ANDERSON_VT, 1400.0)
    assert atmosphere(AtmosphereParams(launch_altitude_m=1190.0), 500.0) == us76(1690.0)
    # The two standards agree within 1 % in the troposphere.
    assert layered_atmosphere(ANDERSON_VT, 5000.0).pressure_pa == pytest.approx(
        us76(5000.0).pressure_pa, rel=1e-2)


@pytest.mark.parametrize(("kwargs", "param"), [
    ({"launch_altitude_m": -1000.0}, "launch_altitude_m"),
    ({"launch_altitude_m": 20_000.0}, "launch_altitude_m"),
    ({"temperature_offset_k": 100.0}, "temperature_offset_k"),
    ({"model": "mars"}, "model"),
])
def test_bad_atmosphere_params(kwargs: dict, param: str) -> None:
    with pytest.raises(ParameterError) as err:
        AtmosphereParams(**kwargs)
    assert err.value.param == param


def test_altitude_out_of_range() -> None:
    with pytest.raises(ParameterError, match=r"\[-5000, 1e\+06\]"):
        us76(-6000.0)
