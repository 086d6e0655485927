"""Deck-motion shaping filters, wind load and the stability margin (seed 000 §4)."""
import numpy as np
import pytest

from flexland.physics import environment as env
from flexland.physics.stability import heron_distance_m, stability_margin_m


def test_deck_motion_statistics_match_filter_theory():
    t, heave, pitch = env.deck_motion(duration_s=6000.0, dt_s=0.1, seed=3, warmup_s=300.0)
    sh = env.shaping_filter_std(env.HEAVE_NUM, env.HEAVE_DEN)
    sp = env.shaping_filter_std(env.PITCH_NUM, env.PITCH_DEN)
    assert np.std(heave) == pytest.approx(sh, rel=0.1)
    assert np.std(pitch) == pytest.approx(sp, rel=0.1)
    assert abs(np.mean(heave)) < 0.2 * sh  # zero-mean (the filters have a zero at s = 0)


def test_deck_motion_spectrum_peaks_at_filter_resonance():
    _, heave, _ = env.deck_motion(duration_s=20000.0, dt_s=0.2, seed=1, warmup_s=300.0)
    from scipy.signal import welch
    f, pxx = welch(heave, fs=5.0, nperseg=4096)
    w_peak = 2 * np.pi * f[np.argmax(pxx)]
    assert 0.3 < w_peak < 0.65  # between the 0.4 and 0.55 rad/s poles of eq 12


def test_deck_motion_reproducible_by_seed():
    a = env.deck_motion(100.0, 0.05, seed=7, warmup_s=50)
    b = env.deck_motion(100.0, 0.05, seed=7, warmup_s=50)
    c = env.deck_motion(100.0, 0.05, seed=8, warmup_s=50)
    np.testing.assert_array_equal(a[1], b[1])
    assert not np.allclose(a[1], c[1])


def test_wind_load_hand_value():
    p = env.WindParams(1.225, 10.0, 0.8, 0.1, 3.0, 10.0)
    f, m = env.wind_load(p)
    assert f == pytest.approx(0.8 * 61.25 * 3.0)
    assert m == pytest.approx(0.1 * 61.25 * 10.0 * 3.0)


def test_stability_margin_square_and_heron_agree():
    pads = np.array([[3.0, 0.0], [0.0, 3.0], [-3.0, 0.0], [0.0, -3.0]])
    d = stability_margin_m([0.0, 0.0], pads)
    assert d[-1] == pytest.approx(3.0 / np.sqrt(2))
    cg = np.array([0.7, -0.4])
    d = stability_margin_m(cg, pads)
    for i in range(4):
        p, q = pads[i], pads[(i + 1) % 4]
        h = heron_distance_m(np.linalg.norm(cg - p), np.linalg.norm(cg - q), np.linalg.norm(p - q))
        assert d[i] == pytest.approx(h, rel=1e-12)
    # outside the footprint: negative margin; reversed pad order gives the same result
    out = stability_margin_m([5.0, 0.0], pads)
    assert out[-1] < 0
    np.testing.assert_allclose(stability_margin_m(cg, pads[::-1])[-1], d[-1])
