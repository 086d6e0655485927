"""Uncached chain: Part -> gmsh tet10 mesh -> FE matrices -> Craig-Bampton -> ReducedBody."""
from __future__ import annotations

import logging
import time

import numpy as np

from flexland.fem.assembly import assemble, mass_properties
from flexland.fem.craig_bampton import (craig_bampton, free_free_eigen,
                                        reduced_free_free_eigenvalues, to_hz)
from flexland.fem.linsolve import resolve_method
from flexland.fem.mesh import interface_node_sets, mesh_part
from flexland.fem.part import Part
from flexland.fem.reduced_body import Interface, ReducedBody

log = logging.getLogger(__name__)
CODE_VERSION = "flexland.fem/3"  # bump when results of the chain change


def compute_reduced_body(part: Part, n_modes: int, n_free_free: int | None = None,
                         solver: str = "auto") -> ReducedBody:
    """Run the whole chain without cache. ``n_free_free`` elastic free-free frequencies
    (default: ``n_modes``) come from a full shift-invert eigensolve."""
    n_ff = n_modes if n_free_free is None else int(n_free_free)
    timings = {}
    t0 = time.perf_counter()
    mesh = mesh_part(part)
    timings["mesh_s"] = time.perf_counter() - t0
    log.info("%s: meshed %d nodes, %d tet10 (%d DOF) in %.2f s", part.name, mesh.n_nodes,
             mesh.n_elements, 3 * mesh.n_nodes, timings["mesh_s"])
    t1 = time.perf_counter()
    fe = assemble(mesh, part.material)
    timings["assembly_s"] = time.perf_counter() - t1
    log.info("%s: assembled M, K in %.2f s", part.name, timings["assembly_s"])
    sets = interface_node_sets(part, mesh.nodes_m)
    cb = craig_bampton(fe.mass, fe.stiffness, mesh.nodes_m, list(sets.values()), n_modes,
                       solver=solver)
    timings.update({f"cb_{k}": v for k, v in cb.timings_s.items()})
    free_free_hz, ff_shapes, timings["free_free_s"] = _free_free(fe, cb, n_ff, solver)
    reduced_hz = to_hz(reduced_free_free_eigenvalues(fe.mass, fe.stiffness, mesh.nodes_m,
                                                     cb.mode_basis))
    mass_kg, com, inertia = mass_properties(fe.mass, mesh.nodes_m)
    timings["total_s"] = time.perf_counter() - t0
    interfaces = tuple(Interface(name=name, node_indices=idx, reference_point_m=ref)
                       for (name, idx), ref in zip(sets.items(), cb.reference_points_m))
    meta = {"timings_s": timings, "solver": resolve_method(solver), "mesh_size_m": part.mesh_size_m,
            "reduced_free_free_frequencies_hz": reduced_hz.tolist(),
            "code_version": CODE_VERSION, "source": part.source}
    return ReducedBody(
        name=part.name, nodes_m=mesh.nodes_m, mass_matrix=fe.mass, stiffness_matrix=fe.stiffness,
        mode_basis=cb.mode_basis, n_static_modes=cb.n_static_modes,
        fixed_interface_frequencies_hz=cb.fixed_interface_frequencies_hz,
        free_free_frequencies_hz=free_free_hz, interfaces=interfaces, mass_kg=mass_kg,
        center_of_mass_m=com, inertia_kg_m2=inertia, volume_m3=fe.volume_m3,
        n_elements=mesh.n_elements, surface_triangles=mesh.surface_triangles,
        tets=mesh.tets, free_free_mode_shapes=ff_shapes, meta=meta)


def _free_free(fe, cb, n_ff: int, solver: str) -> tuple[np.ndarray, np.ndarray, float]:
    if n_ff <= 0:
        return np.zeros(0), np.zeros((fe.mass.shape[0], 0)), 0.0
    t0 = time.perf_counter()
    lam0 = cb.fixed_interface_eigenvalues[0] if cb.fixed_interface_eigenvalues.size else None
    shift = 0.05 * lam0 if lam0 else _shift_from_diagonals(fe)
    vals, vecs = free_free_eigen(fe.mass, fe.stiffness, n_ff, shift, solver)
    return to_hz(vals), vecs, time.perf_counter() - t0


def _shift_from_diagonals(fe) -> float:
    ratio = fe.stiffness.diagonal() / fe.mass.diagonal()
    return float(1e-8 * np.median(ratio))
