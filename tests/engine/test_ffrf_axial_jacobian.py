"""Issue 16: the axial-stiffening object (``ffrf.add_axial_stiffening``) gets an analytic
Jacobian instead of exudyn's numerical differentiation of its Python user force. The Jacobian
must be the derivative of the force (central differences), the force the negative gradient of
U_G, and the sign/scaling handed to exudyn must reproduce exudyn's own numerical Jacobian."""
from types import SimpleNamespace

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np

from flexland.engine.exudyn.ffrf import add_axial_stiffening, axial_stiffening_energy
from flexland.engine.exudyn.ffrf_invariants import (
    axial_stiffening_force,
    axial_stiffening_jacobian,
)

N = 6


def _terms(seed=3):
    """Lander-like magnitudes: K_G ~ 1/m per modal unit, r ~ kN, k_a = E A / L ~ 1e8 N/m."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(N, N))
    kg = a @ a.T + 0.1 * np.eye(N)
    return kg, 5e3 * rng.normal(size=N), 1.0e8, 1e-3 * rng.normal(size=N)


def _central(fun, q, h):
    return np.column_stack([(fun(q + h * e) - fun(q - h * e)) / (2 * h) for e in np.eye(len(q))])


def test_jacobian_matches_central_differences_of_force():
    kg, r, k_a, q = _terms()
    jac = axial_stiffening_jacobian(q, kg, r, k_a)
    fd = _central(lambda x: axial_stiffening_force(x, kg, r, k_a), q, 1e-7)
    assert np.abs(jac - fd).max() <= 1e-6 * np.abs(fd).max()
    assert np.allclose(jac, jac.T, rtol=0, atol=1e-9 * np.abs(jac).max())  # -Hessian of U_G
    # every term matters: dropping the k_a (K_G q)(K_G q)^T part is visible
    kq = kg @ q
    assert np.abs(jac + k_a * np.outer(kq, kq) - fd).max() > 1e-3 * np.abs(fd).max()


def test_force_is_negative_gradient_of_energy():
    kg, r, k_a, q = _terms(5)
    grad = _central(lambda x: axial_stiffening_energy(x, kg, r, k_a), q, 1e-7)[0]
    f = axial_stiffening_force(q, kg, r, k_a)
    assert np.abs(f + grad).max() <= 1e-6 * np.abs(f).max()


def _exudyn_jacobian(analytic: bool, kg, r, k_a, q):
    mbs = exu.SystemContainer().AddSystem()
    node = mbs.AddNode(eii.NodeGenericODE2(referenceCoordinates=[0.0] * N, initialCoordinates=list(q),
                                           initialCoordinates_t=[0.0] * N, numberOfODE2Coordinates=N))
    mbs.AddObject(eii.ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.eye(N)))
    add_axial_stiffening(mbs, SimpleNamespace(n_modes=N, modal_node=node), kg, r, k_a, analytic_jacobian=analytic)
    mbs.Assemble()
    solver = exu.MainSolverImplicitSecondOrder()
    solver.InitializeSolver(mbs, exu.SimulationSettings())
    solver.ComputeJacobianODE2RHS(mbs, scalarFactor_ODE2=0.7, scalarFactor_ODE2_t=0.0, scalarFactor_ODE1=0.0)
    return np.array(solver.GetSystemJacobian())[:N, :N]


def test_exudyn_sign_convention_matches_numerical_jacobian():
    kg, r, k_a, q = _terms(7)
    q = 100 * q  # large enough that exudyn's forward differences are accurate
    analytic = _exudyn_jacobian(True, kg, r, k_a, q)
    numeric = _exudyn_jacobian(False, kg, r, k_a, q)
    assert np.abs(analytic - numeric).max() <= 1e-5 * np.abs(numeric).max()
    # ComputeJacobianODE2RHS gives fODE2 * d(RHS)/dq = 0.7 df/dq: the user function's -fODE2 df/dq
    # (LHS convention) is negated by exudyn, as its numerical Jacobian of the RHS force is
    assert np.allclose(analytic, 0.7 * axial_stiffening_jacobian(q, kg, r, k_a), rtol=1e-12, atol=0)
