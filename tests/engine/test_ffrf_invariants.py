"""FFRF invariants, restricted basis and modal damping (numpy side, checked against exudyn)."""
import numpy as np
import pytest
import scipy.linalg as sla

from flexland.engine.exudyn.ffrf_invariants import (compute_invariants, fit_interface_rigid_motion,
                                                    modal_damping_matrix, restricted_basis, skew_stack)
from tests.support.ffrf_testmodels import exudyn_reference_invariants


@pytest.fixture(scope="module")
def exudyn_reference(beam):
    return exudyn_reference_invariants(beam)


def test_skew_stack_matches_exudyn(rng, exudyn_reference):
    ComputeSkewMatrix = exudyn_reference["skew_function"]
    v = rng.normal(size=12)
    V = rng.normal(size=(12, 3))
    assert np.array_equal(skew_stack(v), ComputeSkewMatrix(v))
    assert np.array_equal(skew_stack(V), ComputeSkewMatrix(V))


def test_invariants_match_exudyn_interface(beam, exudyn_reference):
    cms = exudyn_reference
    inv = compute_invariants(beam.nodes_m, beam.mass_matrix, beam.stiffness_matrix, beam.mode_basis)
    pairs = {"mass_reduced": "massMatrixReduced", "stiffness_reduced": "stiffnessMatrixReduced",
             "inertia_ref_kg_m2": "inertiaLocal", "center_of_mass_m": "chiU",
             "mPsiTildePsi": "mPsiTildePsi", "mPsiTildePsiTilde": "mPsiTildePsiTilde",
             "mPhitTPsi": "mPhitTPsi", "mPhitTPsiTilde": "mPhitTPsiTilde",
             "mXRefTildePsi": "mXRefTildePsi", "mXRefTildePsiTilde": "mXRefTildePsiTilde"}
    for ours, theirs in pairs.items():
        a, b = getattr(inv, ours), cms[theirs]
        assert np.abs(a - b).max() <= 1e-10 * max(np.abs(b).max(), 1e-12), ours
    assert inv.mass_kg == pytest.approx(float(cms["totalMass"]), rel=1e-12)
    assert inv.mass_kg == pytest.approx(beam.mass_kg, rel=1e-12)


def test_restricted_basis_reproduces_interface_rigid_motion(beam):
    rb = restricted_basis(beam.nodes_m, beam.mode_basis, beam.interfaces, output_node_indices=[0, 5])
    for itf in beam.interfaces:
        local = rb.interface_nodes[itf.name]
        w = rb.interface_weights[itf.name]
        assert np.allclose(w @ rb.reference_positions_m[local], itf.reference_point_m, atol=1e-14)
        full = fit_interface_rigid_motion(beam.nodes_m, beam.mode_basis, itf.node_indices)
        virt = fit_interface_rigid_motion(rb.reference_positions_m, rb.mode_basis, local)
        scale = np.abs(full.translation).max() + np.abs(full.rotation).max() + 1e-300
        assert np.abs(virt.translation - full.translation).max() < 1e-12 * scale
        assert np.abs(virt.rotation - full.rotation).max() < 1e-12 * scale
        assert full.rigidity_residual < 1e-10  # RBE2: the interface moves rigidly in every mode
    assert np.array_equal(rb.mode_basis[3 * rb.output_nodes[5]:3 * rb.output_nodes[5] + 3], beam.mode_basis[15:18])


@pytest.mark.parametrize("zeta", [0.02, 0.1])
def test_modal_damping_gives_requested_ratio(beam, zeta):
    inv = compute_invariants(beam.nodes_m, beam.mass_matrix, beam.stiffness_matrix, beam.mode_basis)
    M, K = inv.mass_reduced, inv.stiffness_reduced
    D = modal_damping_matrix(M, K, zeta)
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
    lam = sla.eigvals(A)
    lam = lam[lam.imag > 0]
    ratios = -lam.real / np.abs(lam)
    assert np.allclose(ratios, zeta, rtol=1e-6)
