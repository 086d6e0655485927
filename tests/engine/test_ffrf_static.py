"""Static tip deflection of the cantilevered CB/FFRF body in exudyn vs the full FE model."""
import numpy as np
import pytest

from tests.support.fem_testing import full_static_rbe2
from tests.support.ffrf_testmodels import build_cantilever, marker_position, solve_static

LOADS_N = {"transverse": np.array([0.0, 0.0, -200.0]), "axial": np.array([5.0e3, 0.0, 0.0]),
           "oblique": np.array([1.0e3, 150.0, -100.0])}


def exudyn_tip_displacement(body, force_n, basis):
    model = build_cantilever(body, body.interface("end_a").reference_point_m, force_n=force_n, basis=basis)
    solve_static(model)
    return marker_position(model, model.handle.marker("end_b")) - body.interface("end_b").reference_point_m


@pytest.mark.parametrize("load", sorted(LOADS_N))
@pytest.mark.parametrize("basis", ["restricted", "full"])
def test_static_tip_deflection_matches_full_fe(beam, load, basis):
    force = LOADS_N[load]
    ref = full_static_rbe2(beam, "end_a", "end_b", force)[:3]
    u = exudyn_tip_displacement(beam, force, basis)
    assert np.linalg.norm(u) > 0
    # the loaded component within 1 % (here ~1e-9: static modes span the RBE2 response exactly)
    assert np.linalg.norm(u - ref) <= 0.01 * np.linalg.norm(ref)
    main = np.argmax(np.abs(force))
    assert u[main] == pytest.approx(ref[main], rel=0.01)


def test_transverse_deflection_close_to_beam_theory(beam):
    """Sanity of the FE itself: Timoshenko cantilever, 1 m x 40 x 40 mm steel."""
    spec = beam.meta["spec"]
    F = 200.0
    E, nu = spec.youngs_modulus_pa, spec.poisson_ratio
    I = spec.width_m * spec.height_m**3 / 12
    A = spec.width_m * spec.height_m
    G = E / (2 * (1 + nu))
    timoshenko = F * spec.length_m**3 / (3 * E * I) + F * spec.length_m / (5 / 6 * G * A)
    u = exudyn_tip_displacement(beam, np.array([0.0, 0.0, -F]), "restricted")
    assert -u[2] == pytest.approx(timoshenko, rel=0.03)


@pytest.mark.parametrize("load", ["transverse", "axial"])
def test_restricted_basis_equals_full_node_version(beam, load):
    u_r = exudyn_tip_displacement(beam, LOADS_N[load], "restricted")
    u_f = exudyn_tip_displacement(beam, LOADS_N[load], "full")
    assert np.linalg.norm(u_r - u_f) <= 1e-3 * np.linalg.norm(u_f)


def test_node_position_markers_follow_the_fe_displacement(beam):
    """MarkerSuperElementPosition at FE output nodes (restricted basis) = full basis = full FE solve."""
    force = LOADS_N["oblique"]
    nodes = [int(i) for i in beam.interface("end_b").node_indices[:3]] + [int(np.argmin(np.abs(beam.nodes_m[:, 0] - 0.5)))]
    pos = {}
    for basis in ("restricted", "full"):
        m = build_cantilever(beam, beam.interface("end_a").reference_point_m, force_n=force, basis=basis,
                             output_node_indices=nodes)
        solve_static(m)
        pos[basis] = np.array([marker_position(m, m.info["node_markers"][n]) for n in nodes]) - beam.nodes_m[nodes]
    assert np.abs(pos["restricted"] - pos["full"]).max() <= 1e-9 * np.abs(pos["full"]).max()
    # end_b nodes move rigidly with the RBE2 interface: t + theta x r from the full FE solve
    t_theta = full_static_rbe2(beam, "end_a", "end_b", force)
    r = beam.nodes_m[nodes[:3]] - beam.interface("end_b").reference_point_m
    expected = t_theta[:3] + np.cross(t_theta[3:], r)
    assert np.abs(pos["restricted"][:3] - expected).max() <= 1e-6 * np.abs(expected).max()
