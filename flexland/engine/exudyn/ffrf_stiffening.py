"""All axial-stiffening terms of a model in ONE exudyn object (issue 16, perf5).

:func:`ffrf.add_axial_stiffening` adds one ``ObjectGenericODE2`` with a Python force per FFRF
part; exudyn then calls Python once per part at every residual evaluation (8 calls per Newton
iteration on the rocket lander). :func:`add_axial_stiffening_block` puts the terms of several
parts on one ``ObjectGenericODE2`` over all their modal nodes: the force is the same per part
(block-diagonal K_G, see ``add_axial_stiffening``), computed with one matrix-vector product
per call, and the analytic Jacobian is the block-diagonal of
:func:`ffrf_invariants.axial_stiffening_jacobian` (exact, same numbers to round-off).
"""
from __future__ import annotations

import exudyn.itemInterface as eii
import numpy as np

from flexland.engine.exudyn import ffrf
from flexland.engine.exudyn.ffrf_invariants import axial_stiffening_jacobian


def block_stiffening_functions(blocks):
    """(force, jacobian) callables in exudyn's ``ObjectGenericODE2`` signature for the stacked
    modal coordinates of ``blocks`` = [(K_G, r, k_a), ...] (one per part, in node order)."""
    kgs = [np.ascontiguousarray(kg, dtype=float) for kg, _, _ in blocks]
    rs = [np.ascontiguousarray(r, dtype=float) for _, r, _ in blocks]
    k_as = np.array([float(k) for _, _, k in blocks])
    sizes = np.array([len(r) for r in rs])
    for kg, r in zip(kgs, rs):
        if kg.shape != (len(r), len(r)):
            raise ValueError(f"expected K_G ({len(r)}, {len(r)}) for r ({len(r)},), got {kg.shape}")
    n, nb = int(sizes.sum()), len(blocks)
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    # rows 0..n-1: block-diagonal K_G; rows n..n+nb-1: each part's r in its own columns
    kg_r = np.zeros((n + nb, n))
    for b, (s, m) in enumerate(zip(starts, sizes)):
        kg_r[s:s + m, s:s + m] = kgs[b]
        kg_r[n + b, s:s + m] = rs[b]
    r_all = np.concatenate(rs)
    half_k_a = 0.5 * k_as
    dot, asarray, repeat, reduceat = np.dot, np.asarray, np.repeat, np.add.reduceat

    def force(mbs_, t, item, q, q_t):
        q = asarray(q)
        y = dot(kg_r, q)
        kq = y[:n]
        g = reduceat(q * kq, starts)  # q_b^T K_G,b q_b per part
        return repeat(-(y[n:] + half_k_a * g), sizes) * kq - repeat(0.5 * g, sizes) * r_all

    def jacobian(mbs_, t, item, q, q_t, f_ode2, f_ode2_t):
        q = asarray(q)
        jac = np.zeros((n, n))
        for b, (s, m) in enumerate(zip(starts, sizes)):
            jac[s:s + m, s:s + m] = axial_stiffening_jacobian(q[s:s + m], kgs[b], rs[b], k_as[b])
        return -f_ode2 * jac

    return force, jacobian


def add_axial_stiffening_block(mbs, terms, analytic_jacobian: bool | None = None,
                               zero_mass_matrix: bool = False) -> int:
    """One ``ObjectGenericODE2`` with the axial-stiffening terms of every part in ``terms`` =
    [(handle, K_G, r, k_a), ...] (arguments as :func:`ffrf.add_axial_stiffening`); returns its
    object number. ``analytic_jacobian`` defaults to :data:`ffrf.AXIAL_STIFFENING_JACOBIAN`.
    ``zero_mass_matrix``: give the object a dense zero mass matrix (the code before perf5's
    last change, for A/B runs only; same results, slower)."""
    if not terms:
        raise ValueError("add_axial_stiffening_block needs at least one part")
    for h, kg, r, _ in terms:
        if np.shape(r) != (h.n_modes,):
            raise ValueError(f"expected r ({h.n_modes},) for a part with {h.n_modes} modes, got {np.shape(r)}")
    force, jacobian = block_stiffening_functions([(kg, r, k_a) for _, kg, r, k_a in terms])
    if analytic_jacobian is None:
        analytic_jacobian = ffrf.AXIAL_STIFFENING_JACOBIAN
    extra = {"jacobianUserFunction": jacobian} if analytic_jacobian else {}
    # no massMatrix: a zero dense (n x n) matrix (144 x 144 on the lander) is added entry by entry
    # into the system mass matrix at every Newton iteration (+22 us of 67 per evaluation, ~4 % of
    # a 0.5 s lander run; exact: benchmarks/results/2026-12-25-perf5/micro_0.03s_fast.json)
    if zero_mass_matrix:
        n = sum(h.n_modes for h, _, _, _ in terms)
        extra["massMatrix"] = np.zeros((n, n))
    return mbs.AddObject(eii.ObjectGenericODE2(
        nodeNumbers=[h.modal_node for h, _, _, _ in terms], forceUserFunction=force,
        visualization=eii.VObjectGenericODE2(show=False), **extra))
