"""Small, self-contained FE beams reduced by Craig-Bampton, for engine tests and benchmarks.

This is NOT the production FE chain (that is ``flexland.fem``). It builds a structured
hexahedral beam with scikit-fem (triquadratic ``ElementHex2``, no shear locking), assembles
consistent mass and stiffness, and reduces it with a compact RBE2 Craig-Bampton that follows
the ``ReducedBody`` conventions (static modes of all interfaces but the first, then
fixed-interface normal modes). It also provides the full (unreduced) static reference solve
used to check the reduced FFRF body.

No exudyn import here: pure numpy/scipy/scikit-fem.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from flexland.fem.reduced_body import Interface, ReducedBody


@dataclass(frozen=True)
class BeamSpec:
    """A straight prismatic beam along +x, cross-section centred on the x axis."""

    length_m: float = 1.0
    width_m: float = 0.04  # along y
    height_m: float = 0.04  # along z
    n_elements: tuple[int, int, int] = (12, 2, 2)
    youngs_modulus_pa: float = 2.1e11
    poisson_ratio: float = 0.3
    density_kg_m3: float = 7850.0
    n_eigen_modes: int = 8


def assemble_beam(spec: BeamSpec) -> tuple[np.ndarray, sp.csr_matrix, sp.csr_matrix, int]:
    """Return (nodes_m (n,3), mass (3n,3n), stiffness (3n,3n), n_elements)."""
    from skfem import Basis, BilinearForm, ElementHex2, ElementVector, MeshHex, asm
    from skfem.helpers import dot
    from skfem.models.elasticity import lame_parameters, linear_elasticity

    nx, ny, nz = spec.n_elements
    mesh = MeshHex.init_tensor(
        np.linspace(0.0, spec.length_m, nx + 1),
        np.linspace(-spec.width_m / 2, spec.width_m / 2, ny + 1),
        np.linspace(-spec.height_m / 2, spec.height_m / 2, nz + 1),
    )
    basis = Basis(mesh, ElementVector(ElementHex2()), intorder=4)
    lam, mu = lame_parameters(spec.youngs_modulus_pa, spec.poisson_ratio)
    stiffness = asm(linear_elasticity(lam, mu), basis).tocsr()
    rho = spec.density_kg_m3

    @BilinearForm
    def mass_form(u, v, w):
        return rho * dot(u, v)

    mass = asm(mass_form, basis).tocsr()
    nodes = np.ascontiguousarray(basis.doflocs[:, 0::3].T)
    return nodes, mass, stiffness, int(mesh.t.shape[1])


def _rbe2_map(nodes: np.ndarray, node_idx: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """(3k, 6) map from interface rigid motion (t, theta) to node displacements u = t + theta x r."""
    r = nodes[node_idx] - ref
    k = len(node_idx)
    T = np.zeros((3 * k, 6))
    for i in range(k):
        T[3 * i:3 * i + 3, 0:3] = np.eye(3)
        x, y, z = r[i]
        # theta x r = -skew(r) theta
        T[3 * i:3 * i + 3, 3:6] = -np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return T


def craig_bampton_rbe2(
    nodes: np.ndarray,
    mass: sp.csr_matrix,
    stiffness: sp.csr_matrix,
    interfaces: list[np.ndarray],
    n_eigen_modes: int,
) -> tuple[np.ndarray, int, np.ndarray]:
    """RBE2 Craig-Bampton basis; rigid modes of the first interface dropped.

    Returns (mode_basis (3n, 6*(k-1) + n_eigen), n_static, fixed_interface_frequencies_hz).
    """
    n_dof = mass.shape[0]
    refs = [nodes[idx].mean(axis=0) for idx in interfaces]
    dof_b = np.concatenate([np.ravel(3 * idx[:, None] + np.arange(3)) for idx in interfaces])
    dof_i = np.setdiff1d(np.arange(n_dof), dof_b)
    Kii = stiffness[dof_i][:, dof_i].tocsc()
    Kib = stiffness[dof_i][:, dof_b]
    Mii = mass[dof_i][:, dof_i].tocsc()

    blocks = [_rbe2_map(nodes, idx, ref) for idx, ref in zip(interfaces, refs)]
    T_all = sla.block_diag(*blocks)[:, 6:]  # exclude the first interface (floating frame)
    n_static = T_all.shape[1]
    basis = np.zeros((n_dof, n_static + n_eigen_modes))
    basis[dof_b, :n_static] = T_all
    if n_static:
        lu = spla.splu(Kii)
        basis[dof_i, :n_static] = lu.solve(-(Kib @ T_all))
    freqs = np.array([])
    if n_eigen_modes:
        vals, vecs = spla.eigsh(Kii, k=n_eigen_modes, M=Mii, sigma=0.0, which="LM")
        order = np.argsort(vals)
        vals, vecs = vals[order], vecs[:, order]
        basis[dof_i, n_static:] = vecs
        freqs = np.sqrt(np.abs(vals)) / (2 * np.pi)
    return basis, n_static, freqs


def rigid_properties(nodes: np.ndarray, mass: sp.csr_matrix) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass_kg, centre of mass (3,), inertia about the centre of mass (3,3)) from a consistent mass matrix."""
    n = nodes.shape[0]
    phit = sp.kron(np.ones((n, 1)), sp.eye(3)).tocsr()  # (3n,3)
    m_tt = (phit.T @ mass @ phit).toarray()
    total = float(m_tt[0, 0])
    com = (phit.T @ (mass @ nodes.ravel())) / total
    r = (nodes - com).ravel()
    skew = np.zeros((3 * n, 3))
    rr = r.reshape(n, 3)
    skew[0::3, 1], skew[0::3, 2] = -rr[:, 2], rr[:, 1]
    skew[1::3, 0], skew[1::3, 2] = rr[:, 2], -rr[:, 0]
    skew[2::3, 0], skew[2::3, 1] = -rr[:, 1], rr[:, 0]
    inertia = skew.T @ (mass @ skew)
    return total, np.asarray(com), inertia


def make_beam_body(spec: BeamSpec | None = None, name: str = "test_beam") -> ReducedBody:
    """A ReducedBody for a cantilever-style beam with interfaces ``end_a`` (x=0) and ``end_b`` (x=L)."""
    spec = spec or BeamSpec()
    nodes, mass, stiffness, n_el = assemble_beam(spec)
    tol = 1e-9 * spec.length_m
    idx_a = np.flatnonzero(np.abs(nodes[:, 0]) < tol)
    idx_b = np.flatnonzero(np.abs(nodes[:, 0] - spec.length_m) < tol)
    basis, n_static, fixed_hz = craig_bampton_rbe2(nodes, mass, stiffness, [idx_a, idx_b], spec.n_eigen_modes)
    total, com, inertia = rigid_properties(nodes, mass)
    interfaces = (
        Interface("end_a", idx_a, nodes[idx_a].mean(axis=0)),
        Interface("end_b", idx_b, nodes[idx_b].mean(axis=0)),
    )
    return ReducedBody(
        name=name,
        nodes_m=nodes,
        mass_matrix=mass,
        stiffness_matrix=stiffness,
        mode_basis=basis,
        n_static_modes=n_static,
        fixed_interface_frequencies_hz=fixed_hz,
        free_free_frequencies_hz=np.array([]),
        interfaces=interfaces,
        mass_kg=total,
        center_of_mass_m=com,
        inertia_kg_m2=inertia,
        volume_m3=spec.length_m * spec.width_m * spec.height_m,
        n_elements=n_el,
        meta={"spec": spec, "source": "tests.support.fem_testing"},
    )


def full_static_rbe2(
    body: ReducedBody,
    fixed: str,
    loaded: str,
    force_n: np.ndarray,
    torque_nm: np.ndarray | None = None,
) -> np.ndarray:
    """Full (unreduced) linear static solve: interface ``fixed`` clamped, ``loaded`` an RBE2 with a
    force (and torque) at its reference point. Returns the rigid motion (t (3,), theta (3,)) of the
    loaded interface's reference point."""
    nodes, K = body.nodes_m, body.stiffness_matrix
    n_dof = K.shape[0]
    itf_f, itf_l = body.interface(fixed), body.interface(loaded)
    dof_f = np.ravel(3 * itf_f.node_indices[:, None] + np.arange(3))
    dof_l = np.ravel(3 * itf_l.node_indices[:, None] + np.arange(3))
    dof_i = np.setdiff1d(np.arange(n_dof), np.concatenate([dof_f, dof_l]))
    T = _rbe2_map(nodes, itf_l.node_indices, itf_l.reference_point_m)
    # unknowns: interior DOFs, then the 6 rigid DOFs of the loaded interface
    Kii = K[dof_i][:, dof_i]
    Kil = K[dof_i][:, dof_l] @ T
    Kll = T.T @ (K[dof_l][:, dof_l] @ T)
    A = sp.bmat([[Kii, sp.csr_matrix(Kil)], [sp.csr_matrix(Kil.T), sp.csr_matrix(Kll)]]).tocsc()
    rhs = np.zeros(A.shape[0])
    rhs[-6:-3] = force_n
    if torque_nm is not None:
        rhs[-3:] = torque_nm
    sol = spla.spsolve(A, rhs)
    return sol[-6:]
