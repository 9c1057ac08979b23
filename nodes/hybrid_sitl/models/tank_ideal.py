"""HRPC's ideal-gas equilibrium N2O tank with helium supercharge (HRPC eqs 1-11, after Fernandez).

Liquid phase, state (n_l, n_v, T) with the helium moles n_He fixed (helium does not leave
while liquid covers the outlet):

- eq. 1/3, mass: dn_l/dt + dn_v/dt = -ndot_d, ndot_d = mdot_out / MW;
- eqs 4-8, Raoult + ideal gas + volume: P*(T) (V_T - n_l V_l(T)) = n_v Ru T, differentiated:
  -V_l P* dn_l/dt + [(V_T - n_l V_l) dP*/dT - n_l P* dV_l/dT] dT/dt = Ru (n_v dT/dt + T dn_v/dt);
- eqs 9-10, energy of tank wall + liquid + gas with the liquid leaving at H_l:
  (m_T c_P,T + n_l C_P,l + n_v C_V,v + n_He C_V,He) dT/dt
      = dn_v/dt (Ru T - dH_v) + dn_l/dt (P_T V_l);
- eq. 11, pressure: P_T = (n_v + n_He) Ru T / (V_T - n_l V_l).

Eqs 1, 8 and 10 are linear in the three rates and solved by Cramer's rule.

Vapour phase (after the liquid is gone; HRPC stops at the phase change, this is our
extension in the same assumptions): the ullage mixture of ideal gases leaves with its own
composition; (m_T c_P,T + n_v C_V,v + n_He C_V,He) dT/dt = -ndot Ru T (adiabatic, eq. 9 with
the outflow enthalpy of the mixture), P_T = (n_v + n_He) Ru T / V_T. Condensation of the
expanding vapour is not modelled (the ideal-gas vapour is allowed to supersaturate).

All property closures are the Perry correlations of ``n2o_properties`` (HRPC section 2.2).
"""

from __future__ import annotations

from dataclasses import dataclass

from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.n2o_properties import (
    HELIUM_CP_J_MOL_K,
    HELIUM_CV_J_MOL_K,
    HELIUM_MOLAR_MASS_KG_MOL,
    N2O_MOLAR_MASS_KG_MOL,
    RU_J_MOL_K,
    aluminium_cp_j_kg_k,
    perry_dhvap_j_mol,
    perry_dpvap_dt_pa_k,
    perry_liquid_cp_j_mol_k,
    perry_liquid_molar_volume_m3_mol,
    perry_liquid_molar_volume_slope_m3_mol_k,
    perry_vapour_cp_j_mol_k,
    perry_vapour_cv_j_mol_k,
    perry_vapour_pressure_pa,
)
from hybrid_sitl.models.roots import bracketed_root
from hybrid_sitl.models.tank_common import Phase, TankOutflow, TankParams, TankProperties

__all__ = ["IdealTankRate", "IdealTankState", "derivative", "fill_temperature_k",
           "initial_state", "properties", "split_load"]

MW = N2O_MOLAR_MASS_KG_MOL
MW_HE = HELIUM_MOLAR_MASS_KG_MOL


@dataclass(frozen=True, slots=True)
class IdealTankRate:
    """Time derivative of :class:`IdealTankState`."""

    liquid_mol_s: float
    vapour_mol_s: float
    helium_mol_s: float
    temperature_k_s: float
    n2o_out_mol_s: float
    helium_out_mol_s: float


@dataclass(frozen=True, slots=True)
class IdealTankState:
    """Moles of liquid and vapour N2O and helium, tank temperature, cumulative outflow."""

    liquid_mol: float
    vapour_mol: float
    helium_mol: float
    temperature_k: float
    n2o_out_mol: float = 0.0
    helium_out_mol: float = 0.0
    liquid: bool = True            # liquid phase (eqs 1-11) or vapour phase

    def advanced(self, r: IdealTankRate, dt_s: float) -> IdealTankState:
        """``self + dt_s * r``."""
        return IdealTankState(self.liquid_mol + dt_s * r.liquid_mol_s,
                              self.vapour_mol + dt_s * r.vapour_mol_s,
                              self.helium_mol + dt_s * r.helium_mol_s,
                              self.temperature_k + dt_s * r.temperature_k_s,
                              self.n2o_out_mol + dt_s * r.n2o_out_mol_s,
                              self.helium_out_mol + dt_s * r.helium_out_mol_s, self.liquid)

    def projected(self) -> IdealTankState:
        """Identity (the phase switch is handled by the feed integrator)."""
        return self

    def without_liquid(self) -> IdealTankState:
        """Switch to the vapour phase, moving any residual liquid moles into the vapour."""
        return IdealTankState(0.0, self.vapour_mol + self.liquid_mol, self.helium_mol,
                              self.temperature_k, self.n2o_out_mol, self.helium_out_mol, False)


def split_load(n2o_mass_kg: float, volume_m3: float, t_k: float) -> tuple[float, float]:
    """Liquid and vapour moles of an N2O load at equilibrium (eqs 6-7 solved for n_l)."""
    n_tot = n2o_mass_kg / MW
    pv = perry_vapour_pressure_pa(t_k)
    vl = perry_liquid_molar_volume_m3_mol(t_k)
    rt = RU_J_MOL_K * t_k
    n_l = (n_tot - pv * volume_m3 / rt) / (1.0 - pv * vl / rt)
    n_l = max(n_l, 0.0)
    return n_l, n_tot - n_l


def _check_fill(p: TankParams, t_k: float) -> None:
    vl = perry_liquid_molar_volume_m3_mol(t_k)
    liquid_if_all = p.n2o_mass_kg / MW * vl
    if liquid_if_all >= p.volume_m3:
        raise ParameterError(
            "n2o_mass_kg", p.n2o_mass_kg,
            f"overfilled: {p.n2o_mass_kg:g} kg of liquid N2O at {t_k:.2f} K needs "
            f"{liquid_if_all:.4g} m3, more than the tank's {p.volume_m3:g} m3 (at most "
            f"{p.volume_m3 / vl * MW:.4g} kg)")


def initial_state(p: TankParams) -> IdealTankState:
    """The equilibrium fill at ``p.temperature_k`` (overfill raises ParameterError)."""
    _check_fill(p, p.temperature_k)
    n_l, n_v = split_load(p.n2o_mass_kg, p.volume_m3, p.temperature_k)
    return IdealTankState(n_l, n_v, p.helium_mass_kg / MW_HE, p.temperature_k,
                          liquid=n_l > 0.0)


def _pressure_at_fill(p: TankParams, t_k: float) -> float:
    n_l, n_v = split_load(p.n2o_mass_kg, p.volume_m3, t_k)
    v_g = p.volume_m3 - n_l * perry_liquid_molar_volume_m3_mol(t_k)
    return (n_v + p.helium_mass_kg / MW_HE) * RU_J_MOL_K * t_k / v_g


def fill_temperature_k(p: TankParams, pressure_pa: float) -> float:
    """The fill temperature at which the load reaches ``pressure_pa`` (eq. 11 at t = 0).

    With helium, P_T = P*(T) + n_He Ru T / V_g (eqs 4-6 and 11): the N2O vapour pressure plus
    the helium partial pressure in the ullage. Monotonic in T, solved by bracketed root
    finding (models/roots.py).
    """
    lo, hi = 190.0, 309.0

    def f(t: float) -> float:
        return _pressure_at_fill(p, t) - pressure_pa

    if not f(lo) < 0.0 < f(hi):
        raise ParameterError("fill_pressure_pa", pressure_pa,
                             f"must be between {_pressure_at_fill(p, lo):.4g} and "
                             f"{_pressure_at_fill(p, hi):.4g} Pa for this load (ideal model)")
    t = bracketed_root(f, lo, hi, xtol=1e-9)
    _check_fill(p, t)
    return t


def _wall_heat_capacity_j_k(p: TankParams, t_k: float) -> float:
    return p.wall_mass_kg * aluminium_cp_j_kg_k(t_k)


def properties(s: IdealTankState, p: TankParams) -> TankProperties:
    """Pressure (eq. 11) and the rest of the reported state."""
    t = s.temperature_k
    vl = perry_liquid_molar_volume_m3_mol(t)
    n_l = max(s.liquid_mol, 0.0) if s.liquid else 0.0
    v_g = p.volume_m3 - n_l * vl
    n_g = max(s.vapour_mol, 0.0) + max(s.helium_mol, 0.0)
    pressure = n_g * RU_J_MOL_K * t / v_g
    m_v = max(s.vapour_mol, 0.0) * MW
    m_he = max(s.helium_mol, 0.0) * MW_HE
    cp = (max(s.vapour_mol, 0.0) * perry_vapour_cp_j_mol_k(t)
          + max(s.helium_mol, 0.0) * HELIUM_CP_J_MOL_K)
    gamma = cp / (cp - n_g * RU_J_MOL_K) if n_g > 0.0 else 1.4
    w = m_v / (m_v + m_he) if not s.liquid and m_v + m_he > 0.0 else 1.0
    return TankProperties(
        pressure_pa=pressure, temperature_k=t,
        phase=Phase.LIQUID if s.liquid else Phase.VAPOUR,
        liquid_mass_kg=n_l * MW, vapour_mass_kg=m_v, helium_mass_kg=m_he,
        liquid_density_kg_m3=MW / vl, gas_density_kg_m3=(m_v + m_he) / v_g, gas_gamma=gamma,
        vapour_pressure_pa=perry_vapour_pressure_pa(t),
        helium_partial_pressure_pa=max(s.helium_mol, 0.0) * RU_J_MOL_K * t / v_g,
        liquid_volume_m3=n_l * vl,
        n2o_expelled_kg=s.n2o_out_mol * MW, helium_expelled_kg=s.helium_out_mol * MW_HE,
        outlet_n2o_mass_fraction=w)


def derivative(t_s: float, s: IdealTankState, inputs: TankOutflow,
               p: TankParams) -> IdealTankRate:
    """Rates of the tank state for the N2O and helium outflows of ``inputs`` (eqs 1, 8, 10).

    With liquid over the outlet only N2O leaves; helium drawn anyway (none is, in our runs)
    leaves the ullage adiabatically, -ndot_He Ru T on eq. 10's right-hand side.
    """
    t = s.temperature_k
    ru = RU_J_MOL_K
    c_wall = _wall_heat_capacity_j_k(p, t)
    nhe_dot = inputs.helium_kg_s / MW_HE
    if s.liquid:
        ndot = inputs.n2o_kg_s / MW
        pv = perry_vapour_pressure_pa(t)
        vl = perry_liquid_molar_volume_m3_mol(t)
        v_g = p.volume_m3 - s.liquid_mol * vl
        p_t = (s.vapour_mol + s.helium_mol) * ru * t / v_g
        # Rows: [dn_l, dn_v, dT] coefficients and right-hand side.
        a11, a12, a13, b1 = 1.0, 1.0, 0.0, -ndot                              # eq. 1
        a21 = -vl * pv                                                         # eq. 8
        a22 = -ru * t
        a23 = (v_g * perry_dpvap_dt_pa_k(t)
               - s.liquid_mol * pv * perry_liquid_molar_volume_slope_m3_mol_k(t)
               - ru * s.vapour_mol)
        b2 = 0.0
        a31 = -p_t * vl                                                        # eq. 10
        a32 = -(ru * t - perry_dhvap_j_mol(t))
        a33 = (c_wall + s.liquid_mol * perry_liquid_cp_j_mol_k(t)
               + s.vapour_mol * perry_vapour_cv_j_mol_k(t) + s.helium_mol * HELIUM_CV_J_MOL_K)
        b3 = -ru * t * nhe_dot
        det = (a11 * (a22 * a33 - a23 * a32) - a12 * (a21 * a33 - a23 * a31)
               + a13 * (a21 * a32 - a22 * a31))
        dnl = (b1 * (a22 * a33 - a23 * a32) - a12 * (b2 * a33 - a23 * b3)
               + a13 * (b2 * a32 - a22 * b3)) / det
        dnv = (a11 * (b2 * a33 - a23 * b3) - b1 * (a21 * a33 - a23 * a31)
               + a13 * (a21 * b3 - b2 * a31)) / det
        dt = (a11 * (a22 * b3 - b2 * a32) - a12 * (a21 * b3 - b2 * a31)
              + b1 * (a21 * a32 - a22 * a31)) / det
        return IdealTankRate(dnl, dnv, -nhe_dot, dt, ndot, nhe_dot)
    n_v = max(s.vapour_mol, 0.0)
    n_he = max(s.helium_mol, 0.0)
    if n_v + n_he <= 0.0:
        return IdealTankRate(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    nv_dot = inputs.n2o_kg_s / MW
    c = c_wall + n_v * perry_vapour_cv_j_mol_k(t) + n_he * HELIUM_CV_J_MOL_K
    dt = -(nv_dot + nhe_dot) * ru * t / c       # the mixture leaves adiabatically
    return IdealTankRate(0.0, -nv_dot, -nhe_dot, dt, nv_dot, nhe_dot)

