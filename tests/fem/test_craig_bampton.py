"""Craig-Bampton basis structure and a CB-vs-full transient (end impulse, Newmark)."""
import numpy as np
import scipy.sparse as sp

from flexland.fem.craig_bampton import interface_dofs
from flexland.fem.verification import half_sine, newmark, rbe2_constrained_model


def test_basis_follows_exudyn_rbe2_convention(tube_model):
    cb, sets, nodes = tube_model.cb, tube_model.sets, tube_model.mesh.nodes_m
    assert cb.n_static_modes == 6 and cb.mode_basis.shape[1] == 6 + 12
    dof_a, dof_b = interface_dofs([sets["end_a"]]), interface_dofs([sets["end_b"]])
    phi = cb.mode_basis
    assert np.abs(phi[dof_a]).max() == 0.0  # first interface's rigid modes dropped
    assert np.abs(phi[dof_b, 6:]).max() == 0.0  # fixed-interface modes vanish on interfaces
    ub = phi[dof_b, :6].reshape(-1, 3, 6)
    np.testing.assert_allclose(ub[:, :, 0], np.tile([1.0, 0, 0], (ub.shape[0], 1)))
    d = nodes[sets["end_b"]] - cb.reference_points_m[1]
    np.testing.assert_allclose(ub[:, :, 5], np.stack([d[:, 1], -d[:, 0], 0 * d[:, 0]], 1))  # Skew(d) e_z
    m_ii = phi[:, 6:].T @ (tube_model.fe.mass @ phi[:, 6:])
    np.testing.assert_allclose(m_ii, np.eye(12), atol=1e-8)
    k_ii = phi[:, 6:].T @ (tube_model.fe.stiffness @ phi[:, 6:])
    np.testing.assert_allclose(np.diag(k_ii), cb.fixed_interface_eigenvalues, rtol=1e-7)
    # static modes are K-orthogonal to the fixed-interface modes
    k_si = phi[:, :6].T @ (tube_model.fe.stiffness @ phi[:, 6:])
    assert np.abs(k_si).max() < 1e-6 * np.abs(k_ii).max()


def _transient(tube_model, mode_counts, dt=2e-4, n_steps=120):
    fe, sets, nodes = tube_model.fe, tube_model.sets, tube_model.mesh.nodes_m
    full = rbe2_constrained_model(fe.mass, fe.stiffness, nodes, sets["end_a"], sets["end_b"])
    mid = int(np.argmin(np.linalg.norm(nodes - [0.04, 0.0, 1.0], axis=1)))
    pulse = half_sine(2000.0, 2e-3)  # lateral end impulse, N
    nq = full.mass.shape[0]
    outs = sp.vstack([sp.csr_matrix(([1.0], ([0], [0])), shape=(1, nq)),
                      full.transform[3 * mid:3 * mid + 1]]).tocsr()
    y_full = newmark(full.mass, full.stiffness, lambda t: _unit(nq, pulse(t)), dt, n_steps, outs)
    errors = []
    for n_modes in mode_counts:
        phi = tube_model.cb.mode_basis[:, :6 + n_modes]
        m_r, k_r = phi.T @ (fe.mass @ phi), phi.T @ (fe.stiffness @ phi)
        outs_r = np.vstack([np.eye(6 + n_modes)[0], phi[3 * mid]])
        y_red = newmark(0.5 * (m_r + m_r.T), 0.5 * (k_r + k_r.T),
                        lambda t: _unit(6 + n_modes, pulse(t)), dt, n_steps, outs_r)
        peak = np.abs(np.abs(y_red).max(axis=0) / np.abs(y_full).max(axis=0) - 1)
        rms = np.linalg.norm(y_red - y_full, axis=0) / np.linalg.norm(y_full, axis=0)
        errors.append((peak, rms))
    return errors


def _unit(n, value):
    f = np.zeros(n)
    f[0] = value
    return f


def test_cb_transient_matches_full_model(coarse_tube_model):
    errors = _transient(coarse_tube_model, [0, 4, 12])
    peak12, rms12 = errors[-1]
    assert peak12.max() < 0.02  # tip and mid-span peaks within 2 % at 12 modes
    rms = [e[1][1] for e in errors]  # mid-span history error falls as modes are added
    assert rms[0] > rms[1] > rms[2]


def test_solvers_agree_on_spd_matrix():
    from flexland.fem.linsolve import factorize, pardiso_available
    rng = np.random.default_rng(0)
    a = sp.random(300, 300, density=0.02, random_state=1)
    a = (a @ a.T + 300 * sp.eye(300)).tocsr()
    b = rng.standard_normal((300, 3))
    x_lu = factorize(a, "superlu")(b)
    np.testing.assert_allclose(a @ x_lu, b, atol=1e-10)
    if pardiso_available():
        np.testing.assert_allclose(factorize(a, "pardiso")(b), x_lu, atol=1e-10)
