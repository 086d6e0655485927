"""Force laws of the seed-001 VRD lander alone (flexland.physics.vrd, flexland.physics.soil):
spring energy = integral of its torque, the drum synthesis, soil force never pulling, friction
bounds, the one-way ratchet."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from flexland.physics import soil, vrd

EQ1 = vrd.Eq1Params(1.54, 1.0e4, 50e3 * 3.2e-3**2)  # Table 1: M0, f, k = k_s r1^2
CUBIC = vrd.CubicParams(1147.0, 18.6761, -0.2175, -1.0823e-4)  # Sec. 3
SOIL = soil.SoilParams(7.0e4, 1.0, 700.0, 0.0, 0.804, 0.563, 0.1, 1.0)
RATCHET = soil.RatchetParams(np.radians(7.0), soil.StopParams(1.0e3, 0.2), 0.03, 0.5)
RNG = np.random.default_rng(12)


@pytest.mark.parametrize("law,potential,params", [
    (vrd.eq1_torque_n_m, vrd.eq1_potential_j, EQ1),
    (vrd.cubic_torque_n_m, vrd.cubic_potential_j, CUBIC)])
def test_spring_potential_is_the_integral_of_its_torque(law, potential, params):
    for theta in (-0.05, -1e-4, 0.0, 2e-4, 0.01, 0.3, 0.7):
        integral, _ = quad(lambda t: float(law(t, params)), 0.0, theta, points=[0.0], limit=200)
        assert float(potential(theta, params)) == pytest.approx(integral, rel=1e-7, abs=1e-12)
    # and its derivative is the torque
    th = np.linspace(-0.1, 0.8, 37)
    h = 1e-7
    num = (potential(th + h, params) - potential(th - h, params)) / (2 * h)
    np.testing.assert_allclose(num, law(th, params), rtol=1e-5, atol=1e-6)


def test_eq1_is_the_preload_step_plus_the_spring():
    assert float(vrd.eq1_torque_n_m(0.0, EQ1)) == 0.0
    # f = 1e4: within 1 % of M0 + k theta beyond 0.37 deg (f theta > 64); odd, resisting
    for th in (0.0065, 0.2, 0.5):
        assert float(vrd.eq1_torque_n_m(th, EQ1)) == pytest.approx(1.54 + EQ1.stiffness_n_m_rad * th, rel=1e-2)
        assert float(vrd.eq1_torque_n_m(-th, EQ1)) == -float(vrd.eq1_torque_n_m(th, EQ1))


def test_adams_cubic_is_the_constant_pad_force_torque_of_the_paper():
    """The Sec.-3 cubic gives T ~ 1.5 N m at 30 deg (Sec. 5.2) and is, within 0.4 %, the torque
    F_k l cos(phi_r - theta) that holds a constant vertical pad force, with F_k l = M0 and the
    pad lever 41.7 deg below the horizontal at rest (derived here, not stated by the paper)."""
    assert float(vrd.cubic_torque_n_m(np.radians(30.0), CUBIC)) == pytest.approx(1.508, abs=1e-3)
    th = np.radians(np.linspace(0.0, 40.0, 41))
    fit = vrd.constant_force_torque_n_m(th, 1.5409, np.radians(41.70))
    cub = vrd.cubic_torque_n_m(th, CUBIC)
    assert np.max(np.abs(fit - cub) / cub) < 4e-3
    assert float(vrd.cubic_torque_n_m(-0.1, CUBIC)) == pytest.approx(1.147)  # preload below rest


def _drum():
    d = vrd.DrumDesign(target_force_n=6.09, pad_distance_m=0.253, rest_angle_rad=np.radians(41.7),
                       spring_stiffness_n_m=50e3, spring_preload_n=200.0, leg_pulley_radius_m=3.2e-3,
                       spring_pulley_radius_m=5e-3, centre_distance_m=0.03)
    return d, vrd.synthesize_drum(d, np.radians(40.0), n=300)


def test_synthesised_drum_has_a_monotonic_radius_and_holds_the_pad_force():
    d, r = _drum()
    assert r["theta"][-1] == pytest.approx(np.radians(40.0), rel=1e-6)
    assert np.all(np.diff(r["dg"]) > 0), "effective drum radius must grow monotonically"
    assert np.all(np.diff(r["radius"]) > 0), "profile radius must grow monotonically"
    assert np.all(r["l_t"] > 0) and np.all(r["radius"] < d.centre_distance_m)
    # the leg torque it produces is exactly the constant-pad-force torque (eq 6 by construction)
    lever = d.pad_distance_m * np.cos(d.rest_angle_rad - r["theta"])
    np.testing.assert_allclose(r["torque"], d.target_force_n * lever, rtol=1e-6)
    # virtual work: leg work = spring work
    leg_work = np.trapezoid(r["torque"], r["theta"])
    spring_work = np.trapezoid(r["spring_force"] * d.spring_pulley_radius_m, r["alpha"])
    assert leg_work == pytest.approx(spring_work, rel=1e-4)


def test_drum_synthesis_rejects_a_centre_distance_inside_the_drum():
    d, _ = _drum()
    import dataclasses
    with pytest.raises(ValueError, match="c_d"):
        vrd.synthesize_drum(dataclasses.replace(d, centre_distance_m=0.003), np.radians(40.0))


@pytest.mark.parametrize("ramp", [0.0, 1e-4])
def test_soil_force_never_pulls_and_is_zero_out_of_contact(ramp):
    p = soil.SoilParams(7.0e4, 1.0, 700.0, ramp, 0.804, 0.563, 0.1, 1.0)
    x = RNG.uniform(-2e-3, 2e-3, 4000)
    xd = RNG.uniform(-5.0, 5.0, 4000)
    n = soil.normal_force_n(x, xd, p)
    assert np.all(n >= 0.0)
    assert np.all(n[x <= 0] == 0.0)
    # in contact and compressing: at least the spring force
    comp = (x > 0) & (xd >= 0)
    assert np.all(n[comp] >= soil.elastic_force_n(x[comp], p) - 1e-12)
    # the elastic energy is the integral of the elastic force
    for xx in (1e-5, 1.4e-4, 1e-3):
        assert soil.elastic_energy_j(xx, p) == pytest.approx(quad(lambda s: float(soil.elastic_force_n(s, p)), 0, xx)[0])


def test_soil_static_point_is_the_plate_test():
    """Sec. 2.3: a 1 kg weight sinks the plate 0.141 mm; k_eq = 70 N/mm gives 0.140 mm."""
    x = 9.81 / SOIL.stiffness_n_m_delta
    assert x == pytest.approx(0.141e-3, rel=0.01)
    assert float(soil.normal_force_n(x, 0.0, SOIL)) == pytest.approx(9.81)


def test_ramped_damper_starts_at_zero_linear_damper_does_not():
    ramped = soil.SoilParams(7.0e4, 1.0, 700.0, 1e-4, 0.804, 0.563, 0.1, 1.0)
    assert float(soil.normal_force_n(1e-9, 3.0, ramped)) < 1e-3
    assert float(soil.normal_force_n(1e-9, 3.0, SOIL)) == pytest.approx(700.0 * 3.0, rel=1e-4)
    assert float(soil.normal_force_n(2e-4, 3.0, ramped)) == pytest.approx(7e4 * 2e-4 + 2100.0)


def test_friction_bounded_by_static_coefficient_opposes_slip_and_is_kinetic_when_sliding():
    n = 2000
    centre = np.stack([RNG.normal(size=n), RNG.normal(size=n), RNG.uniform(0.07, 0.0722, n)])
    vel = np.stack([RNG.normal(scale=0.3, size=n), RNG.normal(scale=0.3, size=n), RNG.normal(size=n)])
    omega = RNG.normal(scale=5.0, size=(3, n))
    rho = 0.072
    f, t, normal, speed = soil.pad_force_torque(centre, vel, omega, rho, SOIL)
    ft = np.hypot(f[0], f[1])
    assert np.all(normal >= 0) and np.all(f[2] == normal)
    assert np.all(ft <= SOIL.static_friction * normal * (1 + 1e-12) + 1e-15)
    slip = np.stack([vel[0] - rho * omega[1], vel[1] + rho * omega[0]])
    assert np.all(f[0] * slip[0] + f[1] * slip[1] <= 1e-15)  # dissipative: opposes the slip
    fast = speed > SOIL.sliding_velocity_m_s
    assert fast.sum() > 50
    np.testing.assert_allclose(ft[fast], SOIL.kinetic_friction * normal[fast], rtol=1e-9)
    # torque about the centre of the force at the contact point (0, 0, -rho)
    r = np.array([0.0, 0.0, -rho])[:, None]
    np.testing.assert_allclose(np.stack(t), np.cross(r.T, np.stack(f).T).T, atol=1e-14)
    assert np.all(soil.friction_power_w(normal, speed, SOIL) >= 0)


def test_ratchet_is_one_way():
    lock = np.radians(14.0)
    th = lock + RNG.uniform(0.0, 0.3, 500)
    back = RNG.uniform(-5.0, 0.0, 500)
    # at or beyond the lock the leg turns back freely ...
    assert np.all(soil.ratchet_torque_n_m(th, back, lock, RATCHET) == 0.0)
    # ... splays against the small drag only ...
    fwd = RNG.uniform(0.0, 5.0, 500)
    drag = soil.ratchet_torque_n_m(th, fwd, lock, RATCHET)
    assert np.all((drag >= 0) & (drag <= RATCHET.drag_torque_n_m))
    # ... and behind the lock the pawl pushes it forward, the harder the further back
    pen = RNG.uniform(1e-6, 0.05, 500)
    blocked = soil.ratchet_torque_n_m(lock - pen, 0.0, lock, RATCHET)
    assert np.all(blocked < 0)
    order = np.argsort(pen)
    assert np.all(np.diff(blocked[order]) <= 0)
    for thd in (-3.0, 0.0, 2.0):  # the stop damper never feeds energy in
        assert np.all(soil.ratchet_power_w(lock - pen, thd, lock, RATCHET) >= 0)


def test_ratchet_lock_follows_the_teeth_never_ahead_of_the_leg():
    path = np.concatenate([np.linspace(0, 0.45, 50), np.linspace(0.45, 0.1, 30), np.linspace(0.1, 0.6, 40)])
    theta_max = np.maximum.accumulate(path)
    lock = soil.ratchet_lock_rad(theta_max, RATCHET)
    assert np.all(np.diff(lock) >= 0) and np.all(lock <= theta_max)
    np.testing.assert_allclose(lock / RATCHET.pitch_rad, np.round(lock / RATCHET.pitch_rad), atol=1e-12)
    assert lock[-1] == pytest.approx(RATCHET.pitch_rad * np.floor(0.6 / RATCHET.pitch_rad))
    assert soil.ratchet_lock_rad(RATCHET.pitch_rad * 4, RATCHET) <= RATCHET.pitch_rad * 4


def test_preloaded_leg_released_is_held_by_the_ratchet():
    """1-DOF leg (inertia 1e-3 kg m^2) flung forward against the eq-1 spring: without a ratchet
    it returns to rest; with it, the pawl holds it at the last tooth passed."""
    inertia = 1.0e-3

    def run(ratchet: bool):
        state = {"max": 0.0}

        def f(t, y):
            th, thd = y
            lock = float(soil.ratchet_lock_rad(state["max"], RATCHET)) if ratchet else 0.0
            m = float(vrd.eq1_torque_n_m(th, EQ1))
            m += float(soil.stop_torque_n_m(th, thd, 0.0, soil.StopParams(1e3, 0.2)))
            if ratchet:
                m += float(soil.ratchet_torque_n_m(th, thd, lock, RATCHET))
            return [thd, -m / inertia]

        t, y, dt = 0.0, np.array([0.0, 40.0]), 2e-4
        hist = []
        while t < 0.3:  # the lock is updated between steps, as the exudyn pre-step does
            sol = solve_ivp(f, (t, t + dt), y, method="LSODA", rtol=1e-8, atol=1e-10)
            y = sol.y[:, -1]
            t += dt
            state["max"] = max(state["max"], y[0])
            hist.append(y[0])
        return np.array(hist), state["max"]

    free, top = run(False)
    held, top_r = run(True)
    assert top > np.radians(20) and free[-60:].min() < np.radians(0.5) and free[-1] < np.radians(3.0)
    lock = float(soil.ratchet_lock_rad(top_r, RATCHET))
    assert lock > np.radians(14) and held[-1] > lock - np.radians(0.5) and held.min() > -1e-3
