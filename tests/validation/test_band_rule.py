"""The analysis-band rule (flexland/validation/band.py): a fitted structural mode above the
analysis low-pass cannot name a cause. Pure logic and the drop rig's mode-frequency formula
(no simulation)."""
from __future__ import annotations

import math
from types import SimpleNamespace

from flexland.systems.registry import get_system
from flexland.validation import band, pair_route


def _case(m=1300.0):
    return SimpleNamespace(carriage=SimpleNamespace(mass_kg=m))


def test_drop_rig_structure_frequency_is_the_two_mass_mode_of_its_fitted_values():
    spec = get_system("drop_rig")
    ms, M, f = 20.0, 1300.0, 60.0
    m_red = ms * M / (ms + M)
    c = 1.0 / (m_red * (2 * math.pi * f) ** 2)  # the seeds' own construction
    vals = {"structure.compliance_m_n": c, "structure.modal_mass_kg": ms, "structure.damping_ratio": 0.05}
    assert math.isclose(band.mode_frequency_hz(spec, "structural_flexibility", _case(M), vals), f, rel_tol=1e-12)
    # stiffer by 100 at the same mass: 10x the frequency
    vals["structure.compliance_m_n"] = c / 100.0
    assert math.isclose(band.mode_frequency_hz(spec, "structural_flexibility", _case(M), vals), 10 * f, rel_tol=1e-12)
    # causes without a mode, and a pair's values without the structure's keys
    assert band.mode_frequency_hz(spec, "seal_friction", _case(), {"buffer.seal_friction_n": 1.0}) is None
    assert band.mode_frequency_hz(spec, "structural_flexibility", _case(), {"buffer.seal_friction_n": 1.0}) is None


def test_mark_filters_single_and_pair_fits_with_a_mode_above_the_band():
    spec = get_system("drop_rig")
    M = 1300.0

    def vals(f, ms=14.0):
        m_red = ms * M / (ms + M)
        return {"structure.compliance_m_n": 1.0 / (m_red * (2 * math.pi * f) ** 2),
                "structure.modal_mass_kg": ms, "structure.damping_ratio": 0.01}
    entries = [{"cause": "structural_flexibility", "params": vals(405.0), "delta_bic": 67.0},
               {"cause": "structural_flexibility+seal_friction", "params": {**vals(70.0), "buffer.seal_friction_n": 900.0}},
               {"cause": "seal_friction+structural_flexibility", "params": {**vals(226.0), "buffer.seal_friction_n": 900.0}, "delta_bic": 30.0},
               {"cause": "ground_compliance", "params": {}}]
    band.mark(entries, spec, _case(M), 150.0)
    assert [e["above_band"] for e in entries] == [True, False, True, False]
    assert math.isclose(entries[0]["mode_frequency_hz"]["structural_flexibility"], 405.0)
    assert [e["cause"] for e in band.in_band(entries)] == ["structural_flexibility+seal_friction", "ground_compliance"]
    assert band.in_band(None) is None
    text = band.note(entries, 150.0)
    assert "405 Hz" in text and "150 Hz analysis band" in text and "not named" in text
    assert band.note(entries[3:], 150.0) == ""


def test_an_above_band_cause_is_never_the_route_cause():
    top = {"cause": "ground_compliance", "delta_bic": 40.0, "eligible": True}
    stiff = {"cause": "structural_flexibility", "delta_bic": 240.0, "eligible": False, "above_band": True}
    seal = {"cause": "seal_friction", "delta_bic": 60.0, "eligible": False}
    assert pair_route.route_cause([top, stiff], 10.0) is None
    assert pair_route.route_cause([top, stiff, seal], 10.0) is seal
    stiff["above_band"] = False  # the session-7 behaviour: the largest dBIC is the route cause
    assert pair_route.route_cause([top, stiff, seal], 10.0) is stiff


def test_an_above_band_top_cause_stays_unnamed_on_its_extended_model():
    """The recheck on the extended model keeps the band rule (the session-8 study's one null
    false positive, null_gain_s829, came from a recheck that left it out)."""
    from flexland.validation.diagnose import MIN_DELTA_BIC, MIN_GAIN, extended_eligible
    stiff = {"cause": "structural_flexibility", "delta_bic": 29.0, "score": 0.62, "above_band": True}
    assert not extended_eligible(stiff, stiff)
    ok = {"cause": "seal_friction", "delta_bic": MIN_DELTA_BIC + 1, "score": MIN_GAIN}
    assert extended_eligible(ok, ok)
    assert not extended_eligible(ok, {"score": MIN_GAIN, "above_band": True})
    assert not extended_eligible(ok, {"score": MIN_GAIN - 0.01})
