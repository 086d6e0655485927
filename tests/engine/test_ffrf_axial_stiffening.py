"""A tension-loaded cantilever (beam-column): the FFRF body's tip deflection must not depend on
where its floating frame sits, and must match the beam-column solution. Linear modes alone fail
both (issue ffrfconv: the lander's aux beam, a tie at 80-90 kN, gave peaks 15 % apart for the two
frame placements); ``ffrf.add_axial_stiffening`` adds the missing axial-force terms."""
import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
import pytest

from flexland.engine.exudyn.ffrf import add_axial_stiffening, add_flexible_body, prepare_flexible_body
from flexland.engine.exudyn.ffrf_invariants import axial_geometric_stiffness, mean_axial_force_row

P_N, H_N = 1.0e5, 1.0e3  # tension along the bar, transverse tip load (z)


def tip_deflection(body, frame_at_tip: bool, stiffening: bool) -> float:
    """Transverse tip deflection [m]: clamp at one end, tension P and load H at the other. The
    frame (end_a) sits at the clamp, or (frame_at_tip) at the loaded end with end_b clamped."""
    spec = body.meta["spec"]
    ea = spec.youngs_modulus_pa * spec.width_m * spec.height_m
    prep = prepare_flexible_body(body, interface_names=["end_a", "end_b"])
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    h = add_flexible_body(mbs, prep)
    if stiffening:
        kg = axial_geometric_stiffness(body.nodes_m, body.mode_basis, body.interface("end_a").reference_point_m,
                                       body.interface("end_b").reference_point_m)
        k_a = ea / spec.length_m
        row = mean_axial_force_row(body.nodes_m, body.mode_basis, body.interface("end_a").node_indices,
                                   body.interface("end_b").node_indices, k_a)
        add_axial_stiffening(mbs, h, kg, row, k_a)
    clamp, tip, sign = ("end_b", "end_a", -1.0) if frame_at_tip else ("end_a", "end_b", 1.0)
    ground = mbs.AddObject(eii.ObjectGround())
    mg = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground,
                                           localPosition=list(body.interface(clamp).reference_point_m)))
    mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[mg, h.marker(clamp)], constrainedAxes=[1] * 6,
                                         visualization=eii.VObjectJointGeneric(show=False)))
    mbs.AddLoad(eii.LoadForceVector(markerNumber=h.marker(tip), loadVector=[sign * P_N, 0.0, H_N]))
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ss.staticSolver.numberOfLoadSteps = 10
    ss.staticSolver.newton.relativeTolerance = 1e-10
    ss.staticSolver.verboseMode = 0
    ss.show.computationTime = False
    mbs.SolveStatic(ss)
    p = np.asarray(mbs.GetMarkerOutput(h.marker(tip), exu.OutputVariableType.Position))
    return float(p[2] - body.interface(tip).reference_point_m[2])


def beam_column_deflection(spec) -> float:
    """Euler-Bernoulli cantilever under tension P and tip load H: H/(P k) (kL - tanh kL), k^2 = P/EI."""
    ei = spec.youngs_modulus_pa * spec.width_m * spec.height_m**3 / 12
    k = np.sqrt(P_N / ei)
    return H_N / (P_N * k) * (k * spec.length_m - np.tanh(k * spec.length_m))


@pytest.fixture(scope="module")
def deflections(beam):
    return {(tip, st): tip_deflection(beam, tip, st) for tip in (False, True) for st in (False, True)}


def test_linear_modes_alone_depend_on_the_frame_placement(deflections, beam):
    """The defect the stiffening removes: without it the two placements differ by > 10 % and the
    frame-at-clamp body misses the tension stiffening (it returns the linear H L^3 / 3 EI)."""
    a, b = deflections[(False, False)], deflections[(True, False)]
    assert abs(a - b) > 0.1 * abs(a)
    assert a > 1.5 * beam_column_deflection(beam.meta["spec"])


def test_axial_stiffening_makes_the_frame_placement_irrelevant(deflections, beam):
    exact = beam_column_deflection(beam.meta["spec"])  # P L^2 / EI = 2.2: 47 % below the linear value
    a, b = deflections[(False, True)], deflections[(True, True)]
    assert a == pytest.approx(b, rel=0.02)
    assert a == pytest.approx(exact, rel=0.05) and b == pytest.approx(exact, rel=0.05)

