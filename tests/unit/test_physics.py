"""Force laws at hand-computed points, sign conventions, continuity, vectorisation."""
import numpy as np
import pytest

from flexland.physics import contact, friction, oleo
from flexland.physics.mathops import step_cubic

P = oleo.OleoParams(
    air_area_m2=7.854e-3, precharge_pressure_pa=1.4e6, atmospheric_pressure_pa=101325.0,
    air_height_m=0.30, polytropic_exponent=1.10, oil_density_kg_m3=870.0,
    hydraulic_area_m2=7.854e-3, discharge_coefficient=0.70,
    orifice_area_compression_m2=1.8e-4, orifice_area_extension_m2=1.2e-4,
    seal_friction_n=300.0, friction_velocity_scale_m_s=0.01,
    end_stop_stiffness_n_m=5e7, max_stroke_m=0.185)
C = contact.ContactParams(1e9, 1.5, 1e-4, 2e5)


def test_air_spring_hand_values():
    # s = 0: A (P0 - Patm) = 7.854e-3 * 1298675 = 10199.8 N
    assert oleo.air_spring_force_n(0.0, P) == pytest.approx(7.854e-3 * (1.4e6 - 101325), rel=1e-12)
    # s = 0.15: (0.3/0.15)^1.1 = 2.1435469
    expected = 7.854e-3 * (1.4e6 * 2.0**1.1 - 101325)
    assert oleo.air_spring_force_n(0.15, P) == pytest.approx(expected, rel=1e-12)


def test_air_spring_energy_is_integral_of_force():
    s = np.linspace(0, 0.18, 20001)
    f = oleo.air_spring_force_n(s, P)
    numeric = np.trapezoid(f, s)
    assert oleo.air_spring_energy_j(0.18, P) == pytest.approx(numeric, rel=1e-7)


def test_orifice_damping_signs_and_areas():
    base = 870 * (7.854e-3) ** 3 / (2 * 0.49)
    assert oleo.orifice_damping_force_n(2.0, P) == pytest.approx(base * 4 / 1.8e-4**2, rel=1e-12)
    assert oleo.orifice_damping_force_n(-2.0, P) == pytest.approx(-base * 4 / 1.2e-4**2, rel=1e-12)
    assert oleo.orifice_damping_force_n(0.0, P) == 0.0
    # the force always opposes the stroke rate: dissipative
    v = np.linspace(-3, 3, 101)
    assert np.all(oleo.buffer_dissipated_power_w(v, P) >= 0)


def test_orifice_damping_continuous_at_zero_rate():
    eps = 1e-9
    assert abs(oleo.orifice_damping_force_n(eps, P) - oleo.orifice_damping_force_n(-eps, P)) < 1e-6


def test_seal_friction_and_end_stops():
    assert oleo.seal_friction_force_n(1.0, P) == pytest.approx(300.0, rel=1e-12)
    assert oleo.seal_friction_force_n(-1.0, P) == pytest.approx(-300.0, rel=1e-12)
    assert oleo.end_stop_force_n(0.1, P) == 0.0
    assert oleo.end_stop_force_n(-0.001, P) == pytest.approx(-5e4)
    assert oleo.end_stop_force_n(0.186, P) == pytest.approx(5e4)


def test_buffer_force_is_sum_and_vectorised():
    s = np.array([0.0, 0.05, 0.19])
    v = np.array([1.0, -0.5, 0.0])
    total = oleo.buffer_force_n(s, v, P)
    parts = (oleo.air_spring_force_n(s, P) + oleo.orifice_damping_force_n(v, P)
             + oleo.seal_friction_force_n(v, P) + oleo.end_stop_force_n(s, P))
    assert total.shape == (3,)
    np.testing.assert_allclose(total, parts, rtol=1e-14)


def test_step_cubic_values_and_smoothness():
    assert step_cubic(-1.0, 0, 0, 1, 5) == 0
    assert step_cubic(2.0, 0, 0, 1, 5) == 5
    assert step_cubic(0.5, 0, 0, 1, 5) == pytest.approx(2.5)
    x = np.linspace(-0.5, 1.5, 4001)
    y = step_cubic(x, 0, 0, 1, 1)
    slope = np.diff(y) / np.diff(x)
    assert np.max(np.abs(np.diff(slope))) < 1e-2  # C1: no jump in slope at the ends


def test_impact_contact_hand_values_and_no_pull():
    g = 1e-3
    assert contact.impact_force_n(g, 0.0, C) == pytest.approx(1e9 * g**1.5)
    # beyond d_max full damping
    assert contact.impact_force_n(g, 0.5, C) == pytest.approx(1e9 * g**1.5 + 2e5 * 0.5)
    # half of d_max -> half of c_max (STEP midpoint)
    assert contact.impact_force_n(5e-5, 1.0, C) == pytest.approx(1e9 * 5e-5**1.5 + 1e5)
    # separated or pulling: zero force, never adhesive
    assert contact.impact_force_n(-1e-3, -1.0, C) == 0.0
    assert contact.impact_force_n(1e-5, -100.0, C) == 0.0


def test_friction_curve_continuous_odd_and_limits():
    fp = friction.FrictionParams(0.6, 0.5, 0.01, 0.1)
    v = np.linspace(-0.3, 0.3, 6001)
    mu = friction.friction_coefficient(v, fp)
    np.testing.assert_allclose(mu, -friction.friction_coefficient(-v, fp), atol=1e-14)  # odd
    assert np.max(np.abs(np.diff(mu))) < 0.01  # continuous, including through v = 0
    assert friction.friction_coefficient(0.0, fp) == 0.0
    assert friction.friction_coefficient(0.01, fp) == pytest.approx(-0.6)
    assert friction.friction_coefficient(0.2, fp) == pytest.approx(-0.5)
    assert friction.friction_force_n(-0.2, 1000.0, fp) == pytest.approx(500.0)
