"""Nitrous oxide and helium properties for the tank and injector models.

Two property sources, one per tank model:

1. ``Perry*`` correlations (HRPC section 2.2: "the temperature-dependent formulae provided in
   Perry and Green [19]"). Perry's Chemical Engineers' Handbook (7th ed.), DIPPR forms:

   - vapour pressure, Table 2-8, eq. ``ln P = C1 + C2/T + C3 ln T + C4 T^C5`` [Pa] with
     C = (96.512, -4045, -12.277, 2.886e-5, 2), valid 182.3-309.57 K;
   - liquid density, Table 2-30, ``rho = C1 / C2^(1 + (1 - T/C3)^C4)`` [kmol/m3] with
     C = (2.781, 0.27244, 309.57, 0.2882);
   - heat of vaporisation, Table 2-150, ``dH = C1 (1 - Tr)^C2`` [J/kmol] with
     C = (2.3215e7, 0.384), Tr = T / 309.57;
   - liquid heat capacity, Table 2-153, ``Cp = C1 + C2 T`` [J/(kmol K)] with
     C = (67556, 54.373). Perry lists it for 182.3-200 K only; HRPC (after Fernandez) uses
     it over the whole blowdown. Near room temperature it is about 40 % below the real
     saturated-liquid cp (test_n2o_properties quotes the numbers);
   - ideal-gas heat capacity, Table 2-156 (Aly-Lee), ``Cp = C1 + C2 ((C3/T)/sinh(C3/T))^2
     + C4 ((C5/T)/cosh(C5/T))^2`` [J/(kmol K)] with C = (2.934e4, 3.236e4, 1123.8, 2.177e4,
     479.4); Cv = Cp - Ru;
   - helium: monatomic ideal gas, Cp = 5/2 Ru, Cv = 3/2 Ru (Perry Table 2-156: 20786);
   - aluminium (tank wall), Table 2-151: ``cp = 4.80 + 0.00322 T`` [cal/(mol K)], 273-931 K.

2. :class:`SaturationTable`: CoolProp 8 ``NitrousOxide`` (Lemmon & Span EOS) saturation
   properties tabulated once on a uniform 0.02 K grid from the triple point to 0.1 K below
   the critical point and linearly interpolated (CoolProp calls cost ~2 us each, a table row
   ~2 us; the table agrees with CoolProp to better than 1e-4 relative, see the tests). The
   table is cached on disk so that only its first build pays CoolProp's 3 s import.
"""

from __future__ import annotations

import bisect
import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

__all__ = [
    "HELIUM_CP_J_MOL_K", "HELIUM_CV_J_MOL_K", "HELIUM_MOLAR_MASS_KG_MOL", "N2O_CRITICAL_P_PA",
    "N2O_CRITICAL_T_K", "N2O_MOLAR_MASS_KG_MOL", "N2O_TRIPLE_T_K", "RU_J_MOL_K", "SatProps",
    "SaturationTable", "aluminium_cp_j_kg_k", "aluminium_energy_j_kg", "cache_path",
    "disk_cached", "perry_dhvap_j_mol",
    "perry_dpvap_dt_pa_k", "perry_liquid_cp_j_mol_k", "perry_liquid_molar_volume_m3_mol",
    "perry_liquid_molar_volume_slope_m3_mol_k", "perry_vapour_cp_j_mol_k",
    "perry_vapour_cv_j_mol_k", "perry_vapour_pressure_pa", "saturation_table",
]

RU_J_MOL_K = 8.314462618
N2O_MOLAR_MASS_KG_MOL = 0.0440128          # CoolProp NitrousOxide molar mass
HELIUM_MOLAR_MASS_KG_MOL = 0.004002602
HELIUM_CP_J_MOL_K = 2.5 * RU_J_MOL_K
HELIUM_CV_J_MOL_K = 1.5 * RU_J_MOL_K
N2O_CRITICAL_T_K = 309.52                   # CoolProp (Lemmon & Span); Perry: 309.57 K
N2O_CRITICAL_P_PA = 7.2448e6
N2O_TRIPLE_T_K = 182.33
PERRY_TC_K = 309.57
ALUMINIUM_MOLAR_MASS_KG_MOL = 0.026982
CAL_J = 4.184
_TABLE_VERSION = "v1"


# ---- Perry and Green correlations (the ideal-gas model's closure, HRPC section 2.2) -------

def perry_vapour_pressure_pa(t_k: float) -> float:
    """Saturated vapour pressure P*_ox(T) of N2O, Perry Table 2-8 [Pa]."""
    return math.exp(96.512 - 4045.0 / t_k - 12.277 * math.log(t_k) + 2.886e-5 * t_k * t_k)


def perry_dpvap_dt_pa_k(t_k: float) -> float:
    """dP*_ox/dT of :func:`perry_vapour_pressure_pa` (analytic) [Pa/K]."""
    return perry_vapour_pressure_pa(t_k) * (4045.0 / t_k**2 - 12.277 / t_k + 5.772e-5 * t_k)


def _perry_tau(t_k: float) -> float:
    return max(1.0 - t_k / PERRY_TC_K, 1e-9)


def perry_liquid_molar_volume_m3_mol(t_k: float) -> float:
    """Liquid molar volume V_ox,l(T) = 1 / rho (Perry Table 2-30) [m3/mol]."""
    rho_kmol_m3 = 2.781 / 0.27244 ** (1.0 + _perry_tau(t_k) ** 0.2882)
    return 1.0 / (rho_kmol_m3 * 1000.0)


def perry_liquid_molar_volume_slope_m3_mol_k(t_k: float) -> float:
    """dV_ox,l/dT of :func:`perry_liquid_molar_volume_m3_mol` (analytic) [m3/(mol K)]."""
    tau = _perry_tau(t_k)
    # V = C2^(1 + tau^C4) / (1000 C1); dV/dT = V ln C2 * C4 tau^(C4-1) * (-1/Tc)
    v = perry_liquid_molar_volume_m3_mol(t_k)
    return v * math.log(0.27244) * 0.2882 * tau ** (0.2882 - 1.0) * (-1.0 / PERRY_TC_K)


def perry_dhvap_j_mol(t_k: float) -> float:
    """Molar heat of vaporisation dH_ox,v(T), Perry Table 2-150 [J/mol]."""
    return 2.3215e7 * _perry_tau(t_k) ** 0.384 / 1000.0


def perry_liquid_cp_j_mol_k(t_k: float) -> float:
    """Liquid molar heat capacity C_P,ox,l(T), Perry Table 2-153 [J/(mol K)]."""
    return (67556.0 + 54.373 * t_k) / 1000.0


def perry_vapour_cp_j_mol_k(t_k: float) -> float:
    """Ideal-gas molar heat capacity at constant pressure, Perry Table 2-156 [J/(mol K)]."""
    a = 1123.8 / t_k
    b = 479.4 / t_k
    return (2.934e4 + 3.236e4 * (a / math.sinh(a)) ** 2 + 2.177e4 * (b / math.cosh(b)) ** 2) / 1e3


def perry_vapour_cv_j_mol_k(t_k: float) -> float:
    """Ideal-gas molar heat capacity at constant volume, C_V,ox,v = C_P - Ru [J/(mol K)]."""
    return perry_vapour_cp_j_mol_k(t_k) - RU_J_MOL_K


def aluminium_cp_j_kg_k(t_k: float) -> float:
    """Specific heat of aluminium (tank wall), Perry Table 2-151 [J/(kg K)]."""
    return (4.80 + 0.00322 * t_k) * CAL_J / ALUMINIUM_MOLAR_MASS_KG_MOL


def aluminium_energy_j_kg(t_k: float) -> float:
    """Integral of :func:`aluminium_cp_j_kg_k` from 0 K (a consistent energy datum) [J/kg]."""
    return (4.80 * t_k + 0.5 * 0.00322 * t_k * t_k) * CAL_J / ALUMINIUM_MOLAR_MASS_KG_MOL


# ---- CoolProp saturation table (the real-fluid model and the HEM injector) ----------------

@dataclass(frozen=True, slots=True)
class SatProps:
    """Saturated N2O at one temperature (CoolProp NitrousOxide, interpolated)."""

    temperature_k: float
    pressure_pa: float
    liquid_density_kg_m3: float
    vapour_density_kg_m3: float
    liquid_energy_j_kg: float
    vapour_energy_j_kg: float
    liquid_enthalpy_j_kg: float
    vapour_enthalpy_j_kg: float
    liquid_entropy_j_kg_k: float
    vapour_entropy_j_kg_k: float


# Column order of the table rows.
_COLS = ("pressure_pa", "liquid_density_kg_m3", "vapour_density_kg_m3", "liquid_energy_j_kg",
         "vapour_energy_j_kg", "liquid_enthalpy_j_kg", "vapour_enthalpy_j_kg",
         "liquid_entropy_j_kg_k", "vapour_entropy_j_kg_k")
P, RHO_L, RHO_V, U_L, U_V, H_L, H_V, S_L, S_V = range(len(_COLS))


class SaturationTable:
    """CoolProp saturation properties of N2O on a uniform temperature grid."""

    def __init__(self, rows: np.ndarray, t_min_k: float, dt_k: float) -> None:
        self.rows = np.ascontiguousarray(rows, dtype=float)
        self.t_min_k = float(t_min_k)
        self.dt_k = float(dt_k)
        n = len(self.rows)
        self.t_max_k = self.t_min_k + (n - 1) * self.dt_k
        self.temperature_k = self.t_min_k + self.dt_k * np.arange(n)
        self.columns = self.rows.T.copy()  # column-major copies for vectorised np.interp
        self._py = [list(map(float, c)) for c in self.columns]   # fast scalar look-ups
        self._last_cell = n - 2

    @classmethod
    def from_coolprop(cls, t_min_k: float = N2O_TRIPLE_T_K + 0.01,
                      t_max_k: float = N2O_CRITICAL_T_K - 0.1,
                      dt_k: float = 0.02) -> SaturationTable:
        """Tabulate CoolProp ``NitrousOxide`` (one vectorised PropsSI call per phase)."""
        import CoolProp.CoolProp as CP  # 3 s to import: only when building

        n = round((t_max_k - t_min_k) / dt_k) + 1
        t = np.linspace(t_min_k, t_max_k, n)
        liq = CP.PropsSI(["P", "D", "U", "H", "S"], "T", t, "Q", np.zeros(n), "NitrousOxide")
        vap = CP.PropsSI(["D", "U", "H", "S"], "T", t, "Q", np.ones(n), "NitrousOxide")
        rows = np.column_stack([liq[:, 0], liq[:, 1], vap[:, 0], liq[:, 2], vap[:, 1],
                                liq[:, 3], vap[:, 2], liq[:, 4], vap[:, 3]])
        return cls(rows, t_min_k, (t_max_k - t_min_k) / (n - 1))

    def row(self, t_k: float) -> np.ndarray:
        """All columns at ``t_k`` (clamped to the table), linear interpolation."""
        x = (t_k - self.t_min_k) / self.dt_k
        i = int(x)
        if i < 0:
            return self.rows[0].copy()
        if i >= len(self.rows) - 1:
            return self.rows[-1].copy()
        f = x - i
        r0 = self.rows[i]
        return r0 + f * (self.rows[i + 1] - r0)

    def values(self, t_k: float, cols: tuple[int, ...]) -> list[float]:
        """Selected columns (indices ``P``, ``RHO_L``, ...) at ``t_k`` as Python floats."""
        x = (t_k - self.t_min_k) / self.dt_k
        i = min(max(int(x), 0), self._last_cell)
        f = min(max(x - i, 0.0), 1.0)
        j = i + 1
        py = self._py
        return [py[c][i] + f * (py[c][j] - py[c][i]) for c in cols]

    def at(self, t_k: float) -> SatProps:
        """Saturation properties at ``t_k`` as a :class:`SatProps`."""
        r = self.row(t_k)
        return SatProps(t_k, *(float(v) for v in r))

    def column(self, name: str, t_k: np.ndarray | float) -> np.ndarray:
        """One property (a :class:`SatProps` field name) at one or many temperatures."""
        return np.interp(t_k, self.temperature_k, self.columns[_COLS.index(name)])

    def temperature_at_pressure(self, p_pa: np.ndarray | float) -> np.ndarray:
        """Saturation temperature at ``p_pa`` (inverse of the pressure column)."""
        return np.interp(p_pa, self.columns[P], self.temperature_k)

    def temperature_at_vapour_density(self, rho_kg_m3: float) -> float:
        """Temperature at which saturated vapour has density ``rho_kg_m3`` (dew point;
        clamped to the table: the vapour density rises monotonically with T)."""
        col = self._py[RHO_V]
        i = bisect.bisect_right(col, rho_kg_m3) - 1
        if i < 0:
            return self.t_min_k
        if i >= len(col) - 1:
            return self.t_max_k
        f = (rho_kg_m3 - col[i]) / (col[i + 1] - col[i])
        return self.t_min_k + (i + f) * self.dt_k


def cache_path(name: str) -> Path:
    """Where a property table ``name`` is cached: ``$HYBRID_SITL_CACHE`` (default
    ``~/.cache/hybrid_sitl``)."""
    root = os.environ.get("HYBRID_SITL_CACHE") or Path.home() / ".cache" / "hybrid_sitl"
    return Path(root) / name


def disk_cached(name: str, build: Callable[[], dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """The arrays of table ``name`` (an .npz file under :func:`cache_path`): loaded, else
    built and saved. A file that cannot be read or written only costs the rebuild."""
    path = cache_path(name)
    try:
        with np.load(path) as data:
            return {k: data[k] for k in data.files}
    except (OSError, KeyError, ValueError):
        pass
    arrays = build()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp.npz")
        # allow_pickle: numpy's default, spelt out (else **arrays could be it, to a type checker)
        np.savez(tmp, allow_pickle=True, **arrays)
        os.replace(tmp, path)
    except OSError:
        pass
    return arrays


@lru_cache(maxsize=1)
def saturation_table() -> SaturationTable:
    """The process-wide table: loaded from the disk cache, else built from CoolProp and saved.

    The cache lives in ``$HYBRID_SITL_CACHE`` (default ``~/.cache/hybrid_sitl``); a file that
    cannot be read or written only costs the rebuild (CoolProp import, ~3 s).
    """
    def build() -> dict[str, np.ndarray]:
        t = SaturationTable.from_coolprop()
        return {"rows": t.rows, "t_min_k": np.asarray(t.t_min_k), "dt_k": np.asarray(t.dt_k)}

    data = disk_cached(f"n2o_saturation_{_TABLE_VERSION}.npz", build)
    return SaturationTable(data["rows"], float(data["t_min_k"]), float(data["dt_k"]))
