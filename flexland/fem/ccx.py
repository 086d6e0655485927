"""Independent check with CalculiX (``ccx``): write the same tet10 mesh as C3D10 with a
*FREQUENCY step, run it and read the eigenfrequencies. CalculiX C3D10 node order is the
VTK order used by :class:`~flexland.fem.mesh.TetMesh`; elements are flipped where needed so
every corner Jacobian is positive."""
from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np

from flexland.fem.mesh import TetMesh
from flexland.fem.part import Material

FLIP = np.array([0, 2, 1, 3, 6, 5, 4, 7, 9, 8])  # swap corners 1 <-> 2 with their edges


def ccx_executable() -> str | None:
    return shutil.which("ccx") or shutil.which("ccx_2.20") or shutil.which("ccx2.20")


def positively_oriented(mesh: TetMesh) -> np.ndarray:
    x = mesh.nodes_m[mesh.tets[:, :4]]
    vol = np.einsum("ij,ij->i", np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), x[:, 3] - x[:, 0])
    tets = mesh.tets.copy()
    tets[vol < 0] = tets[vol < 0][:, FLIP]
    return tets


def write_frequency_inp(path: Path, mesh: TetMesh, material: Material, n_modes: int,
                        fixed_nodes: np.ndarray | None = None) -> None:
    """C3D10 model with a *FREQUENCY step (fixed nodes: all three translations clamped)."""
    tets = positively_oriented(mesh)
    lines = ["*HEADING", "flexland tet10 model", "*NODE, NSET=NALL"]
    lines += [f"{i + 1}, {x:.12e}, {y:.12e}, {z:.12e}" for i, (x, y, z) in enumerate(mesh.nodes_m)]
    lines.append("*ELEMENT, TYPE=C3D10, ELSET=EALL")
    lines += [f"{e + 1}, " + ", ".join(str(n + 1) for n in t) for e, t in enumerate(tets)]
    if fixed_nodes is not None and len(fixed_nodes):
        lines.append("*NSET, NSET=NFIX")
        ids = [str(n + 1) for n in fixed_nodes]
        lines += [", ".join(ids[i:i + 12]) for i in range(0, len(ids), 12)]
    lines += ["*MATERIAL, NAME=MAT", "*ELASTIC",
              f"{material.youngs_modulus_pa:.10e}, {material.poisson_ratio}",
              "*DENSITY", f"{material.density_kg_m3}",
              "*SOLID SECTION, ELSET=EALL, MATERIAL=MAT", "*STEP", "*FREQUENCY", f"{n_modes}"]
    if fixed_nodes is not None and len(fixed_nodes):
        lines += ["*BOUNDARY", "NFIX, 1, 3"]
    lines.append("*END STEP")
    path.write_text("\n".join(lines) + "\n")


def run_ccx_frequencies(work_dir: Path, mesh: TetMesh, material: Material, n_modes: int,
                        fixed_nodes: np.ndarray | None = None, timeout_s: float = 900) -> np.ndarray:
    """Run ccx in ``work_dir``; return the eigenfrequencies in Hz."""
    exe = ccx_executable()
    if exe is None:
        raise FileNotFoundError("ccx not found (Debian package calculix-ccx)")
    work_dir.mkdir(parents=True, exist_ok=True)
    write_frequency_inp(work_dir / "model.inp", mesh, material, n_modes, fixed_nodes)
    proc = subprocess.run([exe, "-i", "model"], cwd=work_dir, capture_output=True, text=True,
                          timeout=timeout_s, env={"OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"})
    dat = work_dir / "model.dat"
    if proc.returncode != 0 or not dat.exists():
        raise RuntimeError(f"ccx failed (rc {proc.returncode}): {proc.stdout[-300:]}")
    return parse_dat_frequencies(dat.read_text())


def parse_dat_frequencies(text: str) -> np.ndarray:
    """Frequencies (cycles/time) from the EIGENVALUE OUTPUT table of a ccx .dat file."""
    block = text.split("E I G E N V A L U E   O U T P U T")[1]
    rows = re.findall(r"^\s*(\d+)\s+([-+0-9.Ee]+)\s+([-+0-9.Ee]+)\s+([-+0-9.Ee]+)\s+([-+0-9.Ee]+)\s*$",
                      block.split("P A R T I C I P A T I O N")[0], flags=re.M)
    return np.array([float(r[3]) for r in rows])
