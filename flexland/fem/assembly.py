"""Consistent mass and linear-elastic stiffness of a tet10 mesh with scikit-fem.

The matrices are returned in exudyn's DOF order ``x0, y0, z0, x1, ...`` for the node
numbering of the :class:`~flexland.fem.mesh.TetMesh` (not scikit-fem's internal numbering,
which puts vertices first and edge nodes after). The mapping is built from the DOF tables of
the scikit-fem basis and checked against node coordinates (isoparametric, curved tet10).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from flexland.fem.mesh import TetMesh
from flexland.fem.part import Material


@dataclass(frozen=True)
class FEMatrices:
    mass: sp.csr_matrix  # (3n, 3n) kg
    stiffness: sp.csr_matrix  # (3n, 3n) N/m
    volume_m3: float  # meshed volume (quadrature over the curved elements)


def assemble(mesh: TetMesh, material: Material, stiffness_intorder: int = 2,
             mass_intorder: int = 4) -> FEMatrices:
    """Assemble M and K (symmetric CSR, DOF order x0,y0,z0,x1,...).

    Quadrature orders: 2 integrates the stiffness exactly and 4 the mass exactly on
    straight-sided elements; on curved (isoparametric) elements they are the usual choice.
    The meshed volume uses the mass quadrature, so ``sum(M) / 3 == density * volume``
    to rounding."""
    from skfem import Basis, BilinearForm, ElementTetP2, ElementVector, Functional, MeshTet2
    from skfem.helpers import dot
    from skfem.models.elasticity import lame_parameters, linear_elasticity

    sk_mesh = MeshTet2(mesh.nodes_m.T.copy(), mesh.tets.T.copy())
    element = ElementVector(ElementTetP2())
    basis_k = Basis(sk_mesh, element, intorder=stiffness_intorder)
    basis = Basis(sk_mesh, element, intorder=mass_intorder)
    lam, mu = lame_parameters(material.youngs_modulus_pa, material.poisson_ratio)
    rho = material.density_kg_m3

    @BilinearForm
    def mass_form(u, v, w):
        return rho * dot(u, v)

    @Functional
    def one(w):
        return 1.0 + 0.0 * w.x[0]

    stiffness = linear_elasticity(lam, mu).assemble(basis_k)
    mass = mass_form.assemble(basis)
    volume = float(one.assemble(Basis(sk_mesh, ElementTetP2(), intorder=mass_intorder)))
    perm = skfem_to_mesh_dofs(basis, mesh)
    return FEMatrices(mass=_permute(mass, perm), stiffness=_permute(stiffness, perm),
                      volume_m3=volume)


def skfem_to_mesh_dofs(basis, mesh: TetMesh) -> np.ndarray:
    """``perm[i]`` = mesh DOF (3*node + component) of scikit-fem DOF ``i``."""
    sk_nodes = skfem_to_mesh_nodes(basis.mesh, mesh)
    n_sk = basis.mesh.nvertices
    perm = np.full(basis.N, -1, dtype=np.int64)
    nodal = np.asarray(basis.nodal_dofs)  # (3, nvertices)
    edge = np.asarray(basis.edge_dofs)  # (3, nedges)
    for comp in range(3):
        perm[nodal[comp]] = 3 * sk_nodes[:n_sk] + comp
        perm[edge[comp]] = 3 * sk_nodes[n_sk:] + comp
    if (perm < 0).any() or np.unique(perm).size != perm.size:
        raise RuntimeError("scikit-fem DOF map is not a permutation")
    locs = basis.doflocs[:, np.arange(basis.N)].T
    if not np.allclose(locs, mesh.nodes_m[perm // 3], rtol=0, atol=1e-12 * _scale(mesh)):
        raise RuntimeError("scikit-fem DOF locations do not match the mesh nodes")
    return perm


def skfem_to_mesh_nodes(sk_mesh, mesh: TetMesh) -> np.ndarray:
    """Mesh node index of every scikit-fem P2 node (vertices first, then edges)."""
    corners = mesh.tets[:, :4].T
    uniq = np.unique(corners)
    out = np.full(sk_mesh.nvertices + sk_mesh.nedges, -1, dtype=np.int64)
    out[: uniq.size] = uniq
    # local edge k of element e is global edge t2e[k, e]; same local order as VTK tetra10
    out[sk_mesh.nvertices + sk_mesh.t2e] = mesh.tets[:, 4:].T
    return out


def _scale(mesh: TetMesh) -> float:
    return float(np.ptp(mesh.nodes_m, axis=0).max())


def _permute(a: sp.spmatrix, perm: np.ndarray) -> sp.csr_matrix:
    """Return B with B[perm[i], perm[j]] = A[i, j]."""
    coo = a.tocoo()
    n = a.shape[0]
    b = sp.csr_matrix((coo.data, (perm[coo.row], perm[coo.col])), shape=(n, n))
    b.sum_duplicates()
    b.sort_indices()
    return b


def rigid_body_modes(nodes_m: np.ndarray, origin_m: np.ndarray | None = None) -> np.ndarray:
    """(3n, 6) rigid modes: unit translations x, y, z, then small rotations about x, y, z
    (``u = e_i x (p - origin)``), DOF order x0, y0, z0, ..."""
    origin = np.zeros(3) if origin_m is None else np.asarray(origin_m, float)
    p = nodes_m - origin
    n = nodes_m.shape[0]
    modes = np.zeros((n, 3, 6))
    for i in range(3):
        modes[:, i, i] = 1.0
        axis = np.zeros(3)
        axis[i] = 1.0
        modes[:, :, 3 + i] = np.cross(axis, p)
    return modes.reshape(3 * n, 6)


def mass_properties(mass: sp.spmatrix, nodes_m: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Total mass, centre of mass and inertia tensor about the COM from the FE mass matrix."""
    r0 = rigid_body_modes(nodes_m)
    m_rr = r0.T @ (mass @ r0)
    total = float(m_rr[0, 0])
    # m_rr[0:3, 3:6] = sum m_i [e_a . (e_b x p)] -> COM from the coupling block
    coupling = m_rr[0:3, 3:6]
    com = np.array([coupling[1, 2], coupling[2, 0], coupling[0, 1]]) / total
    rc = rigid_body_modes(nodes_m, com)
    inertia = (rc.T @ (mass @ rc))[3:6, 3:6]
    return total, com, 0.5 * (inertia + inertia.T)
