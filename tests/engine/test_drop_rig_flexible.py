"""Flexible drop rig (FFRF structure between carriage and buffer) against the rigid rig."""
import dataclasses
from pathlib import Path

import numpy as np
import pytest

from flexland.api import load_case
from flexland.engine.base import simulate
from flexland.engine.exudyn.drop_rig_flexible import part_to_global_rotation
from tests.support.fem_testing import BeamSpec, make_beam_body

CASE = Path(__file__).resolve().parents[2] / "cases" / "drop_rig.toml"


@pytest.fixture(scope="module")
def case():
    c = load_case(CASE)
    return dataclasses.replace(c, simulation=dataclasses.replace(c.simulation, end_time_s=0.25))


@pytest.fixture(scope="module")
def rigid(case):
    return simulate(case)


@pytest.fixture(scope="module")
def stiff_light(case):
    """The 1 m bar made 100x stiffer and ~800x lighter (16 g): the rigid limit after touchdown."""
    body = make_beam_body(BeamSpec(n_elements=(8, 2, 2), n_eigen_modes=4, youngs_modulus_pa=2.1e13, density_kg_m3=10.0))
    return simulate(case, "flexible", options={"body": body})


@pytest.fixture(scope="module")
def steel(case):
    body = make_beam_body(BeamSpec(n_elements=(8, 2, 2), n_eigen_modes=4))
    return simulate(case, "flexible", options={"body": body})


def test_rotation_turns_part_axis_down():
    for axis in ([1, 0, 0], [0, 0, 1], [0, 0, -1], [0.3, -0.4, 0.5]):
        R = part_to_global_rotation(axis)
        assert np.allclose(R @ R.T, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)
        assert np.allclose(R @ (np.asarray(axis) / np.linalg.norm(axis)), [0, 0, -1])


def test_same_channels_as_rigid_rig(rigid, steel):
    assert set(rigid.channels) <= set(steel.channels)
    assert steel.meta["model"] == "flexible"


def test_stiff_light_structure_reproduces_rigid_rig(rigid, stiff_light):
    assert np.max(stiff_light["stroke"]) == pytest.approx(np.max(rigid["stroke"]), rel=2e-3)
    assert np.max(stiff_light["ground_force"]) == pytest.approx(np.max(rigid["ground_force"]), rel=5e-3)
    t = rigid.time_s
    after = (t > 3e-3) & (t < 0.24)  # the touchdown transient excites the (still finite) structure
    for name in ("strut_force", "accel", "stroke"):
        f = np.interp(t[after], stiff_light.time_s, stiff_light[name])
        scale = np.max(np.abs(rigid[name]))
        assert np.max(np.abs(f - rigid[name][after])) < 5e-3 * scale, name


def test_steel_structure_energy_balance_and_dynamic_amplification(rigid, steel, case):
    e0 = 0.5 * (case.carriage.mass_kg + case.footpad.mass_kg + steel.meta["structure_mass_kg"]) \
        * case.drop.touchdown_velocity_m_s**2
    assert np.max(np.abs(steel["energy_error"])) < 2e-3 * e0
    # the structure's axial mode rings under the buffer's load step: carriage peak above the rigid one
    assert np.max(steel["accel"]) > 1.05 * np.max(rigid["accel"])
    assert np.max(steel["structure_compression"]) > 0
    assert np.max(steel["stroke"]) == pytest.approx(np.max(rigid["stroke"]), rel=0.03)
