"""Filtering, touchdown alignment, gain nuisance and error metrics."""
from __future__ import annotations

import numpy as np
import pytest

from flexland.api import get_system, load_case, simulate
from flexland.validation import align
from flexland.validation.campaign import Run
from flexland.validation.metrics import iso18571, nrmse, peak_errors, sprague_geers

CHANNELS = ["accel", "strut_force", "stroke", "ground_force"]
ONSET = align.onset_groups(get_system("drop_rig"))


@pytest.fixture(scope="module")
def nominal():
    case = load_case("drop_rig", {"simulation.end_time_s": 0.4})
    return simulate(case)


def test_zero_phase_lowpass_keeps_timing():
    fs = 2000.0
    t = np.arange(0, 1, 1 / fs)
    y = np.exp(-((t - 0.5) / 0.02) ** 2)
    f = align.lowpass(y, fs, 100.0)
    assert abs(t[np.argmax(f)] - 0.5) < 1 / fs  # zero phase: peak not delayed
    causal = align.lowpass(y, fs, 100.0, zero_phase=False)
    assert t[np.argmax(causal)] - 0.5 > 1e-3  # a causal filter delays it


def _measured(res, offset_s, gains, noise, seed=0):
    """Sample a model result at 2 kHz with a trigger offset, gains and noise."""
    rng = np.random.default_rng(seed)
    tr = align.model_traces(res, CHANNELS, 1e4, {}, 9.81)  # unfiltered (cut-off above Nyquist)
    t = np.arange(0.0, 0.35, 5e-4)
    chans = {}
    for c in CHANNELS:
        y = gains.get(c, 1.0) * tr[c].at(t - offset_s)
        chans[c] = y + rng.normal(0, noise * np.ptp(y), size=y.shape)
    return Run("r", "calibrate", {}, t, chans)


@pytest.mark.parametrize("offset_s", [0.0213, 0.0377])
def test_offset_and_gain_recovered(nominal, offset_s):
    run = _measured(nominal, offset_s, {"strut_force": 1.1}, noise=0.01)
    traces = align.model_traces(nominal, CHANNELS, 150.0, {}, 9.81)
    rd = align.prepare_run(run, traces, 150.0, 0.25, ONSET)
    assert abs(rd.offset0_s - offset_s) < 2e-3  # onset detection seed
    res, offs, gains, _ = align.profile_nuisance([rd], [traces], set())
    assert abs(offs[0] - offset_s) < 2.5e-4  # refined below half a sample (0.5 ms)
    assert abs(gains["strut_force"] - 1.1) < 0.01
    assert abs(gains["stroke"] - 1.0) < 0.01
    assert np.sqrt(np.mean(res[0] ** 2)) < 0.01  # only (filtered) noise left


def test_fixed_gain_is_not_fitted(nominal):
    run = _measured(nominal, 0.03, {"stroke": 1.1}, noise=0.0)
    traces = align.model_traces(nominal, CHANNELS, 150.0, {}, 9.81)
    rd = align.prepare_run(run, traces, 150.0, 0.25, ONSET)
    _, _, gains, prior = align.profile_nuisance([rd], [traces], {"stroke"})
    assert gains["stroke"] == 1.0 and len(prior) == 3


def test_sprague_geers_known_values():
    t = np.linspace(0, 1, 2001)
    m = np.sin(2 * np.pi * 3 * t)
    assert sprague_geers(m, m) == {"magnitude": 0.0, "phase": 0.0, "comprehensive": 0.0}
    sg = sprague_geers(1.2 * m, m)
    assert sg["magnitude"] == pytest.approx(0.2, abs=1e-12) and sg["phase"] == pytest.approx(0.0, abs=1e-7)
    # quarter-period shift of a sine over whole periods: orthogonal -> phase error 0.5
    sg = sprague_geers(np.cos(2 * np.pi * 3 * t[:-1]), m[:-1])
    assert sg["phase"] == pytest.approx(0.5, abs=1e-3) and sg["magnitude"] == pytest.approx(0.0, abs=1e-3)


def test_nrmse_and_peak_errors():
    t = np.linspace(0, 1, 1001)
    d = np.exp(-((t - 0.4) / 0.05) ** 2)
    m = 1.1 * np.exp(-((t - 0.41) / 0.05) ** 2)
    pe = peak_errors(t, m, d)
    assert pe["peak_rel_error"] == pytest.approx(0.1, abs=1e-4)
    assert pe["peak_time_error_s"] == pytest.approx(0.01, abs=1e-4)
    assert nrmse(d, d) == 0.0 and 0.0 < nrmse(m, d) < 0.2


def test_iso18571_rates_identical_higher_than_shifted():
    pytest.importorskip("objective_rating_metrics")
    t = np.arange(0, 0.2, 5e-4)
    d = np.sin(2 * np.pi * 10 * t) * np.exp(-10 * t)
    same = iso18571(t, d, d)
    off = iso18571(t, 1.3 * np.sin(2 * np.pi * 10 * (t - 0.01)) * np.exp(-10 * t), d)
    assert same == pytest.approx(1.0, abs=1e-6)
    assert off < 0.9


def test_onset_channel_follows_the_declared_order():
    assert ONSET[0] == {"stroke"}
    assert align.onset_channel(["accel", "strut_force"], ONSET) == "strut_force"
    lander = align.onset_groups(get_system("rlv_lander"))
    assert lander[0] == {"stroke", "stroke_1", "stroke_2", "stroke_3", "stroke_4"}  # no stroke_rate
    assert align.onset_channel(["accel", "stroke_rate_1", "stroke_2"], lander) == "stroke_2"


def test_free_fall_prefix_from_channel_declarations(nominal):
    tr = align.model_traces(nominal, CHANNELS, 1e4, {}, 9.81)
    pre = tr["accel"].t < -1e-3
    assert np.all(tr["accel"].y[pre] == -9.81) and np.all(tr["stroke"].y[pre] == 0.0)


def test_stated_sensor_lowpass_is_applied_to_the_model(nominal):
    plain = align.model_traces(nominal, ["accel"], 150.0, {}, 9.81)["accel"]
    sensed = align.model_traces(nominal, ["accel"], 150.0, {"accel": {"lowpass_hz": 100.0}},
                                9.81)["accel"]
    t = np.linspace(0, 0.05, 501)
    # a causal 100 Hz sensor filter delays the onset (about 2 ms for order 2)
    t_on = [align.onset_time(t, tr.at(t), 0.5) for tr in (plain, sensed)]
    assert 1e-3 < t_on[1] - t_on[0] < 4e-3
