"""Shared lander runs: each Table-1 case is simulated once per test session."""
from __future__ import annotations

import pytest

from flexland.case import load_case


def _run(repo, name, overrides=()):
    from flexland.analysis.runs import simulate

    case = load_case(repo / "cases" / f"{name}.toml", list(overrides))
    return case, simulate(case)


@pytest.fixture(scope="session")
def all_legs_run(repo):
    return _run(repo, "rlv_all_legs")


@pytest.fixture(scope="session")
def one_two_one_run(repo):
    return _run(repo, "rlv_1_2_1")


@pytest.fixture(scope="session")
def two_two_run(repo):
    return _run(repo, "rlv_2_2")


@pytest.fixture(scope="session")
def coarse_parts(repo, tmp_path_factory):
    """Overrides pointing the flexible legs at coarse copies of the lander part files (same
    section and material, mesh 2x coarser) so a test session reduces them in a few seconds."""
    import tomllib

    out = tmp_path_factory.mktemp("lander_parts")
    overrides = []
    for key, stem, size in (("strut_part", "rlv_main_strut", 0.08), ("aux_beam_part", "rlv_aux_beam", 0.07)):
        text = (repo / "fem_meshes" / f"{stem}.toml").read_text()
        data = tomllib.loads(text)
        text = text.replace(f"mesh_size_m = {data['mesh_size_m']}", f"mesh_size_m = {size}")
        assert f"mesh_size_m = {size}" in text
        path = out / f"{stem}.toml"
        path.write_text(text)
        overrides.append(f"leg.{key}={path}")
    return overrides

