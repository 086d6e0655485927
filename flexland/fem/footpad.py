"""Footpad part: a meshed (gmsh tet10) pad reduced by Craig-Bampton, for the lander's
``footpad.model = "meshed"`` (seed 000 Sec. 1.3 meshes its pads with C3D10).

Geometry (part frame, z up along the pad axis, sole at z = 0)::

    joint face (z = height_m, radius hub_radius_m)   <- interface "joint" (piston/aux beam at F)
        frustum (solid), base radius web_radius_m on top of the sole plate
    sole plate: disc radius sole_radius_m, thickness sole_thickness_m
    sole (z = 0): nodes within patch_radius_m of the axis <- interface "sole" (contact patch)

Both interfaces are RBE2-like node sets (``flexland.fem.craig_bampton``); "joint" is the
floating-frame interface (its six rigid columns are dropped), so the basis holds the 6 static
modes of the contact patch plus ``n_modes`` fixed-interface modes. The contact patch is rigid
in the basis (RBE2): a contact force at its centroid is the same as the force spread over the
patch nodes by rigid-motion weights.

Part-file schema (``fem_meshes/rlv_footpad.toml``)::

    shape = "footpad"
    sole_radius_m, height_m, sole_thickness_m, web_radius_m, hub_radius_m, patch_radius_m
    mesh_size_m = 0.02            # optional (default: sole thickness)
    interfaces = ["joint", "sole"]
    [material]  youngs_modulus_pa, poisson_ratio, density_kg_m3

Static checks (:func:`cb_static_stiffness`, :func:`full_static_stiffness`) and frequencies
(:func:`clamped_frequencies_hz`) compare the CB model with the full FE model.
"""
from __future__ import annotations

import hashlib
import json
import logging
import math
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from flexland.errors import UserInputError
from flexland.fem import part as part_mod
from flexland.fem.assembly import assemble, mass_properties
from flexland.fem.craig_bampton import craig_bampton, rbe2_boundary_map, to_hz
from flexland.fem.linsolve import factorize
from flexland.fem.mesh import (GMSH_TET10, GMSH_TRI6, HIGH_ORDER_ELASTIC, _compact, _elements,
                               _nodes, gmsh_to_vtk_tet10)
from flexland.fem.reduced_body import Interface, ReducedBody
from flexland.schema import read_toml

log = logging.getLogger(__name__)
CODE_VERSION = "flexland.fem.footpad/1"
INTERFACES = ("joint", "sole")
_GEOMETRY_KEYS = ("sole_radius_m", "height_m", "sole_thickness_m", "web_radius_m",
                  "hub_radius_m", "patch_radius_m")
_KEYS = ("name", "shape", "mesh_size_m", "interfaces", "material", "description") + _GEOMETRY_KEYS
MAX_DOF = 150_000  # a pad is a small part: beyond this the mesh size is a typo


@dataclass(frozen=True)
class FootpadPart:
    name: str
    sole_radius_m: float
    height_m: float
    sole_thickness_m: float
    web_radius_m: float
    hub_radius_m: float
    patch_radius_m: float
    mesh_size_m: float
    material: part_mod.Material
    interfaces: tuple[str, ...] = INTERFACES
    source: str = ""

    @property
    def volume_m3(self) -> float:
        h = self.height_m - self.sole_thickness_m
        r1, r2 = self.web_radius_m, self.hub_radius_m
        return (math.pi * self.sole_radius_m**2 * self.sole_thickness_m
                + math.pi * h / 3.0 * (r1 * r1 + r1 * r2 + r2 * r2))

    @property
    def mass_kg(self) -> float:
        return self.volume_m3 * self.material.density_kg_m3

    def estimated_dof(self) -> int:
        """Quadratic-tet DOF estimate (as ``Part.estimated_dof``: 15 V / (h^2 min(h, t)))."""
        h = self.mesh_size_m
        return int(3 * part_mod.NODES_PER_UNIT * self.volume_m3
                   / (h * h * min(h, self.sole_thickness_m)))

    def geometry_dict(self) -> dict:
        d = {k: getattr(self, k) for k in _GEOMETRY_KEYS}
        d.update(shape="footpad", mesh_size_m=self.mesh_size_m, interfaces=list(self.interfaces),
                 material={"youngs_modulus_pa": self.material.youngs_modulus_pa,
                           "poisson_ratio": self.material.poisson_ratio,
                           "density_kg_m3": self.material.density_kg_m3})
        return d

    def with_mesh_size(self, mesh_size_m: float, what: str = "mesh_size_m") -> FootpadPart:
        """The same pad with another element size, under the file's own rules."""
        label = Path(self.source).name or "<footpad>"
        if isinstance(mesh_size_m, bool) or not isinstance(mesh_size_m, (int, float)):
            raise UserInputError(f"{label}: {what} = {mesh_size_m!r}: expected a length in metres")
        part_mod._check_positive(label, what, mesh_size_m)
        try:
            return check_footpad(replace(self, mesh_size_m=float(mesh_size_m)), label)
        except UserInputError as exc:
            if what == "mesh_size_m":
                raise
            raise UserInputError(f"{what} {mesh_size_m!r}: {exc}") from None

    def with_geometry(self, **kw) -> FootpadPart:
        """The same pad with some dimensions replaced (checked like the file)."""
        return check_footpad(replace(self, **{k: float(v) for k, v in kw.items()}))


def load_footpad(path: str | Path) -> FootpadPart:
    path = Path(path)
    if not path.is_file():
        raise UserInputError(f"{path}: part file not found: expected an existing .toml file")
    data = read_toml(path)
    return footpad_from_dict(data, label=path.name, default_name=path.stem, source=str(path))


def footpad_from_dict(data: dict, label: str = "<footpad>", default_name: str = "footpad",
                      source: str = "") -> FootpadPart:
    if data.get("shape") != "footpad":
        raise UserInputError(f"{label}: key 'shape' = {data.get('shape')!r}: expected 'footpad'")
    part_mod._check_keys(label, "", data, _KEYS)
    dims = {}
    for key in _GEOMETRY_KEYS:
        value = part_mod._number(label, data, key)
        part_mod._check_positive(label, key, value)
        dims[key] = value
    mesh = part_mod._number(label, data, "mesh_size_m", required=False)
    if mesh is None:
        mesh = dims["sole_thickness_m"]
    part_mod._check_positive(label, "mesh_size_m", mesh)
    names = data.get("interfaces", list(INTERFACES))
    if names != list(INTERFACES):
        raise UserInputError(f"{label}: key 'interfaces' = {names!r}: expected {list(INTERFACES)}")
    name = data.get("name", default_name if set(default_name) <= part_mod.NAME_CHARS else "footpad")
    pad = FootpadPart(name=part_mod.check_name(label, name), mesh_size_m=mesh,
                      material=part_mod._material(label, data), source=source, **dims)
    return check_footpad(pad, label)


def check_footpad(pad: FootpadPart, label: str = "") -> FootpadPart:
    """Consistent proportions (one-line errors naming the key)."""
    label = label or Path(pad.source).name or "<footpad>"
    rules = (("sole_thickness_m", pad.sole_thickness_m < pad.height_m, "< height_m"),
             ("web_radius_m", pad.web_radius_m <= pad.sole_radius_m, "<= sole_radius_m"),
             ("hub_radius_m", pad.hub_radius_m <= pad.web_radius_m, "<= web_radius_m"),
             ("patch_radius_m", pad.patch_radius_m <= pad.sole_radius_m, "<= sole_radius_m"),
             ("mesh_size_m", pad.mesh_size_m <= pad.hub_radius_m, "<= hub_radius_m"))
    for key, ok, want in rules:
        if not ok:
            raise UserInputError(f"{label}: key '{key}' = {getattr(pad, key)!r}: expected {key} {want}")
    if pad.patch_radius_m < pad.mesh_size_m:
        raise UserInputError(f"{label}: key 'patch_radius_m' = {pad.patch_radius_m!r}: expected "
                             f">= mesh_size_m ({pad.mesh_size_m!r}) so the patch holds nodes")
    dof = pad.estimated_dof()
    if dof > MAX_DOF:
        raise UserInputError(f"{label}: key 'mesh_size_m' = {pad.mesh_size_m!r}: the pad mesh "
                             f"would have ~{dof:,} DOF: expected at most {MAX_DOF:,} (coarser mesh)")
    return pad


# ----------------------------------------------------------------------------- mesh
def mesh_footpad(pad: FootpadPart):
    """gmsh tet10 mesh (OCC disc fused with a solid frustum), VTK node order."""
    import gmsh

    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add(pad.name)
        occ = gmsh.model.occ
        t = pad.sole_thickness_m
        disc = occ.addCylinder(0, 0, 0, 0, 0, t, pad.sole_radius_m)
        cone = occ.addCone(0, 0, t, 0, 0, pad.height_m - t, pad.web_radius_m, pad.hub_radius_m)
        occ.fuse([(3, disc)], [(3, cone)])
        occ.synchronize()
        size = pad.mesh_size_m
        gmsh.option.setNumber("Mesh.MeshSizeMax", size)
        gmsh.option.setNumber("Mesh.MeshSizeMin", 0.1 * size)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 12)
        gmsh.option.setNumber("Mesh.ElementOrder", 2)
        gmsh.option.setNumber("Mesh.SecondOrderLinear", 0)
        gmsh.option.setNumber("Mesh.HighOrderOptimize", HIGH_ORDER_ELASTIC)
        try:
            gmsh.model.mesh.generate(3)
        except Exception as exc:
            raise RuntimeError(f"gmsh failed to mesh footpad {pad.name!r}: {exc}") from None
        gmsh.model.mesh.setOrder(2)
        tags, coords = _nodes(gmsh)
        tets = _elements(gmsh, GMSH_TET10, 3, 10)
        tris = _elements(gmsh, GMSH_TRI6, 2, 6)
    finally:
        gmsh.finalize()
    return _compact(tags, coords, gmsh_to_vtk_tet10(tets), tris)


def footpad_node_sets(pad: FootpadPart, nodes_m: np.ndarray) -> dict:
    """"joint": all nodes of the top face (z = height_m); "sole": sole nodes (z = 0) within
    patch_radius_m of the axis."""
    tol = 1e-6 * pad.height_m
    z, r = nodes_m[:, 2], np.hypot(nodes_m[:, 0], nodes_m[:, 1])
    sets = {"joint": np.flatnonzero(np.abs(z - pad.height_m) < tol),
            "sole": np.flatnonzero((np.abs(z) < tol) & (r <= pad.patch_radius_m * (1 + 1e-9)))}
    for name, idx in sets.items():
        if idx.size < 6:
            raise RuntimeError(f"footpad {pad.name!r}: interface {name!r} has {idx.size} nodes")
    return sets


# ----------------------------------------------------------------------------- reduction
def compute_footpad_body(pad: FootpadPart, n_modes: int, solver: str = "auto") -> ReducedBody:
    t0 = time.perf_counter()
    mesh = mesh_footpad(pad)
    fe = assemble(mesh, pad.material)
    sets = footpad_node_sets(pad, mesh.nodes_m)
    cb = craig_bampton(fe.mass, fe.stiffness, mesh.nodes_m, [sets["joint"], sets["sole"]],
                       n_modes, solver=solver)
    mass_kg, com, inertia = mass_properties(fe.mass, mesh.nodes_m)
    interfaces = tuple(Interface(name=n, node_indices=sets[n], reference_point_m=ref)
                       for n, ref in zip(INTERFACES, cb.reference_points_m))
    meta = {"timings_s": {"total_s": time.perf_counter() - t0}, "code_version": CODE_VERSION,
            "source": pad.source, "mesh_size_m": pad.mesh_size_m, "n_nodes": mesh.n_nodes}
    log.info("%s: %d nodes, %d tet10, CB %d modes in %.2f s", pad.name, mesh.n_nodes,
             mesh.n_elements, cb.mode_basis.shape[1], meta["timings_s"]["total_s"])
    return ReducedBody(
        name=pad.name, nodes_m=mesh.nodes_m, mass_matrix=fe.mass, stiffness_matrix=fe.stiffness,
        mode_basis=cb.mode_basis, n_static_modes=cb.n_static_modes,
        fixed_interface_frequencies_hz=cb.fixed_interface_frequencies_hz,
        free_free_frequencies_hz=np.zeros(0), interfaces=interfaces, mass_kg=mass_kg,
        center_of_mass_m=com, inertia_kg_m2=inertia, volume_m3=fe.volume_m3,
        n_elements=mesh.n_elements, surface_triangles=mesh.surface_triangles, tets=mesh.tets,
        meta=meta)


def footpad_cache_key(pad: FootpadPart, n_modes: int) -> str:
    text = json.dumps({"part": pad.geometry_dict(), "name": pad.name, "n_modes": int(n_modes),
                       "code_version": CODE_VERSION}, sort_keys=True, default=float)
    return hashlib.sha256(text.encode()).hexdigest()


def build_footpad_body(pad: FootpadPart, n_modes: int, cache_dir=None,
                       use_cache: bool = True) -> ReducedBody:
    """Cached :func:`compute_footpad_body` (same cache files and checks as ``fem.cache``)."""
    from flexland.fem import cache

    key = footpad_cache_key(pad, n_modes)
    if not use_cache:
        return replace(compute_footpad_body(pad, n_modes), content_hash=key)
    paths = cache.cache_paths(pad, key, cache_dir)
    if paths[1].exists():
        try:
            return cache.load_cached(paths, key)
        except cache._Corrupt as exc:
            log.warning("footpad cache %s unusable (%s): rebuilding", paths[0].name, exc)
    body = replace(compute_footpad_body(pad, n_modes), content_hash=key)
    cache.save_cached(body, paths)
    return body


# ----------------------------------------------------------------------------- checks
def _frame_dofs(body: ReducedBody) -> np.ndarray:
    nodes = np.asarray(body.interface("joint").node_indices)
    return (3 * nodes[:, None] + np.arange(3)).ravel()


def patch_compliance_cb(body: ReducedBody) -> np.ndarray:
    """6x6 compliance of the sole patch centroid (translations, rotations) with the joint
    clamped, from the CB static modes: (Psi_s^T K Psi_s)^-1."""
    psi = body.mode_basis[:, :body.n_static_modes]
    k_red = psi.T @ (body.stiffness_matrix @ psi)
    return np.linalg.inv(0.5 * (k_red + k_red.T))


def cb_static_stiffness(body: ReducedBody) -> dict:
    """Normal (z) and tangential (x, y mean) stiffness of the patch centroid against the joint,
    force at the centroid, patch rotations free (the CB static modes)."""
    c = patch_compliance_cb(body)
    return {"normal_n_m": 1.0 / c[2, 2], "tangential_n_m": 2.0 / (c[0, 0] + c[1, 1])}


def _rbe2_system(body: ReducedBody, matrix) -> sp.csr_matrix:
    """Full FE ``matrix`` with the joint nodes clamped and the patch nodes tied to the rigid
    motion a (6) of their centroid: unknowns [interior DOFs, a] (a transformation of the full
    system, independent of the CB code path)."""
    a = sp.csr_matrix(matrix)
    patch = np.asarray(body.interface("sole").node_indices)
    pd = (3 * patch[:, None] + np.arange(3)).ravel()
    interior = np.setdiff1d(np.setdiff1d(np.arange(a.shape[0]), _frame_dofs(body)), pd)
    t_map, _ = rbe2_boundary_map(body.nodes_m, patch)
    a_ib = sp.csr_matrix(a[interior][:, pd] @ t_map)
    a_bb = sp.csr_matrix(t_map.T @ (a[pd][:, pd] @ t_map))
    return sp.bmat([[a[interior][:, interior], a_ib], [a_ib.T, a_bb]]).tocsr()


def full_static_stiffness(body: ReducedBody, load: str = "traction") -> dict:
    """The same stiffnesses from the full FE model, joint nodes clamped, solved directly.

    ``load="rbe2"``: patch nodes tied to the rigid motion of their centroid
    (:func:`_rbe2_system`) -- must equal the CB value to solver precision.
    ``load="traction"``: a uniform traction over the patch (consistent tet10 face loads,
    corners 0 and mid-side nodes A/3 per face), displacement = its work-conjugate mean; the
    patch deforms freely, so this is the softer, physical contact-patch stiffness."""
    k = sp.csr_matrix(body.stiffness_matrix)
    n = k.shape[0]
    if load == "rbe2":
        kr = _rbe2_system(body, k)
        rhs = np.zeros((kr.shape[0], 3))
        rhs[kr.shape[0] - 6 + np.arange(3), np.arange(3)] = 1.0
        u = factorize(kr)(rhs)[kr.shape[0] - 6:kr.shape[0] - 3]
        return {"normal_n_m": 1.0 / u[2, 2], "tangential_n_m": 2.0 / (u[0, 0] + u[1, 1])}
    if load != "traction":
        raise ValueError(f"load {load!r}: expected 'rbe2' or 'traction'")
    free = np.setdiff1d(np.arange(n), _frame_dofs(body))
    w = patch_traction_weights(body)
    solve = factorize(k[free][:, free])
    out = {}
    for axis, key in ((2, "normal_n_m"), (0, "tx"), (1, "ty")):
        f = np.zeros(n)
        f[3 * np.arange(body.n_nodes) + axis] = w
        u = np.zeros(n)
        u[free] = solve(f[free])
        out[key] = 1.0 / float(w @ u[3 * np.arange(body.n_nodes) + axis])
    return {"normal_n_m": out["normal_n_m"], "tangential_n_m": 0.5 * (out["tx"] + out["ty"])}


def patch_traction_weights(body: ReducedBody) -> np.ndarray:
    """Nodal load fractions (sum 1) of a uniform traction on the sole faces whose centroid
    lies within the patch radius (flat tet10 faces: mid-side nodes A/3 each, corners 0)."""
    patch = set(np.asarray(body.interface("sole").node_indices).tolist())
    x = body.nodes_m
    w = np.zeros(body.n_nodes)
    faces = ((0, 1, 2, 4, 5, 6), (0, 1, 3, 4, 8, 7), (1, 2, 3, 5, 9, 8), (0, 2, 3, 6, 9, 7))
    for tet in body.tets:
        for f in faces:
            corners = tet[list(f[:3])]
            if all(int(c) in patch for c in corners) and np.allclose(x[corners, 2], 0.0, atol=1e-12):
                a = 0.5 * np.linalg.norm(np.cross(x[corners[1]] - x[corners[0]],
                                                  x[corners[2]] - x[corners[0]]))
                w[tet[list(f[3:])]] += a / 3.0
    return w / w.sum()


def clamped_frequencies_hz(body: ReducedBody, n: int = 6, model: str = "cb") -> np.ndarray:
    """Lowest ``n`` frequencies with the joint face clamped and the sole free: ``"cb"`` from
    the CB basis, ``"full_rbe2"`` from the full FE model with the same rigid patch (the CB
    truncation check), ``"full"`` from the full FE model with a free patch (what the RBE2
    patch costs)."""
    import scipy.linalg as sla
    import scipy.sparse.linalg as spla

    if model == "cb":
        psi = body.mode_basis
        kr = psi.T @ (body.stiffness_matrix @ psi)
        mr = psi.T @ (body.mass_matrix @ psi)
        vals = sla.eigh(0.5 * (kr + kr.T), 0.5 * (mr + mr.T), eigvals_only=True)
        return to_hz(np.sort(vals)[:n])
    if model == "full_rbe2":
        k, m = _rbe2_system(body, body.stiffness_matrix), _rbe2_system(body, body.mass_matrix)
    elif model == "full":
        free = np.setdiff1d(np.arange(body.mass_matrix.shape[0]), _frame_dofs(body))
        k = sp.csr_matrix(body.stiffness_matrix)[free][:, free]
        m = sp.csr_matrix(body.mass_matrix)[free][:, free]
    else:
        raise ValueError(f"model {model!r}: expected 'cb', 'full_rbe2' or 'full'")
    op = spla.LinearOperator(k.shape, matvec=factorize(k), dtype=float)
    vals = spla.eigsh(k, k=n, M=m, sigma=0.0, OPinv=op, which="LM", v0=np.ones(k.shape[0]),
                      return_eigenvectors=False)
    return to_hz(np.sort(vals))


def footpad_report(body: ReducedBody, n_freq: int = 6, free_patch: bool = True) -> dict:
    """Mass, static stiffness (CB, full FE rbe2, full FE traction) and joint-clamped frequencies
    (CB, full FE rigid patch and, with ``free_patch``, full FE free patch)."""
    cb = cb_static_stiffness(body)
    rbe2 = full_static_stiffness(body, "rbe2")
    trac = full_static_stiffness(body, "traction")
    n_cb = body.mode_basis.shape[1]
    n = min(n_freq, n_cb)
    f_cb = clamped_frequencies_hz(body, n, "cb")
    f_rbe2 = clamped_frequencies_hz(body, n, "full_rbe2")
    f_full = clamped_frequencies_hz(body, n, "full") if free_patch else np.full(n, np.nan)
    return {"mass_kg": body.mass_kg, "n_nodes": body.n_nodes, "n_elements": body.n_elements,
            "n_modes_basis": n_cb, "stiffness_cb": cb, "stiffness_full_rbe2": rbe2,
            "stiffness_full_traction": trac,
            "clamped_frequencies_cb_hz": f_cb.tolist(),
            "clamped_frequencies_full_rbe2_hz": f_rbe2.tolist(),
            "clamped_frequencies_full_free_patch_hz": f_full.tolist(),
            "fixed_interface_frequencies_hz": np.asarray(body.fixed_interface_frequencies_hz).tolist()}
