"""Thrust-curve files: RASP .eng and CSV."""

from __future__ import annotations

import pytest

from hybrid_sitl.models import thrust_curve as tc
from hybrid_sitl.models.errors import ParameterError

ENG = """; a triangle curve
TEST 75 500 0 1.5 3.0 Test
0.5 1000.0
1.0 0.0
"""


def test_eng_triangle(tmp_path):
    path = tmp_path / "m.eng"
    path.write_text(ENG)
    c = tc.load(path)
    assert c.propellant_mass_kg == 1.5 and c.name == "TEST"
    assert c.total_impulse_ns == pytest.approx(500.0, rel=1e-12)      # 0.5 * 1 s * 1000 N
    assert c.thrust_at(0.25) == pytest.approx(500.0)
    assert c.thrust_at(1.5) == 0.0
    assert c.impulse_to(0.5) == pytest.approx(250.0)
    assert c.propellant_left_kg(0.5) == pytest.approx(0.75)
    assert c.propellant_left_kg(2.0) == pytest.approx(0.0, abs=1e-12)


def test_csv_needs_mass(tmp_path):
    path = tmp_path / "m.csv"
    path.write_text("time_s,thrust_n\n0,0\n0.1,100\n2.0,100\n2.1,0\n")
    with pytest.raises(ParameterError):
        tc.load(path)
    c = tc.load(path, 0.4)
    assert c.total_impulse_ns == pytest.approx(0.5 * 0.1 * 100 * 2 + 1.9 * 100)
    assert c.burn_time_s == pytest.approx(2.1)


def test_bad_files(tmp_path):
    with pytest.raises(ParameterError):
        tc.load(tmp_path / "missing.eng")
    bad = tmp_path / "b.csv"
    bad.write_text("0,0\n1,x\n")
    with pytest.raises(ParameterError):
        tc.load(bad, 1.0)
    back = tmp_path / "c.csv"
    back.write_text("0,0\n1,5\n0.5,3\n")
    with pytest.raises(ParameterError):
        tc.load(back, 1.0)
