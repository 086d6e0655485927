"""The seed-004 lever leg as a Craig-Bampton tube: helpers on plain numpy/scipy data (no
exudyn), used by the flexible builder and by its tests.

Part frame: the tube axis is z (hinge end_a at z = 0, wheel end_b at z = L); the lever lies
in the part's x-z plane and bends about part y.

* :func:`ring_nodes`: FE nodes of the tube slab held by the ESA's lower platen.
* :func:`with_point_mass`: the wheel + tyre mass lumped on the end_b nodes. The CB basis
  is unchanged by it (its fixed-interface modes clamp end_b; its static modes do not
  depend on mass), so only the reduced mass matrix and the FFRF invariants change.
* :func:`section_moment_rows`: bending moment at a cross-section as a linear map of the
  modal coordinates: the moment of the elastic nodal forces K Psi q of all nodes beyond
  the cut about the cut's centroid. Elements entirely beyond the cut are self-equilibrated,
  so this is the resultant the straddling elements carry across the cut (exact FE internal
  moment, dynamics included, since K u is the elastic part of the nodal balance).
* :func:`kinetic_gram`: the exact FFRF kinetic energy of the deformed, rotating tube as a
  small quadratic form over (frame velocity, angular velocity, q_j * angular velocity,
  modal velocities).
* :func:`static_root_check`: a static full-FE solve of the same tube under ESA and tyre
  loads (the verification of the modal stress recovery).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp


def ring_nodes(nodes_m: np.ndarray, z_centre_m: float, half_length_m: float) -> np.ndarray:
    """Indices of the nodes with |z - z_centre| <= half_length (the platen grip)."""
    idx = np.flatnonzero(np.abs(nodes_m[:, 2] - z_centre_m) <= half_length_m + 1e-9)
    if idx.size < 8:
        raise ValueError(f"only {idx.size} nodes within {half_length_m} m of z = {z_centre_m}: mesh too coarse")
    return idx


def with_point_mass(body, interface: str, mass_kg: float):
    """A copy of ``body`` with ``mass_kg`` spread evenly (lumped, all three directions) on the
    nodes of ``interface``."""
    idx = body.interface(interface).node_indices
    n_dof = body.mass_matrix.shape[0]
    diag = np.zeros(n_dof)
    for k in range(3):
        diag[3 * idx + k] = mass_kg / len(idx)
    mass = (body.mass_matrix + sp.diags(diag)).tocsr()
    return dataclasses.replace(body, mass_matrix=mass)


def with_residual_vectors(body, node_idx: np.ndarray, directions=(0, 2), solver: str = "auto"):
    """Append static residual vectors of a distributed load on ``node_idx`` (one per part
    direction) to the CB basis: the static response with all interfaces clamped, made
    mass-orthogonal to the fixed-interface normal modes and normalised to unit modal mass.

    The ESA platen is not a CB interface, so without them its load reaches the tube only
    through the truncated normal modes (8 modes: -4 % in the recovered platen-edge moment).
    With them the static response to ESA + interface loads lies exactly in the basis (the
    residual-flexibility / attachment-mode augmentation of Craig-Bampton). Interface rows
    stay zero, so the floating frame and the RBE2 interfaces are untouched."""
    from flexland.fem.linsolve import factorize

    K, M = body.stiffness_matrix.tocsr(), body.mass_matrix.tocsr()
    n_dof = K.shape[0]
    clamped = np.zeros(n_dof, bool)
    for itf in body.interfaces:
        for k in range(3):
            clamped[3 * itf.node_indices + k] = True
    free = np.flatnonzero(~clamped)
    solve = factorize(K[free][:, free].tocsc(), solver)
    psi = body.mode_basis
    normal = psi[:, body.n_static_modes:]
    new = []
    for d in directions:
        f = np.zeros(n_dof)
        f[3 * np.asarray(node_idx) + d] = 1.0 / len(node_idx)
        v = np.zeros(n_dof)
        v[free] = solve(f[free])
        for basis in [normal] + [c[:, None] for c in new]:
            mb = M @ basis
            v = v - basis @ np.linalg.solve(basis.T @ mb, mb.T @ v)
        v = v / np.sqrt(v @ (M @ v))
        new.append(v)
    meta = dict(body.meta or {})
    meta["residual_vectors"] = {"nodes": int(len(node_idx)), "directions": list(directions)}
    return dataclasses.replace(body, mode_basis=np.hstack([psi] + [c[:, None] for c in new]), meta=meta)


def section_moment_rows(nodes_m: np.ndarray, stiffness, psi: np.ndarray, z_cut_m: float) -> np.ndarray:
    """(3, m): internal moment vector [N m per unit q] at the section z = z_cut about its
    centroid, exerted by the elastic forces on the part beyond the cut (z > z_cut). For a
    load pushing end_b in +x with end_a held, component 1 (about part y) is negative: the
    caller chooses the sign convention."""
    f = np.asarray(stiffness @ psi)  # (3n, m) elastic nodal forces per mode
    out = np.flatnonzero(nodes_m[:, 2] > z_cut_m)
    centre = np.array([0.0, 0.0, z_cut_m])
    r = nodes_m[out] - centre  # (k, 3)
    F = f.reshape(-1, 3, psi.shape[1])[out]  # (k, 3, m)
    return np.cross(r[:, :, None], F, axis=1).sum(axis=0)


@dataclass(frozen=True)
class KineticGram:
    """T = 1/2 y^T G y with y = [w (3), omega (3), q_1 omega (3), ..., q_m omega (3), q_dot (m)],
    w = A^T v_frame, omega = body-frame angular velocity (FFRF kinematics, exact)."""

    gram: np.ndarray
    n_modes: int

    def energy_j(self, w, omega, q, q_t) -> np.ndarray:
        """Kinetic energy for sampled (k, 3), (k, 3), (k, m), (k, m) arrays."""
        qw = (q[:, :, None] * omega[:, None, :]).reshape(len(q), -1)
        y = np.hstack([w, omega, qw, q_t])
        return 0.5 * np.einsum("ki,ij,kj->k", y, self.gram, y)


def _skew_columns(points: np.ndarray) -> np.ndarray:
    """(3n, 3) matrix S with S omega = omega x p_i stacked (i.e. blocks -skew(p_i))."""
    n = len(points)
    S = np.zeros((n, 3, 3))
    x, y, z = points.T
    # omega x p = -p x omega = -skew(p) omega
    S[:, 0, 1], S[:, 0, 2] = z, -y
    S[:, 1, 0], S[:, 1, 2] = -z, x
    S[:, 2, 0], S[:, 2, 1] = y, -x
    return S.reshape(3 * n, 3)


def kinetic_gram(nodes_m: np.ndarray, mass, psi: np.ndarray) -> KineticGram:
    n, m = len(nodes_m), psi.shape[1]
    phi_t = np.tile(np.eye(3), (n, 1))  # rigid translation
    cols = [phi_t, _skew_columns(nodes_m)]
    for j in range(m):
        cols.append(_skew_columns(psi[:, j].reshape(n, 3)))
    cols.append(psi)
    B = np.hstack(cols)
    return KineticGram(np.asarray(B.T @ (mass @ B)), m)


def mass_moments(nodes_m: np.ndarray, mass, psi: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """(total mass, first moment of the undeformed body (3,), first moment per mode (3, m))."""
    n = len(nodes_m)
    phi_t = np.tile(np.eye(3), (n, 1))
    mphi = np.asarray(mass @ phi_t)  # (3n, 3)
    total = float(np.trace(phi_t.T @ mphi) / 3.0)
    first = mphi.T @ nodes_m.ravel()
    per_mode = mphi.T @ psi
    return total, first, per_mode


def static_root_check(body, esa_nodes: np.ndarray, z_esa_m: float, z_cut_m: float, tyre_force_n: float,
                      youngs_modulus_pa: float) -> dict:
    """Static FE solve of the tube clamped at end_a (the floating frame) under the tyre force
    at end_b (+x_part = up) and the ESA reaction on the platen nodes, sized so that the
    clamp carries no moment (as the pinned hinge): F_ESA = F_tyre L / z_esa. Returns the
    cut moment about part y from the full solution (beam statics give
    F_tyre (L - z_cut)), from the CB solution (reduced stiffness, same loads) and the
    outer-fibre bending stress of the full FE solution at the cut (from the axial strains
    of the nodes nearest the section)."""
    from scipy.sparse.linalg import spsolve

    nodes, K = body.nodes_m, body.stiffness_matrix.tocsr()
    L = float(nodes[:, 2].max())
    n = len(nodes)
    f = np.zeros(3 * n)
    end_b = body.interface("end_b").node_indices
    f[3 * end_b + 0] += tyre_force_n / len(end_b)
    f_esa = tyre_force_n * L / z_esa_m
    f[3 * esa_nodes + 0] -= f_esa / len(esa_nodes)
    fixed = np.zeros(3 * n, bool)
    end_a = body.interface("end_a").node_indices
    for k in range(3):
        fixed[3 * end_a + k] = True
    free = ~fixed
    u = np.zeros(3 * n)
    u[free] = spsolve(K[free][:, free].tocsc(), f[free])
    full_rows = section_moment_rows(nodes, K, u[:, None], z_cut_m)[:, 0]
    # CB: generalized static solve K_r q = Psi^T f
    psi = body.mode_basis
    Kr = psi.T @ (K @ psi)
    q = np.linalg.solve(Kr, psi.T @ f)
    cb_rows = section_moment_rows(nodes, K, psi, z_cut_m) @ q
    # FE outer-fibre stress at the cut: sigma_zz = E eps_zz from a quadratic fit of u_z over z
    # on the outermost nodes (|x| ~ R) on the tension/compression sides
    r_out = np.max(np.hypot(nodes[:, 0], nodes[:, 1]))
    return {"beam_moment_nm": tyre_force_n * (L - z_cut_m), "full_moment_nm": float(full_rows[1]),
            "cb_moment_nm": float(cb_rows[1]), "esa_force_n": f_esa,
            "fibre_stress_pa": _fibre_stress(nodes, u, z_cut_m, r_out, youngs_modulus_pa), "outer_radius_m": float(r_out),
            "displacement_tip_m": float(np.mean(u[3 * end_b])), "cb_tip_m": float(np.mean((psi @ q)[3 * end_b]))}


def _fibre_stress(nodes, u, z_cut, r_out, E) -> float:
    """sigma_zz at the extreme fibres (x = +-R) near the cut: E times the slope of u_z(z)
    of the surface nodes on each side, averaged as (sigma(+R) - sigma(-R)) / 2 (uniaxial
    bending stress; the transverse stresses of a tube in bending are small)."""
    out = []
    for side in (1.0, -1.0):
        sel = (np.abs(nodes[:, 0] - side * r_out) < 0.08 * r_out) & (np.abs(nodes[:, 2] - z_cut) < 0.06)
        z, uz = nodes[sel, 2], u[3 * np.flatnonzero(sel) + 2]
        c = np.polyfit(z - z_cut, uz, 2)
        out.append(E * c[1])
    return 0.5 * (out[0] - out[1])
