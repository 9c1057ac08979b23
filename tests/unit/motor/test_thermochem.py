"""CEA tables: interpolation against direct CEA calls, disk cache, clamping; user c*/k table."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from hybrid_sitl.models import propellants, thermochem
from hybrid_sitl.models.errors import ModelWarning, ParameterError

from .conftest import SMALL_GRID


@pytest.mark.parametrize("of, pc, tol", [
    (5.3, 27e5, 5e-3), (7.1, 36.8e5, 5e-3), (9.7, 4.4e5, 5e-3), (4.3, 61e5, 5e-3),
    (3.3, 61e5, 5e-2)])
def test_table_matches_direct_cea_off_grid(n2o_table, of, pc, tol):
    """Off-node points of the coarse test grid (O/F step 0.5) against a direct CEA solve:
    c* within 0.5 %, Tc, k, CF within ``tol`` (0.5 %), pe/pc within 2 tol. Between O/F 3.0
    and 3.5 at 61 bar solid carbon appears (a kink in the properties): at 3.3 Tc is +1.0 %,
    k -1.0 %, cp +4 % off, so that point only gets 5 %; c* is still within 0.44 %."""
    direct = thermochem.cea_point(propellants.pair("n2o_paraffin"), of, pc, 5.99)
    got = n2o_table.props(of, pc)
    assert got.c_star_m_s == pytest.approx(direct.c_star_m_s, rel=5e-3)
    assert got.temperature_k == pytest.approx(direct.temperature_k, rel=tol)
    assert got.gamma == pytest.approx(direct.gamma, rel=tol)
    assert got.cf_optimum == pytest.approx(direct.cf_optimum, rel=tol)
    assert got.exit_pressure_ratio == pytest.approx(direct.exit_pressure_ratio, rel=2 * tol)


def test_table_reproduces_its_nodes(n2o_table):
    i, j = 8, 3
    of, pc = n2o_table.of_grid[i], n2o_table.pc_grid_pa[j]
    got = n2o_table.props(of, pc)
    assert got.c_star_m_s == pytest.approx(n2o_table.values[4, i, j], rel=1e-12)


def test_cache_is_keyed_by_inputs(n2o_table, cache_root):
    files = sorted(cache_root.glob("n2o_paraffin_*.npz"))
    assert len(files) == 1
    again = thermochem.build_cea_table(propellants.pair("n2o_paraffin"), 5.99, "equilibrium",
                                       SMALL_GRID, directory=cache_root)
    np.testing.assert_array_equal(again.values, n2o_table.values)
    k1 = thermochem.table_key(propellants.pair("n2o_paraffin"), SMALL_GRID, 5.99, "equilibrium")
    k2 = thermochem.table_key(propellants.pair("n2o_paraffin"), SMALL_GRID, 6.0, "equilibrium")
    k3 = thermochem.table_key(propellants.pair("n2o_paraffin"), SMALL_GRID, 5.99, "frozen")
    k4 = thermochem.table_key(propellants.pair("gox_abs"), SMALL_GRID, 5.99, "equilibrium")
    assert len({k1, k2, k3, k4}) == 4
    assert files[0].name == f"n2o_paraffin_{k1}.npz"


def test_cache_dir_follows_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("HYBRID_SITL_CACHE", str(tmp_path))
    assert thermochem.cache_dir() == tmp_path / "cea"


def test_clamps_and_warns_once(n2o_table):
    table = thermochem.CeaTable(n2o_table.of_grid, n2o_table.pc_grid_pa, n2o_table.values)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        hi = table.props(40.0, 30e5)
        table.props(0.1, 1e3)
    assert len([w for w in caught if issubclass(w.category, ModelWarning)]) == 1
    assert hi.c_star_m_s == pytest.approx(table.props(12.0, 30e5).c_star_m_s, rel=1e-12)


def test_liquid_n2o_shift_lowers_c_star():
    """Liquid N2O (h_gas - 254.2 kJ/kg) gives a lower c* than the gas at the same O/F."""
    gas = propellants.PropellantPair("gas", (propellants.Ingredient("N2O"),),
                                     propellants.PAIRS["n2o_paraffin"].fuel)
    liq = thermochem.cea_point(propellants.pair("n2o_paraffin"), 7.0, 30e5, 6.0)
    vap = thermochem.cea_point(gas, 7.0, 30e5, 6.0)
    assert 0.97 * vap.c_star_m_s < liq.c_star_m_s < 0.995 * vap.c_star_m_s
    assert liq.temperature_k < vap.temperature_k


VT_OF = tuple(np.round(np.arange(1.0, 3.01, 0.2), 1))
VT_CSTAR = tuple(v * 0.3048 for v in (4825, 5180, 5543, 5767, 5882, 5912, 5885, 5831, 5768,
                                      5703, 5639))
VT_K = (1.308, 1.282, 1.239, 1.201, 1.171, 1.152, 1.143, 1.138, 1.135, 1.133, 1.132)


def test_user_table_spline_through_vt_table():
    t = thermochem.CstarGammaTable(VT_OF, VT_CSTAR, VT_K)
    for of, cs, k in zip(VT_OF, VT_CSTAR, VT_K, strict=True):
        got = t.props(of, 50e5)
        assert got.c_star_m_s == pytest.approx(cs, rel=1e-12)
        assert got.gamma == pytest.approx(k, rel=1e-12)
    mid = t.props(2.1, 1e5)
    assert 5885 * 0.3048 < mid.c_star_m_s < 5912 * 0.3048 * 1.001
    assert math.isnan(mid.cf_optimum)
    # RT from c* and k: c* = sqrt(RT)/Gamma(k).
    rt = mid.temperature_k * thermochem.R_UNIVERSAL_J_MOL_K / mid.molar_mass_kg_mol
    assert math.sqrt(rt) / thermochem.vandenkerckhove(mid.gamma) == pytest.approx(
        mid.c_star_m_s, rel=1e-12)


def test_user_table_bad_input():
    with pytest.raises(ParameterError):
        thermochem.CstarGammaTable((1, 2, 3), (1, 2, 3), (1.2, 1.2, 1.2))
    with pytest.raises(ParameterError):
        thermochem.CstarGammaTable((1, 3, 2, 4), (1, 2, 3, 4), (1.2,) * 4)
    with pytest.raises(ParameterError):
        thermochem.CstarGammaTable((1, 2, 3, 4), (1, 2, 3, 4), (1.2, 1.2, 0.9, 1.2))


def test_frozen_aluminised_is_refused(tmp_path):
    grid = thermochem.GridSpec(2.0, 4.0, 4, 10e5, 40e5, 4)
    with pytest.raises(ParameterError) as err, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        thermochem.build_cea_table(propellants.pair("n2o_al_paraffin"), 5.0, "frozen", grid,
                                   directory=tmp_path)
    assert err.value.param == "nozzle_flow"
