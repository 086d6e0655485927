"""The engine on a body from the production chain (gmsh tet10 -> scikit-fem -> flexland CB)."""
import dataclasses
from pathlib import Path

import numpy as np
import pytest

from tests.support.fem_testing import full_static_rbe2
from tests.support.ffrf_testmodels import build_cantilever, marker_position, solve_static

PART = Path(__file__).resolve().parents[2] / "fem_meshes" / "tube_slender.toml"


@pytest.fixture(scope="module")
def tube():
    from flexland.fem.cache import build_reduced_body
    from flexland.fem.part import load_part

    part = dataclasses.replace(load_part(PART), length_m=0.6).with_mesh_size(0.04)  # ~2.5k nodes, ~4 s
    return build_reduced_body(part, n_modes=4, n_free_free=0, use_cache=False)


@pytest.mark.parametrize("force", [(0.0, -500.0, 0.0), (0.0, 0.0, 2.0e4)], ids=["transverse", "axial"])
def test_tet10_tube_static_tip_vs_full_fe(tube, force):
    force = np.asarray(force)
    ref = full_static_rbe2(tube, "end_a", "end_b", force)[:3]
    tips = {}
    for basis in ("restricted", "full"):
        m = build_cantilever(tube, tube.interface("end_a").reference_point_m, force_n=force, basis=basis)
        solve_static(m)
        tips[basis] = marker_position(m, m.handle.marker("end_b")) - tube.interface("end_b").reference_point_m
    assert np.linalg.norm(tips["restricted"] - ref) <= 0.01 * np.linalg.norm(ref)
    assert np.linalg.norm(tips["restricted"] - tips["full"]) <= 1e-3 * np.linalg.norm(tips["full"])
    assert np.linalg.norm(tips["restricted"] - ref) <= 1e-6 * np.linalg.norm(ref)  # measured ~5e-8
