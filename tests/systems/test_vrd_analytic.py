"""The analytic model of the VRD lander (engine scipy, eqs 7-10) against its analytic limits.

With rigid sand and a massless leg the two-coordinate model becomes the paper's 1-DOF model in
theta (the pad point fixed vertically): energy conservation then gives the maximum leg rotation
in closed form without friction, and the 1-DOF ODE with friction (the pad sliding out against
mu N) gives it with friction."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from flexland.analysis.runs import simulate
from flexland.case import load_case
from flexland.errors import UserInputError
from flexland.physics import soil
from flexland.systems.registry import get_system

SPEC = get_system("vrd_lander")
# rigid sand, a nearly massless leg, no spring stiffness (M = M0 beyond ~0.4 deg)
LIMIT = {"soil.stiffness_n_m_delta": 1.0e6, "soil.damping_n_s_m": 40.0,
         "leg.mass_kg": 1e-3, "leg.inertia_normal_kg_m2": 1e-9, "vrd.spring_stiffness_n_m": 0.0,
         "simulation.end_time_s": 0.15, "simulation.output_step_s": 1e-4}


def _limit_case(**extra):
    return load_case("vrd_flat", {**LIMIT, **extra})


def _one_dof_max_rotation(case, friction: bool) -> float:
    """The 1-DOF model: z = l sin(phi_r - theta), N l (cos phi - mu sin phi) = M0 with mu the
    regularised eq-12 coefficient of the pad's slip speed l sin(phi) theta',
    (m/3) z'' = N - (m/3) g; pad stopped at touchdown (massless leg: no impact loss)."""
    sp = case.soil.params(analytic=True)
    l = case.leg.length_conservative_m
    phi_r = math.radians(case.leg.rest_angle_deg)
    m3 = case.structure.total_mass_kg() / 3.0
    g, m0 = case.drop.gravity_m_s2, case.vrd.preload_torque_n_m

    def f(t, y):
        th, thd = y
        phi = phi_r - th
        c, s = math.cos(phi), math.sin(phi)
        mu = float(soil.friction_magnitude_coefficient(l * s * thd, sp)) if friction else 0.0
        n = m0 / (l * (c - mu * s))
        zdd = n / m3 - g
        # z'' = -l sin(phi) theta'^2 - l cos(phi) theta''
        return [thd, (-zdd - l * s * thd**2) / (l * c)]

    def stop(t, y):
        return y[1]
    stop.terminal, stop.direction = True, -1
    v0 = case.drop.touchdown_velocity_m_s()
    sol = solve_ivp(f, (0, 1.0), [0.0, v0 / (l * math.cos(phi_r))], events=stop, rtol=1e-10, atol=1e-12)
    return float(sol.y_events[0][0][0])


def test_frictionless_limit_matches_the_energy_balance_in_closed_form():
    case = _limit_case(**{"soil.static_friction": 1e-9, "soil.kinetic_friction": 1e-9})
    res = simulate(case, model="analytic_lc", engine="scipy")
    l = case.leg.length_conservative_m
    phi_r = math.radians(case.leg.rest_angle_deg)
    m3 = case.structure.total_mass_kg() / 3.0
    g, m0, v0 = case.drop.gravity_m_s2, case.vrd.preload_torque_n_m, case.drop.touchdown_velocity_m_s()
    ma = case.leg.mass_kg  # 0.6 % of m/3: its weight works on the stroke, its impact KE is lost
    # 1/2 (m/3) v0^2 + (m/3 + m_a/2) g l (sin phi_r - sin(phi_r - th)) = M0 th  (U_VRD -> M0 th)
    th_max = brentq(lambda th: 0.5 * m3 * v0**2 + (m3 + 0.5 * ma) * g * l
                    * (math.sin(phi_r) - math.sin(phi_r - th)) - m0 * th, 1e-3, 1.5)
    # the 1 g leg's motion adds +0.55 % (measured: +0.12 % with 0.2 g, i.e. -> 0 with m_a)
    assert float(np.max(res["leg_rotation_1"])) == pytest.approx(th_max, rel=8e-3)
    # mid-stroke the pad force is the quasi-static M0 / (l cos phi)
    i = int(np.argmax(res["leg_rotation_1"] > 0.5 * th_max))
    phi = phi_r - res["leg_rotation_1"][i]
    assert res["contact_force_1"][i] == pytest.approx(m0 / (l * math.cos(phi)), rel=0.02)


def test_friction_limit_matches_the_one_dof_model():
    case = _limit_case()
    res = simulate(case, model="analytic_lc", engine="scipy")
    expected = _one_dof_max_rotation(case, friction=True)
    assert float(np.max(res["leg_rotation_1"])) == pytest.approx(expected, rel=0.02)
    # and friction matters: the frictionless stroke is much longer
    assert _one_dof_max_rotation(case, friction=False) > 1.15 * expected


def test_nominal_runs_conserve_energy_and_lm_lands_softer():
    case = load_case("vrd_flat", {"simulation.end_time_s": 0.2})
    out = {}
    for model in ("analytic_lc", "analytic_lm"):
        res = simulate(case, model=model, engine="scipy")
        rel = np.max(np.abs(res["energy_error"])) / SPEC.impact_energy_j(case)
        assert rel < 1e-6, (model, rel)
        i_top = int(np.argmax(res["leg_rotation_1"]))
        sl = slice(int(0.02 / 1e-4), i_top)  # the stroke after the touchdown transient
        out[model] = (float(np.degrees(res["leg_rotation_1"][i_top])),
                      float(np.median(res["accel_lowpass"][sl])) / 9.80665)
    # leg.rest_angle_deg is calibrated on the multibody model (30 deg); the analytic point pad
    # on the same contact line, with eq 1 and friction, opens less (measured 22-23 deg)
    assert 15.0 < out["analytic_lc"][0] < 30.0
    # the longer lever of l_m: lower deceleration, more rotation (the paper's trend)
    assert out["analytic_lm"][1] < out["analytic_lc"][1] and out["analytic_lm"][0] > out["analytic_lc"][0]


def test_analytic_model_refuses_a_slope():
    with pytest.raises(UserInputError, match="slope"):
        simulate(load_case("vrd_flat", {"drop.slope_deg": 10.0}), model="analytic_lc", engine="scipy")
