"""The pair route (session-6 rule, docs/diagnosis.md): eligibility judged on a cause's pair.

A cause whose single fit explains the calibrate runs best (the largest single-cause dBIC)
can fail its validate run because it absorbs a second effect it does not model (a weaker
orifice standing in for a harder gas, extrapolating badly at the faster validate run). Such a
cause is ineligible, ranks below an eligible cause of smaller dBIC, and its pair is never
fitted. The route fits that cause's pairs too and lets the best of them replace the top
cause's extended model when the pair passes every test a pair passes now and beats the top
cause's extended model clearly:

* the route cause ``B``: the single cause of the largest dBIC, when it is not the top cause
  (eligible first, then dBIC), its dBIC exceeds ``min_delta_bic`` and it is ineligible;
* ``B``'s best pair by BIC passes the secondary gate against ``B`` alone (dBIC over ``B`` >
  ``min_delta_bic``, validate gain raised by >= ``min_secondary_gain``);
* that pair is eligible (dBIC over the baseline > ``min_delta_bic``, score >= ``min_gain``),
  is not the same two causes as the top cause's extended model, and its BIC is lower than the
  top cause's extended model's by more than ``min_delta_bic``.

Then ``B`` is the top cause and its partner the secondary, named in the BIC order (``B``
first: its single-fit validate score is the one its pair corrects, so the validate order
does not apply). Otherwise nothing changes. Pure bookkeeping on fitted entries: no
simulation here.
"""
from __future__ import annotations

from flexland.validation import compete


def route_cause(ranking: list, min_delta_bic: float) -> dict | None:
    """The cause whose pairs the route fits (``B`` above), or None."""
    if len(ranking) < 2:
        return None
    top = ranking[0]
    cands = [e for e in ranking if not e.get("above_band")]  # band rule: never a route cause
    if not cands:
        return None
    best = max(cands, key=lambda e: e["delta_bic"])
    if best is top or best["eligible"] or best["delta_bic"] <= min_delta_bic:
        return None
    return best


def _causes(entry: dict) -> frozenset:
    return frozenset(entry["cause"].split("+"))


def decide(ranking: list, ext_model: dict, alt: dict, alt_pairs: list, *, min_delta_bic: float,
           min_gain: float, min_secondary_gain: float) -> tuple[list | None, dict, dict | None]:
    """(new ranking or None, route record, gate record of the route or None).

    ``ranking``: the ranked single causes after the top cause's secondary decision;
    ``ext_model``: the top cause's extended model (its supported pair or itself); ``alt``: the
    route cause; ``alt_pairs``: its pair fits (scored entries, causes ``alt+partner``). The
    returned ranking has ``alt`` first and its partner second (``secondary``), flags of the
    old top's secondary cleared; None when the route does not change the decision."""
    rec = {"cause": alt["cause"], "delta_bic": alt["delta_bic"], "score": alt["score"],
           "top": ranking[0]["cause"], "top_extended": ext_model["cause"],
           "top_extended_delta_bic": ext_model["delta_bic"], "taken": False}
    if not alt_pairs:
        rec["why"] = "no pair fits"
        return None, rec, None
    best = min(alt_pairs, key=lambda p: p["bic"])
    over_alt, gain_over_alt = alt["bic"] - best["bic"], best["score"] - alt["score"]
    over_ext = ext_model["bic"] - best["bic"]
    rec.update({"pair": best["cause"], "pair_delta_bic": best["delta_bic"], "pair_score": best["score"],
                "pair_over_cause": float(over_alt), "pair_score_over_cause": float(gain_over_alt),
                "pair_over_top_extended": float(over_ext)})
    checks = [(over_alt > min_delta_bic, "pair dBIC over the route cause alone"),
              (gain_over_alt >= min_secondary_gain, "pair validate gain over the route cause alone"),
              (best["delta_bic"] > min_delta_bic and best["score"] >= min_gain, "pair eligibility"),
              (_causes(best) != _causes(ext_model), "same causes as the top's extended model"),
              (over_ext > min_delta_bic, "pair dBIC over the top's extended model")]
    failed = [why for ok, why in checks if not ok]
    if failed:
        rec["why"] = "failed: " + failed[0]
        return None, rec, None
    new = [alt] + [e for e in ranking if e is not alt]
    for e in new:
        e.pop("secondary", None)
        e.pop("pair", None)
    gate = compete.rank_secondary(new, alt_pairs, min_delta_bic, min_secondary_gain)
    rec["taken"] = True
    rec["why"] = (f"{alt['cause']} (single fit dBIC {alt['delta_bic']:.0f}, validate score {alt['score']:.2f}: "
                  f"ineligible) with {new[1]['cause']}: pair dBIC {best['delta_bic']:.0f}, score "
                  f"{best['score']:.2f}, {over_ext:.0f} below the top cause's extended model "
                  f"{ext_model['cause']}")
    return new, rec, gate


def note(rec: dict | None) -> str:
    """The reason-line addition when the route was taken."""
    if not rec or not rec.get("taken"):
        return ""
    return "; pair route: " + rec["why"]
