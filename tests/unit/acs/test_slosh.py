"""Fuel slosh (USU thesis chapter 5): the equivalent model's parameters against the thesis'
figures, our integration against its closed forms (eqs 5.19-5.21) and its discrete-time
form (section 5.5), and the coupling into the 3-DOF and 6-DOF dynamics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import jnp_zeros

from hybrid_sitl.models import slosh
from hybrid_sitl.models.atmosphere import AtmosphereParams
from hybrid_sitl.models.dynamics import AttitudeOnly, RigidBody6
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.models.gravity import GravityParams
from hybrid_sitl.models.integrator import rk4_step_floats
from hybrid_sitl.models.loads import HeldInputs, VehicleLoads
from hybrid_sitl.models.mass_properties import MassState
from hybrid_sitl.models.rail import RailParams
from hybrid_sitl.models.rigid_body import BodyMass, quat_from_axis_angle, quat_multiply

G = 9.80665
# Table 6.1 / Table 2.1 tank (density read as 947.53 kg/m3: params/usu_acs_case4.yaml)
TANK = dict(fluid_mass_kg=43.73, fluid_density_kg_m3=947.53, tank_radius_m=0.1524,
            tank_length_m=0.6502)


def test_modal_masses_follow_fig_5_4() -> None:
    """Fig. 5.4 (eq. 5.24): the first mode holds up to 80 % of the fluid in a shallow tank
    and less as it deepens, the rigid part the rest, the two equal near h/R = 0.85 (the
    thesis: "most of the fluid mass is rigid for values of h/R greater than 0.85"); each
    mode holds less than the one before, and the third about 3 % at the least depth."""
    hr = np.linspace(0.05, 6.0, 240)
    ratios = np.array([slosh.modal_mass_ratios(h, 10) for h in hr])
    m0 = 1.0 - ratios.sum(axis=1)
    assert np.all(np.diff(ratios[:, 0]) < 0) and np.all(np.diff(m0) > 0)
    assert 0.75 < ratios[0, 0] < 0.84                       # "up to 80 percent"
    cross = hr[np.argmin(np.abs(m0 - ratios[:, 0]))]
    assert cross == pytest.approx(0.85, abs=0.03)
    assert np.all(np.diff(ratios, axis=1) < 0)              # m_n falls with n everywhere
    assert ratios[:, 2].max() == pytest.approx(0.028, abs=0.002)  # "approximately 3 percent"
    assert ratios[:, 3:].sum(axis=1).max() < 0.035          # "only 3 %" in the higher modes


def test_fluid_inertia_eq_5_28_against_eq_5_26() -> None:
    """Figs 5.5-5.6: with the thesis' 4 R^2 (eq. 5.28) the fluid's inertia stays between 0
    and the solid's, drops most for h/R between 1 and 2 and returns to the solid's for
    shallow and deep tanks; Ibrahim's 8 R^2 (eq. 5.26) makes it negative there."""
    hr = np.linspace(0.1, 6.0, 120)
    four = np.array([slosh.inertia_ratios(h, 10) for h in hr])
    eight = np.array([slosh.inertia_ratios(h, 10, coefficient=8.0)[1] for h in hr])
    assert np.all((four[:, 1] > 0.0) & (four[:, 1] < 1.0))
    assert np.all(four[:, 0] < four[:, 1])                   # I0 < I_f (eq. 5.3)
    assert 1.0 <= hr[np.argmin(four[:, 1])] <= 2.0
    assert four[0, 1] > 0.95 and slosh.inertia_ratios(12.0, 10)[1] > 0.9
    assert eight.min() < -0.5 and np.all(eight[(hr > 1.0) & (hr < 2.0)] < 0.0)


def test_mode_parameters_and_constraints() -> None:
    """Eqs 5.1-5.5: h, w_n with the roots of J1', and the constraints 5.2-5.4."""
    p = slosh.SloshParams(**TANK, fluid_cg_from_nose_m=1.0)
    md = slosh.slosh_modes(p)
    h, r = p.fill_height_m, 0.1524
    assert h == pytest.approx(43.73 / (947.53 * math.pi * r * r), rel=1e-12)
    xi = jnp_zeros(1, 10)
    assert md.omega_rad_s[0] == pytest.approx(math.sqrt(xi[0] * G / r * math.tanh(
        xi[0] * h / r)), rel=1e-12)
    assert sum(md.mass_kg) + md.rigid_mass_kg == pytest.approx(43.73, rel=1e-12)      # 5.2
    mh = sum(m * hn for m, hn in zip(md.mass_kg, md.height_m, strict=True))
    assert md.rigid_mass_kg * md.rigid_height_m == pytest.approx(mh, rel=1e-12)        # 5.4
    assert md.rigid_inertia_kg_m2 + md.rigid_mass_kg * md.rigid_height_m ** 2 + sum(
        m * hn * hn for m, hn in zip(md.mass_kg, md.height_m, strict=True)) == pytest.approx(
        md.fluid_inertia_kg_m2, rel=1e-12)                                             # 5.3
    with pytest.raises(ParameterError, match="fluid_mass_kg"):   # overfilled
        slosh.SloshParams(**{**TANK, "fluid_density_kg_m3": 47.53}, fluid_cg_from_nose_m=1.0)


def _pitching(load: slosh.SloshLoad, theta, t_end_s: float, dt_s: float, x0: list[float]
              ) -> tuple[np.ndarray, np.ndarray]:
    """Integrate the load's states with RK4 for a prescribed pitch history about the fluid's
    CG: the vehicle pointing up (gravity settles the fluid aft) turned by theta(t) about its
    FLU y axis. Returns the times and the states."""
    up = quat_from_axis_angle(np.array([0.0, 1.0, 0.0]), -0.5 * math.pi)   # body x up
    held = _held(1.0)

    def rates(t: float, y: list[float]) -> list[float]:
        th, _, th_dd = theta(t)
        q = quat_multiply(up, quat_from_axis_angle(np.array([0.0, 1.0, 0.0]), th))
        pose = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, *q.tolist(), 0.0, 0.0, 0.0)
        return load.rates(t, pose, y, (0.0, 0.0, 0.0), (0.0, th_dd, 0.0), held)

    n = round(t_end_s / dt_s)
    ys, y = [list(x0)], list(x0)
    for i in range(n):
        y = rk4_step_floats(rates, i * dt_s, y, dt_s)
        ys.append(y)
    return np.arange(n + 1) * dt_s, np.array(ys)


def _held(cg_from_nose_m: float, inertia: np.ndarray | None = None) -> HeldInputs:
    inertia = np.diag([0.785, 14.0, 14.0]) if inertia is None else inertia
    ms = MassState(74.61, cg_from_nose_m, inertia)
    return HeldInputs(0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0,), False, (), ms,
                      BodyMass(74.61, inertia))


def test_harmonic_pitching_eqs_5_19_to_5_21() -> None:
    """An undamped tank pitching as theta = Theta sin(W t) about its fluid's CG: our RK4
    states follow eq. 5.19 and, through eqs 5.14/5.15, give the closed forms 5.20 and 5.21
    (the thesis' corrections of Ibrahim's 5.22-5.23) to 2e-5 of their amplitude (the
    linear model's g theta against our exact lateral gravity g sin(theta): theta^2 / 6). Our
    z (FLU) is the thesis' -z, our rotation about FLU y its theta."""
    amp, w = 0.002, 4.0
    load = slosh.SloshLoad(slosh.SloshParams(**TANK, fluid_cg_from_nose_m=1.0,
                                             damping_ratio=0.0), lambda z: G)
    md, n = load.modes, load.n
    a_n = [(G + hn * w * w) / (wn * wn - w * w)
           for hn, wn in zip(md.height_m, md.omega_rad_s, strict=True)]
    x0 = [0.0] * (4 * n)
    for i in range(n):        # on the particular solution (eq. 5.19): no free oscillation
        x0[3 * n + i] = -a_n[i] * amp * w
    t, ys = _pitching(load, lambda t: (amp * math.sin(w * t), amp * w * math.cos(w * t),
                                      -amp * w * w * math.sin(w * t)), 4.0, 1e-3, x0)
    z = -ys[:, 2 * n:3 * n]
    expect = np.outer(amp * np.sin(w * t), a_n)
    assert np.abs(z - expect).max() < 2e-5 * np.abs(expect).max()
    f_amp = slosh.harmonic_force_moment(md, amp, w, math.pi / (2 * w), G)
    for k in range(0, len(t), 250):
        th = amp * math.sin(w * t[k])
        zdd = [-w * w * zi for zi in z[k]]
        got = slosh.hydrodynamic_force_moment(md, z[k], zdd, th, -w * w * th, G)
        want = slosh.harmonic_force_moment(md, amp, w, t[k], G)
        assert got[0] == pytest.approx(want[0], abs=2e-5 * abs(f_amp[0]))
        assert got[1] == pytest.approx(want[1], abs=2e-5 * abs(f_amp[1]))


def test_integration_agrees_with_the_discrete_time_form() -> None:
    """Section 5.5: the bilinear-transform filter (eqs 5.35-5.37) and our RK4 of eq. 5.10
    (damping 0.7, Table 6.1) for a smooth turn over about 1 s agree to 5e-6 of the peak
    displacement at 1 ms, and the difference falls as dt^2 (both are second order; 8.3e-6
    at 2 ms, 2.1e-6 at 1 ms). The turn is 0.03 deg: the thesis' filter is linear in theta,
    our lateral gravity g sin(theta) (3 deg would add a theta^2 / 6 = 5e-4 floor)."""
    amp, tau = 0.03 * math.pi / 180.0, 0.4

    def theta(t: float) -> tuple[float, float, float]:
        e = math.exp(-(t / tau) ** 2)
        return (amp * (1.0 - e), amp * 2.0 * t / tau ** 2 * e,
                amp * (2.0 / tau ** 2) * (1.0 - 2.0 * t * t / tau ** 2) * e)

    load = slosh.SloshLoad(slosh.SloshParams(**TANK, fluid_cg_from_nose_m=1.0), lambda z: G)
    n = load.n
    errors = []
    for dt in (2e-3, 1e-3):
        t, ys = _pitching(load, theta, 3.0, dt, [0.0] * (4 * n))
        ours = -ys[:, 2 * n:3 * n]
        theirs = np.array(slosh.discrete_response(load.modes, [theta(x)[0] for x in t], dt,
                                                  G)).T
        errors.append(np.abs(ours - theirs).max() / np.abs(ours).max())
    assert errors[1] < 5e-6
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.25)


def _slosh_rigid(params: slosh.SloshParams, cg: float) -> tuple[slosh.SloshLoad, HeldInputs]:
    load = slosh.SloshLoad(params)
    inertia = load.rigid_inertia(np.diag([0.785, 14.787, 14.787]), cg)
    return load, _held(cg, inertia)


def test_attitude_mode_conserves_angular_momentum_with_slosh() -> None:
    """3-DOF, no external moment, pure pitch, the fluid sloshing at first (mode 1 displaced
    by 2 cm): the rigid body and the damped modes exchange momentum, L = I_rigid w + sum m_n
    (x_n^2 w - x_n v_n) stays put (1e-9) and the rate settles at L over the low-frequency
    inertia I_rigid + sum m_n x_n^2 = I - (I_s - I_f) (eqs 5.3, 5.27, 5.28)."""
    cg = 1.30
    params = slosh.SloshParams(**TANK, fluid_cg_from_nose_m=1.256)
    load, held = _slosh_rigid(params, cg)
    loads = VehicleLoads(AtmosphereParams(), GravityParams(g0_m_s2=0.0), None, None, True)
    dyn = AttitudeOnly(loads, (1.0, 0.0, 0.0, 0.0), (0.0, 0.05, 0.0), (load,))
    md, n = load.modes, load.n
    dyn.internal_state[2 * n] = 0.02
    dyn.bind(held, False, True)
    x = load.positions_m(cg)
    i_rigid = held.body.inertia_rows[1][1]

    def momentum() -> float:
        v = dyn.internal_state[3 * n:]
        w = dyn.state.wy_rad_s
        return i_rigid * w + sum(m * (xn * xn * w - xn * vn)
                                 for m, xn, vn in zip(md.mass_kg, x, v, strict=True))

    l0 = momentum()
    rates = []
    for k in range(20000):
        dyn.commit(dyn.step(k * 1e-3, 1e-3))
        rates.append(dyn.state.wy_rad_s)
    assert momentum() == pytest.approx(l0, rel=1e-9)
    assert max(rates) - min(rates) > 1e-4 * 0.05           # the modes do take momentum
    low = i_rigid + sum(m * xn * xn for m, xn in zip(md.mass_kg, x, strict=True))
    assert rates[-1] == pytest.approx(l0 / low, rel=1e-6)
    assert low == pytest.approx(14.787 - (md.solid_inertia_kg_m2 - md.fluid_inertia_kg_m2),
                                rel=1e-12)


def test_six_dof_slosh_matches_the_attitude_mode_in_free_space() -> None:
    """The same slosh load in the 6-DOF dynamics (free space, no gravity): the CG now moves
    under the springs' force, which the modes feel back; the pitch rate stays within 1 % of
    the 3-DOF mode's (whose CG is held) over 5 s of a 0.5 N m pitch torque."""
    cg = 1.30
    params = slosh.SloshParams(**TANK, fluid_cg_from_nose_m=1.256)
    out = []
    for cls in (AttitudeOnly, RigidBody6):
        load, held = _slosh_rigid(params, cg)
        held = HeldInputs(0.0, (0.0, 0.0, 0.0), (0.0, 0.5, 0.0), (0.0,), False, (),
                          held.mass, held.body)
        loads = VehicleLoads(AtmosphereParams(), GravityParams(g0_m_s2=0.0), None, None, True)
        if cls is AttitudeOnly:
            dyn = AttitudeOnly(loads, (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (load,))
        else:
            dyn = RigidBody6(loads, RailParams(length_m=0.0), (1.0, 0.0, 0.0, 0.0), (load,))
        dyn.bind(held, False, True)
        w = []
        for k in range(5000):
            dyn.commit(dyn.step(k * 1e-3, 1e-3))
            w.append(dyn.pose(dyn.state)[11])
        out.append(np.array(w))
    assert np.abs(out[1] - out[0]).max() < 0.01 * np.abs(out[0]).max()
    assert np.abs(out[1] - out[0]).max() > 0.0            # and they are not the same model
