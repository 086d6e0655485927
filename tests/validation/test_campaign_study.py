"""The shared loop of the per-system diagnosis studies (flexland.validation.campaign_study):
``--collect`` rebuilds each committed study's summary and rows from its committed diagnoses
exactly (the scripts share the loop, not their figures), unknown campaign names end the
command with exit 2 before any work, and the confusion counts are the definitions."""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from flexland.validation.campaign_study import confusion_counts

REPO = Path(__file__).resolve().parents[2]
STUDIES = {"rlv": ("rlv_diagnosis", "rlv_diagnosis.json", ()),
           "vrd": ("vrd_diagnosis", "vrd_diagnosis.json", ()),
           "sealaunch": ("sealaunch_diagnosis", "sealaunch_diagnosis.json",
                         ("adapter_mu_high", "null_a", "adapter_mu_low", "null_gain"))}


def _script(name):
    path = REPO / "cases" / "studies" / f"{name}_diagnose_campaigns.py"
    spec = importlib.util.spec_from_file_location(f"{name}_diagnose_campaigns", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("system", sorted(STUDIES))
def test_collect_reproduces_the_committed_study(system, tmp_path, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    folder, fname, only = STUDIES[system]
    committed = REPO / "cases" / "studies" / "results" / folder
    for sub in ("campaigns", "diagnosis"):
        (tmp_path / sub).symlink_to(committed / sub)
    argv = ["--out", str(tmp_path), "--collect"] + (["--only", *only] if only else [])
    assert _script(system).main(argv) == 0
    new, old = (json.loads(p.read_text()) for p in (tmp_path / fname, committed / fname))
    # the truth's description is the script's current truth (rlv: 16-20 modes since session 5;
    # the committed campaigns were made with 12-16): everything else is collected from the data
    strip = lambda s: {k: v for k, v in s.items() if k != "truth_model"}  # noqa: E731
    assert strip(new["summary"]) == strip(old["summary"])
    assert [c["campaign"] for c in new["campaigns"]] == [c["campaign"] for c in old["campaigns"]]
    for a, b in zip(new["campaigns"], old["campaigns"]):
        assert a["synth_s"] is None  # collected, not made
        assert {k: v for k, v in a.items() if k != "synth_s"} == {k: v for k, v in b.items() if k != "synth_s"}


def test_unknown_campaign_and_missing_diagnosis_exit_2(tmp_path, capsys):
    mod = _script("rlv")
    with pytest.raises(SystemExit) as exc:
        mod.main(["--out", str(tmp_path), "--only", "flex_zz"])
    assert exc.value.code == 2 and "flex_zz" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        mod.main(["--out", str(tmp_path), "--collect", "--only", "flex_a"])
    assert exc.value.code == 2 and "flex_a" in capsys.readouterr().err
    assert not (tmp_path / "rlv_diagnosis.json").exists()  # no summary from nothing


def test_confusion_counts():
    rows = [{"hidden": "a", "named": "a"}, {"hidden": "a", "named": "b"}, {"hidden": "a", "named": None},
            {"hidden": None, "named": None}, {"hidden": None, "named": "a"}]
    assert confusion_counts(rows) == {"correct": 1, "n_effect": 3, "wrong_cause": 1, "missed": 1,
                                      "false_alarms": 1, "n_null": 2}
