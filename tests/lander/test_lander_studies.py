"""Smoke runs of the seed-000 study scripts (issue 14): leg-height sensitivity, leave-one-
condition-out calibration, rigid-vs-flexible mechanism variants."""
from __future__ import annotations

import importlib.util
import json

import pytest


def _script(repo, name):
    spec = importlib.util.spec_from_file_location(name, repo / "cases" / "studies" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_leg_height_smoke(repo, tmp_path):
    assert _script(repo, "rlv_leg_height").main(["--smoke", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "leg_height.json").read_text())
    rows = {(r["form"], r["realisation"], r["step_mm"]): r for r in doc["rows"]}
    # the second group lands after falling the 50 mm step at 2 m/s (>= 25 ms, a little more
    # once the first legs decelerate the body); the 3 deg tilt separates the groups far more
    for form in ("1-2-1", "2-2"):
        lag = rows[(form, "level, leg step", 50.0)]["second_touch_lag_ms"]
        assert 24.5 < lag < 35.0
        assert rows[(form, "level, leg step", 0.0)]["second_touch_lag_ms"] == pytest.approx(0, abs=0.2)
    assert "| rigid | tilt 3 deg |" in (tmp_path / "leg_height.md").read_text()


def test_loo_smoke(repo, tmp_path):
    assert _script(repo, "rlv_loo").main(["--smoke", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "loo.json").read_text())
    assert [p["name"] for p in doc["protocols"]][:3] == [
        "hold out rlv_all_legs", "hold out rlv_1_2_1", "hold out rlv_2_2"]
    for pr in doc["protocols"]:
        for pred in pr["predictions"].values():
            for v in pred.values():
                assert v["lower"] <= v["predicted"] <= v["upper"]
    assert "paper flexible error (reference)" in (tmp_path / "loo.md").read_text()


def test_verdict_smoke(repo, tmp_path, coarse_parts):
    extra = sum((["--extra", o] for o in coarse_parts + ["leg.reduction_modes=8", "leg.n_modes=8"]), [])
    assert _script(repo, "rlv_verdict").main(["--smoke", "--out", str(tmp_path), *extra]) == 0
    doc = json.loads((tmp_path / "verdict.json").read_text())
    assert set(doc["runs"]) == {"rigid", "flexible (case: Adams damping)", "flexible, constant 2 %"}
    assert (tmp_path / "histories.png").stat().st_size > 1000


def test_loo_tilt_reading_cases(repo, tmp_path):
    """--reading tilt: the 3 deg vehicle tilt stays, the floor offsets leave exactly the 20 mm
    step between touchdown groups (pad sole height above its own floor at touchdown)."""
    from pathlib import Path

    import numpy as np

    from flexland.case import load_case
    from flexland.systems import rlv_lander as sysdef

    mod = _script(repo, "rlv_loo")
    paths = mod.tilt_cases(tmp_path, pitch_deg=3.0, step_m=0.02)
    assert paths[0] == repo / "cases" / "rlv_all_legs.toml"
    for path, pattern in zip(paths[1:], ((0, 1, 2, 1), (0, 0, 1, 1))):
        case = load_case(path)
        assert case.touchdown.pitch_deg == 3.0
        rot, t = sysdef.vehicle_pose(case)
        gap = np.array([(rot @ s + t)[2] for s in sysdef.pad_sole_points_vehicle(case)]) \
            + case.touchdown.leg_offsets_m()
        assert np.allclose(gap, 0.02 * np.array(pattern), atol=1e-9), (path.stem, gap)
        # the flexible part files resolve from the variant's own folder
        for part in (case.leg.strut_part, case.leg.aux_beam_part):
            assert (Path(case.source_dir) / part).is_file(), part
        # without the compensating floor the tilt alone separates the groups by 0.2-0.4 m
        assert max(case.touchdown.leg_offsets_m()) > 0.25
