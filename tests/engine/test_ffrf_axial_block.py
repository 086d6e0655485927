"""Issue 16 (perf5): one ``ObjectGenericODE2`` for the axial-stiffening terms of several parts
(``ffrf_stiffening.add_axial_stiffening_block``) must give exudyn the same system residual and
the same system Jacobian as one ``ffrf.add_axial_stiffening`` object per part (to 1e-12), with
parts of different mode counts."""
from types import SimpleNamespace

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
import pytest

from flexland.engine.exudyn.ffrf import add_axial_stiffening
from flexland.engine.exudyn.ffrf_stiffening import add_axial_stiffening_block

SIZES = (6, 4, 6)


def _parts(seed=7):
    rng = np.random.default_rng(seed)
    out = []
    for m in SIZES:
        a = rng.normal(size=(m, m))
        out.append((a @ a.T + 0.1 * np.eye(m), 5e3 * rng.normal(size=m), 1e8 * (1 + rng.random()),
                    1e-3 * rng.normal(size=m)))
    return out


def _system(block: bool, parts):
    mbs = exu.SystemContainer().AddSystem()
    terms = []
    for kg, r, k_a, q in parts:
        m = len(q)
        node = mbs.AddNode(eii.NodeGenericODE2(referenceCoordinates=[0.0] * m, initialCoordinates=list(q),
                                               initialCoordinates_t=[0.0] * m, numberOfODE2Coordinates=m))
        mbs.AddObject(eii.ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.eye(m)))
        terms.append((SimpleNamespace(n_modes=m, modal_node=node), kg, r, k_a))
    if block:
        add_axial_stiffening_block(mbs, terms)
    else:
        for t in terms:
            add_axial_stiffening(mbs, *t)
    mbs.Assemble()
    solver = exu.MainSolverImplicitSecondOrder()
    solver.InitializeSolver(mbs, exu.SimulationSettings())
    solver.ComputeODE2RHS(mbs)
    rhs = np.array(solver.GetSystemResidual())[:sum(SIZES)]
    solver.ComputeJacobianODE2RHS(mbs, scalarFactor_ODE2=0.7, scalarFactor_ODE2_t=0.0, scalarFactor_ODE1=0.0)
    return rhs, np.array(solver.GetSystemJacobian())[:sum(SIZES), :sum(SIZES)]


def test_block_object_equals_one_object_per_part():
    parts = _parts()
    f_part, j_part = _system(False, parts)
    f_block, j_block = _system(True, parts)
    assert np.abs(f_part).max() > 1.0  # the terms are there
    assert np.abs(f_block - f_part).max() <= 1e-12 * np.abs(f_part).max()
    assert np.abs(j_block - j_part).max() <= 1e-12 * np.abs(j_part).max()
    # block-diagonal: no coupling between parts
    assert np.abs(j_block[:SIZES[0], SIZES[0]:]).max() == 0.0


def test_block_rejects_mismatched_row():
    kg, r, k_a, _ = _parts()[0]
    with pytest.raises(ValueError, match="expected r"):
        add_axial_stiffening_block(None, [(SimpleNamespace(n_modes=len(r) + 1, modal_node=0), kg, r, k_a)])
