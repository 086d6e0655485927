"""Issue axial: ``ffrf_stiffening_setup.beam_stiffening`` (K_G, r, k_a and the section EI of a
beam-like part) against beam-column theory, on the 1 m steel bar of ``tests/engine/conftest.py``
(40 x 40 mm, clamped-interface CB basis: the bar is a cantilever clamped at end_a).

Static, linear algebra only (no exudyn): the tangent stiffness of the stiffened body at the
pre-stressed state q0 (axial tip load P) is K_red - J(q0), J = ``axial_stiffening_jacobian``.
- zero force: the term adds nothing at q = 0 (J(0) = 0) and only the fourth-order membrane energy
  k_a (int w'^2 / 2)^2 / 2 of a lateral deflection;
- tension: the cantilever's lateral tip stiffness rises as P / (L - tanh(kL)/k) (~ 3EI/L^3 + 6P/5L);
- compression: K_red - P K_G goes singular at the cantilever's Euler load pi^2 EI / (4 L^2).
"""
import numpy as np
import pytest
import scipy.linalg as sla

from flexland.engine.exudyn.ffrf_invariants import axial_stiffening_jacobian
from flexland.engine.exudyn.ffrf_stiffening_setup import beam_stiffening, section_bending_stiffness
from flexland.fem.part import Material, Part

AXIAL, LATERAL = 0, 1  # CB columns 0..5: end_b's RBE2 motion (x along the bar, y lateral)


def bar_part(spec, **kw) -> Part:
    mat = Material(spec.youngs_modulus_pa, spec.poisson_ratio, spec.density_kg_m3)
    return Part(name="bar", shape="box", length_m=spec.length_m, material=mat, mesh_size_m=0.1,
                width_m=spec.width_m, height_m=spec.height_m, **kw)


@pytest.fixture(scope="module")
def bar(beam):
    spec = beam.meta["spec"]
    st = beam_stiffening(beam, bar_part(spec))
    psi = beam.mode_basis
    k_red = psi.T @ (beam.stiffness_matrix @ psi)
    return {"st": st, "k": 0.5 * (k_red + k_red.T), "ei": spec.youngs_modulus_pa * spec.width_m ** 4 / 12.0,
            "spec": spec}


def prestressed_state(bar, p_n: float) -> np.ndarray:
    """q0 of the linear body under an axial tip force p_n (tension > 0) at end_b."""
    f = np.zeros(len(bar["k"]))
    f[AXIAL] = p_n
    return np.linalg.solve(bar["k"], f)


def lateral_tip_stiffness(k_t: np.ndarray) -> float:
    return 1.0 / np.linalg.solve(k_t, np.eye(len(k_t))[LATERAL])[LATERAL]


def test_section_and_scales(bar):
    st, ei, length = bar["st"], bar["ei"], bar["spec"].length_m
    assert st.length_m == pytest.approx(length, rel=1e-12)
    assert st.bending_stiffness_n_m2 == pytest.approx((ei, ei), rel=1e-12)
    ea = bar["spec"].youngs_modulus_pa * bar["spec"].width_m * bar["spec"].height_m
    assert st.axial_stiffness_n_m == pytest.approx(ea / length, rel=1e-12)
    sc = st.euler_scales_n()
    assert sc["three_ei_l2_n"] == pytest.approx(3 * ei / length ** 2) and sc["pi2_ei_l2_n"] > sc["three_ei_l2_n"]


def test_section_bending_stiffness_of_tube_and_hollow_box():
    mat = Material(2.0e11, 0.3, 7800.0)
    tube = Part(name="t", shape="tube", length_m=1.0, material=mat, mesh_size_m=0.05, outer_radius_m=0.05,
                wall_thickness_m=0.01)
    i_tube = np.pi / 4 * (0.05 ** 4 - 0.04 ** 4)
    assert section_bending_stiffness(tube, 0.5) == pytest.approx((1e11 * i_tube,) * 2, rel=1e-12)
    box = Part(name="b", shape="box", length_m=1.0, material=mat, mesh_size_m=0.05, width_m=0.1, height_m=0.04,
               wall_thickness_m=0.005)
    i_weak = (0.1 * 0.04 ** 3 - 0.09 * 0.03 ** 3) / 12  # bending across the 40 mm height
    i_strong = (0.04 * 0.1 ** 3 - 0.03 * 0.09 ** 3) / 12
    assert section_bending_stiffness(box) == pytest.approx((2e11 * i_weak, 2e11 * i_strong), rel=1e-12)


def test_axial_force_row_gives_the_applied_tension(bar):
    p = 0.5 * bar["st"].euler_scales_n()["three_ei_l2_n"]
    q0 = prestressed_state(bar, p)
    assert bar["st"].axial_force(q0, stiffened=False)[0] == pytest.approx(p, rel=0.01)
    # the slope term is second order: no lateral slopes under pure tension
    assert bar["st"].axial_force(q0)[0] == pytest.approx(bar["st"].axial_force(q0, stiffened=False)[0], rel=1e-6)


def test_zero_axial_force_changes_nothing(bar):
    st = bar["st"]
    m = len(bar["k"])
    assert np.abs(axial_stiffening_jacobian(np.zeros(m), st.geometric_stiffness, st.axial_force_row,
                                            st.axial_stiffness_n_m)).max() == 0.0
    # a lateral tip deflection delta = L/1000 with no axial load: U_G is the fourth-order membrane
    # energy of the chord shortening s = int w'^2 / 2 = 0.6 delta^2 / L (cubic cantilever line),
    # U_G = k_a s^2 / 2, ~1e-3 of the bending energy here (EA L^2 / EI large), not a second-order term
    length = bar["spec"].length_m
    q = np.linalg.solve(bar["k"], np.eye(m)[LATERAL])
    q *= 1e-3 * length / q[LATERAL]
    u_g = float(st.energy(q)[0])
    delta = 1e-3 * length
    assert u_g == pytest.approx(0.5 * st.axial_stiffness_n_m * (0.6 * delta ** 2 / length) ** 2, rel=0.05)
    assert float(st.energy(2.0 * q)[0]) == pytest.approx(16.0 * u_g, rel=1e-9)
    assert u_g < 2e-3 * (0.5 * q @ bar["k"] @ q)


@pytest.mark.parametrize("load", [1.0, 3.0])  # P in units of EI/L^2
def test_tension_stiffens_the_cantilever_as_a_beam_column(bar, load):
    st, ei, length = bar["st"], bar["ei"], bar["spec"].length_m
    p = load * ei / length ** 2
    q0 = prestressed_state(bar, p)
    jac = axial_stiffening_jacobian(q0, st.geometric_stiffness, st.axial_force_row, st.axial_stiffness_n_m)
    k0 = lateral_tip_stiffness(bar["k"])
    kp = lateral_tip_stiffness(bar["k"] - jac)
    kk = np.sqrt(p / ei)
    exact = p / (length - np.tanh(kk * length) / kk) / (3 * ei / length ** 3)  # k(P) / k(0), beam column
    assert kp / k0 == pytest.approx(exact, rel=0.02)
    assert kp / k0 - 1.0 == pytest.approx(0.4 * load, rel=0.25)  # ~ (6 P / 5 L) / (3 EI / L^3)
    # without the term the linear body does not see the tension at all
    assert lateral_tip_stiffness(bar["k"]) == pytest.approx(k0, rel=1e-12)


def test_compression_buckles_at_the_cantilever_euler_load(bar):
    st, ei, length = bar["st"], bar["ei"], bar["spec"].length_m
    # K - P K_G singular: largest mu of K_G x = mu K x is 1 / P_cr
    mu = sla.eigh(st.geometric_stiffness, bar["k"], eigvals_only=True)
    p_cr = 1.0 / mu.max()
    assert p_cr == pytest.approx(np.pi ** 2 * ei / (4 * length ** 2), rel=0.03)
    # and the tangent lateral stiffness at 90 % of it has dropped to ~ 1/10 (beam column: 1 - P/P_cr)
    q0 = prestressed_state(bar, -0.9 * p_cr)
    jac = axial_stiffening_jacobian(q0, st.geometric_stiffness, st.axial_force_row, st.axial_stiffness_n_m)
    ratio = lateral_tip_stiffness(bar["k"] - jac) / lateral_tip_stiffness(bar["k"])
    assert 0.0 < ratio < 0.2
