"""Elastomer hysteresis of the seed-004 ESA: the catalog's standard-linear-solid branch (fit
model), the Bouc-Wen truth model, and the cause found on a fresh Bouc-Wen campaign and not
on a fresh null campaign, against the threshold frozen by the committed null study."""
import importlib.util
import json

import numpy as np
import pytest

from flexland.api import load_case, simulate
from flexland.systems import lslg_gear as lg

END = {"simulation.end_time_s": 0.45}


@pytest.fixture(scope="module")
def rig(repo):
    return lambda ov=(): load_case(repo / "cases/lslg_drop_test.toml", {**END, **dict(ov)})


@pytest.fixture(scope="module")
def study(repo):
    spec = importlib.util.spec_from_file_location("lslg_hysteresis", repo / "cases/studies/lslg_hysteresis.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_standard_linear_solid_branch_limits_and_energy(rig):
    base = simulate(rig(), model="three_mass", engine="scipy")
    e0 = lg.initial_energy_j(rig())
    # tau >> loading time: the branch is a spring, k1 (1 - phi) + phi k1 = k1: the base model
    slow = rig({"esa.hysteresis_fraction": 0.4, "esa.hysteresis_relaxation_time_s": 50.0})
    assert simulate(slow, model="three_mass", engine="scipy")["ground_force"].max() == pytest.approx(
        base["ground_force"].max(), rel=2e-3)
    # tau << loading time: the branch relaxes at once, only k1 (1 - phi) is left: softer, lower peak
    fast = rig({"esa.hysteresis_fraction": 0.4, "esa.hysteresis_relaxation_time_s": 1e-4})
    soft = rig({"esa.stiffness_n_m": 0.6 * lg.gear_model(rig()).esa.stiffness_n_m})
    f_fast = simulate(fast, model="three_mass", engine="scipy")["ground_force"].max()
    assert f_fast == pytest.approx(simulate(soft, model="three_mass", engine="scipy")["ground_force"].max(), rel=0.01)
    # in between it dissipates: energy balance closes with the branch's dissipation, in both engines
    mid = rig({"esa.hysteresis_fraction": 0.4, "esa.hysteresis_relaxation_time_s": 0.02})
    ref, exu = simulate(mid, model="three_mass", engine="scipy"), simulate(mid, model="three_mass")
    assert np.max(np.abs(ref["energy_error"])) < 1e-6 * e0
    assert np.max(np.abs(exu["energy_error"])) < 5e-4 * e0
    assert ref["energy_dissipated"][-1] > 1.5 * base["energy_dissipated"][-1]
    assert exu["ground_force"].max() == pytest.approx(ref["ground_force"].max(), rel=2e-3)


def test_bouc_wen_truth_model(rig):
    base = simulate(rig(), model="three_mass", engine="scipy")
    same = simulate(rig(), model="bouc_wen_esa", engine="scipy", options={"alpha": 1.0})
    np.testing.assert_allclose(same["ground_force"], base["ground_force"], rtol=1e-5, atol=5.0)
    bw = simulate(rig(), model="bouc_wen_esa", engine="scipy", options={"alpha": 0.6})
    e0 = lg.initial_energy_j(rig())
    assert np.max(np.abs(bw["energy_error"])) < 1e-6 * e0
    # a hysteresis loop: the ESA force on loading exceeds the force at the same compression on unloading
    s, f = bw["stroke"], bw["strut_force"]
    i = int(np.argmax(s))
    s_mid = 0.5 * s[i]
    load = np.interp(s_mid, s[:i], f[:i])
    j = i + int(np.argmax(s[i:] < s_mid))
    assert f[j] < load - 5e3
    assert bw["energy_dissipated"][-1] > 1.5 * base["energy_dissipated"][-1]


def test_hysteresis_found_on_bouc_wen_campaign_and_null_without(repo, study):
    frozen = json.loads((repo / "cases/results/lslg_hysteresis/hysteresis.json").read_text())
    thr = frozen["threshold"]
    assert 0.0 < thr < 0.5
    one = ((0.3, 0.5),)  # one fit start per cause (CI time); the committed study uses two
    truth = study.diagnose(study.synth_campaign({"alpha": 0.65, "yield_displacement_m": 0.015}, 300), thr, starts=one)
    assert truth["cause"] == "elastomer_hysteresis" and truth["gain"] > thr
    assert truth["ranking"][0]["validate_error"] < truth["ranking"][1]["validate_error"]
    null = study.diagnose(study.synth_campaign(None, 400), thr, starts=one)
    assert null["cause"] is None and null["gain"] < thr
