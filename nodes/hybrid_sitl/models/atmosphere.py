"""Layered standard atmospheres: US Standard Atmosphere 1976 and the VT paper's Anderson model.

Both are the same physics (VT paper section 1.3): hydrostatic equilibrium
``dp = -g0 rho dh`` in *geopotential* altitude ``h = r0 z / (r0 + z)`` (VT eq. for h, US76
eq. 18) with the perfect-gas law ``rho = p / (R T)``, and a temperature that is piecewise
linear in ``h``. In a gradient layer (lapse ``a != 0``, base ``h_b, T_b, p_b``)

    T = T_b + a (h - h_b),   p = p_b (T / T_b) ** (-g0 / (a R))

and in an isothermal layer ``p = p_b exp(-g0 (h - h_b) / (R T_b))`` (VT section 1.3; the
text extraction prints the density law as ``rho = RT/P``, the hydrostatic law without its
minus sign and the isothermal exponent with misplaced brackets: these are the corrected
forms, which are also US76 eqs. 33a/33b).

Tables:
- ``US76``: US Standard Atmosphere 1976, seven layers from 0 to 84.852 km geopotential
  (86 km geometric), R* = 8.31432 J/(mol K), M0 = 28.9644 g/mol, g0 = 9.80665 m/s^2,
  r0 = 6356.766 km, T0 = 288.15 K, p0 = 101325 Pa.
- ``ANDERSON_VT``: the model the VT paper uses (Anderson, Introduction to Flight, ch. 3):
  layers at 0, 11, 25, 47, 53, 79, 90 km geopotential with lapse -6.5, 0, +3, 0, -4.5, 0,
  +4 K/km up to 105 km; T0 = 288.16 K, p0 = 101325 Pa, R = 287 J/(kg K); the VT code uses
  g0 = 9.807 m/s^2 and RE = 6.356766e6 m (VT appendix, ``stdAtmosphereCalc``).

Below 86 km US76's temperature is the molecular-scale temperature T_M, which equals the
kinetic temperature up to 80 km and exceeds it by at most 0.04 % at 86 km (186.946 K
against 186.87 K); it is what the hydrostatic and gas laws need, so it is reported as is.

Above the top of a table (84.852 km geopotential for US76) this module continues the last
temperature as an isothermal layer. That is a documented extension, not US76: the real
1976 model above 86 km uses geometric altitude, a rising thermosphere temperature and
diffusive separation. At 100 km the extension gives 0.0311 Pa against US76's 0.0320 Pa
(-3 %). Below sea level the first layer is continued down to -5 km (as US76 does).

``temperature_offset_k`` adds a constant to the whole temperature profile (a hot or cold
day) and integrates the hydrostatic law with it, so sea-level pressure stays p0 and
density and pressure aloft change consistently.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

from hybrid_sitl.models.earth import G0_M_S2, US76_EARTH_RADIUS_M
from hybrid_sitl.models.errors import ParameterError, require, require_range

__all__ = [
    "ANDERSON_VT",
    "US76",
    "AtmosphereParams",
    "AtmosphereState",
    "FastAtmosphere",
    "AtmosphereTable",
    "atmosphere",
    "geopotential_altitude_m",
    "gravity_m_s2",
    "layered_atmosphere",
    "us76",
]

MIN_ALTITUDE_M = -5000.0
MAX_ALTITUDE_M = 1_000_000.0


@dataclass(frozen=True, slots=True)
class AtmosphereTable:
    """A layered standard atmosphere: layer bases in geopotential metres and lapse rates."""

    base_geopotential_m: tuple[float, ...]
    lapse_k_per_m: tuple[float, ...]
    sea_level_temperature_k: float
    sea_level_pressure_pa: float
    gas_constant_j_kg_k: float
    g0_m_s2: float
    earth_radius_m: float
    gamma: float = 1.4

    def __post_init__(self) -> None:
        require(len(self.base_geopotential_m) == len(self.lapse_k_per_m) > 0,
                "lapse_k_per_m", self.lapse_k_per_m,
                "must have one entry per layer base")
        require(self.base_geopotential_m[0] == 0.0, "base_geopotential_m",
                self.base_geopotential_m, "must start at 0")
        require(all(b > a for a, b in zip(self.base_geopotential_m,
                                           self.base_geopotential_m[1:], strict=False)),
                "base_geopotential_m", self.base_geopotential_m, "must be strictly increasing")
        for name in ("sea_level_temperature_k", "sea_level_pressure_pa", "gas_constant_j_kg_k",
                     "g0_m_s2", "earth_radius_m", "gamma"):
            require(getattr(self, name) > 0.0, name, getattr(self, name), "must be > 0")


US76 = AtmosphereTable(
    base_geopotential_m=(0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0,
                         84_852.0),
    lapse_k_per_m=(-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3, 0.0),
    sea_level_temperature_k=288.15,
    sea_level_pressure_pa=101_325.0,
    gas_constant_j_kg_k=8.31432 / 28.9644e-3,
    g0_m_s2=G0_M_S2,
    earth_radius_m=US76_EARTH_RADIUS_M,
)

ANDERSON_VT = AtmosphereTable(
    base_geopotential_m=(0.0, 11_000.0, 25_000.0, 47_000.0, 53_000.0, 79_000.0, 90_000.0,
                         105_000.0),
    lapse_k_per_m=(-6.5e-3, 0.0, 3.0e-3, 0.0, -4.5e-3, 0.0, 4.0e-3, 0.0),
    sea_level_temperature_k=288.16,
    sea_level_pressure_pa=101_325.0,
    gas_constant_j_kg_k=287.0,
    g0_m_s2=9.807,
    earth_radius_m=6.356766e6,
)

_TABLES = {"us76": US76, "anderson_vt": ANDERSON_VT}


@dataclass(frozen=True, slots=True)
class AtmosphereParams:
    """Which atmosphere, the launch site's altitude above mean sea level and a hot/cold day.

    ``launch_altitude_m``: geometric altitude of the pad above MSL (e.g. 1190 m Stanford,
    1400 m VT). ``temperature_offset_k``: added to the whole temperature profile.
    """

    model: Literal["us76", "anderson_vt"] = "us76"
    launch_altitude_m: float = 0.0
    temperature_offset_k: float = 0.0

    def __post_init__(self) -> None:
        require(self.model in _TABLES, "model", self.model, "must be 'us76' or 'anderson_vt'")
        require_range("launch_altitude_m", self.launch_altitude_m, -500.0, 10_000.0)
        require_range("temperature_offset_k", self.temperature_offset_k, -60.0, 60.0)


@dataclass(frozen=True, slots=True)
class AtmosphereState:
    """Static air properties at one point."""

    pressure_pa: float
    density_kg_m3: float
    temperature_k: float
    speed_of_sound_m_s: float


def geopotential_altitude_m(geometric_altitude_m: float,
                            earth_radius_m: float = US76.earth_radius_m) -> float:
    """Geopotential altitude h = r0 z / (r0 + z) (VT section 1.3; US76 eq. 18)."""
    return earth_radius_m * geometric_altitude_m / (earth_radius_m + geometric_altitude_m)


def gravity_m_s2(geometric_altitude_m: float, table: AtmosphereTable = US76) -> float:
    """Inverse-square gravity g0 (r0 / (r0 + z))^2 consistent with the table (US76 eq. 17)."""
    r0 = table.earth_radius_m
    return table.g0_m_s2 * (r0 / (r0 + geometric_altitude_m)) ** 2


@lru_cache(maxsize=64)
def _layer_bases(table: AtmosphereTable, temperature_offset_k: float
                 ) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Base temperature and pressure of every layer, integrating upwards from sea level."""
    temps = [table.sea_level_temperature_k + temperature_offset_k]
    press = [table.sea_level_pressure_pa]
    h = table.base_geopotential_m
    for i in range(len(h) - 1):
        t_top, p_top = _in_layer(table, temps[i], press[i], table.lapse_k_per_m[i],
                                 h[i + 1] - h[i])
        temps.append(t_top)
        press.append(p_top)
    return tuple(temps), tuple(press)


_BASES_BY_ID: dict[tuple[int, float], tuple[AtmosphereTable, tuple[tuple[float, ...],
                                                                tuple[float, ...]]]] = {}


def _bases_of(table: AtmosphereTable, temperature_offset_k: float
              ) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """``_layer_bases`` looked up by the table's identity (hashing the frozen table on
    every call costs more than the layer arithmetic); the stored table is compared by
    identity, so a new table with a recycled id is recomputed."""
    key = (id(table), temperature_offset_k)
    hit = _BASES_BY_ID.get(key)
    if hit is not None and hit[0] is table:
        return hit[1]
    bases = _layer_bases(table, temperature_offset_k)
    if len(_BASES_BY_ID) > 256:
        _BASES_BY_ID.clear()
    _BASES_BY_ID[key] = (table, bases)
    return bases


def _in_layer(table: AtmosphereTable, t_base_k: float, p_base_pa: float, lapse_k_per_m: float,
              dh_m: float) -> tuple[float, float]:
    g_over_r = table.g0_m_s2 / table.gas_constant_j_kg_k
    if lapse_k_per_m == 0.0:
        return t_base_k, p_base_pa * math.exp(-g_over_r * dh_m / t_base_k)
    t = t_base_k + lapse_k_per_m * dh_m
    return t, p_base_pa * (t / t_base_k) ** (-g_over_r / lapse_k_per_m)


def layered_atmosphere(table: AtmosphereTable, geometric_altitude_m: float,
                       temperature_offset_k: float = 0.0) -> AtmosphereState:
    """Air at ``geometric_altitude_m`` above mean sea level in the layered model ``table``.

    Raises ParameterError outside [-5 km, 1000 km].
    """
    z = float(geometric_altitude_m)
    if not MIN_ALTITUDE_M <= z <= MAX_ALTITUDE_M:
        raise ParameterError("geometric_altitude_m", z,
                             f"must be in [{MIN_ALTITUDE_M:g}, {MAX_ALTITUDE_M:g}]")
    h = geopotential_altitude_m(z, table.earth_radius_m)
    temps, press = _bases_of(table, float(temperature_offset_k))
    i = max(bisect.bisect_right(table.base_geopotential_m, h) - 1, 0)
    t, p = _in_layer(table, temps[i], press[i], table.lapse_k_per_m[i],
                     h - table.base_geopotential_m[i])
    r = table.gas_constant_j_kg_k
    return AtmosphereState(pressure_pa=p, density_kg_m3=p / (r * t), temperature_k=t,
                           speed_of_sound_m_s=math.sqrt(table.gamma * r * t))


def us76(geometric_altitude_m: float, temperature_offset_k: float = 0.0) -> AtmosphereState:
    """US Standard Atmosphere 1976 at a geometric altitude above mean sea level."""
    return layered_atmosphere(US76, geometric_altitude_m, temperature_offset_k)


def atmosphere(params: AtmosphereParams, height_above_launch_m: float) -> AtmosphereState:
    """Air at a height above the launch site (world ENU z), per ``params``."""
    return layered_atmosphere(_TABLES[params.model],
                              params.launch_altitude_m + height_above_launch_m,
                              params.temperature_offset_k)


def table_for(params: AtmosphereParams) -> AtmosphereTable:
    """The layer table ``params.model`` names (for gravity_m_s2 consistent with it)."""
    return _TABLES[params.model]


class FastAtmosphere:
    """:func:`atmosphere` in floats for the integrator's hot path.

    The layer bases (temperature, pressure) come from the reference model itself, evaluated
    once at each base; inside a layer the same laws apply (models/atmosphere.py docstring:
    gradient ``p = p_b (T / T_b)^(-g0 / (a R))``, isothermal ``p = p_b exp(-g0 dh / (R T_b))``
    in geopotential altitude). Above the model's top: vacuum. Tested equal to the
    reference to 1e-12 relative (tests/unit/vehicle/test_vehicle_component.py).
    """

    def __init__(self, params: AtmosphereParams) -> None:
        tab = table_for(params)
        self.r_earth = tab.earth_radius_m
        self.gas = tab.gas_constant_j_kg_k
        self.g_over_r = tab.g0_m_s2 / tab.gas_constant_j_kg_k
        self.gamma_r = tab.gamma * tab.gas_constant_j_kg_k
        self.bases = list(tab.base_geopotential_m)
        self.lapse = list(tab.lapse_k_per_m)
        self.site = params.launch_altitude_m
        self.offset = params.temperature_offset_k
        self.t_base, self.p_base = [], []
        for h in self.bases:
            z = self.r_earth * h / (self.r_earth - h)
            st = layered_atmosphere(tab, min(z, MAX_ALTITUDE_M), self.offset)
            self.t_base.append(st.temperature_k)
            self.p_base.append(st.pressure_pa)
        self.top = atmosphere(params, MAX_ALTITUDE_M - params.launch_altitude_m)

    def at(self, height_m: float) -> tuple[float, float, float]:
        """(density, speed of sound, pressure) at a height above the launch site."""
        z = self.site + height_m
        if z > MAX_ALTITUDE_M:
            return 0.0, self.top.speed_of_sound_m_s, 0.0
        h = self.r_earth * z / (self.r_earth + z)
        i = max(bisect.bisect_right(self.bases, h) - 1, 0)
        dh = h - self.bases[i]
        lapse = self.lapse[i]
        tb = self.t_base[i]
        if lapse == 0.0:
            t, p = tb, self.p_base[i] * math.exp(-self.g_over_r * dh / tb)
        else:
            t = tb + lapse * dh
            p = self.p_base[i] * (t / tb) ** (-self.g_over_r / lapse)
        return p / (self.gas * t), math.sqrt(self.gamma_r * t), p

    def state(self, height_m: float) -> AtmosphereState:
        """The full state (with temperature) at a height above the launch site; above the
        model's top, vacuum at the top's temperature."""
        rho, sound, p = self.at(height_m)
        t = self.top.temperature_k if rho == 0.0 else sound * sound / self.gamma_r
        return AtmosphereState(p, rho, t, sound)
