"""``write_modes``: frequencies and mode shapes of a part for inspection in ParaView."""
from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from flexland.fem.cache import build_reduced_body
from flexland.fem.craig_bampton import free_free_eigen
from flexland.fem.mesh import TetMesh, write_vtu
from flexland.fem.part import load_part
from flexland.schema import read_toml


def load_any_part(path: str | Path):
    """A part file of any kind ``flexland modes`` reads: a beam/tube :class:`Part` or a meshed
    footpad (``shape = "footpad"``)."""
    p = Path(path)
    if p.is_file() and p.suffix == ".toml" and read_toml(p).get("shape") == "footpad":
        from flexland.fem.footpad import load_footpad
        return load_footpad(p)
    return load_part(p)


def _reduced_body(part, n_modes: int, mesh_size_m, cache_dir):
    from flexland.fem.footpad import FootpadPart, build_footpad_body

    if isinstance(part, FootpadPart):
        if mesh_size_m is not None:
            part = part.with_mesh_size(mesh_size_m, "--mesh-size-m")
        return build_footpad_body(part, n_modes, cache_dir=cache_dir)
    return build_reduced_body(part, n_modes, mesh_size_m=mesh_size_m, cache_dir=cache_dir)


def write_modes(part_path: str | Path, n_modes: int, out_dir: str | Path,
                mesh_size_m: float | None = None, cache_dir: str | Path | None = None) -> dict:
    """Build (or load) the reduced body of ``part_path`` and write ``modes.json`` and
    ``modes.vtu`` to ``out_dir``. ``modes.vtu`` holds, as point data, the free-free elastic
    modes (``free_free_<i>_<f>hz``, mass-normalised), the fixed-interface modes
    (``fixed_interface_<i>_<f>hz``) and the static interface modes (``static_<i>``).
    Returns the ``modes.json`` content."""
    if int(n_modes) != n_modes or n_modes < 1:
        from flexland.errors import UserInputError
        raise UserInputError(f"--modes {n_modes}: expected an integer >= 1")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    part = load_any_part(part_path)
    t0 = time.perf_counter()
    body = _reduced_body(part, int(n_modes), mesh_size_m, cache_dir)
    t_body = time.perf_counter() - t0
    t1 = time.perf_counter()
    ff_hz, ff_vecs = body.free_free_frequencies_hz, body.free_free_mode_shapes
    if ff_vecs is None or ff_vecs.shape[1] < ff_hz.size:
        ff_hz, ff_vecs = _free_free_shapes(body, int(n_modes))
    t_shapes = time.perf_counter() - t1
    point_data = _point_data(body, ff_hz, ff_vecs)
    mesh = TetMesh(nodes_m=body.nodes_m, tets=body.tets, surface_triangles=body.surface_triangles)
    write_vtu(out / "modes.vtu", mesh, point_data)
    summary = {
        "part": body.name, "source": str(part_path),
        "free_free_frequencies_hz": [float(f) for f in (body.free_free_frequencies_hz
                                                        if body.free_free_frequencies_hz.size else ff_hz)],
        "fixed_interface_frequencies_hz": [float(f) for f in body.fixed_interface_frequencies_hz],
        "reduced_free_free_frequencies_hz": body.meta.get("reduced_free_free_frequencies_hz", [])[: int(n_modes)],
        "mass_kg": body.mass_kg, "volume_m3": body.volume_m3,
        "center_of_mass_m": [float(c) for c in body.center_of_mass_m],
        "n_nodes": body.n_nodes, "n_elements": body.n_elements, "n_dof": 3 * body.n_nodes,
        "mesh_size_m": body.meta.get("mesh_size_m"), "n_static_modes": body.n_static_modes,
        "interfaces": [itf.name for itf in body.interfaces], "content_hash": body.content_hash,
        "timings_s": {"build_or_load_s": t_body, "mode_shapes_s": t_shapes,
                      "build": body.meta.get("timings_s", {})},
    }
    (out / "modes.json").write_text(json.dumps(summary, indent=2))
    return summary


def _free_free_shapes(body, n_modes: int) -> tuple[np.ndarray, np.ndarray]:
    lam0 = (2 * np.pi * body.fixed_interface_frequencies_hz[0]) ** 2 if body.fixed_interface_frequencies_hz.size else 1.0
    vals, vecs = free_free_eigen(body.mass_matrix, body.stiffness_matrix, n_modes, 0.05 * lam0)
    return np.sqrt(np.abs(vals)) / (2 * np.pi), vecs


def _point_data(body, ff_hz, ff_vecs) -> dict:
    n = body.n_nodes
    data = {}
    for i, (f, v) in enumerate(zip(ff_hz, ff_vecs.T)):
        data[f"free_free_{i + 1:02d}_{f:.1f}hz"] = v.reshape(n, 3)
    s = body.n_static_modes
    for i, f in enumerate(body.fixed_interface_frequencies_hz):
        data[f"fixed_interface_{i + 1:02d}_{f:.1f}hz"] = body.mode_basis[:, s + i].reshape(n, 3)
    for i in range(s):
        data[f"static_{i + 1:02d}"] = body.mode_basis[:, i].reshape(n, 3)
    return data
