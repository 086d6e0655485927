"""The synthetic campaign generator: sensor model and hidden truth."""
from __future__ import annotations

import json

import numpy as np
import pytest

from flexland.errors import UserInputError
from flexland.validation.campaign import load_campaign
from flexland.validation.synth import SensorModel, synth_campaign


def test_sensor_model_and_roles(tmp_path):
    d = synth_campaign("drop_rig", tmp_path / "c", causes=["seal_friction"],
                       params={"buffer.seal_friction_n": 2000.0}, seed=5, n_runs=5,
                       sensor=SensorModel(gain_errors={"stroke": 1.1}))
    camp = load_campaign(d)
    truth = json.loads((d / "truth.json").read_text())
    assert [r.role for r in camp.runs] == ["calibrate"] * 3 + ["validate"] * 2
    assert len({r.condition["drop.touchdown_velocity_m_s"] for r in camp.runs}) == 5
    assert len({r.condition["carriage.mass_kg"] for r in camp.runs}) >= 3
    for run, tr in zip(camp.runs, truth["runs"]):
        assert np.allclose(np.diff(run.time_s), 5e-4)  # 2 kHz
        assert 0.02 <= tr["touchdown_at_s"] <= 0.06  # data time zero is not touchdown
        assert tr["hidden_overrides"]["buffer.seal_friction_n"] == 2000.0
        assert abs(tr["sensors"]["stroke"]["gain"] - 1.1) < 0.05
        pre = run.time_s < tr["touchdown_at_s"] - 2e-3
        assert abs(np.mean(run.channels["accel"][pre]) + 9.81) < 0.5  # free fall before
        assert np.std(run.channels["strut_force"][pre]) > 0  # noisy
    assert "seal_friction" not in (d / "campaign.toml").read_text()  # the effect is hidden


def test_synth_bad_input(tmp_path):
    with pytest.raises(UserInputError, match="missing --param structure.damping_ratio"):
        synth_campaign("drop_rig", tmp_path, causes=["structural_flexibility"],
                       params={"structure.compliance_m_n": 1e-7})
    with pytest.raises(UserInputError, match="not applicable"):
        synth_campaign("drop_rig", tmp_path, causes=["footpad_friction"])
    with pytest.raises(UserInputError, match="--cause 'friction'"):
        synth_campaign("drop_rig", tmp_path, causes=["friction"])
