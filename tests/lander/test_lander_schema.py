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
    assert case.touchdown.pitch_deg == 0.0  # level drop; the form comes from the leg step
    assert case.touchdown.leg_height_step_m == (0.0 if name == "rlv_all_legs" else 0.02)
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
    tilt = ["touchdown.pitch_deg=3", "touchdown.leg_height_step_m=0"]
    z = _sole_heights(load_case(repo / "cases" / "rlv_1_2_1.toml", tilt))
    assert z[0] == pytest.approx(0.0, abs=1e-12)  # leg 1 first
    assert z[1] == pytest.approx(z[3], abs=1e-12) and z[1] > 0.1  # legs 2 and 4 together
    assert z[2] > z[1] + 0.1  # leg 3 last
    z = _sole_heights(load_case(repo / "cases" / "rlv_2_2.toml", tilt))
    assert z[0] == pytest.approx(0.0, abs=1e-12) and z[1] == pytest.approx(0.0, abs=1e-12)
    assert z[2] == pytest.approx(z[3], abs=1e-12) and z[2] > 0.1


def test_leg_height_step_sets_floor_offsets_not_attitude(repo):
    case = load_case(repo / "cases" / "rlv_2_2.toml", ["touchdown.pitch_deg=0",
                                                      "touchdown.leg_height_step_m=0.02"])
    assert np.allclose(case.touchdown.leg_offsets_m(), [0, 0, 0.02, 0.02])
    rot, _ = sysdef.vehicle_pose(case)
    assert np.allclose(rot, np.eye(3))  # level vehicle
    z = _sole_heights(case)
    # every sole at the same height; the floor under legs 3, 4 lies 20 mm lower
    assert np.allclose(z, 0.0, atol=1e-12)
    case = load_case(repo / "cases" / "rlv_1_2_1.toml", ["touchdown.pitch_deg=0",
                                                        "touchdown.leg_height_step_m=0.01"])
    assert np.allclose(case.touchdown.leg_offsets_m(), [0, 0.01, 0.02, 0.01])


@pytest.mark.parametrize("overrides, fragment", [
    ({"touchdown.leg_height_step_m": 0.02}, "expected 0 for landing_form 'all_legs'"),
    ({"touchdown.leg_height_offsets_m": [0.0, 0.1]}, "expected 4 values in [0, 1] m"),
    ({"provenance.paper": ["vehicle.no_such_key"]}, "lists 'vehicle.no_such_key'"),
])
def test_bad_offset_and_provenance_keys(raw, overrides, fragment):
    with pytest.raises(UserInputError) as err:
        load_case(raw, overrides)
    assert fragment in str(err.value) and "\n" not in str(err.value)


def _leaf_keys(table: dict, prefix=""):
    for k, v in table.items():
        if isinstance(v, dict):
            yield from _leaf_keys(v, f"{prefix}{k}.")
        else:
            yield f"{prefix}{k}"


@pytest.mark.parametrize("name", CASES)
def test_every_physical_value_has_one_provenance(repo, name):
    """Issue 14 item 4: each value of the resolved case is labelled exactly once, and the
    calibrated ones name the test figures they came from."""
    from flexland.case import resolve_case_raw

    case = load_case(repo / "cases" / f"{name}.toml")
    raw = resolve_case_raw(repo / "cases" / f"{name}.toml")[0]
    physical = {k for k in _leaf_keys(raw) if k.split(".")[0] in
                ("vehicle", "leg", "buffer", "ground", "friction", "footpad", "touchdown",
                 "simulation")}
    prov = case.provenance
    listed = [k for kind in sysdef.PROVENANCE_KINDS for k in getattr(prov, kind)]
    assert len(listed) == len(set(listed)), "a key is listed under two kinds"
    assert physical <= set(listed), sorted(physical - set(listed))
    assert prov.kind_of("vehicle.total_mass_kg") == "paper"
    assert prov.kind_of("buffer.precharge_pressure_pa") == "calibrated"
    assert "Table 2" in prov.calibrated_against
