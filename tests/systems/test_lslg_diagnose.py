"""The shared `flexland diagnose`, unchanged, on the gear: the Bouc-Wen truth campaigns
(an independent scipy model; the catalog fits a Maxwell branch on the 3-mass model) name
elastomer_hysteresis, a null campaign stays null. The full 14-campaign study is
cases/studies/lslg_diagnose_campaigns.py -> cases/results/lslg_hysteresis/flexland_diagnose.json."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from flexland.api import diagnose

CAMPAIGNS = Path(__file__).resolve().parents[2] / "cases/results/lslg_hysteresis/campaigns"


@pytest.mark.parametrize("name,expected", [("truth_02", "elastomer_hysteresis"), ("null_02", None)])
def test_diagnose_names_hysteresis_and_stays_silent_on_null(tmp_path, name, expected):
    doc = diagnose(CAMPAIGNS / name, tmp_path, workers=2)
    assert doc["cause"] == expected
    if expected:
        assert doc["gain"] > 0.4  # validate error at least 40 % lower with the named extension
    saved = json.loads((tmp_path / "diagnosis.json").read_text())
    assert saved["cause"] == expected
