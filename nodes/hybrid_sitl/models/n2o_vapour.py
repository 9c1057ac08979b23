"""Superheated N2O vapour for the real-fluid tank: CoolProp ``NitrousOxide`` tabulated once.

After the liquid has run out the real tank (``tank_real``) needs the vapour's specific
internal energy u(T, rho), its T-derivative at constant density, the pressure p(T, rho) and
the enthalpy h = u + p / rho. CoolProp (Lemmon & Span EOS) gives them at (rho, T), but its
import alone costs a run 2.5-9 s, so :class:`VapourTable` tabulates them once on a uniform
grid, T 182.4-330 K every 0.5 K by rho 0-420 kg/m^3 every 1 kg/m^3, cached on disk as the
saturation table is (``n2o_properties.disk_cached``), and interpolates bilinearly in u and in
the compressibility z = p / (rho T) (which removes the ideal-gas part of p's curvature).
Grid points under the dew line hold the EOS's metastable-vapour continuation (CoolProp with
the phase imposed), so the cells along the dew line interpolate a smooth function. Against
CoolProp at 3000 random superheated states within 40 K of the dew line: u within 1.2e-5,
p within 1.7e-5 relative (tests/unit/feed/test_n2o_properties.py checks 5e-5).

Outside the grid :func:`vapour_state` asks CoolProp itself.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from hybrid_sitl.models.n2o_properties import disk_cached

__all__ = ["VapourTable", "coolprop_state", "vapour_state", "vapour_table"]

T_MIN_K = 182.4
T_MAX_K = 330.0
DT_K = 0.5
RHO_MAX_KG_M3 = 420.0
DRHO_KG_M3 = 1.0
_TABLE_VERSION = "v1"


@lru_cache(maxsize=1)
def coolprop_state() -> tuple[Any, Any]:
    """(CoolProp module, a HEOS NitrousOxide AbstractState), imported on first use."""
    import CoolProp.CoolProp as CP  # slow (seconds): only when a table is built or missed

    return CP, CP.AbstractState("HEOS", "NitrousOxide")


def _coolprop(t_k: float, rho_kg_m3: float) -> tuple[float, float, float]:
    """(u [J/kg], du/dT at constant rho = cv [J/(kg K)], p / rho [J/kg]) from CoolProp."""
    cp_mod, st = coolprop_state()
    st.update(cp_mod.DmassT_INPUTS, rho_kg_m3, t_k)
    return st.umass(), st.cvmass(), st.p() / rho_kg_m3


class VapourTable:
    """u and z = p / (rho T) on a uniform (T, rho) grid, bilinear interpolation."""

    def __init__(self, u: np.ndarray, z: np.ndarray) -> None:
        self.u_rows = np.asarray(u, float).tolist()     # Python floats: fast scalar look-ups
        self.z_rows = np.asarray(z, float).tolist()
        self.n_t = len(self.u_rows)
        self.n_rho = len(self.u_rows[0])
        self.t_max_k = T_MIN_K + (self.n_t - 1) * DT_K
        self.rho_max_kg_m3 = (self.n_rho - 1) * DRHO_KG_M3

    @classmethod
    def from_coolprop(cls) -> VapourTable:
        """Tabulate CoolProp (vapour phase imposed: metastable states under the dew line)."""
        cp_mod, st = coolprop_state()
        t = T_MIN_K + DT_K * np.arange(round((T_MAX_K - T_MIN_K) / DT_K) + 1)
        rho = DRHO_KG_M3 * np.arange(round(RHO_MAX_KG_M3 / DRHO_KG_M3) + 1)
        u = np.empty((len(t), len(rho)))
        z = np.empty_like(u)
        st.specify_phase(cp_mod.iphase_gas)
        try:
            for i, ti in enumerate(t):
                for j, rj in enumerate(rho):
                    r = max(float(rj), 1e-6)
                    st.update(cp_mod.DmassT_INPUTS, r, float(ti))
                    u[i, j] = st.umass()
                    z[i, j] = st.p() / (r * ti)
        finally:
            st.unspecify_phase()
        return cls(u, z)

    def contains(self, t_k: float, rho_kg_m3: float) -> bool:
        """True inside the grid."""
        return T_MIN_K <= t_k <= self.t_max_k and 0.0 <= rho_kg_m3 <= self.rho_max_kg_m3

    def state(self, t_k: float, rho_kg_m3: float) -> tuple[float, float, float]:
        """(u [J/kg], du/dT at constant rho [J/(kg K)], p / rho [J/kg]) inside the grid;
        du/dT is the interpolant's own slope, so Newton on T converges on it exactly."""
        x = (t_k - T_MIN_K) / DT_K
        i = min(int(x), self.n_t - 2)
        fx = x - i
        y = rho_kg_m3 / DRHO_KG_M3
        j = min(int(y), self.n_rho - 2)
        fy = y - j
        u0, u1 = self.u_rows[i], self.u_rows[i + 1]
        ua = u0[j] + fy * (u0[j + 1] - u0[j])
        ub = u1[j] + fy * (u1[j + 1] - u1[j])
        z0, z1 = self.z_rows[i], self.z_rows[i + 1]
        za = z0[j] + fy * (z0[j + 1] - z0[j])
        zb = z1[j] + fy * (z1[j + 1] - z1[j])
        return ua + fx * (ub - ua), (ub - ua) / DT_K, (za + fx * (zb - za)) * t_k


@lru_cache(maxsize=1)
def vapour_table() -> VapourTable:
    """The process-wide table: from the disk cache, else built from CoolProp (a second or
    two after CoolProp's import) and saved."""
    def build() -> dict[str, np.ndarray]:
        tab = VapourTable.from_coolprop()
        return {"u": np.asarray(tab.u_rows), "z": np.asarray(tab.z_rows)}

    data = disk_cached(f"n2o_vapour_{_TABLE_VERSION}.npz", build)
    return VapourTable(data["u"], data["z"])


def vapour_state(t_k: float, rho_kg_m3: float) -> tuple[float, float, float, float]:
    """(u [J/kg], du/dT [J/(kg K)], p [Pa], h [J/kg]) of N2O vapour at (T, rho): the table,
    or CoolProp outside it."""
    tab = vapour_table()
    if tab.contains(t_k, rho_kg_m3):
        u, du, pv = tab.state(t_k, rho_kg_m3)
    else:
        u, du, pv = _coolprop(t_k, max(rho_kg_m3, 1e-9))
    return u, du, pv * rho_kg_m3, u + pv
