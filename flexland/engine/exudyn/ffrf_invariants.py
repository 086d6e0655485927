"""FFRF inertia invariants and mesh-independent mode bases, in plain numpy (no exudyn import).

``ObjectFFRFreducedOrder`` needs (Zwoelfer & Gerstmayr 2021 notation, exudyn argument names)
the reduced mass/stiffness/damping matrices, the rigid-body terms (mass, inertia w.r.t. the
frame origin, centre of mass) and six mode-coupling matrices (mPsiTildePsi, ...). Once these
are given, the C++ object never touches the mode basis in its equations of motion; the basis
is only used by markers, sensors and graphics. So we compute all invariants once from the FULL
FE mass matrix and hand exudyn a *restricted* basis that holds only the rows it needs:

* per interface: 4 virtual nodes (a regular tetrahedron around the interface reference point)
  that carry the interface's least-squares rigid motion (t, theta) per mode. With equal weights
  their weighted centroid is the reference point and their weighted rotation is exactly the one
  ``MarkerSuperElementRigid`` computes from the full node set (the marker's formulas are the
  weighted least-squares rigid fit), so marker kinematics are unchanged to round-off while the
  per-iteration cost no longer grows with the number of interface nodes;
* optional output nodes (FE node indices) copied verbatim, for sensors and position markers.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

# Regular tetrahedron vertex directions (unit length, centroid at the origin).
_TETRA = np.array([[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]]) / np.sqrt(3.0)
_TETRA.setflags(write=False)


def skew_stack(v: np.ndarray) -> np.ndarray:
    """exudyn's ComputeSkewMatrix, vectorised.

    v (3n,) -> (3n, 3) with node block skew(v_i); v (3n, m) -> (3n, 3m) with block column j = that of v[:, j].
    """
    vec = v.ndim == 1
    V = v[:, None] if vec else v
    n3, m = V.shape
    n = n3 // 3
    X = V.reshape(n, 3, m)
    out = np.zeros((n, 3, m, 3))
    x, y, z = X[:, 0, :], X[:, 1, :], X[:, 2, :]
    out[:, 0, :, 1], out[:, 0, :, 2] = -z, y
    out[:, 1, :, 0], out[:, 1, :, 2] = z, -x
    out[:, 2, :, 0], out[:, 2, :, 1] = -y, x
    out = out.reshape(n3, 3 * m)
    return out


def _sum_nodes(Y: np.ndarray) -> np.ndarray:
    """Phit^T Y for Y (3n, c): sum over nodes of the 3-row blocks -> (3, c)."""
    return Y.reshape(-1, 3, Y.shape[1]).sum(axis=0)


@dataclass(frozen=True)
class FFRFInvariants:
    """Everything ``ObjectFFRFreducedOrder`` needs besides the mode basis rows."""

    mass_reduced: np.ndarray  # (m, m)
    stiffness_reduced: np.ndarray  # (m, m)
    mass_kg: float
    inertia_ref_kg_m2: np.ndarray  # (3, 3) w.r.t. the frame origin (exudyn 'inertia')
    center_of_mass_m: np.ndarray  # (3,)
    mPsiTildePsi: np.ndarray  # (3m, m)
    mPsiTildePsiTilde: np.ndarray  # (3m, 3m)
    mPhitTPsi: np.ndarray  # (3, m)
    mPhitTPsiTilde: np.ndarray  # (3, 3m)
    mXRefTildePsi: np.ndarray  # (3, m)
    mXRefTildePsiTilde: np.ndarray  # (3, 3m)


def compute_invariants(nodes_m: np.ndarray, mass: sp.spmatrix, stiffness: sp.spmatrix, psi: np.ndarray) -> FFRFInvariants:
    """FFRF invariants from the full FE matrices (same definitions as exudyn's
    ObjectFFRFreducedOrderInterface, without its O(n^2) dense helper matrices)."""
    M = sp.csr_matrix(mass)
    x_ref = np.asarray(nodes_m, dtype=float).ravel()
    m_psi = M @ psi  # (3n, m)
    psi_t = skew_stack(psi)  # (3n, 3m)
    m_psi_t = M @ psi_t  # (3n, 3m)
    x_t = skew_stack(x_ref)  # (3n, 3)
    m_x_t = M @ x_t
    m_x = M @ x_ref
    e_x = np.tile([1.0, 0.0, 0.0], len(x_ref) // 3)
    total = float(e_x @ (M @ e_x))
    mr = psi.T @ m_psi
    kr = psi.T @ (sp.csr_matrix(stiffness) @ psi)
    return FFRFInvariants(
        mass_reduced=0.5 * (mr + mr.T),
        stiffness_reduced=0.5 * (kr + kr.T),
        mass_kg=total,
        inertia_ref_kg_m2=x_t.T @ m_x_t,
        center_of_mass_m=m_x.reshape(-1, 3).sum(axis=0) / total,
        mPsiTildePsi=psi_t.T @ m_psi,
        mPsiTildePsiTilde=psi_t.T @ m_psi_t,
        mPhitTPsi=_sum_nodes(m_psi),
        mPhitTPsiTilde=_sum_nodes(m_psi_t),
        mXRefTildePsi=x_t.T @ m_psi,
        mXRefTildePsiTilde=x_t.T @ m_psi_t,
    )


def modal_damping_matrix(mass_reduced: np.ndarray, stiffness_reduced: np.ndarray, damping_ratio) -> np.ndarray:
    """D = M Phi diag(2 zeta_i omega_i) Phi^T M on the reduced (frame-fixed) matrices.

    Phi are the mass-normalised eigenvectors of (K, M); every reduced mode i gets the damping
    ratio zeta_i (scalar or one value per mode, lowest frequency first)."""
    lam, phi = sla.eigh(stiffness_reduced, mass_reduced)
    omega = np.sqrt(np.clip(lam, 0.0, None))
    zeta = np.broadcast_to(np.asarray(damping_ratio, dtype=float), omega.shape)
    mphi = mass_reduced @ phi
    D = mphi @ np.diag(2.0 * zeta * omega) @ mphi.T
    return 0.5 * (D + D.T)


def load_participation_basis(mass_reduced: np.ndarray, stiffness_reduced: np.ndarray, loads: np.ndarray,
                             min_fraction: float = 1e-6) -> np.ndarray:
    """Modal truncation by load participation, with static correction, in reduced coordinates.

    ``loads`` (n, p): the generalized-force patterns g_j that can act on the body. With the
    frame-fixed modes phi_i (mass-normalised, eigenvalue lam_i = omega_i^2) mode i is kept when,
    for some load j, its share of the static compliance (phi_i.g_j)^2/lam_i / g_j.K^-1.g_j or
    of the effective mass (phi_i.g_j)^2 / g_j.M^-1.g_j reaches ``min_fraction``. The dropped
    modes' quasi-static response to each load (K^-1 g_j minus the kept modes' part: the static
    correction of the mode-acceleration method) is appended when its compliance share reaches
    ``min_fraction``. Returns V (n, k), M-orthonormal."""
    M, K = np.asarray(mass_reduced, float), np.asarray(stiffness_reduced, float)
    G = np.asarray(loads, float).reshape(len(K), -1)
    lam, phi = sla.eigh(K, M)
    P = phi.T @ G
    static = P**2 / lam[:, None]
    compliance = static / static.sum(axis=0)
    mass = P**2 / np.maximum((P**2).sum(axis=0), np.finfo(float).tiny)
    keep = np.max(np.maximum(compliance, mass), axis=1) >= min_fraction
    basis = [phi[:, i] for i in np.flatnonzero(keep)]
    residual = np.linalg.solve(K, G) - phi[:, keep] @ (P[keep] / lam[keep, None])
    for j, r in enumerate(residual.T):
        if G[:, j] @ r < min_fraction * static[:, j].sum():
            continue
        for _ in range(2):  # Gram-Schmidt, twice
            for v in basis:
                r = r - (v @ M @ r) * v
        n = np.sqrt(max(r @ M @ r, 0.0))
        if n > 0.0:
            basis.append(r / n)
    return np.column_stack(basis)


def fixed_frame_frequencies_hz(mass_reduced: np.ndarray, stiffness_reduced: np.ndarray) -> np.ndarray:
    """Eigenfrequencies of the reduced body with its floating frame held fixed (first interface clamped)."""
    lam = sla.eigh(stiffness_reduced, mass_reduced, eigvals_only=True)
    return np.sqrt(np.clip(lam, 0.0, None)) / (2.0 * np.pi)


@dataclass(frozen=True)
class InterfaceRigidFit:
    name: str
    reference_point_m: np.ndarray  # (3,)
    translation: np.ndarray  # (3, m): t per mode
    rotation: np.ndarray  # (3, m): linearised rotation vector per mode (u = t + theta x r)
    radius_m: float  # RMS distance of the interface nodes from the reference point
    rigidity_residual: float  # max |u - (t + theta x r)| / max |u| over the interface (0 for RBE2)


def fit_interface_rigid_motion(nodes_m: np.ndarray, psi: np.ndarray, node_idx: np.ndarray, name: str = "",
                               weights: np.ndarray | None = None) -> InterfaceRigidFit:
    """Weighted least-squares rigid motion of an interface node set, per mode.

    Identical to what MarkerSuperElementRigid evaluates: t = sum w u, theta = W^-1 sum w r x (u - t),
    W = -sum w skew(r)^2, with r relative to the weighted centroid."""
    idx = np.asarray(node_idx, dtype=int)
    w = np.full(len(idx), 1.0 / len(idx)) if weights is None else np.asarray(weights, float) / np.sum(weights)
    p = nodes_m[idx]
    ref = w @ p
    r = p - ref
    m = psi.shape[1]
    U = psi[(3 * idx[:, None] + np.arange(3)).ravel()].reshape(len(idx), 3, m)
    t = np.einsum("i,ijk->jk", w, U)
    W = np.einsum("i,ij,ik->jk", w, r, r)
    W = np.trace(W) * np.eye(3) - W  # -sum w skew(r)^2
    rhs = np.einsum("i,ijk->jk", w, np.cross(r[:, :, None], (U - t[None]), axis=1))
    theta = np.linalg.solve(W, rhs)
    fit = t[None] + np.cross(theta.T[None, :, :], r[:, None, :], axis=2).transpose(0, 2, 1)
    scale = max(np.abs(U).max(), 1e-300)
    resid = float(np.abs(U - fit).max() / scale) if np.abs(U).max() > 0 else 0.0
    radius = float(np.sqrt(w @ np.sum(r * r, axis=1)))
    return InterfaceRigidFit(name, ref, t, theta, radius, resid)


@dataclass(frozen=True)
class RestrictedBasis:
    """Rows of the mode basis that exudyn sees, and where markers/outputs find them."""

    reference_positions_m: np.ndarray  # (k, 3)
    mode_basis: np.ndarray  # (3k, m)
    interface_nodes: dict[str, np.ndarray] = field(default_factory=dict)  # name -> local node numbers
    interface_weights: dict[str, np.ndarray] = field(default_factory=dict)
    output_nodes: dict[int, int] = field(default_factory=dict)  # FE node index -> local node number
    rigidity_residual: dict[str, float] = field(default_factory=dict)


def restricted_basis(nodes_m: np.ndarray, psi: np.ndarray, interfaces, output_node_indices=()) -> RestrictedBasis:
    """Build the restricted basis: 4 virtual nodes per interface + the requested FE output nodes.

    ``interfaces``: iterable of objects with ``name`` and ``node_indices`` (flexland Interface)."""
    pos, rows = [], []
    itf_nodes, itf_w, resid = {}, {}, {}
    k = 0
    for itf in interfaces:
        fit = fit_interface_rigid_motion(nodes_m, psi, itf.node_indices, itf.name)
        a = fit.radius_m if fit.radius_m > 0 else 1.0
        for d in _TETRA:
            rv = a * d
            pos.append(fit.reference_point_m + rv)
            rows.append(fit.translation + np.cross(fit.rotation.T, rv).T)  # t + theta x r
        itf_nodes[itf.name] = np.arange(k, k + 4)
        itf_w[itf.name] = np.full(4, 0.25)
        resid[itf.name] = fit.rigidity_residual
        k += 4
    out = {}
    for fe in output_node_indices:
        fe = int(fe)
        if fe in out:
            continue
        pos.append(nodes_m[fe])
        rows.append(psi[3 * fe:3 * fe + 3])
        out[fe] = k
        k += 1
    basis = np.vstack(rows) if rows else np.zeros((0, psi.shape[1]))
    return RestrictedBasis(np.array(pos).reshape(-1, 3), basis, itf_nodes, itf_w, out, resid)


def full_basis(nodes_m: np.ndarray, psi: np.ndarray, interfaces) -> RestrictedBasis:
    """The unrestricted variant (all FE nodes; markers on all interface nodes), for verification."""
    n = nodes_m.shape[0]
    itf_nodes = {i.name: np.asarray(i.node_indices, dtype=int) for i in interfaces}
    itf_w = {k: np.full(len(v), 1.0 / len(v)) for k, v in itf_nodes.items()}
    return RestrictedBasis(np.asarray(nodes_m, float), psi, itf_nodes, itf_w, {i: i for i in range(n)}, {})


def with_frame_payload(inv: FFRFInvariants, mass_kg: float, point_m, inertia_kg_m2=None) -> FFRFInvariants:
    """Merge a rigid payload (mass, centre ``point_m`` in the part frame, inertia about that centre)
    that is clamped to the floating-frame interface (the one whose modal displacements are zero).

    Exact: such a payload has no modal motion, so only mass, centre of mass and the frame inertia
    change; all mode-coupling invariants stay. It replaces a separate rigid body plus a fixed joint
    (saves the joint's algebraic equations and marker Jacobians in every Newton iteration)."""
    p = np.asarray(point_m, dtype=float)
    J = np.zeros((3, 3)) if inertia_kg_m2 is None else np.asarray(inertia_kg_m2, dtype=float)
    m_new = inv.mass_kg + float(mass_kg)
    com = (inv.mass_kg * inv.center_of_mass_m + mass_kg * p) / m_new
    inertia = inv.inertia_ref_kg_m2 + mass_kg * (p @ p * np.eye(3) - np.outer(p, p)) + J
    return replace(inv, mass_kg=m_new, center_of_mass_m=com, inertia_ref_kg_m2=inertia)


def axial_geometric_stiffness(nodes_m: np.ndarray, psi: np.ndarray, point_a_m, point_b_m,
                              n_slices: int = 40) -> np.ndarray:
    """Unit-tension geometric stiffness of a beam-like part in its reduced basis (frame-relative):
    K_G = int_0^L (v_1'^T v_1' + v_2'^T v_2') ds, so that an axial force N (tension positive)
    adds the energy N/2 q^T K_G q (the second-order 'P-delta' work that linear FFRF modes lack).
    v_1, v_2 (n_slices, m): lateral displacements of the centre line per mode, each the mean
    lateral displacement of the FE nodes in one of ``n_slices`` equal slices of the axis (empty ones dropped) from
    ``point_a_m`` to ``point_b_m`` (part frame); slopes by central differences, trapezoidal rule.
    Beam theory (Euler-Bernoulli centre line); torsion/Wagner terms are not included."""
    a, b = np.asarray(point_a_m, float), np.asarray(point_b_m, float)
    length = float(np.linalg.norm(b - a))
    e = (b - a) / length
    e1 = np.cross(e, [1.0, 0.0, 0.0] if abs(e[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(e, e1)
    s = (np.asarray(nodes_m, float) - a) @ e
    edges = np.linspace(s.min(), s.max(), n_slices + 1)
    which = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, n_slices - 1)
    counts = np.bincount(which, minlength=n_slices)
    used = np.flatnonzero(counts)  # a coarse mesh may leave slices empty: drop them
    if used.size < 3:
        raise ValueError(f"axial_geometric_stiffness: nodes in {used.size} of {n_slices} axial slices, need >= 3")
    which = np.searchsorted(used, which)
    counts, n_slices = counts[used], used.size
    m = psi.shape[1]
    U = psi.reshape(-1, 3, m)
    centres = np.bincount(which, weights=s, minlength=n_slices) / counts
    K = np.zeros((m, m))
    w = np.gradient(centres)  # trapezoid weights on the (non-uniform) slice centres
    w[0], w[-1] = 0.5 * (centres[1] - centres[0]), 0.5 * (centres[-1] - centres[-2])
    for d in (e1, e2):
        lat = np.einsum("nim,i->nm", U, d)
        v = np.stack([np.bincount(which, weights=lat[:, j], minlength=n_slices) for j in range(m)], axis=1) / counts[:, None]
        dv = np.gradient(v, centres, axis=0)
        K += dv.T @ (w[:, None] * dv)
    return 0.5 * (K + K.T)


def free_free_damping_matrix(mass_full: np.ndarray, stiffness_reduced: np.ndarray, damping_ratio,
                             n_rigid: int = 6) -> np.ndarray:
    """Modal damping of a floating-frame body applied to its FREE-FREE elastic modes (as Adams
    damps an MNF's modes), as an m x m matrix on the modal velocities.

    ``mass_full``: mass matrix over [frame translation, frame rotation, modal coordinates]
    (6 + m); ``stiffness_reduced``: m x m; ``damping_ratio``: scalar or one per elastic
    free-free mode, ascending. With x_k the mass-normalised elastic free-free eigenvectors
    (omega_k), the modal velocity eta_k = x_k^T M c only involves the modal part of c (the
    rigid rows of M x_k vanish for omega_k > 0), so D = sum_k 2 zeta_k omega_k g_k g_k^T with
    g_k = (M x_k)[6:]. Unlike :func:`modal_damping_matrix` (frame-fixed modes, i.e. the body
    clamped at its frame interface), this dissipation does not depend on which interface
    carries the floating frame."""
    m = stiffness_reduced.shape[0]
    M = 0.5 * (mass_full + mass_full.T)
    k = np.zeros((n_rigid + m, n_rigid + m))
    k[n_rigid:, n_rigid:] = 0.5 * (stiffness_reduced + stiffness_reduced.T)
    lam, x = sla.eigh(k, M)
    lam, x = lam[n_rigid:], x[:, n_rigid:]
    omega = np.sqrt(np.clip(lam, 0.0, None))
    zeta = np.broadcast_to(np.asarray(damping_ratio, dtype=float), omega.shape)
    g = (M @ x)[n_rigid:]
    D = g @ np.diag(2.0 * zeta * omega) @ g.T
    return 0.5 * (D + D.T)


def mean_axial_force_row(nodes_m: np.ndarray, psi: np.ndarray, node_idx_a, node_idx_b,
                         axial_stiffness_n_m: float) -> np.ndarray:
    """r with r q = k_a (elongation of the chord from interface a to interface b per mode), the
    axial force of the MEAN axial strain (k_a = E A / L). The axial-stiffening energy of
    :func:`flexland.engine.exudyn.ffrf.add_axial_stiffening` is bounded below only with this row
    (a local strain gauge row puts higher axial modes, whose chord elongation is zero, into N)."""
    fa = fit_interface_rigid_motion(nodes_m, psi, node_idx_a)
    fb = fit_interface_rigid_motion(nodes_m, psi, node_idx_b)
    e = fb.reference_point_m - fa.reference_point_m
    e = e / np.linalg.norm(e)
    return float(axial_stiffness_n_m) * (e @ (fb.translation - fa.translation))


def axial_stiffening_force(q: np.ndarray, unit_geometric_stiffness: np.ndarray, axial_force_row: np.ndarray,
                           axial_stiffness_n_m: float) -> np.ndarray:
    """f(q) = -(r q + k_a g / 2) K_G q - (g / 2) r with g = q^T K_G q: the generalized force
    (right-hand side, = -dU_G/dq) of :func:`flexland.engine.exudyn.ffrf.add_axial_stiffening`."""
    kq = unit_geometric_stiffness @ q
    g = float(q @ kq)
    return -(float(axial_force_row @ q) + 0.5 * axial_stiffness_n_m * g) * kq - 0.5 * g * axial_force_row


def axial_stiffening_jacobian(q: np.ndarray, unit_geometric_stiffness: np.ndarray, axial_force_row: np.ndarray,
                              axial_stiffness_n_m: float) -> np.ndarray:
    """df/dq of :func:`axial_stiffening_force` (symmetric: -Hessian of U_G):
    -(r q + k_a g / 2) K_G - K_G q r^T - r (K_G q)^T - k_a (K_G q)(K_G q)^T (K_G symmetric)."""
    kq = unit_geometric_stiffness @ q
    g = float(q @ kq)
    n_axial = float(axial_force_row @ q) + 0.5 * axial_stiffness_n_m * g
    return -(n_axial * unit_geometric_stiffness + np.outer(kq, axial_force_row + axial_stiffness_n_m * kq)
             + np.outer(axial_force_row, kq))
