"""Seed-002 flexible vehicle (CB/FFRF tube) on a 2x coarser mesh: the adapter rings, the
static start and the equivalent tube's mass properties. The rigid-vs-flexible figures of the
full runs are in cases/studies/results/sealaunch_flexible/ (cases/studies/sealaunch_flexible.py)."""
import numpy as np
import pytest

from flexland.analysis.runs import simulate
from flexland.case import load_case
from flexland.systems.sealaunch import SYSTEM
from tests.conftest import coarse_part_overrides


@pytest.fixture(scope="module")
def coarse_case(tmp_path_factory):
    case = load_case("cases/sealaunch_mode3.toml")
    ov = coarse_part_overrides(SYSTEM, case, tmp_path_factory.mktemp("sealaunch_parts"))
    return lambda extra=None: load_case("cases/sealaunch_mode3.toml", {**ov, **(extra or {})})


def test_rings_and_equivalent_tube(coarse_case):
    from flexland.engine.exudyn.sealaunch_flexible import (RING_NODES, reduced_vehicle,
                                                           rigid_equivalent_overrides, ring_nodes,
                                                           vehicle_part)

    case = coarse_case()
    body, part = reduced_vehicle(case), vehicle_part(case)
    for z in case.adapters.levels_m:
        nodes = body.nodes_m[ring_nodes(body, part, z)]
        assert len(nodes) == RING_NODES
        assert np.allclose(np.hypot(nodes[:, 0], nodes[:, 1]), part.outer_radius_m, atol=1e-6)
        assert np.all(np.abs(nodes[:, 2] - z) <= 0.5 * part.mesh_size_m + 1e-9)
        assert np.linalg.norm(nodes[:, :2].mean(axis=0)) < 0.1     # spread around the axis
    twin = rigid_equivalent_overrides(body, case)
    assert twin["vehicle.mass_kg"] == pytest.approx(120000.0, rel=2e-3)   # the part's density
    assert twin["vehicle.cg_from_tip_m"] == pytest.approx(case.vehicle.length_m / 2, rel=1e-3)


def test_flexible_vehicle_starts_at_rest_in_equilibrium(coarse_case):
    case = coarse_case({"vessel.roll_amplitude_deg": 0.0, "vessel.pitch_amplitude_deg": 0.0,
                        "simulation.end_time_s": 0.3})
    res = simulate(case, model="flexible")
    weight = case.vehicle.mass_kg * case.environment.gravity_m_s2
    assert np.allclose(res["pad_force"], weight, rtol=1e-3)        # the gravity sag start
    assert np.max(res["energy_kinetic"]) < 1e-3                      # J: nothing moves
    assert np.max(np.abs(res["roll"])) < 1e-9
    assert res["energy_strain"][0] > 100.0                           # the sag is elastic energy
