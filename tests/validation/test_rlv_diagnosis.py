"""Seed-000 four-leg lander, issue 15 item 6: diagnosis names flexibility of the legs.

The data come from the truth variant :mod:`flexland.engine.exudyn.rlv_truth` (flexible legs of
another discretisation, modal damping scheme, mode count and modulus, unknown leg-height
offsets, another time step; null truth: the rigid lander with the same nuisances) through the
sensor chain of :mod:`flexland.validation.sensors`. The fit model is the case's rigid lander;
``structural_flexibility`` on this system is the switch to the case's flexible model. The CI
campaign ci_flex (cases/studies/rlv_diagnose_campaigns.py --ci, committed) has one calibrate and
one validate run against the case with coarse part meshes; the full study (3 flexible-truth and 3
null campaigns of 3 runs, all applicable causes) is cases/studies/results/rlv_diagnosis/.
"""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from flexland.api import diagnose, get_system, load_case
from flexland.engine.exudyn.rlv_truth import LanderTruth, truth_overrides
from flexland.validation.causes import applicable_causes

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "cases/studies/results/rlv_diagnosis"
SPEC = get_system("rlv_lander")
CAUSE = "structural_flexibility"
CI_CAUSES = ["orifice_damping", CAUSE]


def test_truth_is_not_the_fit_model_with_a_catalog_override(tmp_path):
    """The truth variant changes keys no cause of the catalog fits (mesh, modes, damping
    scheme, modulus, leg-height offsets, step), and differs from the case's flexible model."""
    case = load_case(SPEC.default_case)
    truth = LanderTruth(leg_height_offsets_m=(0.0, 1e-3, 5e-4, 2e-3))
    ov = truth_overrides(case, truth, tmp_path)
    fitted = set()
    for c in applicable_causes(SPEC):
        for form in c.all_forms():
            mid = {p.name: p.value(0.5) for p in form.params}
            fitted |= set(form.overrides(case, mid))
    assert not fitted & set(ov), fitted & set(ov)
    assert ov["leg.n_modes"] != case.leg.n_modes
    assert ov["leg.damping_scheme"] != case.leg.damping_scheme
    assert ov["leg.flexible_stiffness_scale"] != case.leg.flexible_stiffness_scale
    for key in ("leg.strut_part", "leg.aux_beam_part"):  # a finer mesh of the same part
        text = Path(ov[key]).read_text()
        assert "truth: 0.8 x the case's" in text
    assert applicable_causes(SPEC, [CAUSE])[0].model == "flexible"


def _committed(name: str) -> Path:
    d = RESULTS / "campaigns" / name
    if not (d / "campaign.toml").is_file():
        pytest.skip(f"{d} not committed (python cases/studies/rlv_diagnose_campaigns.py --ci)")
    return d


@pytest.fixture(scope="module")
def ci_docs():
    # CI time (<= ~30 s): the flexible-truth campaign only; the rigid-truth CI campaign ci_null
    # costs another ~20 s (two flexible evaluations) and is diagnosed by
    # ``python cases/studies/rlv_diagnose_campaigns.py --ci``; the study's three nulls are
    # checked from the committed summary below
    return {"ci_flex": diagnose(_committed("ci_flex"), None, workers=2, causes=CI_CAUSES,
                                quiet=True, report=False)}


def test_flexible_truth_campaign_names_leg_flexibility(ci_docs):
    doc = ci_docs["ci_flex"]
    assert json.loads((RESULTS / "campaigns/ci_flex/truth.json").read_text())["hidden"] == CAUSE
    assert doc["cause"] == CAUSE, doc["decision"]["reason"]
    assert doc["gain"] >= doc["decision"]["min_gain"]
    rank = {e["cause"]: e for e in doc["ranking"]}
    # the competing cause explains less: lower evidence and a larger validate error
    assert rank[CAUSE]["delta_bic"] > rank["orifice_damping"]["delta_bic"]
    assert rank[CAUSE]["validate_error"] < rank["orifice_damping"]["validate_error"]
    assert doc["extended"]["validate_error"] < doc["baseline"]["validate_error"]
    assert doc["pairs"] == []  # a model switch is not combined with another model's overrides


def test_committed_study_names_leg_flexibility_only_where_the_truth_has_it():
    """The full study (all applicable causes compete; committed by the script): every
    flexible-truth campaign names structural_flexibility, above every other cause in dBIC and
    validate error; no rigid-truth campaign names a cause."""
    path = RESULTS / "rlv_diagnosis.json"
    if not path.is_file():
        pytest.skip(f"{path} not committed (python cases/studies/rlv_diagnose_campaigns.py)")
    study = json.loads(path.read_text())
    rows = study["campaigns"]
    assert {r["hidden"] for r in rows} == {CAUSE, None}
    for r in rows:
        truth = json.loads((RESULTS / "campaigns" / r["campaign"] / "truth.json").read_text())
        assert truth["hidden"] == r["hidden"]  # the row's label is the truth model's
        if r["hidden"]:
            assert r["named"] == CAUSE, r["reason"]
            flex = r["causes"][CAUSE]
            others = [v for k, v in r["causes"].items() if k != CAUSE]
            assert all(flex["delta_bic"] > o["delta_bic"] for o in others)
            assert all(flex["validate_error"] < o["validate_error"] for o in others)
        else:
            assert r["named"] is None, r["reason"]
