"""Thrust-curve files: RASP .eng and CSV."""

from __future__ import annotations

import dataclasses
import math
import random
from fractions import Fraction

import numpy as np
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
    assert c.total_impulse_n_s == pytest.approx(500.0, rel=1e-12)      # 0.5 * 1 s * 1000 N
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
    assert c.total_impulse_n_s == pytest.approx(0.5 * 0.1 * 100 * 2 + 1.9 * 100)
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
    for row in ("1,inf", "nan,5", "1,-inf"):
        infinite = tmp_path / "d.csv"
        infinite.write_text(f"time_s,thrust_n\n0,0\n{row}\n2,0\n")
        with pytest.raises(ParameterError, match="line 3: time and thrust must be finite"):
            tc.load(infinite, 1.0)
    header = tmp_path / "e.eng"
    header.write_text("T 75 500 0 heavy 3.0 X\n0.5 1000.0\n1.0 0.0\n")
    with pytest.raises(ParameterError, match="propellant mass"):
        tc.load(header)
    with pytest.raises(ParameterError, match="finite"):
        tc.ThrustCurve((0.0, 1.0), (0.0, math.inf), 1.0)
    with pytest.raises(ParameterError, match="finite"):
        tc.ThrustCurve((0.0, 1.0), (0.0, 1.0), math.nan)


# --- the precomputed curve against the straightforward numpy evaluation ----------------------
def _reference(curve: tc.ThrustCurve, t_s: float) -> tuple[float, float, float]:
    """(thrust, impulse, propellant left) by numpy.interp / numpy.trapezoid over the knots,
    as models/thrust_curve.py computed them before the impulse was precomputed."""
    t = np.asarray(curve.time_s, float)
    f = np.asarray(curve.thrust_n, float)
    if t[0] > 0.0:
        t, f = np.concatenate([[0.0], t]), np.concatenate([[0.0], f])
    thrust = 0.0 if t_s < 0.0 or t_s > t[-1] else float(np.interp(t_s, t, f))
    tc_s = min(max(t_s, 0.0), float(t[-1]))
    ts = np.concatenate([t[t < tc_s], [tc_s]])
    fs = np.concatenate([f[t < tc_s], [np.interp(tc_s, t, f)]])
    impulse = float(np.trapezoid(fs, ts)) if len(ts) > 1 else 0.0
    total = float(np.trapezoid(f, t))
    left = curve.propellant_mass_kg * (1.0 - impulse / total) if total > 0.0 \
        else curve.propellant_mass_kg
    return thrust, impulse, left


def _exact_impulse(curve: tc.ThrustCurve, t_s: float) -> Fraction:
    """The integral of the piecewise-linear curve from 0 to ``t_s`` in exact arithmetic."""
    t = [Fraction(0)] + [Fraction(x) for x in curve.time_s]
    f = [Fraction(0)] + [Fraction(x) for x in curve.thrust_n]
    if curve.time_s[0] == 0.0:
        t, f = t[1:], f[1:]
    x, total = Fraction(min(max(t_s, 0.0), curve.time_s[-1])), Fraction(0)
    for k in range(len(t) - 1):
        if x <= t[k]:
            break
        end = min(x, t[k + 1])
        f_end = f[k] + (f[k + 1] - f[k]) * (end - t[k]) / (t[k + 1] - t[k])
        total += (end - t[k]) * (f[k] + f_end) / 2
    return total


def _random_curve(rng: random.Random, points: int) -> tc.ThrustCurve:
    t = [rng.choice([0.0, rng.uniform(0.0, 0.3)])]
    for _ in range(points - 1):
        t.append(t[-1] + rng.uniform(1e-3, 0.8))
    f = [rng.choice([0.0, rng.uniform(0.0, 5000.0)]) for _ in t]
    return tc.ThrustCurve(tuple(t), tuple(f), rng.uniform(0.1, 5.0))


def _queries(rng: random.Random, curve: tc.ThrustCurve) -> list[float]:
    end = curve.time_s[-1]
    return ([rng.uniform(-0.2, end + 0.2) for _ in range(60)] + list(curve.time_s)
            + [-1.0, 0.0, end, end + 1.0, math.nextafter(end, 0.0)])


@pytest.mark.parametrize("points", [2, 3, 4, 7])
def test_short_curves_equal_numpy_bit_for_bit(points):
    """Up to 7 segments numpy sums sequentially, as the precomputed impulse does."""
    rng = random.Random(points)
    for _ in range(40):
        curve = _random_curve(rng, points)
        for t_s in _queries(rng, curve):
            got = curve.state_at(t_s)
            assert got == _reference(curve, t_s), t_s
            assert got == (curve.thrust_at(t_s), curve.impulse_to(t_s),
                           curve.propellant_left_kg(t_s))
            assert all(type(x) is float for x in got)


@pytest.mark.parametrize("points", [10, 40])
def test_long_curves_equal_numpy_and_the_exact_integral(points):
    """numpy sums 8 or more segments pairwise: equal to rounding; both match the exact
    integral of the linear segments."""
    rng = random.Random(points)
    for _ in range(20):
        curve = _random_curve(rng, points)
        total = curve.total_impulse_n_s
        for t_s in _queries(rng, curve)[::3]:
            thrust, impulse, left = curve.state_at(t_s)
            ref = _reference(curve, t_s)
            assert thrust == ref[0]
            assert impulse == pytest.approx(ref[1], rel=1e-12, abs=1e-12 * total)
            assert left == pytest.approx(ref[2], abs=1e-12 * curve.propellant_mass_kg)
            assert impulse == pytest.approx(float(_exact_impulse(curve, t_s)), rel=1e-13,
                                            abs=1e-13 * total)


def test_curve_is_a_frozen_parameter_object():
    a = tc.ThrustCurve((0.5, 1.0), (1000.0, 0.0), 1.5, "A")
    assert a == tc.ThrustCurve((0.5, 1.0), (1000.0, 0.0), 1.5, "A")
    assert "_knot" not in repr(a)
    with pytest.raises(AttributeError):
        a.propellant_mass_kg = 2.0
    b = dataclasses.replace(a, thrust_n=(2000.0, 0.0))
    assert b.total_impulse_n_s == pytest.approx(1000.0) and a.total_impulse_n_s == 500.0
    c = tc.ThrustCurve((0, 1, 2), (0, 10, 0), 1)               # ints are taken as floats
    assert c.state_at(0.5) == (5.0, 1.25, 1 * (1.0 - 1.25 / 10.0))
