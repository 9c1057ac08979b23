"""CEA thermochemistry: our ``cea`` set-up and cached tables against checked values.

Sources: REFERENCES.md "Thermochemistry" (values run with cea 3.3.4: equilibrium,
infinite-area combustor) and the VT paper's Table 2.1 (Sutton, LOX/HTPB c* and k).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from hybrid_sitl.components.motor import Motor, MotorParams
from hybrid_sitl.models import propellants, thermochem
from hybrid_sitl.models.errors import ModelWarning
from hybrid_sitl.params import build

PSIA_1000_PA = 1000.0 / 14.5037738 * 1e5
GAS_N2O_PARAFFIN = propellants.PropellantPair(
    "gas_n2o_paraffin", (propellants.Ingredient("N2O"),), (propellants.Ingredient("Paraffin"),))


def test_references_n2o_gas_paraffin():
    """REFERENCES: N2O(g)/Paraffin 30 bar O/F 7 eps 6: Tc 3318 K, k 1.154, MW 26.24,
    c* 1603.8 m/s. Ours: 3318.4 K, 1.1536, 26.238, 1603.75 m/s (tolerance 0.05 %)."""
    p = thermochem.cea_point(GAS_N2O_PARAFFIN, 7.0, 30e5, 6.0)
    assert p.temperature_k == pytest.approx(3318.0, rel=5e-4)
    assert p.gamma == pytest.approx(1.154, rel=5e-4)
    assert p.molar_mass_kg_mol == pytest.approx(26.24e-3, rel=5e-4)
    assert p.c_star_m_s == pytest.approx(1603.8, rel=5e-4)


def test_references_lox_htpb_and_gox_abs():
    """REFERENCES: LOX(90 K)/HTPB O/F 2.0, 1000 psia: Tc 3654 K, k 1.155, MW 22.92,
    c* 1800.2; GOX/ABS O/F 2.33: Tc 3848 K, k 1.138, MW 25.33, c* 1768.5. Ours: 3653.7 K,
    1.1545, 22.919, 1800.20; 3848.4 K, 1.1376, 25.334, 1768.45 (tolerance 0.05 %)."""
    lox = thermochem.cea_point(propellants.pair("lox_htpb"), 2.0, PSIA_1000_PA, 6.0)
    assert (lox.temperature_k, lox.gamma, lox.molar_mass_kg_mol * 1e3, lox.c_star_m_s) == \
        pytest.approx((3654.0, 1.155, 22.92, 1800.2), rel=5e-4)
    gox = thermochem.cea_point(propellants.pair("gox_abs"), 2.33, PSIA_1000_PA, 6.0)
    assert (gox.temperature_k, gox.gamma, gox.molar_mass_kg_mol * 1e3, gox.c_star_m_s) == \
        pytest.approx((3848.0, 1.138, 25.33, 1768.5), rel=5e-4)


VT_OF = np.round(np.arange(1.0, 3.01, 0.2), 1)
VT_CSTAR_FT_S = (4825, 5180, 5543, 5767, 5882, 5912, 5885, 5831, 5768, 5703, 5639)
VT_K = (1.308, 1.282, 1.239, 1.201, 1.171, 1.152, 1.143, 1.138, 1.135, 1.133, 1.132)


@pytest.mark.parametrize("i", range(len(VT_OF)))
def test_lox_htpb_against_sutton_table(i):
    """VT Table 2.1 (Sutton) vs our CEA at 1000 psia: c* within 1 % at every O/F (worst
    -0.72 % at O/F 1.2; 0.1 % at 2.0); k within 3 % (worst -2.8 % at O/F 1.0, 0.2 % from
    O/F 1.6 up), the table's k being a different (frozen-like) definition at low O/F."""
    of = float(VT_OF[i])
    p = thermochem.cea_point(propellants.pair("lox_htpb"), of, PSIA_1000_PA, 6.0)
    assert p.c_star_m_s == pytest.approx(VT_CSTAR_FT_S[i] * 0.3048, rel=0.01)
    assert p.gamma == pytest.approx(VT_K[i], rel=0.03 if of < 1.6 else 0.005)


@pytest.fixture(scope="module")
def default_tables(tmp_path_factory):
    root = tmp_path_factory.mktemp("cea")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelWarning)      # fuel-rich gap filling
        return {name: thermochem.build_cea_table(propellants.pair(name), 5.99,
                                                 directory=root)
                for name in propellants.PAIRS}


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(propellants.PAIRS))
def test_default_tables_against_direct_cea(default_tables, name):
    """Default grid (O/F 0.5-15 step 0.25 x Pc 0.05-100 bar, 15 levels): at 12 random
    off-grid points with O/F >= 1.5 c* within 0.3 % and k within 0.5 % of direct CEA; k of
    the aluminised pair within 1 % (condensed Al2O3 phase changes put kinks in k: 0.8 % off
    at O/F 1.57, 32 bar)."""
    table = default_tables[name]
    rng = np.random.default_rng(7)
    for _ in range(12):
        of = float(rng.uniform(1.5, 14.5))
        pc = float(np.exp(rng.uniform(np.log(0.3e5), np.log(90e5))))
        d = thermochem.cea_point(propellants.pair(name), of, pc, 5.99)
        if not math.isfinite(d.c_star_m_s):
            continue
        got = table.props(of, pc)
        assert got.c_star_m_s == pytest.approx(d.c_star_m_s, rel=3e-3), (of, pc)
        tol_k = 1e-2 if name == "n2o_al_paraffin" else 5e-3
        assert got.gamma == pytest.approx(d.gamma, rel=tol_k), (of, pc)


@pytest.mark.slow
def test_phoenix_run_stays_inside_the_default_table(default_tables):
    """A Phoenix-1A-like burn (ignition at 1 atm, 1.6 kg/s for 3 s, then a vapour-like tail
    falling to 0.05 kg/s) never leaves the default table: no clamp warning."""
    params = build(MotorParams, {
        "grain": {"length_m": 0.4, "outer_diameter_m": 0.156, "port_diameter_m": 0.05,
                  "density_kg_m3": 930.0, "regression_a": 0.155e-3, "regression_n": 0.5},
        "nozzle": {"throat_diameter_m": 0.0298, "expansion_ratio": 5.99,
                   "divergence_factor": 0.985},
        "chamber": {"free_volume_m3": 0.001, "combustion_efficiency": 0.9}})
    motor = Motor(params, table=default_tables["n2o_paraffin"])
    from hybrid_sitl import topics
    inputs: dict = {}
    with warnings.catch_warnings():
        warnings.simplefilter("error", ModelWarning)
        for k in range(1401):
            t = k * 0.005
            out = motor.step(round(t * 1e9), inputs)
            flow = 1.6 if t < 3.0 else max(1.6 * math.exp(-(t - 3.0) / 1.0), 0.05)
            inputs = {topics.FEED_STATE: [{"flow_law": 3, "prescribed_mass_flow_kg_s": flow,
                                           "valve_position": 1.0, "valve_command": 1.0}],
                      topics.IGNITER_CMD: [{"fire": True}] if k == 0 else []}
    state = out[topics.MOTOR_STATE][0]
    assert state["burning"] and state["chamber_pressure_pa"] < 3e5


def test_frozen_nozzle_flow_delivers_less():
    """Frozen (composition fixed at the chamber) vs equilibrium nozzle flow, N2O/paraffin
    O/F 7, 30 bar, eps 5.99: same chamber temperature, a higher k (frozen cp/cv), and less
    exhaust velocity (no recombination in the nozzle). Ours: k 1.155 -> 1.245, c* 1581.1 ->
    1538.8 m/s (-2.7 %), ve = CF c* 2415.6 -> 2338.2 m/s (-3.2 %); asserted: 1-6 % lower."""
    pair = propellants.pair("n2o_paraffin")
    eq = thermochem.cea_point(pair, 7.0, 30e5, 5.99, "equilibrium")
    fr = thermochem.cea_point(pair, 7.0, 30e5, 5.99, "frozen")
    assert fr.temperature_k == pytest.approx(eq.temperature_k, rel=1e-6)
    ve_eq, ve_fr = eq.cf_optimum * eq.c_star_m_s, fr.cf_optimum * fr.c_star_m_s
    assert 0.94 * ve_eq < ve_fr < 0.99 * ve_eq
    assert 0.94 * eq.c_star_m_s < fr.c_star_m_s < 0.99 * eq.c_star_m_s
    assert fr.gamma > eq.gamma + 0.05
