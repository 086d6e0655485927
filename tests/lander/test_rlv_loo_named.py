"""Named-knob leave-one-condition-out of the lander (issue 14 item 5): the rig geometry of the
tilt reading, the linearised screening, the Jacobian's physics and the LOO protocol at
smoke size (cases/studies/rlv_calib.py, rlv_loo_sensitivity.py, rlv_loo_named.py)."""
from __future__ import annotations

import importlib
import json
import sys

import numpy as np
import pytest


def _script(repo, name):
    folder = str(repo / "cases" / "studies")
    if folder not in sys.path:
        sys.path.insert(0, folder)
    return importlib.import_module(name)


@pytest.mark.parametrize("form,pattern", [("rlv_1_2_1", (0, 1, 2, 1)), ("rlv_2_2", (0, 0, 1, 1))])
def test_rig_knobs_set_the_touchdown_order_and_gaps(repo, form, pattern):
    from flexland.case import load_case
    from flexland.systems import rlv_lander as sysdef

    rc = _script(repo, "rlv_calib")
    for pitch, step in ((3.0, 0.02), (2.0, 0.05)):
        over = rc.condition_overrides(form, {"rig.pitch_deg": pitch, "rig.group_step_m": step})
        case = load_case(rc.CASES[form], over)
        assert case.touchdown.pitch_deg == pitch
        rot, t = sysdef.vehicle_pose(case)
        floor = -np.array(over["touchdown.leg_height_offsets_m"])
        gap = np.array([(rot @ s + t)[2] for s in sysdef.pad_sole_points_vehicle(case)]) - floor
        # the first group touches at t = 0; each later group falls one more step
        assert gap == pytest.approx(step * np.array(pattern, dtype=float), abs=1e-9)
    # condition 1 is a level drop: rig knobs change nothing there
    assert rc.condition_overrides("rlv_all_legs", {"rig.pitch_deg": 2.5}) == {}


def test_linear_screening_recovers_a_linear_truth(repo):
    """With channels exactly linear in two knobs, fitting them on two conditions predicts
    the third exactly; a knob that moves nothing cannot help."""
    sens = _script(repo, "rlv_loo_sensitivity")
    rc = sens.rc
    knobs = [rc.KNOBS["buffer.orifice_area_compression_m2"], rc.KNOBS["buffer.precharge_pressure_pa"],
             rc.KNOBS["buffer.seal_friction_n"]]
    rng = np.random.default_rng(3)
    ju = np.zeros((9, 3))
    ju[:, :2] = rng.normal(0, 0.3, (9, 2))
    true_du = np.array([0.1, -0.05])
    r0 = -ju[:, :2] @ true_du  # the model at base + true_du matches the test exactly
    base_u = [k.to_u(k.base) for k in knobs]
    loo = sens.linear_loo(r0, ju, knobs, [0, 1], base_u)
    for errs in loo.values():
        assert np.allclose(errs, 0.0, atol=1e-9)
    assert sens.wins_of(loo) == 9
    only_dead = sens.linear_loo(r0, ju, knobs, [2], base_u)
    assert np.allclose(np.concatenate(list(only_dead.values())), r0)


def test_sensitivity_smoke_signs(repo, tmp_path):
    """Larger orifice: less oil damping, lower accel and strut peaks in every condition;
    the sensor low-pass acts on filtered channels only (not on the raw stroke)."""
    sens = _script(repo, "rlv_loo_sensitivity")
    assert sens.main(["--smoke", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "sensitivity.json").read_text())
    rows = doc["analysis"]["rows"]
    el = np.array(doc["analysis"]["elasticity"])
    names = [k["name"] for k in doc["knobs"]]
    a = names.index("buffer.orifice_area_compression_m2")
    lp = names.index("sensor.lowpass_hz")
    for i, row in enumerate(rows):
        if row.endswith("peak_accel_g") or row.endswith("peak_strut_force_n"):
            assert el[i, a] < -0.3, row
        else:
            assert el[i, lp] == 0.0, row
    assert "smoke size" in (tmp_path / "sensitivity.md").read_text()


def test_named_loo_smoke_protocols(repo, tmp_path):
    loo = _script(repo, "rlv_loo")
    assert loo.main(["--set", "orifice_precharge_tilt", "--smoke", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "loo.json").read_text())
    names = [p["name"] for p in doc["protocols"]]
    assert names == ["hold out rlv_all_legs", "hold out rlv_1_2_1", "hold out rlv_2_2", "condition 1 only"]
    for pr in doc["protocols"]:
        assert not set(pr["fit_on"]) & set(pr["predictions"])  # nothing held out is fitted
        for pred in pr["predictions"].values():
            for v in pred.values():
                assert v["lower"] <= v["predicted"] <= v["upper"]
    # the rig knob cannot be fitted on the level drop alone
    assert "rig.pitch_deg" not in doc["protocols"][3]["fit"]["knobs"]
    wins, total = doc["loo_channels_below_paper"]["rigid"]
    assert total == 9 and f"rigid **{wins} of 9**" in (tmp_path / "loo.md").read_text()
    assert (tmp_path / "loo.png").stat().st_size > 0


def test_flexible_only_reruns_the_predictions_at_the_committed_fits(repo, tmp_path, monkeypatch, capsys):
    """``--flexible-only``: one flexible evaluation per held-out condition at exactly the
    committed rigid fit, the rigid interval half-widths kept, the fits untouched (the
    flexible model here is a stand-in 10 % above the test; no simulation)."""
    import shutil

    loo = _script(repo, "rlv_loo")
    named = _script(repo, "rlv_loo_named")
    shutil.copy(repo / "cases/studies/results/rlv_loo_named/loo.json", tmp_path / "loo.json")
    before = json.loads((tmp_path / "loo.json").read_text())
    calls = []

    def fake_evaluate(name, values, extra=None, model="rigid"):
        calls.append((name, dict(values), model))
        return {c: 1.1 * v for c, v in named.rc.reference_values(name).items()}

    monkeypatch.setattr(named.rc, "evaluate", fake_evaluate)
    argv = ["--set", "orifice_precharge_tilt", "--flexible-only", "--workers", "1", "--out", str(tmp_path)]
    assert loo.main(argv) == 0
    after = json.loads((tmp_path / "loo.json").read_text())
    expected = [(h, pr["fit"]["values"], "flexible") for pr in before["protocols"] for h in pr["predictions"]]
    assert calls == expected  # 3 held-out + 2 condition-1-only predictions, at the committed fits
    for a, b in zip(after["protocols"], before["protocols"]):
        assert a["fit"] == b["fit"] and a["predictions"] == b["predictions"]
        for h, pred in a["flexible_predictions"].items():
            for c, v in pred.items():
                assert v["relative_error"] == pytest.approx(0.1)
                rigid = b["predictions"][h][c]
                assert v["upper"] - v["lower"] == pytest.approx(rigid["upper"] - rigid["lower"])
    text = (tmp_path / "loo.md").read_text()
    # 10 % is below the paper's error only for the all-legs strut (10.7 %) and 1-2-1 accel (10.6 %)
    assert "flexible at the rigid fit **2 of 9**" in text and "rerun at these committed fits" in text
    with pytest.raises(SystemExit) as exc:  # another set's file: one line, exit 2
        loo.main(["--set", "orifice_precharge_cg", "--flexible-only", "--out", str(tmp_path)])
    assert exc.value.code == 2 and "orifice_precharge_cg" in capsys.readouterr().err
