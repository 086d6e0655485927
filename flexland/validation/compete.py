"""Fair competition between causes: nested model forms chosen by BIC, the secondary cause
ranked from two-cause fits, and whether the runs can tell the two best causes apart (and
which extra run would).

Every comparison is at matched accounting: each fit's BIC carries ``k ln(n_eff)`` for its
``k`` parameters on the same residual vector (the same nuisances profiled out), so a wider
form or a pair of causes wins only by explaining more than its extra parameters cost.
"""
from __future__ import annotations

import numpy as np

from flexland.errors import SimulationDiverged, UserInputError


def choose_forms(fits: list) -> list:
    """One entry per cause: the form with the lowest BIC, with every form's figures in
    ``forms`` and the choice in ``form_choice``."""
    by_cause: dict = {}
    for e in fits:
        by_cause.setdefault(e["cause"], []).append(e)
    out = []
    for cid, es in by_cause.items():
        best = min(es, key=lambda e: e["bic"])
        entry = dict(best)
        entry["forms"] = [{"form": e["form"], "n_params": e["n_params"], "delta_bic": e["delta_bic"],
                           "calibrate_error": e["calibrate_error"], "validate_error": e["validate_error"],
                           "score": e["score"], "params": e["params"]} for e in es]
        if len(es) > 1:
            others = [e for e in es if e is not best]
            entry["form_choice"] = (f"{best['form']} ({best['n_params']} parameters) by BIC over "
                                    + ", ".join(f"{e['form']} ({e['n_params']}: dBIC "
                                                f"{best['delta_bic'] - e['delta_bic']:+.1f})" for e in others))
        out.append(entry)
    return out


def rank_secondary(ranking: list, pairs: list, min_delta_bic: float, min_gain: float | None = None) -> dict | None:
    """Rank the secondary cause from the two-cause fits of the top cause: the partner whose
    pair lowers the BIC of the top cause alone the most, if by more than ``min_delta_bic``
    and (``min_gain`` given) if its pair raises the score (validate gain) of the top cause
    alone by at least ``min_gain``, moves to rank 2 (``secondary``: true). Every partner gets
    its pair figures. Returns the gate's record for the best partner (None without pairs)."""
    top = ranking[0]
    best, best_gain, best_pair = None, -np.inf, None
    for p in pairs:
        partner = p["cause"].split("+", 1)[1]
        gain = top["bic"] - p["bic"]
        p["delta_bic_over_top"] = float(gain)
        p["score_over_top"] = float(p.get("score", np.nan) - top.get("score", np.nan))
        for e in ranking:
            if e["cause"] == partner:
                e["pair"] = {"delta_bic_over_top": float(gain), "score_over_top": p["score_over_top"],
                             "validate_error": p["validate_error"],
                             "calibrate_error": p["calibrate_error"], "params": p["params"]}
                if gain > best_gain:
                    best, best_gain, best_pair = e, gain, p
    if best is None:
        return None
    bic_ok = bool(best_gain > min_delta_bic)
    gain_ok = bool(min_gain is None or best_pair["score_over_top"] >= min_gain)
    gate = {"partner": best["cause"], "delta_bic_over_top": float(best_gain),
            "score_over_top": best_pair["score_over_top"], "min_delta_bic": min_delta_bic,
            "min_secondary_gain": min_gain, "passed": bic_ok and gain_ok,
            "failed_on": None if bic_ok and gain_ok else ("delta_bic" if not bic_ok else "validate_gain")}
    if gate["passed"]:
        ranking.remove(best)
        best["secondary"] = True
        ranking.insert(1, best)
    return gate


def separability(ev, ranking: list, spec, cause_of, threshold: float) -> dict | None:
    """Whether the runs separate the two best single causes (dBIC apart by more than
    ``threshold``); if not, the extra run (one campaign condition at its extremes) where the
    two fitted models differ most."""
    singles = [e for e in ranking if "+" not in e["cause"]]
    if len(singles) < 2:
        return None
    a, b = singles[0], singles[1]
    gap = a["delta_bic"] - b["delta_bic"]
    out = {"between": [a["cause"], b["cause"]], "delta_bic_gap": float(gap),
           "separable": bool(abs(gap) > threshold)}
    if out["separable"]:
        return out
    run = ev.campaign.by_role("calibrate")[0]
    ca, cb = cause_of(a["key"], spec), cause_of(b["key"], spec)
    best = None
    for key, values in spec.campaign_conditions.items():
        for v in (min(values), max(values)):
            cond = {key: v}
            try:
                diff = _prediction_gap(ev, run, cond, (ca, a["params"]), (cb, b["params"]))
            except (SimulationDiverged, UserInputError, RuntimeError, FloatingPointError):
                continue
            if best is None or diff > best[1]:
                best = (cond, diff)
    if best:
        out["suggested_run"] = best[0]
        out["predicted_difference"] = float(best[1])
        out["note"] = (f"{a['cause']} and {b['cause']} are not separable with these runs (dBIC gap "
                       f"{gap:.1f}); a run at " + ", ".join(f"{k} = {v:g}" for k, v in best[0].items())
                       + f" separates them most (fitted models differ by {100 * best[1]:.1f} % NRMSE)")
    return out


def _prediction_gap(ev, run, cond: dict, fa, fb) -> float:
    """Mean NRMSE between the two fitted models' channels for ``run`` at condition ``cond``."""
    traces = []
    for cause, values in (fa, fb):
        base = ev.campaign.case_for(run, cond)
        ov = dict(cond, **cause.overrides(base, values))
        traces.append(ev._traces(run, ov, list(ev.prepared[run.name].y), cause.model))
    errs = []
    for c in traces[0]:
        ya, yb = traces[0][c].y, traces[1][c].y
        errs.append(float(np.sqrt(np.mean((ya - yb) ** 2)) / max(np.ptp(ya), 1e-12)))
    return float(np.mean(errs))


def part_effect(ev, cause, values: dict) -> float:
    """A cause's own effect in noise units, the study's SNR statistic applied to the model:
    per calibrate run and channel RMS(model with ``cause`` at ``values`` - baseline nominal
    model) / the channel's noise sigma from the data; best channel per run, weakest run.
    ``nan`` when no series run or no noise estimate."""
    per_run = []
    for run in ev.campaign.by_role("calibrate"):
        if run.is_peaks or run.name not in ev.nominal:
            continue
        channels = list(ev.prepared[run.name].y)
        tr = ev._traces(run, cause.overrides(ev.base_case(run), values), channels, cause.model)
        noise = ev.raw_noise.get(run.name, {})
        snrs = []
        for c in channels:
            sig = noise.get(c, 0.0)
            if not sig > 0:
                continue
            b = ev.nominal[run.name][c]
            d = tr[c].at(b.t) - b.y
            snrs.append(float(np.sqrt(np.mean(d ** 2))) / sig)
        if snrs:
            per_run.append(max(snrs))
    return float(min(per_run)) if per_run else float("nan")


def pair_part_effects(ev, pair_key, params: dict, cause_of, spec) -> dict:
    """{cause id: own effect} of each part of a fitted pair (:func:`part_effect`), each part
    alone with its pair-fitted values, the other at nominal."""
    out = {}
    for k in pair_key:
        c = cause_of((k,), spec)
        out[c.id] = part_effect(ev, c, {p.name: params[p.name] for p in c.params})
    return out


def shared_element(spec, a: str, b: str) -> str:
    """The model element both causes change (``CauseModel.element``: two terms of one force
    law, separately identifiable in a pair fit), or "" when they differ or one is unstated."""
    ea, eb = (getattr(spec.causes.get(c), "element", "") for c in (a, b))
    return ea if ea and ea == eb else ""


def order_pair(by_bic: list, effects: dict) -> dict:
    """The naming order of a supported pair ``by_bic`` = [top by BIC, secondary]: the part
    with the larger own effect first; equal or unknown effects keep the BIC order. A
    relabelling only (the decision is made before it)."""
    a, b = by_bic
    ea, eb = effects.get(a, float("nan")), effects.get(b, float("nan"))
    swapped = bool(np.isfinite(ea) and np.isfinite(eb) and eb > ea)
    return {"from": "pair", "by_bic": [a, b], "effects": {a: ea, b: eb}, "swapped": swapped,
            "order": [b, a] if swapped else [a, b],
            "definition": "own effect of each part alone (pair-fitted values, the other part at "
                          "nominal): RMS of the model change vs the baseline model over the "
                          "channel noise sigma, best channel, weakest calibrate run"}


def order_by_score(by_bic: list, scores: dict, tie: float) -> dict:
    """The naming order of a supported pair ``by_bic`` = [top by BIC, secondary] by the
    members' single-fit validate scores (held-out gain beyond noise; the calibrate score
    without validate runs): the larger first; closer than ``tie`` or unknown keeps the BIC
    order. A relabelling only (the decision is made before it)."""
    a, b = by_bic
    sa, sb = scores.get(a, float("nan")), scores.get(b, float("nan"))
    swapped = bool(np.isfinite(sa) and np.isfinite(sb) and sb > sa + tie)
    return {"from": "validate", "by_bic": [a, b], "scores": {a: sa, b: sb}, "swapped": swapped,
            "order": [b, a] if swapped else [a, b], "tie": tie,
            "definition": "single-fit score of each member (relative reduction of the validate error "
                          "beyond noise); the larger first, a difference within the tie keeps the BIC order"}


def apply_order(ranking: list, order: dict) -> None:
    """Swap ranks 1 and 2 when ``order`` says so: the new second carries its pair figures
    relative to the new first alone (the report's secondary line stays true)."""
    if not order["swapped"]:
        return
    a, b = ranking[0], ranking[1]
    pair = dict(b["pair"])
    pair["delta_bic_over_top"] = float(b["bic"] - (a["bic"] - b["pair"]["delta_bic_over_top"]))
    a["pair"] = pair
    a["secondary"], b["secondary"] = True, False
    b["primary_by_effect"] = True
    ranking[0], ranking[1] = b, a
