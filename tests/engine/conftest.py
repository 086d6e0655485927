"""Shared fixtures for the exudyn engine tests: one small Craig-Bampton beam per session."""
import numpy as np
import pytest

pytest.importorskip("exudyn")

from tests.support.fem_testing import BeamSpec, make_beam_body  # noqa: E402


@pytest.fixture(scope="session")
def beam():
    """1 m steel bar 40 x 40 mm, 8x2x2 triquadratic hexahedra (425 nodes), 6 + 6 modes."""
    return make_beam_body(BeamSpec(n_elements=(8, 2, 2), n_eigen_modes=6))


@pytest.fixture(scope="session")
def beam_fine():
    """The same bar on a finer mesh (16x3x3, 2359 nodes)."""
    return make_beam_body(BeamSpec(n_elements=(16, 3, 3), n_eigen_modes=6))


@pytest.fixture
def rng():
    return np.random.default_rng(1)
