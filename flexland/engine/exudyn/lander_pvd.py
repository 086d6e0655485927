"""Deformed shapes of the flexible lander parts for ParaView: a ``.pvd`` time series.

``simulate(case, "flexible", options={"pvd_dir": DIR, "pvd_frames": N})`` writes
``DIR/deformed.pvd`` and ``DIR/frame_XXXX.vtu``: every frame holds the surface mesh
(linear triangles) of all FFRF parts (main struts, auxiliary beams) at N output samples
evenly spread over the run, node positions in world coordinates,

    x = r0 + A (x_ref + Psi q)          (seed 000 eq 8: frame origin r0, rotation A)

with point data ``elastic_displacement_m`` (= A Psi q, world axes) and ``part`` (index), from
the stored frame-node and modal-coordinate sensors and the parts' full CB basis (reloaded
from the reduction cache). Pure numpy + meshio; the caller owns the directory.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from flexland.engine.exudyn import runner
from flexland.engine.exudyn.ffrf import recentred_body
from flexland.engine.exudyn.lander_flexible import reduced_leg_body, truncated_body


def part_surface(case, part) -> dict:
    """Full-basis data of one FFRF part: surface node indices, triangles (local), x_ref, Psi."""
    lg = case.leg
    # the same part frame as the run (origin on end_a, see lander_flexible.prepared_leg_body)
    if "pvd_body" in part.extra:  # meshed footpad (lander_footpad)
        body = part.extra["pvd_body"]()
    else:
        body = recentred_body(truncated_body(reduced_leg_body(case, part.extra["part_key"], part.extra["length_m"]),
                                             lg.n_modes, lg.flexible_stiffness_scale))
    tri = body.surface_triangles
    nodes = np.unique(tri)
    local = np.searchsorted(nodes, tri)
    rows = (3 * nodes[:, None] + np.arange(3)[None, :]).ravel()
    return {"nodes": nodes, "triangles": local, "x_ref": body.nodes_m[nodes],
            "psi": body.mode_basis[rows, :], "body": body}


def deformed_points(x_ref, psi, pos, rot, q):
    """World positions and elastic displacements of the nodes at one sample."""
    u_local = (psi @ q).reshape(-1, 3)
    a = rot.reshape(3, 3)
    return pos + (x_ref + u_local) @ a.T, u_local @ a.T


def write_pvd(case, mbs, handles, sens, out_dir, frames: int = 40) -> Path:
    import meshio

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    parts = [(j, p) for j, p in enumerate(sens["_parts"]) if "handle" in p.extra]
    data = []
    for j, p in parts:
        t, pos = runner.sensor_values(mbs, sens[(j, "pos")])
        rot = runner.sensor_values(mbs, sens[(j, "rot")])[1]
        q = runner.sensor_values(mbs, sens[(j, "q")])[1]
        data.append((p, part_surface(case, p), pos, rot, q))
    n = len(t)
    picks = np.unique(np.linspace(0, n - 1, max(int(frames), 1)).round().astype(int))
    entries = []
    for k, idx in enumerate(picks):
        pts, disp, tris, tag, offset = [], [], [], [], 0
        for i, (p, surf, pos, rot, q) in enumerate(data):
            x, u = deformed_points(surf["x_ref"], surf["psi"], pos[idx], rot[idx], q[idx])
            pts.append(x)
            disp.append(u)
            tris.append(surf["triangles"] + offset)
            tag.append(np.full(len(x), i))
            offset += len(x)
        name = f"frame_{k:04d}.vtu"
        meshio.write(str(out / name), meshio.Mesh(
            np.vstack(pts), [("triangle", np.vstack(tris))],
            point_data={"elastic_displacement_m": np.vstack(disp),
                        "part": np.concatenate(tag).astype(np.int32)}), binary=True)
        entries.append(f'    <DataSet timestep="{t[idx]:.9g}" part="0" file="{name}"/>')
    names = ", ".join(f"{i}: {p.name}" for i, (p, *_rest) in enumerate(data))
    text = ("<?xml version=\"1.0\"?>\n<!-- flexland: deformed FFRF parts; part ids " + names
            + " -->\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n"
            + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n")
    path = out / "deformed.pvd"
    path.write_text(text)
    return path
