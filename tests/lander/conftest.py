"""Shared lander runs: each Table-1 case is simulated once per test session."""
from __future__ import annotations

import pytest

from flexland.case import load_case


def _run(repo, name, overrides=()):
    from flexland.engine.exudyn.rlv_lander import simulate_lander

    case = load_case(repo / "cases" / f"{name}.toml", list(overrides))
    return case, simulate_lander(case)


@pytest.fixture(scope="session")
def all_legs_run(repo):
    return _run(repo, "rlv_all_legs")


@pytest.fixture(scope="session")
def one_two_one_run(repo):
    return _run(repo, "rlv_1_2_1")


@pytest.fixture(scope="session")
def two_two_run(repo):
    return _run(repo, "rlv_2_2")
