"""The diagnosis study's sizing (tests/support/diagnosis_scenarios.py) and the campaign's
cached case loading.

Sizing: a two-effect campaign's secondary must be detectable on its own (SNR >= MIN_SNR in
the weakest run) and smaller than the main effect (main SNR >= DOMINANCE x secondary), as
the study's definition states; checked by recomputing the SNRs independently of the sizing
loop. Case loading: Campaign.case_for reads the case file once per campaign; it must give
the same case and the same bad-input message as load_case.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from flexland.case import load_case
from flexland.errors import UserInputError
from tests.support.diagnosis_scenarios import (DOMINANCE, MIN_SNR, Scenario, effect_snrs,
                                               two_effect_sized)
from tests.validation.test_campaign import TOML, _good_csv, _write

N_RUNS, RECORD_S = 2, 0.3  # small: the check is of the sizing rule, not of the study


def test_two_effect_secondary_is_detectable_and_smaller():
    scn, cseed, snr, draws = two_effect_sized(5, 505, N_RUNS, RECORD_S)  # ground + seal
    assert scn.expected == "ground_compliance" and scn.secondary == "seal_friction"
    sec_alone = Scenario("s", scn.secondary, scn.parts[scn.secondary])
    main_alone = Scenario("m", scn.expected, scn.parts[scn.expected])
    s_sec = effect_snrs(sec_alone, cseed, N_RUNS, RECORD_S)["all"]
    s_main = effect_snrs(main_alone, cseed, N_RUNS, RECORD_S)["all"]
    assert s_sec == pytest.approx(snr["seal_friction"], rel=1e-9)
    assert s_sec >= MIN_SNR
    assert s_main >= DOMINANCE * s_sec
    # the campaign's truth is both parts together, nothing else
    assert scn.truth == {**scn.parts[scn.expected], **scn.parts[scn.secondary]}


def test_campaign_case_for_equals_load_case(tmp_path):
    from flexland.validation.campaign import load_campaign

    camp = load_campaign(_write(tmp_path / "c", _good_csv(), TOML))
    run = camp.runs[0]
    ov = {"buffer.seal_friction_n": 1234.0, "carriage.mass_kg": 1400.0}
    a = camp.case_for(run, ov)
    b = load_case(camp.case_source, {**run.condition, **ov})
    assert dataclasses.asdict(a) == dataclasses.asdict(b)
    assert a.buffer.seal_friction_n == 1234.0
    again = camp.case_for(run, {})  # the cached table was not changed by the overrides
    assert again.buffer.seal_friction_n == load_case(camp.case_source).buffer.seal_friction_n
    with pytest.raises(UserInputError) as e1:
        camp.case_for(run, {"carriage.mass_kg": "heavy"})
    with pytest.raises(UserInputError) as e2:
        load_case(camp.case_source, {**run.condition, "carriage.mass_kg": "heavy"})
    assert str(e1.value) == str(e2.value)
    assert np.isfinite(a.carriage.mass_kg)
