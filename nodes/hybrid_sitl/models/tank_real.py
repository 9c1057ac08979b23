"""Real-fluid equilibrium N2O tank (CoolProp ``NitrousOxide``) with helium as an ideal gas.

HRPC (section 4) attributes its over-long liquid phase to the ideal-gas tank; this is the
real-fluid counterpart in the same equilibrium assumptions (HRPC section 2.2 assumptions 1 and
3-7): liquid and vapour N2O saturated at the tank temperature T, helium an ideal gas sharing
the ullage (Dalton: P_T = P_sat(T) + n_He Ru T / V_ullage, the real-fluid form of eqs 4-6 and
11), tank wall in thermal equilibrium with the contents (eq. 9's m_T u_T).

The state is conserved quantities only: N2O mass m, helium mass, and the total internal
energy U = m_l u_l + m_v u_v + n_He C_V,He T + m_T u_T(T). Mass and energy balances (eqs 1
and 9): dm/dt = -mdot_N2O, dU/dt = -mdot h_out. The liquid leaves with h = u_l + P_T / rho_l
(flow work at the tank pressure, as eq. 10's P_T V_l); after the liquid is gone the ullage
mixture leaves with its own composition and enthalpy. Given (m, m_He, U) the temperature
follows from the volume constraint m_l / rho_l + m_v / rho_v = V_T and U(T) = U:

- two-phase (U below its value at the dew point, where all N2O is saturated vapour):
  saturation table (``n2o_properties.SaturationTable``);
- superheated vapour (liquid gone): CoolProp (T, rho) states (tabulated once and cached,
  ``n2o_vapour``), Newton on T.

The liquid-vapour transition is therefore a property of the state, not an event. N2O is a
wet fluid: the vapour expanding after the liquid is gone re-condenses a little at the dew
point. Those grams are mist in the ullage, not a liquid column over the outlet: once the
liquid has run out (``RealTankState.liquid_depleted``, set by the feed at the end of the
substep where it does), :func:`properties` reports the vapour phase with the mist as
``liquid_mass_kg``, and the outlet draws the ullage mixture (N2O at the tank's mean density,
mist included, plus helium). Drawing the mist as liquid spiked the flow fourfold for single
steps every 0.1 s of the SSRP vapour phase.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.n2o_properties import (
    H_L,
    H_V,
    HELIUM_CP_J_MOL_K,
    HELIUM_CV_J_MOL_K,
    HELIUM_MOLAR_MASS_KG_MOL,
    N2O_MOLAR_MASS_KG_MOL,
    RHO_L,
    RHO_V,
    RU_J_MOL_K,
    U_L,
    U_V,
    P,
    aluminium_cp_j_kg_k,
    aluminium_energy_j_kg,
    perry_vapour_cp_j_mol_k,
    saturation_table,
)
from hybrid_sitl.models.n2o_vapour import vapour_state, vapour_table
from hybrid_sitl.models.roots import bracketed_root
from hybrid_sitl.models.tank_common import Phase, TankOutflow, TankParams, TankProperties

__all__ = ["RealTankRate", "RealTankState", "derivative", "fill_temperature_k",
           "initial_state", "properties", "with_hint"]

MW = N2O_MOLAR_MASS_KG_MOL
MW_HE = HELIUM_MOLAR_MASS_KG_MOL
CV_HE = HELIUM_CV_J_MOL_K / MW_HE   # J/(kg K)
CP_HE = HELIUM_CP_J_MOL_K / MW_HE


@dataclass(frozen=True, slots=True)
class RealTankRate:
    """Time derivative of :class:`RealTankState`."""

    n2o_kg_s: float
    helium_kg_s: float
    energy_w: float
    n2o_out_kg_s: float
    helium_out_kg_s: float


@dataclass(frozen=True, slots=True)
class RealTankState:
    """Conserved contents of the tank; ``temperature_hint_k`` only seeds the T solve;
    ``liquid_depleted``: the liquid has run out (any liquid since is re-condensed mist)."""

    n2o_kg: float
    helium_kg: float
    energy_j: float
    n2o_out_kg: float = 0.0
    helium_out_kg: float = 0.0
    temperature_hint_k: float = 293.15
    liquid_depleted: bool = False

    def advanced(self, r: RealTankRate, dt_s: float) -> RealTankState:
        """``self + dt_s * r``."""
        return RealTankState(self.n2o_kg + dt_s * r.n2o_kg_s,
                             self.helium_kg + dt_s * r.helium_kg_s,
                             self.energy_j + dt_s * r.energy_w,
                             self.n2o_out_kg + dt_s * r.n2o_out_kg_s,
                             self.helium_out_kg + dt_s * r.helium_out_kg_s,
                             self.temperature_hint_k, self.liquid_depleted)

    def projected(self) -> RealTankState:
        """Identity."""
        return self


def warm_up() -> None:
    """Load the property tables now (at start-up; from the disk cache, or built with
    CoolProp the first time), not at the first vapour-phase step of a run, where the seconds
    a build takes would stall a lockstep graph."""
    saturation_table()
    vapour_table()


_TWO_PHASE_COLS = (P, RHO_L, RHO_V, U_L, U_V)
_RL, _RV = 1, 2   # positions in a _two_phase row


def _two_phase(m: float, m_he: float, t: float,
               p: TankParams) -> tuple[float, float, list[float]]:
    """(vapour mass, energy) of a saturated split at T; (P, rho_l, rho_v, u_l, u_v) as well."""
    row = saturation_table().values(t, _TWO_PHASE_COLS)
    _, rl, rv, ul, uv = row
    m_v = (p.volume_m3 - m / rl) / (1.0 / rv - 1.0 / rl)
    m_l = m - m_v
    u = m_l * ul + m_v * uv + m_he * CV_HE * t + p.wall_mass_kg * aluminium_energy_j_kg(t)
    return m_v, u, row


def _superheated(m: float, m_he: float, t: float,
                 p: TankParams) -> tuple[float, float, float, float]:
    """(energy, dU/dT, N2O pressure, N2O h) of superheated vapour at T (``n2o_vapour``)."""
    u_n2o, du_n2o, p_n2o, h_n2o = vapour_state(t, m / p.volume_m3)
    u = m * u_n2o + m_he * CV_HE * t + p.wall_mass_kg * aluminium_energy_j_kg(t)
    du = m * du_n2o + m_he * CV_HE + p.wall_mass_kg * aluminium_cp_j_kg_k(t)
    return u, du, p_n2o, h_n2o


def _check_fill(p: TankParams, t: float) -> None:
    rl = saturation_table().row(t)[RHO_L]
    v_liq = p.n2o_mass_kg / rl
    if v_liq >= p.volume_m3:
        raise ParameterError(
            "n2o_mass_kg", p.n2o_mass_kg,
            f"overfilled: {p.n2o_mass_kg:g} kg of liquid N2O at {t:.2f} K needs {v_liq:.4g} m3,"
            f" more than the tank's {p.volume_m3:g} m3 (at most {p.volume_m3 * rl:.4g} kg)")


def _fill_pressure(p: TankParams, t: float) -> float:
    m_v, _, row = _two_phase(p.n2o_mass_kg, p.helium_mass_kg, t, p)
    v_ull = m_v / row[_RV] if m_v > 0 else p.volume_m3 - p.n2o_mass_kg / row[_RL]
    n_he = p.helium_mass_kg / MW_HE
    return float(saturation_table().row(t)[0]) + n_he * RU_J_MOL_K * t / v_ull


def fill_temperature_k(p: TankParams, pressure_pa: float) -> float:
    """The fill temperature at which the load reaches ``pressure_pa``.

    P_T(T) = P_sat(T) + m_He Ru T / (MW_He V_ullage(T)), V_ullage from the saturated split
    of the N2O load (liquid and vapour densities at T). Monotonic in T; bracketed root
    finding (models/roots.py).
    """
    tab = saturation_table()
    lo = 190.0
    hi = tab.t_max_k - 0.05
    # Above the temperature where the liquid fills the tank the load is overfilled.
    t_full = bracketed_root(lambda t: p.n2o_mass_kg / tab.row(t)[RHO_L] - 0.999 * p.volume_m3,
                            lo, hi) \
        if p.n2o_mass_kg / tab.row(hi)[RHO_L] > 0.999 * p.volume_m3 else hi

    def f(t: float) -> float:
        return _fill_pressure(p, t) - pressure_pa

    if not f(lo) < 0.0 < f(t_full):
        raise ParameterError("fill_pressure_pa", pressure_pa,
                             f"must be between {_fill_pressure(p, lo):.4g} and "
                             f"{_fill_pressure(p, t_full):.4g} Pa for this load (real model)")
    t = bracketed_root(f, lo, t_full, xtol=1e-9)
    _check_fill(p, t)
    return t


def initial_state(p: TankParams) -> RealTankState:
    """The equilibrium fill at ``p.temperature_k`` (overfill raises ParameterError)."""
    t = p.temperature_k
    _check_fill(p, t)
    m_v, u, _ = _two_phase(p.n2o_mass_kg, p.helium_mass_kg, t, p)
    vapour_only = m_v > p.n2o_mass_kg   # too little N2O for any liquid at this temperature
    if vapour_only:
        u = _superheated(p.n2o_mass_kg, p.helium_mass_kg, t, p)[0]
    return RealTankState(p.n2o_mass_kg, p.helium_mass_kg, u, temperature_hint_k=t,
                         liquid_depleted=vapour_only)


def _solve_two_phase(m: float, m_he: float, u: float, p: TankParams, t_hi: float,
                     hint: float) -> tuple[float, tuple[float, float, list[float]] | None]:
    """T of a two-phase state, and the :func:`_two_phase` split at that T when the secant
    ended on it (None otherwise)."""
    tab = saturation_table()
    last: list[tuple[float, tuple[float, float, list[float]]]] = []

    def f(t: float) -> float:
        split = _two_phase(m, m_he, t, p)
        last[:] = [(t, split)]
        return split[1] - u

    # Secant from the hint (the table is piecewise linear: exact within a cell).
    t0 = min(max(hint, tab.t_min_k), t_hi)
    t1 = min(t0 + 0.01, t_hi) if t0 < t_hi else t0 - 0.01
    f0, f1 = f(t0), f(t1)
    for _ in range(8):
        if f1 == f0:
            break
        t2 = t1 - f1 * (t1 - t0) / (f1 - f0)
        if not tab.t_min_k <= t2 <= t_hi:
            break
        t0, f0, t1 = t1, f1, t2
        f1 = f(t1)
        if abs(t1 - t0) < 1e-9:
            return t1, last[0][1]
    lo = tab.t_min_k
    if f(lo) > 0.0:
        return lo, None
    if f(t_hi) < 0.0:
        return t_hi, None
    return bracketed_root(f, lo, t_hi, xtol=1e-10), None


def _solve(s: RealTankState, p: TankParams
           ) -> tuple[float, bool, tuple[float, float, list[float]] | None]:
    """(T, two-phase?, the two-phase split at T if the solve has it) of a state."""
    tab = saturation_table()
    m, m_he, u = max(s.n2o_kg, 1e-12), max(s.helium_kg, 0.0), s.energy_j
    rho_avg = m / p.volume_m3
    t_dew = tab.temperature_at_vapour_density(rho_avg)
    if u <= _two_phase(m, m_he, t_dew, p)[1]:
        t, split = _solve_two_phase(m, m_he, u, p, t_dew, s.temperature_hint_k)
        return t, True, split
    t = max(s.temperature_hint_k, t_dew)
    for _ in range(30):
        uu, du, *_ = _superheated(m, m_he, t, p)
        step = (uu - u) / du
        t -= step
        if abs(step) < 1e-9:
            break
    return t, False, None


_ENTHALPY_COLS = (H_L, H_V)


class _Split:
    """The phase split of a solved state: what both :func:`properties` and the lighter
    :func:`_outflow` (the RK stages of a coupled draw) need."""

    __slots__ = ("t", "two_phase", "m", "m_he", "m_l", "m_v", "v_l", "v_g", "p_sat", "rho_l",
                 "u_l", "p_n2o", "h_vapour", "p_he", "liquid_out")

    def __init__(self, s: RealTankState, p: TankParams) -> None:
        t, two_phase, split = _solve(s, p)
        m, m_he = max(s.n2o_kg, 0.0), max(s.helium_kg, 0.0)
        if two_phase:
            m_v, _, row = split if split is not None else _two_phase(m, m_he, t, p)
            p_sat, rho_l, u_l = row[0], row[1], row[3]
            m_v = min(max(m_v, 0.0), m)
            m_l = m - m_v
            v_l = m_l / rho_l
            v_g = p.volume_m3 - v_l
            p_n2o, h_vapour = p_sat, 0.0
        else:
            p_sat, rho_l, u_l = saturation_table().values(t, _PROPS_COLS)
            m_v, m_l, v_l, v_g = m, 0.0, 0.0, p.volume_m3
            _, _, p_n2o, h_vapour = _superheated(m, m_he, t, p)
        self.t, self.two_phase, self.m, self.m_he = t, two_phase, m, m_he
        self.m_l, self.m_v, self.v_l, self.v_g = m_l, m_v, v_l, v_g
        self.p_sat, self.rho_l, self.u_l = p_sat, rho_l, u_l
        self.p_n2o, self.h_vapour = p_n2o, h_vapour
        self.p_he = m_he / MW_HE * RU_J_MOL_K * t / v_g
        self.liquid_out = m_l > 0.0 and not s.liquid_depleted

    def outflow_enthalpy(self) -> float:
        """h of the N2O leaving: the liquid with h_l + (P_T - P_sat) / rho_l = u_l + P_T /
        rho_l; after the liquid has run out the mist and vapour as the equilibrium mixture;
        superheated vapour its own."""
        if self.liquid_out:
            return self.u_l + (self.p_n2o + self.p_he) / self.rho_l
        if self.two_phase:
            h_l, h_v = saturation_table().values(self.t, _ENTHALPY_COLS)
            return (self.m_l * h_l + self.m_v * h_v) / self.m if self.m > 0.0 else 0.0
        return self.h_vapour


_PROPS_COLS = (P, RHO_L, U_L)


def properties(s: RealTankState, p: TankParams) -> TankProperties:
    """Temperature, pressure, split and the rest of the reported state."""
    x = _Split(s, p)
    t, m, m_he, m_v = x.t, x.m, x.m_he, x.m_v
    # Orifice exponent of the ullage gas: ideal-gas heat capacities (Perry), mass-weighted.
    cp_v = perry_vapour_cp_j_mol_k(t) / MW
    cv_v = cp_v - RU_J_MOL_K / MW
    cp_gas = m_v * cp_v + m_he * CP_HE
    cv_gas = m_v * cv_v + m_he * CV_HE
    gamma = cp_gas / cv_gas if cv_gas > 0.0 else 1.3
    w = m / (m + m_he) if not x.liquid_out and m + m_he > 0.0 else 1.0
    return TankProperties(
        pressure_pa=x.p_n2o + x.p_he, temperature_k=t,
        phase=Phase.LIQUID if x.liquid_out else Phase.VAPOUR,
        liquid_mass_kg=x.m_l, vapour_mass_kg=m_v, helium_mass_kg=m_he,
        liquid_density_kg_m3=x.rho_l, gas_density_kg_m3=(m_v + m_he) / x.v_g,
        gas_gamma=gamma,
        vapour_pressure_pa=x.p_sat, helium_partial_pressure_pa=x.p_he,
        liquid_volume_m3=x.v_l,
        n2o_expelled_kg=s.n2o_out_kg, helium_expelled_kg=s.helium_out_kg,
        outlet_n2o_mass_fraction=w, n2o_outflow_enthalpy_j_kg=x.outflow_enthalpy())


def derivative(t_s: float, s: RealTankState, inputs: TankOutflow, p: TankParams,
               props: TankProperties | None = None) -> RealTankRate:
    """Rates for the N2O and helium outflows of ``inputs`` (eqs 1 and 9, real fluid).

    The N2O leaves with ``n2o_outflow_enthalpy_j_kg`` (:class:`TankProperties`), helium with
    cp T. ``props`` (the :func:`properties` of ``s``) may be passed to skip the temperature
    solve; without it only the solve and the split are done, not the whole report.
    """
    n2o, he = inputs.n2o_kg_s, inputs.helium_kg_s
    if n2o == 0.0 and he == 0.0:
        return RealTankRate(0.0, 0.0, 0.0, 0.0, 0.0)
    if props is not None:
        h, t = props.n2o_outflow_enthalpy_j_kg, props.temperature_k
    else:
        x = _Split(s, p)
        h, t = x.outflow_enthalpy(), x.t
    return RealTankRate(-n2o, -he, -(n2o * h + he * CP_HE * t), n2o, he)


def with_hint(s: RealTankState, t_k: float, liquid_left: bool = True) -> RealTankState:
    """The same state with a new temperature seed (after a step), marked
    ``liquid_depleted`` once a step ends with no liquid left (``liquid_left`` False)."""
    depleted = s.liquid_depleted or not liquid_left
    if not math.isfinite(t_k):
        t_k = s.temperature_hint_k
        if depleted == s.liquid_depleted:
            return s
    return RealTankState(s.n2o_kg, s.helium_kg, s.energy_j, s.n2o_out_kg, s.helium_out_kg, t_k,
                         depleted)
