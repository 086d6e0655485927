"""The exudyn multibody model of the seed-001 VRD lander (rigid and flexible PLA legs):
compiled laws equal the numpy laws, statics, the calibration, the ratchet's effect, symmetry
on flat ground and the upstream/downstream legs on the incline, flexible mass properties."""
from __future__ import annotations

import numpy as np
import pytest

from flexland.analysis.runs import simulate
from flexland.case import load_case
from flexland.systems import vrd_lander as sysdef
from tests.conftest import coarse_part_overrides

SPEC = sysdef.SYSTEM


@pytest.fixture(scope="module")
def flat_short():
    """The flat drop up to just past the maximum leg rotation (the first stroke)."""
    return simulate(load_case("vrd_flat", {"simulation.end_time_s": 0.14}), model="rigid")


def test_compiled_symbolic_laws_equal_the_python_laws():
    ov = {"simulation.end_time_s": 0.01}
    sym = simulate(load_case("vrd_flat", ov), model="rigid")
    py = simulate(load_case("vrd_flat", {**ov, "simulation.force_path": "python"}), model="rigid")
    for ch in ("leg_rotation_1", "contact_force_1", "friction_force_2", "accel", "vrd_torque_3"):
        np.testing.assert_allclose(sym[ch], py[ch], rtol=1e-6, atol=1e-6 * np.max(np.abs(py[ch])))


def test_lander_at_rest_carries_its_weight_equally_on_three_pads():
    case = load_case("vrd_flat", {"drop.height_m": 1e-8, "simulation.end_time_s": 0.25})
    res = simulate(case, model="rigid")
    weight = case.total_mass_kg() * case.drop.gravity_m_s2
    pads = np.array([res[f"contact_force_{i}"][-1] for i in (1, 2, 3)])
    assert pads.sum() == pytest.approx(weight, rel=0.01)
    np.testing.assert_allclose(pads, pads.mean(), rtol=1e-6)
    # the preload holds the legs on their cover stops: no rotation beyond a fraction of a degree
    assert np.max(np.abs(np.degrees(res["leg_rotation_1"]))) < 0.5


def test_calibrated_rigid_model_reaches_30_degrees_and_legs_stay_symmetric(flat_short):
    res = flat_short
    top = np.degrees(np.max(res["leg_rotation_1"]))
    assert top == pytest.approx(30.0, abs=0.3)  # leg.rest_angle_deg calibration (Sec. 5.2)
    for ch in ("leg_rotation", "contact_force"):  # to round-off amplified by the pad stick-slip
        scale = np.max(np.abs(res[f"{ch}_1"]))
        np.testing.assert_allclose(res[f"{ch}_2"], res[f"{ch}_1"], atol=1e-5 * scale)
        np.testing.assert_allclose(res[f"{ch}_3"], res[f"{ch}_1"], atol=1e-5 * scale)
    assert np.max(np.abs(res["tilt"])) < 1e-6
    # structure never reaches the sand, and the ratchet locked the teeth passed
    assert np.min(res["structure_height"]) > 0.0
    lock = np.degrees(res["ratchet_lock_1"][-1])
    assert lock == pytest.approx(7.0 * np.floor(top / 7.0), abs=1e-9)
    # the VRD torque channel is the cubic law of the leg rotation
    torque, _ = sysdef.leg_torque_laws(load_case("vrd_flat"))
    np.testing.assert_allclose(res["vrd_torque_1"], torque(res["leg_rotation_1"]), rtol=1e-12)


def test_ratchets_hold_the_legs_and_cut_the_rebound():
    out = {}
    for enabled in (True, False):
        case = load_case("vrd_flat", {"simulation.end_time_s": 0.35, "ratchet.enabled": enabled})
        res = simulate(case, model="rigid")
        i_top = int(np.argmax(res["leg_rotation_1"]))
        after = slice(i_top, None)
        out[enabled] = (np.degrees(res["leg_rotation_1"][i_top]),
                        np.degrees(np.min(res["leg_rotation_1"][after])),
                        float(np.max(res["structure_height"][after])))
    held, free = out[True], out[False]
    assert held[1] > held[0] - 8.0  # falls back at most one tooth pitch plus the stop
    assert free[1] < 1.0  # without ratchets the spring discharges the leg to rest
    assert held[2] < free[2]  # and the lander bounces less high (Sec. 1)
    assert held[0] < free[0]  # the pawl drag opens the legs less (Sec. 5.1)


def test_incline_upstream_leg_touches_first_downstream_legs_rotate_more():
    case = load_case("vrd_incline", {"simulation.end_time_s": 0.2})
    res = simulate(case, model="rigid")
    first = {i: int(np.argmax(res[f"contact_force_{i}"] > 0)) for i in (1, 2, 3)}
    assert first[1] < first[2] and first[2] == first[3]
    rot = {i: np.degrees(np.max(res[f"leg_rotation_{i}"])) for i in (1, 2, 3)}
    assert rot[2] == pytest.approx(rot[3], rel=1e-2) and rot[2] > rot[1] + 5.0  # mirror legs
    rel = np.max(np.abs(res["energy_error"])) / SPEC.impact_energy_j(case)
    assert rel < SPEC.energy_tolerance


def test_flexible_leg_has_the_rigid_legs_mass_properties(tmp_path):
    from flexland.engine.exudyn.vrd_flexible import FlexibleLegFactory

    coarse = coarse_part_overrides(SPEC, load_case("vrd_flat"), tmp_path)
    case = load_case("vrd_flat", coarse)
    data = FlexibleLegFactory(case).prepared()
    inv, pl = data["prepared"].invariants, data["payload"]
    d = sysdef.pad_geometry(case)["centre_distance_m"]
    lg = case.leg
    mass = inv.mass_kg + pl["pad_mass_kg"]
    com = (inv.mass_kg * inv.center_of_mass_m[2] + pl["pad_mass_kg"] * d) / mass
    joint = inv.inertia_ref_kg_m2[0, 0] + pl["pad_mass_kg"] * d * d + pl["pad_inertia_kg_m2"][0, 0]
    assert mass == pytest.approx(lg.mass_kg, rel=1e-12)
    assert com == pytest.approx(lg.com_distance_m, rel=1e-9)
    assert joint == pytest.approx(lg.inertia_normal_kg_m2 + lg.mass_kg * lg.com_distance_m**2, rel=1e-9)
    # PLA modulus is a case key: the leg's modes scale with sqrt(E)
    stiff = load_case("vrd_flat", {**coarse, "leg.youngs_modulus_pa": 4 * lg.youngs_modulus_pa})
    f0 = np.array(data["frequencies_hz"])
    f1 = np.array(FlexibleLegFactory(stiff).prepared()["frequencies_hz"])
    np.testing.assert_allclose(f1, 2.0 * f0, rtol=1e-9)


def test_topple_criterion_separates_a_gentle_from_a_steep_slope():
    out = {}
    for beta in (20.0, 75.0):
        case = load_case("vrd_incline", {"drop.slope_deg": beta, "simulation.end_time_s": 0.5})
        res = simulate(case, model="rigid")
        out[beta] = (sysdef.toppled(res, case), float(np.degrees(res["slope_tilt"][-1])))
    assert out[20.0][0] is False and out[20.0][1] < 20.0  # settles onto its pads on the slope
    assert out[75.0][0] is True
