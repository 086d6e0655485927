"""Hidden-effect tests: a synthetic campaign hides one physical effect behind a realistic
sensor model (noise, unknown anti-alias filters, gauge gains, unknown trigger offset, 2 kHz);
diagnose must name it (top-1) and cut the validate error by >= 50 %; nominal physics, or a
gauge gain error alone, must give ``cause: null``. CI subset: seed 0, 3 runs (2 calibrate,
1 validate), 0.38 s records; the full study is benchmarks/bench_diagnose.py."""
from __future__ import annotations

import json

import pytest

from flexland.cli import main as cli_main
from flexland.validation.diagnose import diagnose
from tests.support.diagnosis_scenarios import (CAUSE_IDS, build, gain_error_scenario,
                                               lowpass_artefact_scenario, null_scenario,
                                               single_cause, two_effect_scenario, variant_scenario)

SEED = 0
RUNS = 3
RECORD_S = 0.38


def _diagnose(scn, tmp_path_factory):
    d = build(scn, tmp_path_factory.mktemp(scn.name), SEED, RUNS, RECORD_S)
    return diagnose(d, None, workers=2, report=False, quiet=True)


@pytest.mark.parametrize("cause", CAUSE_IDS)
def test_hidden_cause_named_and_validate_error_halved(cause, tmp_path_factory):
    scn = single_cause(cause, SEED)
    doc = _diagnose(scn, tmp_path_factory)
    assert doc["ranking"][0]["cause"] == cause, [(e["cause"], e["score"]) for e in doc["ranking"]]
    assert doc["cause"] == cause
    assert doc["gain"] >= 0.5, doc["gain"]
    assert doc["extended"]["validate_error"] <= 0.5 * doc["baseline"]["validate_error"]


@pytest.mark.parametrize("scn", [null_scenario(SEED), gain_error_scenario(SEED),
                                 lowpass_artefact_scenario(SEED)], ids=lambda s: s.name)
def test_nominal_physics_and_gauge_gain_error_give_null(scn, tmp_path_factory):
    doc = _diagnose(scn, tmp_path_factory)
    assert doc["cause"] is None, doc["decision"]["reason"]
    assert doc["gain"] == 0.0
    if scn.gain_errors:  # the artefact is absorbed by the gain nuisance, and reported there
        (ch, g), = scn.gain_errors.items()
        assert abs(doc["nuisance"]["gains"][ch] / g - 1.0) < 0.03, doc["nuisance"]["gains"]
    if scn.lowpass_hz_range[1] < 150:  # the sensor filters are recovered as the artefact
        (art,) = doc["artefacts"]
        for v in art["params"].values():
            assert 0.6 * scn.lowpass_hz_range[0] < v < 1.4 * scn.lowpass_hz_range[1], art["params"]


def test_model_variant_not_in_catalog_is_explained(tmp_path_factory):
    """Data from a rate-dependent gas exponent (scipy model variant); the catalog fits a
    constant exponent: not an inverse crime, the cause must still be named."""
    scn = variant_scenario(SEED)
    doc = _diagnose(scn, tmp_path_factory)
    assert doc["cause"] == "gas_polytropic_exponent", [(e["cause"], e["score"]) for e in doc["ranking"]]
    assert doc["gain"] >= 0.5


def test_two_effects_larger_ranks_first(tmp_path_factory):
    scn = two_effect_scenario(SEED)
    doc = _diagnose(scn, tmp_path_factory)
    assert doc["cause"] == "seal_friction"
    fitted = doc["ranking"][0]["params"]["buffer.seal_friction_n"]
    assert abs(fitted / scn.params["buffer.seal_friction_n"] - 1) < 0.3


def test_cli_synth_then_diagnose_writes_schema_and_report(tmp_path, capsys):
    camp = tmp_path / "camp"
    assert cli_main(["synth", "drop_rig", "--cause", "seal_friction", "--param",
                     "buffer.seal_friction_n=3000", "--seed", "4", "--runs", "3",
                     "--out", str(camp)]) == 0
    truth = json.loads((camp / "truth.json").read_text())
    assert truth["causes"] == ["seal_friction"]
    out = tmp_path / "out"
    assert cli_main(["diagnose", str(camp), "--out", str(out), "--no-iso"]) == 0
    doc = json.loads((out / "diagnosis.json").read_text())
    assert {"cause", "ranking", "baseline", "extended", "gain"} <= set(doc)
    assert doc["cause"] == "seal_friction"
    for e in doc["ranking"]:
        assert {"cause", "params", "score", "evidence"} <= set(e) and e["evidence"]
    assert {e["cause"] for e in doc["ranking"]} == set(CAUSE_IDS)
    assert set(doc["not_applicable"]) == {"footpad_friction", "elastomer_hysteresis"}
    rep = (out / "report.md").read_text()
    assert "seal_friction" in rep and "ranking.png" in rep and (out / "ranking.png").is_file()
    assert len(list(out.glob("run_*.png"))) == 3
    err = capsys.readouterr().err
    assert "diagnose: baseline" in err and "fitted seal_friction" in err
