"""Helpers that verify the FE / Craig-Bampton chain: beam-mode classification, an
RBE2-constrained full model and a Newmark integrator for full-vs-reduced transients."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from flexland.fem.craig_bampton import interface_dofs, rbe2_boundary_map
from flexland.fem.linsolve import factorize


def classify_beam_modes(nodes_m: np.ndarray, vecs: np.ndarray, n_slices: int = 40) -> list[str]:
    """Label mode shapes of a beam along z: "bending", "torsion", "axial" or "other".

    Per z-slice the section-average translation (bending: x, y; axial: z) and the average
    twist are projected out; the label is the part holding more than half of |u|^2."""
    z = nodes_m[:, 2]
    bins = np.minimum((n_slices * (z - z.min()) / np.ptp(z)).astype(int), n_slices - 1)
    counts = np.bincount(bins, minlength=n_slices).astype(float)
    r_xy = nodes_m[:, :2] - nodes_m[:, :2].mean(axis=0)
    r2 = np.maximum((r_xy**2).sum(axis=1), 1e-30)
    labels = []
    for u in vecs.reshape(nodes_m.shape[0], 3, -1).transpose(2, 0, 1):
        total = (u**2).sum()
        mean = np.stack([np.bincount(bins, u[:, c], n_slices) / np.maximum(counts, 1)
                         for c in range(3)], axis=1)[bins]
        twist = (r_xy[:, 0] * u[:, 1] - r_xy[:, 1] * u[:, 0]) / r2
        twist_mean = (np.bincount(bins, twist, n_slices) / np.maximum(counts, 1))[bins]
        parts = {"bending": (mean[:, :2] ** 2).sum(), "axial": (mean[:, 2] ** 2).sum(),
                 "torsion": (twist_mean**2 * r2).sum()}
        best = max(parts, key=parts.get)
        labels.append(best if parts[best] > 0.5 * total else "other")
    return labels


def bending_frequencies(freqs_hz: np.ndarray, labels: list[str], n: int) -> np.ndarray:
    """First ``n`` bending frequencies, each the mean of its (x, y) pair."""
    bend = np.asarray([f for f, lab in zip(freqs_hz, labels) if lab == "bending"])
    if bend.size < 2 * n:
        raise ValueError(f"only {bend.size} bending modes found, need {2 * n}")
    return bend[: 2 * n].reshape(n, 2).mean(axis=1)


@dataclass(frozen=True)
class ConstrainedModel:
    """Full FE model with the nodes of ``fixed`` clamped and those of ``rigid`` tied (RBE2) to
    their centroid. Coordinates q = [6 rigid-end DOFs (ux, uy, uz, exudyn rotation), rest]."""

    mass: sp.csr_matrix
    stiffness: sp.csr_matrix
    transform: sp.csr_matrix  # u_full = T q


def rbe2_constrained_model(mass, stiffness, nodes_m, fixed: np.ndarray, rigid: np.ndarray) -> ConstrainedModel:
    n = mass.shape[0]
    dof_f, dof_r = interface_dofs([fixed]), interface_dofs([rigid])
    free = np.setdiff1d(np.arange(n), np.concatenate([dof_f, dof_r]))
    t_r, _ = rbe2_boundary_map(nodes_m, rigid)
    rows = np.concatenate([np.repeat(dof_r, 6), free])
    cols = np.concatenate([np.tile(np.arange(6), dof_r.size), 6 + np.arange(free.size)])
    vals = np.concatenate([t_r.ravel(), np.ones(free.size)])
    t = sp.csr_matrix((vals, (rows, cols)), shape=(n, 6 + free.size))
    m_q = (t.T @ mass @ t).tocsr()
    k_q = (t.T @ stiffness @ t).tocsr()
    return ConstrainedModel(mass=m_q, stiffness=k_q, transform=t)


def newmark(mass, stiffness, load, dt: float, n_steps: int, outputs: np.ndarray,
            solver: str = "auto") -> np.ndarray:
    """Average-acceleration Newmark (beta = 1/4, gamma = 1/2), zero initial state.

    ``load(t) -> (n,)`` force vector, ``outputs`` (n_out, n) maps the state to the recorded
    quantities; returns (n_steps + 1, n_out). Sparse systems use ``linsolve.factorize``."""
    a0, a1 = 4.0 / dt**2, 4.0 / dt
    n = mass.shape[0]
    eff = stiffness + a0 * mass
    if sp.issparse(eff):
        solve = factorize(sp.csr_matrix(eff), solver)
    else:
        factor = sla.cho_factor(eff)

        def solve(b):
            return sla.cho_solve(factor, b)
    u, v = np.zeros(n), np.zeros(n)
    acc = np.zeros(n)  # zero initial load assumed
    out = np.zeros((n_steps + 1, outputs.shape[0]))
    for k in range(1, n_steps + 1):
        rhs = load(k * dt) + mass @ (a0 * u + a1 * v + acc)
        u_new = solve(rhs)
        acc_new = a0 * (u_new - u) - a1 * v - acc
        v = v + 0.5 * dt * (acc + acc_new)
        u, acc = u_new, acc_new
        out[k] = outputs @ u
    return out


def half_sine(amplitude: float, duration_s: float):
    """Scalar pulse F(t) = A sin(pi t / T) for 0 <= t <= T, else 0."""
    def f(t: float) -> float:
        return amplitude * np.sin(np.pi * t / duration_s) if 0.0 <= t <= duration_s else 0.0
    return f
