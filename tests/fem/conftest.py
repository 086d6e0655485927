"""Shared, session-scoped FE models (kept small: the whole of tests/fem runs in < 2 min)."""
from __future__ import annotations

import logging
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from flexland.fem.assembly import FEMatrices, assemble
from flexland.fem.craig_bampton import CBResult, craig_bampton, free_free_eigen, to_hz
from flexland.fem.mesh import TetMesh, interface_node_sets, mesh_part
from flexland.fem.part import Part, load_part, part_from_dict

ROOT = Path(__file__).resolve().parents[2]
TUBE_FILE = ROOT / "fem_meshes" / "tube_slender.toml"
TUBE_TEST_MESH_M = 0.02  # 51k DOF: frequencies within 0.4 % of Timoshenko, mass within 0.01 %
TUBE_TRANSIENT_MESH_M = 0.03  # 26k DOF: the full-model Newmark run stays a few seconds
logging.getLogger("skfem").setLevel(logging.WARNING)
# the machine is shared: OpenMP spin-waiting with 2 MKL threads under load is 3x slower
os.environ.setdefault("MKL_NUM_THREADS", "1")


@dataclass(frozen=True)
class TubeModel:
    part: Part
    mesh: TetMesh
    fe: FEMatrices
    sets: dict
    cb: CBResult
    free_free_hz: np.ndarray
    free_free_vecs: np.ndarray


def _tube(mesh_size_m: float, n_free_free: int) -> TubeModel:
    part = load_part(TUBE_FILE).with_mesh_size(mesh_size_m)
    mesh = mesh_part(part)
    fe = assemble(mesh, part.material)
    sets = interface_node_sets(part, mesh.nodes_m)
    cb = craig_bampton(fe.mass, fe.stiffness, mesh.nodes_m, list(sets.values()), 12)
    lam, vecs = np.zeros(0), np.zeros((fe.mass.shape[0], 0))
    if n_free_free:
        lam, vecs = free_free_eigen(fe.mass, fe.stiffness, n_free_free,
                                    0.05 * cb.fixed_interface_eigenvalues[0])
    return TubeModel(part, mesh, fe, sets, cb, to_hz(lam), vecs)


@pytest.fixture(scope="session")
def tube_model() -> TubeModel:
    """Slender steel tube (fem_meshes/tube_slender.toml) at 0.02 m, 12 CB modes, 8 free-free."""
    return _tube(TUBE_TEST_MESH_M, 8)


@pytest.fixture(scope="session")
def coarse_tube_model() -> TubeModel:
    """The same tube at 0.03 m for the full-model transient."""
    return _tube(TUBE_TRANSIENT_MESH_M, 0)


@pytest.fixture(scope="session")
def small_tube():
    """Factory: ``small_tube(**overrides)`` -> Part."""
    return _small_tube


def _small_tube(**over) -> Part:
    """A small tube (a few thousand DOF) for cache / command tests."""
    data = {"shape": "tube", "length_m": 0.3, "outer_radius_m": 0.02, "wall_thickness_m": 0.005,
            "mesh_size_m": 0.02, "interfaces": ["end_a", "end_b"],
            "material": {"youngs_modulus_pa": 2.1e11, "poisson_ratio": 0.3, "density_kg_m3": 7850}}
    data.update(over)
    return part_from_dict(data, label="small.toml", default_name="small_tube")
