"""Craig-Bampton reduction with RBE2-like (rigid) interfaces, exudyn's FFRF convention.

Basis (columns of ``CBResult.mode_basis``, DOF order x0, y0, z0, x1, ...), identical in
construction to exudyn's ``FEMinterface.ComputeHurtyCraigBamptonModes(..., RBE2,
excludeRigidBodyMotion=True)``:

1. Static (constraint) modes: for every interface j with nodes p_k and centroid c_j
   (unweighted mean), the boundary map T_j (3 n_j x 6) has columns "unit translation x, y, z"
   and "unit rotation vector" with node displacement ``Skew(p_k - c_j) @ theta``
   (= (p_k - c_j) x theta; note the sign: exudyn's column for axis i is a rotation of
   -1 rad about axis i). All interface DOFs are set by block_diag(T_1, ..., T_m), the interior
   follows statically: u_i = -K_ii^-1 K_ib u_b. The six columns of the FIRST interface are
   dropped (the floating frame carries the rigid motion), leaving 6 (m - 1) static modes.
2. Fixed-interface normal modes: K_ii x = w^2 M_ii x with all interface-node DOFs fixed,
   the ``n_modes`` lowest, M-orthonormal (x^T M_ii x = 1), sign fixed so that the entry of
   largest magnitude is positive, zero on the interface DOFs.

Free-free elastic frequencies come from a full shift-invert eigensolve (six rigid modes
dropped) and, for comparison, from the reduced matrices of [rigid modes, CB basis].
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from flexland.fem.assembly import rigid_body_modes
from flexland.fem.linsolve import factorize, resolve_method

log = logging.getLogger(__name__)
TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class CBResult:
    mode_basis: np.ndarray  # (3n, 6 (m-1) + n_modes)
    n_static_modes: int
    fixed_interface_eigenvalues: np.ndarray  # omega^2, (n_modes,)
    reference_points_m: tuple[np.ndarray, ...]
    timings_s: dict = field(default_factory=dict)

    @property
    def fixed_interface_frequencies_hz(self) -> np.ndarray:
        return np.sqrt(np.abs(self.fixed_interface_eigenvalues)) / TWO_PI


def interface_dofs(node_sets: list[np.ndarray]) -> np.ndarray:
    """Boundary DOFs in interface order, node by node, x, y, z."""
    nodes = np.concatenate([np.asarray(s, dtype=np.int64) for s in node_sets])
    if np.unique(nodes).size != nodes.size:
        raise ValueError("interface node sets overlap")
    return (3 * nodes[:, None] + np.arange(3)).ravel()


def rbe2_boundary_map(nodes_m: np.ndarray, node_set: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(3 n_j, 6) map of interface j (exudyn's T: translations, then Skew(p - c)) and c."""
    p = nodes_m[node_set]
    centre = p.mean(axis=0)
    d = p - centre
    t = np.zeros((len(node_set), 3, 6))
    t[:, :, :3] = np.eye(3)
    # rows x, y, z of Skew(d) = [[0, -dz, dy], [dz, 0, -dx], [-dy, dx, 0]]
    t[:, 0, 4], t[:, 0, 5] = -d[:, 2], d[:, 1]
    t[:, 1, 3], t[:, 1, 5] = d[:, 2], -d[:, 0]
    t[:, 2, 3], t[:, 2, 4] = -d[:, 1], d[:, 0]
    return t.reshape(-1, 6), centre


def craig_bampton(mass: sp.spmatrix, stiffness: sp.spmatrix, nodes_m: np.ndarray,
                  node_sets: list[np.ndarray], n_modes: int, solver: str = "auto",
                  exclude_rigid: bool = True) -> CBResult:
    """RBE2 Craig-Bampton basis (see module docstring)."""
    t0 = time.perf_counter()
    n = mass.shape[0]
    dof_b = interface_dofs(node_sets)
    dof_i = np.setdiff1d(np.arange(n), dof_b)
    k_csr = sp.csr_matrix(stiffness)
    k_ii = k_csr[dof_i][:, dof_i]
    k_ib = k_csr[dof_i][:, dof_b]
    m_ii = sp.csr_matrix(mass)[dof_i][:, dof_i]
    maps, centres = zip(*(rbe2_boundary_map(nodes_m, s) for s in node_sets))
    t_all = sla.block_diag(*maps)
    if exclude_rigid:
        t_all = t_all[:, 6:]
    timings = {"partition_s": time.perf_counter() - t0}

    t1 = time.perf_counter()
    method = resolve_method(solver)
    solve = factorize(k_ii, method)
    timings["factorize_s"] = time.perf_counter() - t1
    log.info("CB: %d DOF (%d interior), K_ii factorised with %s in %.2f s", n, dof_i.size,
             method, timings["factorize_s"])

    t2 = time.perf_counter()
    n_static = t_all.shape[1]
    basis = np.zeros((n, n_static + n_modes))
    basis[dof_b, :n_static] = t_all
    if n_static:
        basis[dof_i, :n_static] = solve(-(k_ib @ t_all))
    timings["static_modes_s"] = time.perf_counter() - t2

    t3 = time.perf_counter()
    eigvals = np.zeros(0)
    if n_modes:
        eigvals, vecs = _shift_invert_eigsh(k_ii, m_ii, n_modes, solve, sigma=0.0)
        basis[dof_i, n_static:] = vecs
    timings["eigen_s"] = time.perf_counter() - t3
    timings["total_s"] = time.perf_counter() - t0
    log.info("CB: %d static + %d fixed-interface modes in %.2f s", n_static, n_modes,
             timings["total_s"])
    return CBResult(mode_basis=basis, n_static_modes=n_static,
                    fixed_interface_eigenvalues=eigvals,
                    reference_points_m=tuple(np.asarray(c) for c in centres), timings_s=timings)


def _shift_invert_eigsh(k, m, n_modes, solve, sigma):
    """Lowest ``n_modes`` of K x = lam M x around ``sigma`` with ``solve`` = (K - sigma M)^-1."""
    op = spla.LinearOperator(k.shape, matvec=solve, dtype=np.float64)
    ncv = min(k.shape[0] - 1, max(2 * n_modes + 1, n_modes + 20))
    start = np.ones(k.shape[0])  # deterministic start vector -> reproducible cache contents
    vals, vecs = spla.eigsh(k, k=n_modes, M=m, sigma=sigma, which="LM", OPinv=op, ncv=ncv,
                            v0=start, tol=1e-10)
    order = np.argsort(vals)
    vals, vecs = vals[order], vecs[:, order]
    idx = np.argmax(np.abs(vecs), axis=0)
    signs = np.sign(vecs[idx, np.arange(vecs.shape[1])])
    return vals, vecs * signs


def free_free_eigen(mass: sp.spmatrix, stiffness: sp.spmatrix, n_elastic: int,
                    shift: float, solver: str = "auto") -> tuple[np.ndarray, np.ndarray]:
    """Full free-free eigensolve: ``n_elastic`` elastic eigenpairs (six rigid modes dropped).

    ``shift`` > 0 (rad^2/s^2): K + shift M is factorised (positive definite), i.e. the
    spectral shift is sigma = -shift."""
    t0 = time.perf_counter()
    solve = factorize(sp.csr_matrix(stiffness) + shift * sp.csr_matrix(mass), solver)
    vals, vecs = _shift_invert_eigsh(stiffness, mass, n_elastic + 6, solve, sigma=-shift)
    log.info("free-free eigensolve (%d DOF) in %.2f s", mass.shape[0], time.perf_counter() - t0)
    return vals[6:], vecs[:, 6:]


def reduced_free_free_eigenvalues(mass: sp.spmatrix, stiffness: sp.spmatrix,
                                  nodes_m: np.ndarray, basis: np.ndarray) -> np.ndarray:
    """Elastic free-free eigenvalues of the reduced model spanned by [rigid modes, basis]."""
    full = np.hstack([rigid_body_modes(nodes_m, nodes_m.mean(axis=0)), basis])
    k_r = full.T @ (stiffness @ full)
    m_r = full.T @ (mass @ full)
    vals = sla.eigh(0.5 * (k_r + k_r.T), 0.5 * (m_r + m_r.T), eigvals_only=True)
    return np.sort(vals)[6:]


def to_hz(eigenvalues: np.ndarray) -> np.ndarray:
    return np.sqrt(np.abs(eigenvalues)) / TWO_PI
