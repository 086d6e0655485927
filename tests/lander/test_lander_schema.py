"""Lander case schema, geometry and touchdown pose (no simulation)."""
from __future__ import annotations

import numpy as np
import pytest

from flexland.case import load_case, read_toml
from flexland.errors import UserInputError
from flexland.systems import rlv_lander as sysdef

CASES = ("rlv_all_legs", "rlv_1_2_1", "rlv_2_2")


@pytest.fixture(scope="module")
def raw(repo):
    return read_toml(repo / "cases" / "rlv_all_legs.toml")


@pytest.mark.parametrize("name", CASES)
def test_cases_load_and_respect_table1(repo, name):
    case = load_case(repo / "cases" / f"{name}.toml")
    assert case.vehicle.total_mass_kg == 5200.0
    assert case.touchdown.vertical_velocity_m_s == 2.0
    assert case.touchdown.horizontal_velocity_m_s == 0.0
    assert case.touchdown.pitch_deg == (0.0 if name == "rlv_all_legs" else 3.0)
    assert case.buffer.max_stroke_m == 0.185
    assert sysdef.initial_energy_j(case) == pytest.approx(0.5 * 5200 * 4.0)


@pytest.mark.parametrize("overrides, fragment", [
    ({"vehicle.total_mass_kgg": 1.0}, "unknown key 'vehicle.total_mass_kgg' (did you mean 'total_mass_kg'?)"),
    ({"touchdown.landing_form": "1-3"}, "key 'touchdown.landing_form' = '1-3': expected one of"),
    ({"touchdown.pitch_deg": -1.0}, "key 'touchdown.pitch_deg' = -1.0: expected >= 0"),
    ({"touchdown.pitch_deg": 3.0}, "expected 0 for landing_form 'all_legs'"),
    ({"touchdown.landing_form": "2-2"}, "expected > 0 for landing_form '2-2'"),
    ({"vehicle.total_mass_kg": 200.0}, "expected > the four legs' mass"),
    ({"leg.aux_hinge_height_m": 2.0}, "key 'leg.aux_hinge_height_m' = 2.0: expected <"),
    ({"leg.strut_mass_kg": "heavy"}, "key 'leg.strut_mass_kg' = 'heavy': expected a number"),
    ({"friction.dynamic_coefficient": 0.9}, "expected <= friction.static_coefficient"),
    ({"buffer.air_height_m": 0.1}, "expected > buffer.max_stroke_m"),
])
def test_bad_keys_give_one_line_errors(raw, overrides, fragment):
    with pytest.raises(UserInputError) as err:
        load_case(raw, overrides)
    msg = str(err.value)
    assert fragment in msg
    assert "\n" not in msg


def test_missing_section_is_named(raw):
    bad = {k: v for k, v in raw.items() if k != "friction"}
    with pytest.raises(UserInputError, match="missing key 'friction'"):
        load_case(bad)


def test_leg_geometry_and_strut_ratio(repo):
    case = load_case(repo / "cases" / "rlv_all_legs.toml")
    geo = sysdef.leg_plane_geometry(case)
    assert geo["footprint_radius_m"] == pytest.approx(1 + 3.79 * np.sin(np.radians(50)))
    # CG-to-pad-line distance of the square footprint exceeds the paper's 2.4 m sea margin
    assert geo["footprint_radius_m"] / np.sqrt(2) > 2.4
    assert sysdef.static_strut_ratio(case) == pytest.approx(2.07, abs=0.02)
    assert case.body_mass_kg() == pytest.approx(4900.0)
    s0 = sysdef.free_fall_stroke_m(case.buffer.params())
    assert -1e-3 < s0 < 0  # gas preload held by the extension stop


def _sole_heights(case):
    rot, trans = sysdef.vehicle_pose(case)
    return np.array([(rot @ p + trans)[2] for p in sysdef.pad_sole_points_vehicle(case)])


def test_touchdown_pose_realises_landing_forms(repo):
    z = _sole_heights(load_case(repo / "cases" / "rlv_all_legs.toml"))
    assert np.allclose(z, 0.0, atol=1e-12)
    z = _sole_heights(load_case(repo / "cases" / "rlv_1_2_1.toml"))
    assert z[0] == pytest.approx(0.0, abs=1e-12)  # leg 1 first
    assert z[1] == pytest.approx(z[3], abs=1e-12) and z[1] > 0.1  # legs 2 and 4 together
    assert z[2] > z[1] + 0.1  # leg 3 last
    z = _sole_heights(load_case(repo / "cases" / "rlv_2_2.toml"))
    assert z[0] == pytest.approx(0.0, abs=1e-12) and z[1] == pytest.approx(0.0, abs=1e-12)
    assert z[2] == pytest.approx(z[3], abs=1e-12) and z[2] > 0.1
