"""Barrowman normal force / CP and the aerodynamic loads."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hybrid_sitl.models.aero import (
    AeroParams,
    aero_loads,
    cn_alpha_cp,
    drag_coefficient,
    static_margin_cal,
)
from hybrid_sitl.models.barrowman import (
    barrowman,
    barrowman_components,
    compressibility_beta,
    nose_cp_fraction,
)
from hybrid_sitl.models.errors import ParameterError

# Hand-calculation rocket: d = 0.1 m, 1 m long, conical nose 0.3 m, four trapezoidal fins
# C_R = 0.12, C_T = 0.06, S = 0.1, X_R = 0.06, root leading edge 0.88 m from the nose.
HAND = AeroParams(body_diameter_m=0.1, body_length_m=1.0, nose_length_m=0.3,
                  nose_shape="conical", fin_count=4, fin_root_chord_m=0.12,
                  fin_tip_chord_m=0.06, fin_span_m=0.1, fin_sweep_m=0.06,
                  fin_leading_edge_from_nose_m=0.88,
                  mach=(0.0, 0.8, 1.1, 2.0), cd_power_off=(0.50, 0.55, 0.80, 0.60),
                  cd_power_on=(0.40, 0.45, 0.70, 0.50))


def test_barrowman_hand_calculation() -> None:
    """Hand calculation (Barrowman / TIR-33), M = 0:

    nose: CN = 2, X_N = 2/3 * 0.3 = 0.2 m.
    fins: L_F = sqrt(0.1^2 + (0.06 + 0.03 - 0.06)^2) = 0.104403 m;
    2 L_F / (C_R + C_T) = 1.160034; 1 + sqrt(1 + 1.160034^2) = 2.531561;
    4 N (S/d)^2 = 16; K_fb = 1 + 0.05/0.15 = 1.333333; CN_F = 21.33333 / 2.531561 = 8.42695.
    X_F = 0.88 + 0.06 * 0.24 / 0.54 + (0.18 - 0.0072/0.18)/6 = 0.88 + 0.026667 + 0.023333
    = 0.93 m. Total CN = 10.42695 /rad, X_cp = (0.4 + 8.42695 * 0.93) / 10.42695 = 0.789979 m.
    (RocketPy 1.13 gives 10.426948 and 0.789978 for the same rocket: test_rocketpy_cross_check.)
    """
    comps = {name: (cn, x) for name, cn, x in barrowman_components(HAND, 0.0)}
    assert comps["nose"] == pytest.approx((2.0, 0.2), rel=1e-6)
    assert comps["fins"][0] == pytest.approx(8.42695, rel=1e-5)
    assert comps["fins"][1] == pytest.approx(0.93, rel=1e-9)
    cn, cp = barrowman(HAND, 0.0)
    assert cn == pytest.approx(10.42695, rel=1e-5)
    assert cp == pytest.approx(0.789979, abs=2e-6)


def test_nose_cp_fractions() -> None:
    """Barrowman's nose CPs: cone 2/3 L, ellipsoid 1/3 L; tangent ogive -> 0.466 L when slender."""
    assert nose_cp_fraction("conical") == pytest.approx(2 / 3, rel=1e-6)
    assert nose_cp_fraction("elliptical") == pytest.approx(1 / 3, rel=1e-5)
    assert nose_cp_fraction("ogive", 10.0) == pytest.approx(0.466, abs=1e-3)
    assert nose_cp_fraction("von_karman") == pytest.approx(0.5, abs=1e-4)


def test_boattail_by_hand() -> None:
    """Boat tail 0.1 -> 0.08 m over 0.05 m at the aft end (X_P = 0.95 m):
    CN = 2 (0.64 - 1) = -0.72; X = 0.95 + 0.05/3 (1 + (1 - 1.25) / (1 - 1.5625)) = 0.974074 m."""
    p = dataclasses.replace(HAND, boattail_length_m=0.05, boattail_aft_diameter_m=0.08)
    comps = {name: (cn, x) for name, cn, x in barrowman_components(p, 0.0)}
    assert comps["boattail"][0] == pytest.approx(-0.72, rel=1e-12)
    assert comps["boattail"][1] == pytest.approx(0.974074, abs=1e-6)


def test_compressibility_raises_fin_lift() -> None:
    """Prandtl-Glauert beta in Diederich's form: at M = 0.5 fin CN rises; plateau 0.6 from
    M 0.8 until sqrt(M^2 - 1) takes over at M = 1.1662 (continuous).

    By hand at M = 0.5: beta = 0.866025, 2 beta L_F/(C_R+C_T) = 1.004619,
    1 + sqrt(1 + 1.009259) = 2.417485, CN_F = 21.33333 / 2.417485 = 8.82459.
    """
    comps = {name: (cn, x) for name, cn, x in barrowman_components(HAND, 0.5)}
    assert comps["fins"][0] == pytest.approx(8.82459, rel=1e-5)
    assert barrowman(HAND, 1.0) == barrowman(HAND, 0.8)
    assert compressibility_beta(1.1662) == pytest.approx(0.6, abs=1e-4)
    assert compressibility_beta(2.0) == pytest.approx(math.sqrt(3.0))
    assert barrowman(HAND, 1.1661)[0] == pytest.approx(barrowman(HAND, 1.1663)[0], rel=1e-3)


@pytest.mark.slow
def test_rocketpy_cross_check() -> None:
    """RocketPy 1.13 (independent implementation) for the hand rocket at M = 0 ... 2 (not in
    1.1-1.166 where RocketPy's beta jumps): measured agreement 1e-15 in CN_alpha and 3e-9 m
    in CP; tolerance 1e-9 relative and 1e-6 m. RocketPy's tangent ogive
    CP (0.138736 m for L = 0.3, d = 0.1) matches ours to 1e-6 m."""
    rocketpy = pytest.importorskip("rocketpy")
    r = rocketpy.Rocket(radius=0.05, mass=5.0, inertia=(1, 1, 0.01), power_off_drag=0.5,
                        power_on_drag=0.5, center_of_mass_without_motor=0.5,
                        coordinate_system_orientation="nose_to_tail")
    r.add_nose(length=0.3, kind="conical", position=0.0)
    r.add_trapezoidal_fins(n=4, root_chord=0.12, tip_chord=0.06, span=0.1, position=0.88,
                           sweep_length=0.06)
    for mach in (0.0, 0.3, 0.6, 0.8, 0.95, 1.05, 1.5, 2.0):
        cn, cp = barrowman(HAND, mach)
        assert cn == pytest.approx(r.total_lift_coeff_der.get_value(mach), rel=1e-9)
        assert cp == pytest.approx(r.cp_position.get_value(mach), abs=1e-6)
    ogive = rocketpy.Rocket(radius=0.05, mass=5.0, inertia=(1, 1, 0.01), power_off_drag=0.5,
                            power_on_drag=0.5, center_of_mass_without_motor=0.5,
                            coordinate_system_orientation="nose_to_tail")
    ogive.add_nose(length=0.3, kind="ogive", position=0.0)
    assert ogive.aerodynamic_surfaces[0][0].cpz == pytest.approx(
        0.3 * nose_cp_fraction("ogive", 3.0), abs=1e-6)


def _loads(v, w=(0.0, 0.0, 0.0), cg=0.55, motor_on=False, params=HAND):
    return aero_loads(params, velocity_air_flu_m_s=np.array(v, float),
                      omega_flu_rad_s=np.array(w, float), density_kg_m3=1.2,
                      speed_of_sound_m_s=340.0, cg_from_nose_m=cg, motor_on=motor_on)


def test_axial_drag_power_on_off_and_multiplier() -> None:
    """Straight flight at 170 m/s (M 0.5): F_x = -q S C_D(M) beta; Cd interpolated linearly."""
    q = 0.5 * 1.2 * 170.0 ** 2
    s = math.pi * 0.1 ** 2 / 4
    cd_off = 0.50 + (0.55 - 0.50) * 0.5 / 0.8
    out = _loads([170.0, 0, 0])
    assert out.mach == pytest.approx(0.5)
    assert out.cd == pytest.approx(cd_off)
    np.testing.assert_allclose(out.force_flu_n, [-q * s * cd_off, 0, 0], rtol=1e-12)
    np.testing.assert_allclose(out.moment_flu_nm, 0.0, atol=1e-12)
    on = _loads([170.0, 0, 0], motor_on=True)
    assert on.cd == pytest.approx(0.40 + 0.05 * 0.5 / 0.8)
    doubled = dataclasses.replace(HAND, drag_multiplier=2.0)
    assert drag_coefficient(doubled, 0.5, False) == pytest.approx(2 * cd_off)
    # Outside the table the end value holds.
    assert drag_coefficient(HAND, 3.0, False) == pytest.approx(0.60)


def test_normal_force_and_restoring_moment() -> None:
    """Air from below (v_z > 0 in FLU, alpha = 2 deg): normal force along -z, and with the CP
    aft of the CG the moment turns the nose toward the velocity (negative about y)."""
    alpha = math.radians(2.0)
    v = 100.0 * np.array([math.cos(alpha), 0.0, math.sin(alpha)])
    out = _loads(v)
    cn, cp = barrowman(HAND, 100.0 / 340.0)
    q = 0.5 * 1.2 * 100.0 ** 2
    s = math.pi * 0.1 ** 2 / 4
    assert out.alpha_total_rad == pytest.approx(alpha)
    assert out.force_flu_n[2] == pytest.approx(-q * s * cn * math.sin(alpha), rel=1e-12)
    assert out.force_flu_n[1] == 0.0
    assert out.moment_flu_nm[1] == pytest.approx((cp - 0.55) * out.force_flu_n[2], rel=1e-12)
    assert out.moment_flu_nm[1] < 0.0
    assert out.static_margin_cal == pytest.approx((cp - 0.55) / 0.1)
    # Hand rocket at M = 0 with the CG at 0.55 m: (0.789979 - 0.55) / 0.1 = 2.39979 cal.
    assert static_margin_cal(HAND, 0.0, 0.55) == pytest.approx(2.39979, abs=1e-5)
    # The same on the y axis: air from the left gives force along -y and a moment about +z
    # that yaws the nose toward +y (toward the velocity).
    side = _loads(100.0 * np.array([math.cos(alpha), math.sin(alpha), 0.0]))
    assert side.force_flu_n[1] == pytest.approx(out.force_flu_n[2])
    assert side.moment_flu_nm[2] == pytest.approx(-out.moment_flu_nm[1])


def test_pitch_damping_opposes_rate() -> None:
    """Pitch rate 1 rad/s at 100 m/s: M_y = -1/2 rho V S sum CN_i (x_i - x_cg)^2 * q."""
    out = _loads([100.0, 0, 0], w=[0.0, 1.0, 0.0])
    comps = barrowman_components(HAND, 100.0 / 340.0)
    c = 0.5 * 1.2 * 100.0 * math.pi * 0.1 ** 2 / 4 * sum(cn * (x - 0.55) ** 2
                                                          for _, cn, x in comps)
    assert out.moment_flu_nm[1] == pytest.approx(-c, rel=1e-12)
    extra = _loads([100.0, 0, 0], w=[2.0, 0.0, 0.0],
                   params=dataclasses.replace(HAND, roll_damping_clp=-0.1))
    q = 0.5 * 1.2 * 100.0 ** 2
    assert extra.moment_flu_nm[0] == pytest.approx(
        q * math.pi * 0.1 ** 2 / 4 * 0.1 * -0.1 * 0.1 / 200.0 * 2.0, rel=1e-12)


def test_user_tables_replace_barrowman() -> None:
    p = dataclasses.replace(HAND, cn_source="table", table_mach=(0.0, 1.0),
                            table_cn_alpha_per_rad=(9.0, 11.0),
                            table_cp_from_nose_m=(0.80, 0.70))
    assert cn_alpha_cp(p, 0.5) == pytest.approx((10.0, 0.75))


def test_zero_airspeed_gives_zero_load() -> None:
    out = _loads([0.0, 0.0, 0.0])
    assert not out.force_flu_n.any() and not out.moment_flu_nm.any()


def test_tail_first_drag_pushes_forward() -> None:
    out = _loads([-30.0, 0.0, 0.0])
    assert out.force_flu_n[0] > 0.0
    assert out.alpha_total_rad == pytest.approx(math.pi)


@pytest.mark.parametrize(("change", "param"), [
    ({"mach": (0.0, 0.8, 0.8, 2.0)}, "mach"),          # repeated Mach
    ({"mach": (0.0, 1.1, 0.8, 2.0)}, "mach"),          # decreasing Mach
    ({"cd_power_off": (0.5, 0.5, -0.1, 0.5)}, "cd_power_off"),
    ({"cd_power_on": (0.5, 0.5)}, "cd_power_on"),       # wrong length
    ({"drag_multiplier": 0.0}, "drag_multiplier"),
    ({"body_diameter_m": -0.1}, "body_diameter_m"),
    ({"nose_length_m": 1.5}, "nose_length_m"),
    ({"fin_leading_edge_from_nose_m": 0.95}, "fin_leading_edge_from_nose_m"),
    ({"fin_count": 2}, "fin_count"),
    ({"boattail_length_m": 0.05, "boattail_aft_diameter_m": 0.12},
     "boattail_aft_diameter_m"),
    ({"cn_source": "table", "table_mach": (0.0, 0.5, 0.4),
      "table_cn_alpha_per_rad": (9.0, 9.0, 9.0), "table_cp_from_nose_m": (0.8, 0.8, 0.8)},
     "table_mach"),
    ({"pitch_damping_cmq": 1.0}, "pitch_damping_cmq"),
])
def test_bad_aero_params(change: dict, param: str) -> None:
    with pytest.raises(ParameterError) as err:
        dataclasses.replace(HAND, **change)
    assert err.value.param == param
    assert err.value.allowed


def test_monotonic_message_states_the_rule() -> None:
    with pytest.raises(ParameterError, match="strictly increasing"):
        dataclasses.replace(HAND, mach=(0.0, 0.8, 0.8, 2.0))
