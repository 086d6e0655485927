"""Mesh node order, interface sets, FE matrix invariants, mass properties vs analytic."""
import numpy as np
import pytest

from flexland.fem.assembly import assemble, mass_properties, rigid_body_modes
from flexland.fem.mesh import interface_node_sets, mesh_part

VTK_EDGES = [(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)]


def test_tet10_mid_nodes_follow_vtk_order():
    """Box beam (flat faces only): every mid-side node is the midpoint of its VTK edge."""
    from flexland.fem.part import part_from_dict
    part = part_from_dict({"shape": "box_beam", "length_m": 0.2, "width_m": 0.04, "height_m": 0.03,
                           "wall_thickness_m": 0.008, "mesh_size_m": 0.015,
                           "material": {"youngs_modulus_pa": 1e9, "poisson_ratio": 0.3,
                                        "density_kg_m3": 1000}})
    mesh = mesh_part(part)
    x = mesh.nodes_m[mesh.tets]
    for k, (a, b) in enumerate(VTK_EDGES):
        np.testing.assert_allclose(x[:, 4 + k], 0.5 * (x[:, a] + x[:, b]), atol=1e-12)
    # gmsh's own order would swap (1,3) and (2,3): make sure the check can fail
    assert not np.allclose(x[:, 8], 0.5 * (x[:, 2] + x[:, 3]))
    # no unused nodes, positive volume, exact volume of a prismatic section
    assert np.array_equal(np.unique(mesh.tets), np.arange(mesh.n_nodes))
    fe = assemble(mesh, part.material)
    exact = (0.04 * 0.03 - 0.024 * 0.014) * 0.2
    assert fe.volume_m3 == pytest.approx(exact, rel=1e-12)


def test_interface_sets_and_surface(small_tube):
    part = small_tube(interfaces=["end_a", "end_b", "mid"])
    mesh = mesh_part(part)
    sets = interface_node_sets(part, mesh.nodes_m)
    for name, z in (("end_a", 0.0), ("end_b", 0.3), ("mid", 0.15)):
        np.testing.assert_allclose(mesh.nodes_m[sets[name], 2], z, atol=1e-9)
        r = np.hypot(*mesh.nodes_m[sets[name], :2].T)
        assert r.min() > 0.015 - 1e-6 and r.max() < 0.02 + 1e-9
    # surface: only boundary faces, none on the internal mid plane
    tri_nodes = np.unique(mesh.surface_triangles)
    z = mesh.nodes_m[tri_nodes, 2]
    r = np.hypot(*mesh.nodes_m[tri_nodes, :2].T)
    interior_mid = (np.abs(z - 0.15) < 1e-9) & (r > 0.0151) & (r < 0.0199)
    assert not interior_mid.any()


def test_matrices_symmetric_with_rigid_null_space(tube_model):
    k, m = tube_model.fe.stiffness, tube_model.fe.mass
    assert abs(k - k.T).max() <= 1e-10 * abs(k).max()
    assert abs(m - m.T).max() <= 1e-12 * abs(m).max()
    r = rigid_body_modes(tube_model.mesh.nodes_m)
    assert np.abs(k @ r).max() < 1e-9 * abs(k).max()
    assert np.all(m.diagonal() > 0)


def test_mass_com_inertia_vs_analytic(tube_model):
    part, fe = tube_model.part, tube_model.fe
    rho, length, ro = part.material.density_kg_m3, part.length_m, part.outer_radius_m
    ri = ro - part.wall_thickness_m
    mass, com, inertia = mass_properties(fe.mass, tube_model.mesh.nodes_m)
    assert mass == pytest.approx(rho * fe.volume_m3, rel=1e-9)  # FE mass = rho x meshed volume
    m_exact = rho * np.pi * (ro**2 - ri**2) * length
    assert mass == pytest.approx(m_exact, rel=2e-3)
    np.testing.assert_allclose(com, [0, 0, length / 2], atol=2e-3 * length)
    j_axial = m_exact * (ro**2 + ri**2) / 2
    j_lateral = m_exact * ((ro**2 + ri**2) / 4 + length**2 / 12)
    np.testing.assert_allclose(np.diag(inertia), [j_lateral, j_lateral, j_axial], rtol=5e-3)
