"""Seed 002 laws alone: vessel motion (eqs 1-5, Table 1), path-difference theory (eqs 6-12),
eq-14 contact and eq-15 friction, and the launcher-frame contact kinematics."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from flexland.physics import adapter_contact as ac
from flexland.physics import contact, vessel

FP = ac.StepFrictionParams(0.15, 0.10, 0.25e-3, 0.30e-3)   # Table 3 adapters (speeds swapped)
CP = contact.ContactParams(2855.0 * 1000.0**1.1, 1.1, 1e-4, 570.0)


# --- vessel motion -------------------------------------------------------------------------
def test_table1_modes_amplitudes_phases_and_period():
    for mode, dphi in ((1, 0.0), (2, -math.pi / 4), (3, -math.pi / 2)):
        m = vessel.table1_motion(mode)
        t = np.linspace(0.0, 14.0, 2801)
        a, b, _, _ = m.angles(t)
        assert np.max(np.abs(a)) == pytest.approx(math.radians(2.6), rel=1e-4)
        assert np.max(np.abs(b)) == pytest.approx(math.radians(1.1), rel=1e-4)
        assert m.roll_phase_rad - m.pitch_phase_rad == pytest.approx(dphi)
        np.testing.assert_allclose(m.angles(t + 7.0)[0], a, atol=1e-14)


def test_angular_rates_are_the_derivatives_and_omega_is_the_skew_of_rdot_rt():
    m = vessel.VesselMotion(0.05, 0.02, 7.0, 0.3, 1.2, ramp_time_s=5.0, heave_amplitude_m=0.4)
    t, h = np.linspace(0.5, 12.0, 40), 1e-6
    a, b, a_t, b_t = m.angles(t)
    ap, bp, _, _ = m.angles(t + h)
    am, bm, _, _ = m.angles(t - h)
    np.testing.assert_allclose(a_t, (ap - am) / (2 * h), rtol=1e-6, atol=1e-10)
    np.testing.assert_allclose(b_t, (bp - bm) / (2 * h), rtol=1e-6, atol=1e-10)
    r0, rp, rm = (vessel.rotation_matrix(m, s) for s in (t, t + h, t - h))
    skew = np.einsum("nij,nkj->nik", (rp - rm) / (2 * h), r0)
    omega = np.array(m.pose(t)[1]).T
    np.testing.assert_allclose(skew[:, 2, 1], omega[:, 0], atol=1e-8)
    np.testing.assert_allclose(skew[:, 0, 2], omega[:, 1], atol=1e-8)
    np.testing.assert_allclose(skew[:, 1, 0], omega[:, 2], atol=1e-8)
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", r0, r0), np.broadcast_to(np.eye(3), r0.shape),
                               atol=1e-14)
    z, z_t = m.heave(t)
    zp, zm = m.heave(t + h)[0], m.heave(t - h)[0]
    np.testing.assert_allclose(z_t, (zp - zm) / (2 * h), rtol=1e-6, atol=1e-9)


def test_ramp_starts_at_rest_and_reaches_full_amplitude():
    m = vessel.table1_motion(3, ramp_time_s=7.0)
    a, b, a_t, b_t = m.angles(np.array([0.0, 7.0 + 1.75]))
    assert a[0] == 0 and b[0] == 0 and a_t[0] == 0 and b_t[0] == 0
    assert a[1] == pytest.approx(math.radians(2.6))     # sin(pi/2) one quarter after the ramp


def test_eq3_is_an_exact_solution_of_eq2_without_damping():
    dof = vessel.LinearMotionDOF(inertia=4.0e9, damping=0.0, restoring=1.3e9)
    t, h = np.linspace(0.0, 30.0, 301), 1e-4
    args = (0.01, dof, 0.03, 7.0, 0.4)
    th = vessel.linear_response(t, *args)
    th_t = (vessel.linear_response(t + h, *args) - vessel.linear_response(t - h, *args)) / (2 * h)
    th_tt = (vessel.linear_response(t + h, *args) - 2 * th + vessel.linear_response(t - h, *args)) / h**2
    forcing = dof.restoring * 0.03 * np.cos(2 * np.pi / 7.0 * t + 0.4)
    res = dof.residual(th, th_t, th_tt, forcing)
    assert np.max(np.abs(res)) < 1e-5 * dof.restoring * 0.03


def test_eq3_free_part_decays_at_mu():
    dof = vessel.LinearMotionDOF(inertia=4.0e9, damping=8.0e8, restoring=1.3e9)
    t = np.array([0.0, dof.natural_period_s * 1.0])
    free = vessel.linear_response(t, 0.02, dof, 0.0, 7.0, 0.0)
    wr = math.sqrt((2 * math.pi / dof.natural_period_s) ** 2 - dof.decay_1_s**2)
    assert free[1] == pytest.approx(0.02 * math.exp(-dof.decay_1_s * t[1]) * math.cos(wr * t[1]))
    # the full eq 2 with damping: numerical solution approaches the damped free response
    sol = solve_ivp(lambda s, y: [y[1], -(dof.damping * y[1] + dof.restoring * y[0]) / dof.inertia],
                    (0, 40), [0.02, -dof.decay_1_s * 0.02], rtol=1e-10, atol=1e-12,
                    t_eval=np.linspace(0, 40, 81))
    np.testing.assert_allclose(sol.y[0], vessel.linear_response(sol.t, 0.02, dof, 0.0, 7.0, 0.0),
                               atol=1e-8)


# --- path-difference theory ----------------------------------------------------------------
@pytest.mark.parametrize("mode", [1, 2, 3])
def test_paper_projection_path_matches_rigid_rotation(mode):
    m = vessel.table1_motion(mode)
    t = np.linspace(0.0, 7.0, 3001)
    a, b, _, _ = m.angles(t)
    xe, ye = vessel.axis_point_path(m, t, 18.0)
    xp, yp = vessel.paper_projection_path(a, b, 18.0)
    # eqs 6-7 take the projection angles for the Euler angles: O(angle^3) apart (< 0.2 mm)
    assert np.max(np.hypot(xe - xp, ye - yp)) < 2e-4
    ok = (np.abs(a) > 1e-3) & (np.abs(b) > 1e-3)
    np.testing.assert_allclose(np.hypot(xp, yp)[ok], vessel.eq7_c(a[ok], b[ok], 18.0), rtol=1e-12)


def test_mode1_path_is_a_line_and_the_phase_difference_opens_an_ellipse():
    l, t = 18.0, np.linspace(0.0, 7.0, 4001)[:-1]
    areas = {}
    for mode in (1, 2, 3):
        m = vessel.table1_motion(mode)
        areas[mode] = vessel.enclosed_area(*vessel.axis_point_path(m, t, l))
    ar, ap = math.radians(2.6), math.radians(1.1)
    assert abs(areas[1]) < 1e-12
    assert areas[3] == pytest.approx(-math.pi * l * l * math.tan(ar) * math.tan(ap), rel=2e-3)
    assert areas[2] == pytest.approx(areas[3] * math.sin(math.pi / 4), rel=2e-3)
    # the envelope rectangle of Sec. 3.3: [-l sin 2.6, l sin 2.6] x [-l sin 1.1, l sin 1.1]
    x, y = vessel.axis_point_path(vessel.table1_motion(2), t, l)
    assert np.max(np.abs(y)) <= l * math.sin(ar) + 1e-12 and np.max(np.abs(x)) <= l * math.sin(ap) + 1e-12


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_torque_free_roll_per_cycle_is_the_path_area_over_l_squared(mode):
    m = vessel.table1_motion(mode)
    t = np.linspace(0.0, 7.0, 20001)[:-1]
    area = vessel.enclosed_area(*vessel.axis_point_path(m, t, 1.0))
    drift = vessel.torque_free_drift_rate(m) * m.period_s
    assert drift == pytest.approx(area, rel=1e-3, abs=1e-12)


# --- eq 14 contact and eq 15 friction -------------------------------------------------------
def test_eq15_coefficient_branches():
    vs, vd = FP.static_transition_velocity_m_s, FP.dynamic_transition_velocity_m_s
    assert ac.friction_magnitude(0.0, FP) == 0.0
    assert ac.friction_magnitude(vs, FP) == pytest.approx(0.15)
    assert ac.friction_magnitude(np.array([vd, 2 * vd, 1.0]), FP) == pytest.approx([0.10] * 3)
    h = 1e-9
    assert ac.friction_magnitude(h, FP) / h == pytest.approx(1.5 * 0.15 / vs, rel=1e-6)
    v = np.linspace(-3 * vd, 3 * vd, 20001)
    mu = ac.friction_coefficient(v, FP)
    np.testing.assert_allclose(mu, -ac.friction_coefficient(-v, FP), atol=1e-15)   # odd
    assert np.all(mu * v <= 0)                                    # opposes the slip
    assert np.max(np.abs(np.diff(mu))) < 1e-3                     # continuous on a fine grid
    # the middle branch of eq 15: -STEP(|V|, V_s, mu_s, V_d, mu_d) sign(V)
    mid = (np.abs(v) > vs) & (np.abs(v) < vd)
    u = (np.abs(v[mid]) - vs) / (vd - vs)
    np.testing.assert_allclose(mu[mid], -np.sign(v[mid]) * (0.15 - 0.05 * u * u * (3 - 2 * u)))
    # the stiction branch: STEP(V, -V_s, mu_s, V_s, -mu_s)
    st = np.abs(v) <= vs
    u = (v[st] + vs) / (2 * vs)
    np.testing.assert_allclose(mu[st], 0.15 - 0.30 * u * u * (3 - 2 * u), atol=1e-15)
    with pytest.raises(ValueError):
        ac.StepFrictionParams(0.15, 0.1, 0.3e-3, 0.25e-3)   # Table 3 literally: V_s > V_d


def test_normal_force_never_pulls_and_friction_is_bounded_by_mu_n():
    rng = np.random.default_rng(4)
    g = rng.uniform(-2e-3, 5e-3, 5000)
    g_t = rng.normal(0.0, 0.5, 5000)
    n = contact.impact_force_n(g, g_t, CP)
    assert np.all(n >= 0) and np.all(n[g <= 0] == 0)
    slip = rng.normal(0.0, 1e-3, (3, 5000)) * rng.choice([1e-3, 1.0, 1e3], 5000)
    f = np.array(ac.friction_force_2d(list(slip), n, FP))
    mag = np.linalg.norm(f, axis=0)
    assert np.all(mag <= 0.15 * n * (1 + 1e-12))
    assert np.all(np.einsum("ij,ij->j", f, slip) <= 0)            # dissipative
    fast = np.linalg.norm(slip, axis=0) > FP.dynamic_transition_velocity_m_s
    np.testing.assert_allclose(mag[fast], 0.10 * n[fast], rtol=1e-9)


def _block_on_incline(theta_deg, t_end=2.0):
    """1-D block on an incline with eq-15 friction: x'' = g sin - mu(x') g cos (down-slope +)."""
    g, th = 9.8, math.radians(theta_deg)

    def rhs(_, y):
        return [y[1], g * math.sin(th) + ac.friction_coefficient(y[1], FP) * g * math.cos(th)]

    return solve_ivp(rhs, (0, t_end), [0.0, 0.0], method="Radau", rtol=1e-9, atol=1e-12,
                     max_step=0.01)


def test_stick_below_vs_on_an_incline_and_slide_above_mu_s():
    # tan(theta) = 0.12 < mu_s: regularised stick, the creep speed solves m(v) = tan(theta) < mu_s
    stick = _block_on_incline(math.degrees(math.atan(0.12)))
    v_end = stick.y[1, -1]
    assert 0 < v_end < FP.static_transition_velocity_m_s
    assert ac.friction_magnitude(v_end, FP) == pytest.approx(0.12, rel=1e-6)
    assert stick.y[0, -1] < 1e-3                                      # < 1 mm in 2 s
    # tan(theta) = 0.2 > mu_s: slides with g (sin - mu_d cos)
    slide = _block_on_incline(math.degrees(math.atan(0.2)))
    th = math.atan(0.2)
    a = (slide.y[1, -1] - slide.y[1, len(slide.t) // 2]) / (slide.t[-1] - slide.t[len(slide.t) // 2])
    assert a == pytest.approx(9.8 * (math.sin(th) - 0.10 * math.cos(th)), rel=1e-4)


# --- contact kinematics in the launcher frame ------------------------------------------------
def test_a_point_fixed_to_the_launcher_does_not_slip():
    m = vessel.VesselMotion(0.045, 0.019, 7.0, 0.0, 1.57, heave_amplitude_m=0.3)
    rng = np.random.default_rng(0)
    for t in rng.uniform(0, 20, 10):
        pose = m.pose(t)
        rot = np.array(pose[0], float)
        local = rng.normal(size=3) * 5
        p = rot @ local + np.array(pose[2], float)
        v = np.cross(pose[1], rot @ local) + np.array(pose[3], float)
        q, w = ac.relative_state(list(p), list(v), pose)
        np.testing.assert_allclose(q, local, atol=1e-12)
        np.testing.assert_allclose(w, 0.0, atol=1e-12)


def test_adapter_and_pad_forces_point_the_right_way():
    # adapter at +x pressed 1 mm into a guideway of radius 1.4 m, sliding along +y
    f, n, g, g_t, s = ac.adapter_force_local([1.401, 0.0, 3.0], [0.0, 0.01, 0.0], 1.4, CP, FP)
    assert g == pytest.approx(1e-3) and n == pytest.approx(CP.stiffness_n_m_r * 1e-3**1.1)
    assert f[0] == pytest.approx(-n) and f[1] == pytest.approx(-0.10 * n) and f[2] == 0
    # pad point 2 mm into the pad, moving down (closing): damping adds; sliding -x
    fp_, n2, g2, g2_t, _ = ac.pad_force_local([1.0, 0.0, 7.998], [-0.01, 0.0, -0.001], 8.0, CP, FP)
    assert g2 == pytest.approx(2e-3) and g2_t == pytest.approx(1e-3)
    assert n2 == pytest.approx(CP.stiffness_n_m_r * 2e-3**1.1 + CP.max_damping_n_s_m * 1e-3)
    assert fp_[2] == pytest.approx(n2) and fp_[0] == pytest.approx(0.10 * n2)
