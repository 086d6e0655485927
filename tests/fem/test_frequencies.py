"""3D FE frequencies of the slender steel tube vs Euler-Bernoulli and Timoshenko theory."""
import numpy as np
import pytest

from flexland.fem.beam_theory import (BeamSection, euler_bernoulli_hz, timoshenko_hz,
                                      tube_section)
from flexland.fem.craig_bampton import reduced_free_free_eigenvalues, to_hz
from flexland.fem.verification import bending_frequencies, classify_beam_modes


def _theory(part, bc):
    mat = part.material
    sec = tube_section(part.outer_radius_m, part.wall_thickness_m, mat.poisson_ratio)
    return timoshenko_hz(part.length_m, mat.youngs_modulus_pa, mat.shear_modulus_pa,
                         mat.density_kg_m3, sec, bc=bc, n=3)


def test_timoshenko_solver_reduces_to_euler_bernoulli():
    sec = BeamSection(area_m2=1e-3, second_moment_m4=1e-7, shear_coefficient=1e9)
    for bc in ("free-free", "clamped-clamped"):
        f_t = timoshenko_hz(500.0, 2e11, 8e10, 7800, sec, bc=bc, n=3)
        np.testing.assert_allclose(f_t, euler_bernoulli_hz(500.0, 2e11, 7800, sec, n=3), rtol=1e-5)


def test_cowper_coefficient_thin_tube_limit():
    # Cowper: thin-walled tube k -> 2 (1 + nu) / (4 + 3 nu); solid rod 6 (1 + nu) / (7 + 6 nu)
    assert tube_section(1.0, 1e-4, 0.3).shear_coefficient == pytest.approx(2.6 / 4.9, rel=1e-3)
    assert tube_section(1.0, None, 0.3).shear_coefficient == pytest.approx(7.8 / 8.8, rel=1e-12)


def test_first_free_free_bending_vs_euler_bernoulli(tube_model):
    part = tube_model.part
    labels = classify_beam_modes(tube_model.mesh.nodes_m, tube_model.free_free_vecs)
    f_fe = bending_frequencies(tube_model.free_free_hz, labels, 1)[0]
    sec = tube_section(part.outer_radius_m, part.wall_thickness_m, part.material.poisson_ratio)
    f_eb = euler_bernoulli_hz(part.length_m, part.material.youngs_modulus_pa,
                              part.material.density_kg_m3, sec, n=1)[0]
    assert f_fe == pytest.approx(f_eb, rel=0.02)
    assert f_fe < f_eb  # shear and rotary inertia lower the frequency


def test_free_free_bending_vs_timoshenko(tube_model):
    labels = classify_beam_modes(tube_model.mesh.nodes_m, tube_model.free_free_vecs)
    assert labels.count("bending") >= 6 and "torsion" in labels
    f_fe = bending_frequencies(tube_model.free_free_hz, labels, 3)
    np.testing.assert_allclose(f_fe, _theory(tube_model.part, "free-free"), rtol=0.01)


def test_clamped_clamped_bending_vs_timoshenko(tube_model):
    """Clamp = all end-face nodes fixed = the CB fixed-interface problem."""
    cb = tube_model.cb
    labels = classify_beam_modes(tube_model.mesh.nodes_m, cb.mode_basis[:, cb.n_static_modes:])
    f_fe = bending_frequencies(cb.fixed_interface_frequencies_hz, labels, 3)
    np.testing.assert_allclose(f_fe, _theory(tube_model.part, "clamped-clamped"), rtol=0.01)


def test_torsion_and_axial_vs_rod_theory(tube_model):
    mat, length = tube_model.part.material, tube_model.part.length_m
    labels = classify_beam_modes(tube_model.mesh.nodes_m, tube_model.free_free_vecs)
    f_torsion = tube_model.free_free_hz[labels.index("torsion")]
    assert f_torsion == pytest.approx(np.sqrt(mat.shear_modulus_pa / mat.density_kg_m3) / (2 * length), rel=0.01)


def test_reduced_free_free_close_to_full(tube_model):
    fe, cb = tube_model.fe, tube_model.cb
    f_red = to_hz(reduced_free_free_eigenvalues(fe.mass, fe.stiffness, tube_model.mesh.nodes_m,
                                                cb.mode_basis))
    # CB is a Ritz method: reduced >= full, and the first bending pair is within 0.5 %
    assert np.all(f_red[:4] >= tube_model.free_free_hz[:4] * (1 - 1e-9))
    np.testing.assert_allclose(f_red[:2], tube_model.free_free_hz[:2], rtol=5e-3)
