"""Combustion-gas properties over O/F and chamber pressure: NASA CEA tables or a user c*/k table.

HRPC section 3.1/3.2: NASA-CEA is run once per propellant pair, expansion ratio and nozzle flow
composition to build lookup tables of flame temperature Tc, specific-heat ratio k, molar mass,
cp and c* over O/F and Pc; the motor interpolates them every step. Here the tables come from the
``cea`` package (REFERENCES.md), are built once and cached on disk under
``$HYBRID_SITL_CACHE`` or ``~/.cache/hybrid_sitl/cea/`` keyed by a SHA-256 of every input.
Besides the chamber properties the table holds CEA's nozzle-exit results at the motor's area
ratio: the exit pressure ratio pe/pc and the thrust coefficient at optimum expansion
CF,CEA = ve,CEA / c*_CEA, which HRPC eqs 21-24 correct (see ``nozzle.py``).

Interpolation: tensor-product Catmull-Rom cubic (C1-smooth) on a uniform grid in O/F and
ln(Pc); outside the grid the point is clamped to the edge and a ModelWarning is issued once.

User table (VT paper Table 2.1, Sutton): c* and k over O/F, interpolated with a not-a-knot
cubic spline as the paper does (its section 3.5); independent of Pc.
"""

from __future__ import annotations

import hashlib
import math
import os
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Protocol

import numpy as np

from hybrid_sitl.models.errors import ModelNotice, ModelWarning, ParameterError, require
from hybrid_sitl.models.propellants import PropellantPair

__all__ = ["ThermoProps", "ThermoTable", "GridSpec", "CeaTable", "CstarGammaTable",
           "build_cea_table", "cea_point", "cache_dir", "table_key", "vandenkerckhove", "FIELDS"]

NozzleFlow = Literal["equilibrium", "frozen"]
R_UNIVERSAL_J_MOL_K = 8.314462618
BAR_PA = 1.0e5
FIELDS = ("temperature_k", "gamma", "molar_mass_kg_mol", "cp_j_kg_k", "c_star_m_s",
          "cf_optimum", "exit_pressure_ratio")
TABLE_VERSION = 1


@dataclass(frozen=True, slots=True)
class ThermoProps:
    """Combustion-gas properties at one (O/F, Pc).

    ``cf_optimum`` and ``exit_pressure_ratio`` (pe/pc) are CEA's nozzle results at the
    table's area ratio; NaN for a user c*/k table (the nozzle then uses ideal relations).
    """

    temperature_k: float
    gamma: float
    molar_mass_kg_mol: float
    cp_j_kg_k: float
    c_star_m_s: float
    cf_optimum: float
    exit_pressure_ratio: float


class ThermoTable(Protocol):
    """Anything that gives :class:`ThermoProps` at an O/F [1] and chamber pressure [Pa]."""

    def props(self, of_ratio: float, chamber_pressure_pa: float) -> ThermoProps: ...


@dataclass(frozen=True, slots=True)
class GridSpec:
    """The O/F x Pc grid of a CEA table (uniform in O/F and in ln Pc)."""

    of_min: float = 0.5
    of_max: float = 15.0
    of_points: int = 59
    pc_min_pa: float = 0.05e5
    pc_max_pa: float = 100.0e5
    pc_points: int = 15

    def __post_init__(self) -> None:
        require(0.0 < self.of_min < self.of_max, "of_min", self.of_min, "must be in (0, of_max)")
        require(self.of_points >= 4, "of_points", self.of_points, "must be >= 4")
        require(0.0 < self.pc_min_pa < self.pc_max_pa, "pc_min_pa", self.pc_min_pa,
                "must be in (0, pc_max_pa)")
        require(self.pc_points >= 4, "pc_points", self.pc_points, "must be >= 4")

    def of_grid(self) -> np.ndarray:
        return np.linspace(self.of_min, self.of_max, self.of_points)

    def pc_grid_pa(self) -> np.ndarray:
        return np.geomspace(self.pc_min_pa, self.pc_max_pa, self.pc_points)


def _catmull_rom_weights(u: float) -> tuple[float, float, float, float]:
    u2 = u * u
    u3 = u2 * u
    return (0.5 * (-u3 + 2.0 * u2 - u), 0.5 * (3.0 * u3 - 5.0 * u2 + 2.0),
            0.5 * (-3.0 * u3 + 4.0 * u2 + u), 0.5 * (u3 - u2))


def _pad_linear(values: np.ndarray, axis: int) -> np.ndarray:
    """One extra node each side along ``axis`` by linear extrapolation (Catmull-Rom ends)."""
    v = np.moveaxis(values, axis, 0)
    lo = 2.0 * v[0] - v[1]
    hi = 2.0 * v[-1] - v[-2]
    return np.moveaxis(np.concatenate([lo[None], v, hi[None]], axis=0), 0, axis)


class CeaTable:
    """A gridded table of :data:`FIELDS`, shape (fields, O/F, Pc), interpolated smoothly."""

    def __init__(self, of_grid: np.ndarray, pc_grid_pa: np.ndarray, values: np.ndarray,
                 name: str = "") -> None:
        self.of_grid = np.asarray(of_grid, float)
        self.pc_grid_pa = np.asarray(pc_grid_pa, float)
        self.values = np.asarray(values, float)
        if self.values.shape != (len(FIELDS), len(self.of_grid), len(self.pc_grid_pa)):
            raise ValueError(f"table shape {self.values.shape} does not match its grids")
        self.name = name
        self._x0 = float(self.of_grid[0])
        self._dx = float(self.of_grid[1] - self.of_grid[0])
        self._nx = len(self.of_grid)
        self._y0 = math.log(self.pc_grid_pa[0])
        self._dy = math.log(self.pc_grid_pa[1]) - self._y0
        self._ny = len(self.pc_grid_pa)
        padded = _pad_linear(_pad_linear(self.values, 1), 2)
        # Per cell (i, j) its 4 x 4 stencil of every field, contiguous: (nx-1, ny-1, F, 16).
        cells = np.empty((self._nx - 1, self._ny - 1, len(FIELDS), 16))
        for i in range(self._nx - 1):
            for j in range(self._ny - 1):
                cells[i, j] = padded[:, i:i + 4, j:j + 4].reshape(len(FIELDS), 16)
        self._cells = cells
        self._warned = False

    def _clamped(self, of_ratio: float, chamber_pressure_pa: float) -> tuple[float, float]:
        of_lo, of_hi = self._x0, float(self.of_grid[-1])
        pc_lo, pc_hi = float(self.pc_grid_pa[0]), float(self.pc_grid_pa[-1])
        of_c = min(max(of_ratio, of_lo), of_hi)
        pc_c = min(max(chamber_pressure_pa, pc_lo), pc_hi)
        if (of_c != of_ratio or pc_c != chamber_pressure_pa) and not self._warned:
            self._warned = True
            warnings.warn(
                f"thermochemistry table {self.name}: the chamber reached O/F {of_ratio:.4g} at "
                f"{chamber_pressure_pa:.4g} Pa, outside the table (O/F {of_lo:g}-{of_hi:g}, "
                f"Pc {pc_lo:g}-{pc_hi:g} Pa): its gas properties are held at the table's "
                "edge there, so thrust and c* are approximate while it stays outside (warned "
                "once)", ModelWarning, stacklevel=3)
        return of_c, pc_c

    def props(self, of_ratio: float, chamber_pressure_pa: float) -> ThermoProps:
        """Properties at (O/F, Pc), clamped to the grid (ModelWarning once)."""
        of_c, pc_c = self._clamped(of_ratio, chamber_pressure_pa)
        fx = (of_c - self._x0) / self._dx
        fy = (math.log(pc_c) - self._y0) / self._dy
        i = min(int(fx), self._nx - 2)
        j = min(int(fy), self._ny - 2)
        wx = _catmull_rom_weights(fx - i)
        wy = _catmull_rom_weights(fy - j)
        w = np.array([a * b for a in wx for b in wy])   # padded index i+1 is grid node i
        return ThermoProps(*(self._cells[i, j] @ w).tolist())


class CstarGammaTable:
    """A user table of c* [m/s] and k [1] over O/F (VT paper Table 2.1), cubic spline.

    The paper interpolates with its own cubic spline (section 3.5); scipy's not-a-knot
    CubicSpline is used here. Pc does not enter. ``temperature_k`` is the RT that makes the
    ideal c* relation hold with an assumed ``molar_mass_kg_mol`` (reporting only).
    """

    def __init__(self, of_ratio: tuple[float, ...], c_star_m_s: tuple[float, ...],
                 gamma: tuple[float, ...], molar_mass_kg_mol: float = 0.023,
                 name: str = "user") -> None:
        of = np.asarray(of_ratio, float)
        require(len(of) >= 4, "of_ratio", of_ratio, "needs at least 4 points")
        require(len(c_star_m_s) == len(of), "c_star_m_s", c_star_m_s,
                "must have one value per of_ratio")
        require(len(gamma) == len(of), "gamma", gamma, "must have one value per of_ratio")
        require(bool(np.all(np.diff(of) > 0)), "of_ratio", of_ratio, "must increase strictly")
        require(bool(np.all(np.asarray(c_star_m_s) > 0)), "c_star_m_s", c_star_m_s,
                "must all be > 0")
        require(bool(np.all(np.asarray(gamma) > 1)), "gamma", gamma, "must all be > 1")
        from scipy.interpolate import CubicSpline  # only user tables pay scipy's import

        self.of_grid = of
        self._cstar = CubicSpline(of, np.asarray(c_star_m_s, float))
        self._gamma = CubicSpline(of, np.asarray(gamma, float))
        self._mw = molar_mass_kg_mol
        self.name = name
        self._warned = False

    def props(self, of_ratio: float, chamber_pressure_pa: float) -> ThermoProps:
        """c* and k at O/F (clamped to the table, ModelWarning once); Pc is ignored."""
        lo, hi = float(self.of_grid[0]), float(self.of_grid[-1])
        of_c = min(max(of_ratio, lo), hi)
        if of_c != of_ratio and not self._warned:
            self._warned = True
            warnings.warn(f"c*/k table {self.name}: the chamber reached O/F {of_ratio:.3g}, "
                          f"outside the table's {lo:g}-{hi:g}: c* and k are held at its edge "
                          "there, so thrust is approximate while it stays outside (warned "
                          "once)", ModelWarning, stacklevel=2)
        c_star = float(self._cstar(of_c))
        k = float(self._gamma(of_c))
        rt = (c_star * vandenkerckhove(k)) ** 2
        r_gas = R_UNIVERSAL_J_MOL_K / self._mw
        return ThermoProps(rt / r_gas, k, self._mw, k / (k - 1.0) * r_gas, c_star,
                           math.nan, math.nan)


def vandenkerckhove(gamma: float) -> float:
    """Gamma(k) = sqrt(k) (2/(k+1))^((k+1)/(2(k-1))), so that c* = sqrt(R T) / Gamma."""
    return math.sqrt(gamma) * (2.0 / (gamma + 1.0)) ** ((gamma + 1.0) / (2.0 * (gamma - 1.0)))


# --- building CEA tables -------------------------------------------------------------------

def cache_dir() -> Path:
    """Where built tables live: $HYBRID_SITL_CACHE/cea or ~/.cache/hybrid_sitl/cea."""
    root = os.environ.get("HYBRID_SITL_CACHE")
    base = Path(root) if root else Path.home() / ".cache" / "hybrid_sitl"
    return base / "cea"


def table_key(pair: PropellantPair, grid: GridSpec, expansion_ratio: float,
              nozzle_flow: NozzleFlow) -> str:
    """SHA-256 of every input of a table (pair, grid, area ratio, flow, cea version)."""
    import cea

    text = repr((TABLE_VERSION, pair.cache_key(), grid, float(expansion_ratio), nozzle_flow,
                 getattr(cea, "__version__", "?")))
    return hashlib.sha256(text.encode()).hexdigest()[:32]


class _CeaCase:
    """One propellant pair set up in CEA: reactant mixture, solver, weight builder."""

    def __init__(self, pair: PropellantPair) -> None:
        import cea

        self.cea = cea
        cea.set_log_level(cea.LOG_NONE)
        parts = list(pair.fuel) + list(pair.oxidiser)
        species = []
        for p in parts:
            if p.formula:
                species.append(cea.Reactant(
                    name=p.cea_name, formula=dict(p.formula),
                    molecular_weight=p.molecular_weight_g_mol, enthalpy=p.enthalpy_j_mol,
                    enthalpy_units="J/mol", temperature=p.temperature_k))
            else:
                species.append(p.cea_name)
        nf = len(pair.fuel)
        self.fuel_w = np.array([p.mass_fraction for p in pair.fuel] + [0.0] * len(pair.oxidiser))
        self.ox_w = np.array([0.0] * nf + [p.mass_fraction for p in pair.oxidiser])
        self.temps = np.array([p.temperature_k for p in parts])
        self.shift = np.array([p.enthalpy_shift_j_kg for p in parts])
        self.reac = cea.Mixture(species)
        self.prod = cea.Mixture(species, products_from_reactants=True)
        self.solver = cea.RocketSolver(self.prod, reactants=self.reac)
        self.sol = cea.RocketSolution(self.solver)

    def weights_and_enthalpy(self, of_ratio: float) -> tuple[np.ndarray, float]:
        w = self.reac.of_ratio_to_weights(self.ox_w, self.fuel_w, float(of_ratio))
        w = np.asarray(w, float) / float(np.sum(w))
        h_j_kg = float(self.reac.calc_property(self.cea.ENTHALPY, w, self.temps))
        h_j_kg += float(np.dot(w, self.shift))
        return w, h_j_kg

    def solve(self, of_ratio: float, pc_pa: float, expansion_ratio: float,
              nozzle_flow: NozzleFlow) -> np.ndarray | None:
        """The :data:`FIELDS` at one point, or None if CEA did not converge."""
        w, h = self.weights_and_enthalpy(of_ratio)
        kwargs = {"n_frz": 1} if nozzle_flow == "frozen" else {}
        for _attempt in range(2):
            s = self.sol
            self.solver.solve(s, w, pc_pa / BAR_PA, supar=[float(expansion_ratio)],
                              hc=h / self.cea.R, iac=True, **kwargs)
            if s.converged:
                break
            # A failed solve can leave a poor initial guess behind: retry from scratch.
            self.sol = self.cea.RocketSolution(self.solver)
        else:
            return None
        cp = (s.cp_fr[0] if nozzle_flow == "frozen" else s.cp_eq[0]) * 1.0e3
        c_star = float(s.c_star[-1])
        ve = float(s.Isp[-1])
        return np.array([s.T[0], s.gamma_s[0], s.MW[0] * 1.0e-3, cp, c_star, ve / c_star,
                         s.P[-1] / s.P[0]], float)


def cea_point(pair: PropellantPair, of_ratio: float, chamber_pressure_pa: float,
              expansion_ratio: float, nozzle_flow: NozzleFlow = "equilibrium") -> ThermoProps:
    """One direct CEA solve (no table); ParameterError if CEA does not converge."""
    row = _CeaCase(pair).solve(of_ratio, chamber_pressure_pa, expansion_ratio, nozzle_flow)
    if row is None:
        raise ParameterError("of_ratio", of_ratio, "CEA did not converge at this point")
    return ThermoProps(*(float(v) for v in row))


def _fill_gaps(values: np.ndarray, ok: np.ndarray, nozzle_flow: str) -> None:
    """Replace non-converged points by the nearest converged O/F of the same Pc column."""
    of_idx = np.arange(values.shape[1])
    for j in range(values.shape[2]):
        good = of_idx[ok[:, j]]
        if len(good) == 0:
            raise ParameterError("nozzle_flow", nozzle_flow,
                                 "CEA does not converge for this pair with this nozzle flow "
                                 "(e.g. frozen flow with condensed Al2O3): use equilibrium")
        for i in of_idx[~ok[:, j]]:
            values[:, i, j] = values[:, good[np.argmin(np.abs(good - i))], j]


def build_cea_table(pair: PropellantPair, expansion_ratio: float,
                    nozzle_flow: NozzleFlow = "equilibrium", grid: GridSpec | None = None,
                    *, use_cache: bool = True, directory: Path | None = None) -> CeaTable:
    """Build (or load from the disk cache) the CEA table of ``pair``.

    The cache file is ``<cache_dir>/<pair>_<key>.npz`` with ``key`` from :func:`table_key`;
    it is written atomically. Points where CEA does not converge or gives no c* (very
    fuel-rich O/F, e.g. N2O/paraffin at O/F 0.5 with condensed carbon) are filled from the
    nearest good O/F of the same Pc and warned about.
    """
    require(expansion_ratio > 1.0, "expansion_ratio", expansion_ratio, "must be > 1")
    grid = grid or GridSpec()
    of_grid, pc_grid = grid.of_grid(), grid.pc_grid_pa()
    key = table_key(pair, grid, expansion_ratio, nozzle_flow)
    path = (directory or cache_dir()) / f"{pair.name}_{key}.npz"
    name = f"{pair.name}/{nozzle_flow}/eps {expansion_ratio:g}"
    if use_cache and path.exists():
        with np.load(path) as data:
            return CeaTable(data["of_grid"], data["pc_grid_pa"], data["values"], name)
    case = _CeaCase(pair)
    values = np.zeros((len(FIELDS), len(of_grid), len(pc_grid)))
    ok = np.ones((len(of_grid), len(pc_grid)), bool)
    for i, of in enumerate(of_grid):
        for j, pc in enumerate(pc_grid):
            row = case.solve(of, pc, expansion_ratio, nozzle_flow)
            if row is None or not np.all(np.isfinite(row)):
                ok[i, j] = False
            else:
                values[:, i, j] = row
    if not ok.all():
        warnings.warn(f"CEA table {name}: {int((~ok).sum())} of {ok.size} points did not "
                      "converge and were filled from the nearest O/F (the table's fuel-rich, "
                      "low-pressure corner)", ModelNotice, stacklevel=2)
        _fill_gaps(values, ok, nozzle_flow)
    if use_cache:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp.npz")
        np.savez(tmp, of_grid=of_grid, pc_grid_pa=pc_grid, values=values)
        os.replace(tmp, path)
    return CeaTable(of_grid, pc_grid, values, name)
