"""The pair route of :mod:`flexland.validation.pair_route` (session 6): a cause whose single
fit is the best calibrate fit but fails the validate run may still be named through its pair.
Constructed entries after the s303 pattern (no simulation): the orifice alone dBIC 61, score
-0.47 (absorbs the gas effect); ground eligible at dBIC 11, score 0.29, extended by gas."""
from __future__ import annotations

from flexland.validation import pair_route
from flexland.validation.diagnose import MIN_DELTA_BIC, MIN_GAIN, MIN_SECONDARY_GAIN, secondary_decision

BIC0 = 1000.0


def _e(cause, dbic, score):
    return {"cause": cause, "bic": BIC0 - dbic, "delta_bic": dbic, "score": score, "validate_error": 0.1,
            "calibrate_error": 0.1, "params": {}, "eligible": dbic > MIN_DELTA_BIC and score >= MIN_GAIN}


def _campaign(orifice_gas_dbic=123.0, orifice_gas_score=0.93):
    ground, gas, orifice, seal = _e("ground", 11, 0.29), _e("gas", 9, 0.27), _e("orifice", 61, -0.47), _e("seal", -3, 0.0)
    ranking = sorted([ground, gas, orifice, seal], key=lambda e: (not e["eligible"], -e["delta_bic"]))
    pairs = [_e("ground+gas", 79, 0.76), _e("ground+orifice", 60, 0.1), _e("ground+seal", 9, 0.29)]
    alt_pairs = [_e("orifice+gas", orifice_gas_dbic, orifice_gas_score), _e("orifice+ground", 60, 0.1),
                 _e("orifice+seal", 58, -0.4)]
    return ranking, pairs, alt_pairs


def _route(ranking, pairs, alt_pairs):
    gate, ext = secondary_decision(ranking, pairs)
    alt = pair_route.route_cause(ranking, MIN_DELTA_BIC)
    new, rec, gate_b = pair_route.decide(ranking, ext, alt, alt_pairs, min_delta_bic=MIN_DELTA_BIC,
                                         min_gain=MIN_GAIN, min_secondary_gain=MIN_SECONDARY_GAIN)
    return ranking, ext, alt, new, rec, gate_b


def test_without_the_route_the_eligible_neighbour_is_named_with_the_wrong_partner():
    ranking, pairs, _ = _campaign()
    gate, ext = secondary_decision(ranking, pairs)
    assert ranking[0]["cause"] == "ground" and ranking[1]["cause"] == "gas" and ranking[1]["secondary"]
    assert ext["cause"] == "ground+gas" and gate["passed"]


def test_route_names_the_ineligible_best_fit_through_its_pair():
    ranking, ext, alt, new, rec, gate_b = _route(*_campaign())
    assert alt["cause"] == "orifice" and rec["taken"]
    assert [e["cause"] for e in new[:2]] == ["orifice", "gas"] and new[1]["secondary"]
    assert not any(e.get("secondary") for e in new[2:])  # the old top's secondary flag is cleared
    assert gate_b["passed"] and gate_b["partner"] == "gas"
    assert abs(rec["pair_over_top_extended"] - (123 - 79)) < 1e-9
    assert "pair route" in pair_route.note(rec)


def test_route_needs_a_clear_bic_win_and_an_eligible_pair():
    # within MIN_DELTA_BIC of the top's extended model: no change
    _, _, _, new, rec, _ = _route(*_campaign(orifice_gas_dbic=79 + MIN_DELTA_BIC - 1))
    assert new is None and not rec["taken"] and "extended model" in rec["why"]
    # the pair itself fails validation (score below MIN_GAIN): no change
    _, _, _, new, rec, _ = _route(*_campaign(orifice_gas_score=MIN_GAIN - 0.05))
    assert new is None and "eligibility" in rec["why"]


def test_no_route_when_the_best_fit_is_eligible_or_the_pair_is_the_same_two_causes():
    ranking, pairs, _ = _campaign()
    best = max(ranking, key=lambda e: e["delta_bic"])
    best["eligible"] = True
    ranking.sort(key=lambda e: (not e["eligible"], -e["delta_bic"]))
    assert pair_route.route_cause(ranking, MIN_DELTA_BIC) is None
    # same two causes as the top's extended model (seal+ground vs ground+seal): no change
    ground, seal = _e("ground", 96, 0.40), _e("seal", 149, 0.18)
    ranking = [ground, seal]
    gate, ext = secondary_decision(ranking, [_e("ground+seal", 96 + 687, 0.78)])
    new, rec, _ = pair_route.decide(ranking, ext, seal, [_e("seal+ground", 96 + 700, 0.79)],
                                    min_delta_bic=MIN_DELTA_BIC, min_gain=MIN_GAIN,
                                    min_secondary_gain=MIN_SECONDARY_GAIN)
    assert new is None and "same causes" in rec["why"]
