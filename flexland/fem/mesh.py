"""Parametric gmsh meshes (OCC kernel, second-order tetrahedra) for :class:`Part` shapes.

Node order of ``TetMesh.tets`` (m, 10): the VTK / meshio ``tetra10`` order, i.e. corners
0-3, then mid-side nodes of edges (0,1), (1,2), (2,0), (0,3), (1,3), (2,3). gmsh's own order
has (2,3) and (1,3) as nodes 8 and 9 (swapped); :func:`gmsh_to_vtk_tet10` converts. The same
local edge order is used by scikit-fem's ``MeshTet2`` (edges (0,1),(1,2),(0,2),(0,3),(1,3),(2,3)).

Nodes are numbered 0..n-1 compactly (nodes not used by any tetrahedron, e.g. geometry
points, are dropped). ``surface_triangles`` (k, 3) are linear triangles: every boundary
six-node triangle is split into four, so mid-side nodes are drawn too.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from flexland.fem.part import Part

log = logging.getLogger(__name__)

GMSH_TET10 = 11  # gmsh element type ids
GMSH_TRI6 = 9
GMSH_TO_VTK_TET10 = np.array([0, 1, 2, 3, 4, 5, 6, 7, 9, 8])
MIN_ELEMENTS_PER_CIRCLE = 8  # curvature-based size cap: coarse sizes stay valid on tubes
HIGH_ORDER_ELASTIC = 3  # gmsh Mesh.HighOrderOptimize: 3 = elastic (fast; 2 can abort the process)


@dataclass(frozen=True)
class TetMesh:
    nodes_m: np.ndarray  # (n, 3) float
    tets: np.ndarray  # (m, 10) int, VTK tetra10 order
    surface_triangles: np.ndarray  # (k, 3) int, linear sub-triangles of the boundary tri6

    @property
    def n_nodes(self) -> int:
        return int(self.nodes_m.shape[0])

    @property
    def n_elements(self) -> int:
        return int(self.tets.shape[0])


def gmsh_to_vtk_tet10(tets_gmsh: np.ndarray) -> np.ndarray:
    """Reorder gmsh tet10 connectivity to VTK/meshio order (swap nodes 8 and 9)."""
    return np.asarray(tets_gmsh)[:, GMSH_TO_VTK_TET10]


def mesh_part(part: Part, mesh_size_m: float | None = None) -> TetMesh:
    """Mesh ``part`` with gmsh (headless) and return compact tet10 connectivity."""
    import gmsh

    size = float(mesh_size_m if mesh_size_m is not None else part.mesh_size_m)
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add(part.name)
        _build_geometry(gmsh, part)
        gmsh.option.setNumber("Mesh.MeshSizeMax", size)
        gmsh.option.setNumber("Mesh.MeshSizeMin", 0.1 * size)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", MIN_ELEMENTS_PER_CIRCLE)
        gmsh.option.setNumber("Mesh.ElementOrder", 2)
        gmsh.option.setNumber("Mesh.SecondOrderLinear", 0)  # mid-side nodes on the true surface
        # elastic high-order curving: moves interior nodes so thin curved walls do not fold
        gmsh.option.setNumber("Mesh.HighOrderOptimize", HIGH_ORDER_ELASTIC)
        try:
            gmsh.model.mesh.generate(3)
        except Exception as exc:  # gmsh raises a bare Exception
            raise RuntimeError(f"gmsh failed to mesh part {part.name!r} with mesh_size_m = "
                               f"{size}: {exc}") from None
        gmsh.model.mesh.setOrder(2)
        tags, coords = _nodes(gmsh)
        tets = _elements(gmsh, GMSH_TET10, 3, 10)
        tris = _elements(gmsh, GMSH_TRI6, 2, 6)
    finally:
        gmsh.finalize()
    return _compact(tags, coords, gmsh_to_vtk_tet10(tets), tris)


def _build_geometry(gmsh, part: Part) -> None:
    """OCC solid along z in two halves [0, L/2], [L/2, L], fragmented so the mid section
    is a conforming internal face (needed by the "mid" interface)."""
    occ = gmsh.model.occ
    half = 0.5 * part.length_m
    solids = [_section_solid(occ, part, z0, half) for z0 in (0.0, half)]
    occ.fragment([(3, solids[0])], [(3, solids[1])])
    occ.synchronize()


def _section_solid(occ, part: Part, z0: float, dz: float) -> int:
    wall = part.wall_thickness_m
    if part.shape == "tube":
        r = part.outer_radius_m
        outer = occ.addCylinder(0, 0, z0, 0, 0, dz, r)
        if wall is None:
            return outer
        inner = occ.addCylinder(0, 0, z0, 0, 0, dz, r - wall)
    elif part.shape == "box_beam":
        w, h = part.width_m, part.height_m
        outer = occ.addBox(-w / 2, -h / 2, z0, w, h, dz)
        if wall is None:
            return outer
        inner = occ.addBox(-w / 2 + wall, -h / 2 + wall, z0, w - 2 * wall, h - 2 * wall, dz)
    else:  # validated in part.py
        raise ValueError(f"unknown shape {part.shape!r}")
    out, _ = occ.cut([(3, outer)], [(3, inner)])
    return out[0][1]


def _nodes(gmsh) -> tuple[np.ndarray, np.ndarray]:
    tags, coords, _ = gmsh.model.mesh.getNodes()
    return np.asarray(tags, dtype=np.int64), np.asarray(coords, dtype=float).reshape(-1, 3)


def _elements(gmsh, etype: int, dim: int, nper: int) -> np.ndarray:
    blocks = []
    for _, tag in gmsh.model.getEntities(dim):
        types, _, enodes = gmsh.model.mesh.getElements(dim, tag)
        for t, en in zip(types, enodes):
            if t == etype:
                blocks.append(np.asarray(en, dtype=np.int64).reshape(-1, nper))
    if not blocks:
        return np.zeros((0, nper), dtype=np.int64)
    return np.vstack(blocks)


def _compact(tags, coords, tets_tag, tris_tag) -> TetMesh:
    """Map gmsh node tags to 0..n-1 over the nodes that tetrahedra use."""
    lookup = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
    lookup[tags] = np.arange(tags.size)
    tets_all = lookup[tets_tag]
    used = np.unique(tets_all)
    new_index = np.full(tags.size, -1, dtype=np.int64)
    new_index[used] = np.arange(used.size)
    tets = new_index[tets_all]
    tris6 = new_index[lookup[tris_tag]]
    tris6 = tris6[(tris6 >= 0).all(axis=1)]
    tris6 = _boundary_only(tris6, tets)
    nodes = coords[used]
    folded = count_folded(nodes, tets)
    if folded:
        log.info("mesh: %d of %d curved tet10 fold near a corner (det J < 0 at a check point); "
                 "refine the mesh for solvers that reject them (CalculiX)", folded, len(tets))
    return TetMesh(nodes_m=nodes, tets=tets, surface_triangles=split_tri6(tris6))


# natural coordinates (r, s, t) where curved-element Jacobians are checked: corners, edge
# midpoints, centroid and the 4-point Gauss rule (CalculiX C3D10 checks the latter)
_CHECK_POINTS = np.array(
    [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0.5, 0, 0), (0.5, 0.5, 0), (0, 0.5, 0),
     (0, 0, 0.5), (0.5, 0, 0.5), (0, 0.5, 0.5), (0.25, 0.25, 0.25), (0.1381966, 0.1381966, 0.1381966),
     (0.5854102, 0.1381966, 0.1381966), (0.1381966, 0.5854102, 0.1381966),
     (0.1381966, 0.1381966, 0.5854102)])
_VTK_EDGES = ((0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3))


def tet10_shape_gradients(rst) -> np.ndarray:
    """(10, 3) derivatives of the VTK-ordered tet10 shape functions at natural point rst."""
    r, s, t = rst
    lam = (1 - r - s - t, r, s, t)
    dlam = np.array([[-1, -1, -1], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    d = np.zeros((10, 3))
    for i in range(4):
        d[i] = (4 * lam[i] - 1) * dlam[i]
    for k, (a, b) in enumerate(_VTK_EDGES):
        d[4 + k] = 4 * (lam[a] * dlam[b] + lam[b] * dlam[a])
    return d


def jacobian_ratio(nodes_m: np.ndarray, tets: np.ndarray) -> np.ndarray:
    """min(det J) / |det J at the centroid| per element over the check points (> 0: valid)."""
    x = nodes_m[tets]
    dets = np.stack([np.linalg.det(np.einsum("eni,nj->eij", x, tet10_shape_gradients(p)))
                     for p in _CHECK_POINTS])
    centre = dets[10]
    return (dets * np.sign(centre)).min(axis=0) / np.abs(centre)


def count_folded(nodes_m: np.ndarray, tets: np.ndarray) -> int:
    """Number of curved tet10 whose Jacobian changes sign at a check point (folded)."""
    return int((jacobian_ratio(nodes_m, tets) <= 0.0).sum())


def _boundary_only(tris6: np.ndarray, tets: np.ndarray) -> np.ndarray:
    """Drop internal faces (the fragment face at L/2 is meshed but is not on the boundary)."""
    faces = np.sort(np.vstack([tets[:, [0, 1, 2]], tets[:, [0, 1, 3]],
                               tets[:, [0, 2, 3]], tets[:, [1, 2, 3]]]), axis=1)
    uniq, counts = np.unique(faces, axis=0, return_counts=True)
    boundary = {tuple(f) for f in uniq[counts == 1]}
    keep = [tuple(sorted(t[:3])) in boundary for t in tris6]
    return tris6[np.asarray(keep, dtype=bool)] if len(tris6) else tris6


def split_tri6(tris6: np.ndarray) -> np.ndarray:
    """Split six-node triangles (corners 0-2, mid nodes 3:(0,1), 4:(1,2), 5:(2,0)) into four."""
    if len(tris6) == 0:
        return np.zeros((0, 3), dtype=np.int64)
    t = tris6
    return np.vstack([t[:, [0, 3, 5]], t[:, [3, 1, 4]], t[:, [5, 4, 2]], t[:, [3, 4, 5]]])


def interface_node_sets(part: Part, nodes_m: np.ndarray, tol_m: float | None = None) -> dict:
    """Geometric node sets: "end_a" (z = 0), "end_b" (z = L), "mid" (z = L/2 section)."""
    tol = tol_m if tol_m is not None else 1e-6 * part.length_m
    z = nodes_m[:, 2]
    planes = {"end_a": 0.0, "end_b": part.length_m, "mid": 0.5 * part.length_m}
    sets = {}
    for name in part.interfaces:
        idx = np.flatnonzero(np.abs(z - planes[name]) < tol)
        if idx.size < 3:
            raise RuntimeError(f"interface {name!r} of part {part.name!r}: only {idx.size} nodes "
                               f"found at z = {planes[name]} m")
        sets[name] = idx
    return sets


def write_vtu(path: str | Path, mesh: TetMesh, point_data: dict | None = None) -> None:
    """Write the tet10 mesh (with optional point data) as VTU for ParaView."""
    import meshio

    out = meshio.Mesh(points=mesh.nodes_m, cells=[("tetra10", mesh.tets)],
                      point_data=point_data or {})
    meshio.write(str(path), out, binary=True)
