"""Seed-001 lander, issue 12 item 6: the soil as a cause.

The truth of the diagnosis campaigns is the scipy ``reduced_rigid`` model (the rigid multibody
lander reduced by its flat-ground symmetry, another formulation and integrator than the exudyn
fit model). Its premises: on the case's own soil it reproduces the exudyn rigid model over the
diagnosis window (at the system's fit step), and a soil other than the case's moves the pad
sinkage (the measured channel that carries the soil) far beyond that, the leg stroke hardly.
Then `flexland diagnose` (shared, unchanged) on the committed CI campaigns (made by
cases/studies/vrd_diagnose_campaigns.py --ci): a half-stiff, half-damped sand names
ground_compliance and recovers k_eq and c_eq; a nominal-soil campaign names nothing. The full
confusion study (7 effect, 6 null campaigns) is
cases/studies/results/vrd_diagnosis/.
"""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from flexland.api import diagnose, get_system, load_case, simulate
from flexland.validation import align, fit

ROOT = Path(__file__).resolve().parents[2]
CAMPAIGNS = ROOT / "cases/studies/results/vrd_diagnosis/campaigns"
SPEC = get_system("vrd_lander")
ACCEL = SPEC.role("accel")
FORCE = SPEC.role("contact_force")
ROTATION = SPEC.family("leg_rotation")[0]
SINKAGE = SPEC.family("pad_sinkage")[0]
HALF = {"soil.stiffness_n_m_delta": 3.5e4, "soil.damping_n_s_m": 350.0}  # ci_soil's hidden sand


def _run(model, engine, extra=None):
    ov = {"simulation.end_time_s": SPEC.record.window_s + 0.01, "simulation.step_s": SPEC.record.fit_step_s,
          "simulation.output_step_s": 5e-5, **(extra or {})}
    return simulate(load_case(SPEC.default_case, ov), model=model, engine=engine)


def _nrmse(a, b) -> dict:
    out = {}
    t = np.asarray(a.time_s)
    sel = t <= SPEC.record.window_s
    for ch in (ACCEL, ROTATION, FORCE, SINKAGE):
        fa = align.lowpass(a.channels[ch], 2e4, 150.0)[sel]
        fb = align.lowpass(b.channels[ch], 2e4, 150.0)[sel]
        out[ch] = float(np.sqrt(np.mean((fa - fb) ** 2)) / np.ptp(fb))
    return out


@pytest.fixture(scope="module")
def truth_nominal():
    return _run("reduced_rigid", "scipy")


def test_reduced_truth_reproduces_rigid_multibody_first_stroke(truth_nominal):
    e = _nrmse(_run("rigid", "exudyn"), truth_nominal)
    assert max(e.values()) < 0.01, e  # measured 0.2-0.7 % (sinkage 0.6 %; 2.4 % at 5e-5 s)
    th = np.degrees(np.max(truth_nominal.channels[ROTATION]))
    assert 29.0 < th < 31.0  # the case's calibrated ~30 deg stroke
    en = truth_nominal.channels["energy_error"]
    assert np.max(np.abs(en)) < 1e-6 * SPEC.impact_energy_j(load_case(SPEC.default_case))


def test_soil_shows_in_the_pad_sinkage_not_in_the_stroke(truth_nominal):
    e = _nrmse(_run("reduced_rigid", "scipy", HALF), truth_nominal)
    assert e[SINKAGE] > 0.2, e  # the sinkage almost doubles ...
    assert e[ROTATION] < 0.01, e  # ... the leg stroke hardly moves
    sink = _run("reduced_rigid", "scipy", HALF).channels[SINKAGE]
    # quasi-static end of the relaxation: N / k_eq with the pad load N
    t = np.asarray(truth_nominal.time_s)
    i = int(np.searchsorted(t, 0.06))
    load = truth_nominal.channels[FORCE][i]
    assert truth_nominal.channels[SINKAGE][i] == pytest.approx(load / 7.0e4, rel=0.1)
    assert sink[i] > 1.6 * truth_nominal.channels[SINKAGE][i]


CI_NFEV, CI_STARTS = 3, 1  # least-squares iterations and starts at CI size (the study: 8, 1; shared 20, 2)


@pytest.fixture
def ci_fit(monkeypatch):
    full = fit.settings_for
    monkeypatch.setattr(fit, "settings_for", lambda camp: dataclasses.replace(
        full(camp), max_nfev=CI_NFEV, n_starts=CI_STARTS))


@pytest.mark.parametrize("name,expected", [("ci_soil", "ground_compliance"), ("ci_null", None)])
def test_diagnose_names_ground_compliance_only_on_another_soil(tmp_path, ci_fit, name, expected):
    doc = diagnose(CAMPAIGNS / name, tmp_path, workers=1, causes=["ground_compliance"],
                   report=False, quiet=True)
    assert doc["cause"] == expected, doc["decision"]["reason"]
    if expected:
        assert doc["gain"] > 0.2
        p = doc["ranking"][0]["params"]
        assert p["soil.stiffness_n_m_delta"] == pytest.approx(HALF["soil.stiffness_n_m_delta"], rel=0.3)
        assert p["soil.damping_n_s_m"] == pytest.approx(HALF["soil.damping_n_s_m"], rel=0.3)
    saved = json.loads((tmp_path / "diagnosis.json").read_text())
    assert saved["cause"] == expected


def test_a_model_switch_pairs_with_a_parametrised_cause():
    """The two-cause fit of ground_compliance with structural_flexibility (a switch to the
    flexible model, no parameters) is the flexible model on the fitted soil (it raised before:
    'need different models')."""
    from flexland.validation.causes import cause_from_key

    pair = cause_from_key((("ground_compliance", 0), ("structural_flexibility", 0)), SPEC.name)
    assert pair.model == "flexible"
    assert [p.name for p in pair.params] == ["soil.stiffness_n_m_delta", "soil.damping_n_s_m"]
    case = load_case(SPEC.default_case)
    assert pair.overrides(case, {"soil.stiffness_n_m_delta": 2e4, "soil.damping_n_s_m": 300.0}) == {
        "soil.stiffness_n_m_delta": 2e4, "soil.damping_n_s_m": 300.0}
    with pytest.raises(ValueError):  # two parametrised causes of different models still refuse
        from flexland.validation.causes import combined
        combined([dataclasses.replace(pair, model="a"), dataclasses.replace(pair, model="b")])
