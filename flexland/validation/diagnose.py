"""``diagnose``: which physical cause explains where the nominal model misses a campaign.

1. Baseline: nominal case per run, nuisances (trigger offset per run, gauge gain per channel)
   fitted on the calibrate runs; the validate runs reuse the calibrate gains.
2. Every applicable cause of the catalog: bounded multi-start least squares on the
   calibrate runs (parallel over ``workers`` processes).
3. Comparison: BIC/AIC on the calibrate residuals with an effective sample count from the
   residual autocorrelation (filtered noise is not independent sample to sample), and the
   error on the validate runs (``score``: relative reduction of the validate error, of the
   calibrate error when there are no validate runs). A cause is eligible when its BIC beats
   the baseline by more than ``MIN_DELTA_BIC`` and its score is at least ``MIN_GAIN``.
   Ranking: eligible causes first, then by dBIC. The top cause is named only when eligible
   and when it beats the sensor-artefact hypothesis (:mod:`flexland.validation.artefacts`,
   unknown per-channel low-pass) by dBIC and by ``ARTEFACT_MARGIN`` in score; otherwise
   ``cause: null`` (what is left is noise or a sensor artefact).
4. Secondary cause: two-cause fits of the top cause; the best pair names its partner only
   when it beats the top cause alone by ``MIN_DELTA_BIC`` and raises its validate gain by
   ``MIN_SECONDARY_GAIN`` (:func:`secondary_decision`); the pair is then the extended model.
5. Naming order of a supported pair (a relabelling after the decision): the member with the
   larger single-fit validate score first, a tie within ``ORDER_TIE`` keeping the BIC order
   (:func:`validate_order`, session 5c; docs/diagnosis.md).
"""
from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

from flexland.errors import UserInputError
from flexland.results import check_output_dir, write_json
from flexland.study.executors import process_pool
from flexland.validation import fit
from flexland.validation.artefacts import fit_sensor_lowpass
from flexland.validation.campaign import load_campaign
from flexland.validation.causes import applicable_causes, cause_for, cause_from_key, not_applicable
from flexland.validation.report import write_report
from flexland.validation.signatures import signature_features  # noqa: F401 (public here too)
from flexland.validation import band, compete, pair_route

# Decision thresholds, frozen from the null study (docs/diagnosis.md, THRESHOLDS_FROM)
MIN_DELTA_BIC = 10.0  # dBIC of the best cause over the baseline
MIN_GAIN = 0.2  # relative error reduction required to name a cause
ARTEFACT_MARGIN = 0.1  # a cause must beat the sensor-artefact hypothesis by this score
THRESHOLDS_FROM = ("null study benchmarks/results/diagnose_null_calibration.json (30 independent-truth "
                   "null campaigns, seeds 100-129): 0/30 named at these values; docs/diagnosis.md")
N_COMBO_PARTNERS = 2  # two-cause fits of the top cause with the next candidates
COMBO_MAX_NFEV = 10  # pair fits start at the single-cause optima
SEPARABLE_DELTA_BIC = 10.0  # causes closer than this in dBIC are not separated by the runs
ORDER_TIE = 0.01  # pair_order "validate": scores closer than this keep the BIC order
MIN_SECONDARY_GAIN = 0.10  # a secondary's pair must raise the top cause's validate gain by this
SECONDARY_GAIN_FROM = ("secondary calibration benchmarks/results/diagnose/secondary_calibration.json "
                       "(python -m benchmarks.bench_diagnose secondary-calibration): over the 60 "
                       "single-cause campaigns of the session-4/5 studies 2/60 spurious secondaries reach "
                       "it (largest 0.114); all 14 correct secondaries of the two-effect campaigns pass "
                       "(smallest 0.133); docs/diagnosis.md, rule change for session 5b")


def _progress(msg: str, quiet: bool) -> None:
    if not quiet:
        sys.stderr.write(f"diagnose: {msg}\n")
        sys.stderr.flush()


_cause_of = cause_from_key


_WORKER_EVALUATOR: dict = {}  # per worker process: the last campaign's Evaluator


def _worker_evaluator(campaign, settings) -> fit.Evaluator:
    """The Evaluator of this campaign in this worker process, built once per campaign (its
    nominal runs and prepared data) rather than once per fit task; evaluation is
    deterministic, so reuse changes no result."""
    key = (str(campaign.directory), repr(settings), tuple(r.name for r in campaign.runs))
    if key not in _WORKER_EVALUATOR:
        _WORKER_EVALUATOR.clear()
        _WORKER_EVALUATOR[key] = fit.Evaluator(campaign, settings)
    return _WORKER_EVALUATOR[key]


def _fit_task(campaign, settings, key, system: str, features: dict, starts=None,
              max_nfev=None) -> dict:
    """Worker entry point: fit one cause form or combination (runs in a separate process;
    ``system`` is the system's registry name, which pickles where a SystemSpec does not)."""
    ev = _worker_evaluator(campaign, settings)
    n0, t0 = ev.n_sims, ev.sim_time_s
    out = fit.fit_cause(ev, _cause_of(key, system), features, starts=starts, max_nfev=max_nfev)
    out["key"] = key
    out["n_sims"] = ev.n_sims - n0
    out["sim_time_s"] = ev.sim_time_s - t0
    for k in ("calibrate", "validate"):  # traces are large; the parent re-evaluates
        if k in out:
            out[k].traces = {}
    return out


def _evidence(cause, entry: dict, features: dict) -> str:
    parts = [f"calibrate error {entry['calibrate_error']:.4f}, validate error "
             f"{entry['validate_error']:.4f}" if entry["validate_error"] is not None else
             f"calibrate error {entry['calibrate_error']:.4f}",
             f"dBIC {entry['delta_bic']:+.1f} vs baseline"]
    sig = cause.explain(features) if cause.explain else ""
    if sig:
        parts.append(sig)
    if entry.get("at_bound"):
        parts.append("fit at bound: " + ", ".join(entry["at_bound"]))
    return "; ".join(parts)


def diagnose(campaign_dir, out_dir=None, workers: int = 2, causes=None, quiet: bool = False,
             report: bool = True, iso: bool = False, partners: str = "all",
             pair_order: str = "element", route: bool = True, band_rule: bool = True) -> dict:
    """Diagnose a campaign; write ``diagnosis.json`` (and ``report.md`` + figures) to
    ``out_dir`` when given. ``causes``: restrict to these cause ids; ``iso``: ISO/TS 18571
    ratings of the held-out runs in the report (costly: ~2 s per channel and run).
    ``partners``: the two-cause fits pair the top cause with every other same-model
    candidate (``"all"``, the session-5 rule: finds a secondary that the main effect masks
    in the single fits) or with the next N_COMBO_PARTNERS candidates of positive dBIC
    (``"top"``, the session-4 rule). The best pair names a secondary when it beats the top
    cause alone by ``MIN_DELTA_BIC`` and raises its validate gain by ``MIN_SECONDARY_GAIN``
    (session 5b). A supported pair of two causes of one model element (two terms of the
    buffer's force law) is named in the order of each part's own effect in the pair fit, any
    other pair with the member of the larger single-fit validate score first
    (``pair_order="element"``, the session-7 default); ``"validate"`` (session 5c: always the
    validate score; a tie within ORDER_TIE keeps the BIC order), in the BIC order (``"bic"``, session 5b) or in the order of each part's own
    effect (:func:`compete.order_pair`, ``"effect"``, the session-5 rule, failed on its study):
    :func:`order_supported_pair`. ``band_rule``: a cause whose fitted mode lies above the
    analysis low-pass is not named, as top cause, secondary or route cause
    (:mod:`flexland.validation.band`, session 8; False = the session-7 rule)."""
    t_start = time.perf_counter()
    if partners not in ("top", "all"):
        raise UserInputError(f"partners {partners!r}: expected 'top' or 'all'")
    if pair_order not in ("element", "validate", "effect", "bic"):
        raise UserInputError(f"pair_order {pair_order!r}: expected 'element', 'validate', 'effect' or 'bic'")
    camp = load_campaign(campaign_dir)
    if out_dir is not None:
        check_output_dir(out_dir)  # before the fits, not after them
    settings = fit.settings_for(camp)
    ev = fit.Evaluator(camp, settings)
    spec = camp.spec()
    system = spec.name
    cands = applicable_causes(spec, causes)
    has_val = bool(camp.by_role("validate"))
    keys = [((c.id, i),) for c in cands for i in range(len(c.all_forms()))]
    _progress(f"{len(camp.runs)} runs ({len(camp.by_role('calibrate'))} calibrate), "
              f"{len(cands)} causes ({len(keys)} model forms), low-pass {settings.lowpass_hz:g} Hz", quiet)
    base = ev.evaluate(None, None, "calibrate", keep_traces=True)
    base_val = ev.evaluate(None, None, "validate", gains=base.gains, keep_traces=True) if has_val else None
    feats = signature_features(ev, base, spec)
    _progress(f"baseline calibrate error {base.error:.4f}"
              + (f", validate {base_val.error:.4f}" if base_val else "") + f"; signatures {feats}", quiet)

    pool = None
    if workers and workers > 1 and len(keys) > 1:
        # forkserver/spawn, workers exit with this process (a case script calling this with
        # workers > 1 needs the usual ``if __name__ == "__main__":`` guard)
        pool = process_pool(min(workers, len(keys)))

    def run_fits(jobs, meanwhile=None, max_nfev=None):  # jobs: list of (key, starts)
        out = []
        if pool is not None:
            # most parameters first: the longest fits start first on the cores
            order = sorted(jobs, key=lambda j: -len(_cause_of(j[0], spec).params))
            futs = [pool.submit(_fit_task, camp, settings, k, system, feats, st, max_nfev)
                    for k, st in order]
            if meanwhile:
                meanwhile()
            for fut in futs:
                out.append(fut.result())
                _log_fit(out[-1], quiet)
        else:
            for k, st in jobs:
                r = fit.fit_cause(ev, _cause_of(k, spec), feats, starts=st, max_nfev=max_nfev)
                r["key"] = k
                out.append(r)
                _log_fit(r, quiet)
            if meanwhile:
                meanwhile()
        return out

    artefact_out: list = []  # the sensor-artefact fit needs no simulation: meanwhile, here
    try:
        results = run_fits([(k, None) for k in keys],
                           meanwhile=lambda: artefact_out.append(fit_sensor_lowpass(ev)))
        artefact = artefact_out[0] if artefact_out else None

        n = len(base.residuals)
        best_res = min(results, key=lambda r: r["rss"]) if results else None
        segs = _segments(ev, best_res["calibrate"] if best_res else base)
        tau = fit.integrated_autocorr(segs)
        n_eff = n / tau
        series = any(not r.is_peaks for r in camp.runs)
        sigma2 = None if series else 1.0
        bic0, aic0 = fit.information_criteria(float(np.sum(base.residuals ** 2)), n, 0, n_eff, sigma2)
        ic = (n, n_eff, sigma2, bic0, aic0, base, base_val)
        fits = [_entry(r, ic) for r in results]
        ranking = compete.choose_forms(fits)
        case0 = ev.base_case(camp.by_role("calibrate")[0]) if band_rule else None
        if band_rule:
            band.mark(ranking, spec, case0, settings.lowpass_hz)
        for e in ranking:
            e["evidence"] = _evidence(cause_for(e["cause"], spec), e, feats)
            e["eligible"] = bool(e["delta_bic"] > MIN_DELTA_BIC and e["score"] >= MIN_GAIN
                                 and not e.get("above_band"))
        # causes that pass both tests first, then by calibrate evidence (BIC penalises parameters)
        ranking.sort(key=lambda e: (not e["eligible"], -e["delta_bic"]))
        top = ranking[0] if ranking else None
        pairs = None
        # pairs only of causes on the same model: a pair across a model switch (e.g. to the
        # flexible model) would fit the other cause's parameters on the switched model, at
        # tens of times the cost of a rigid fit (causes.combined supports it when asked)
        same = ([e for e in ranking[1:] if _cause_of(e["key"], spec).model
                 == _cause_of(top["key"], spec).model] if top else [])
        if top and top["delta_bic"] > MIN_DELTA_BIC and same:
            chosen = (same if partners == "all" else
                      [e for e in same if e["delta_bic"] > 0][:N_COMBO_PARTNERS] or same[:1])
            jobs = [(top["key"] + p["key"], [top["unit_params"] + p["unit_params"]]) for p in chosen]
            _progress(f"two-cause fits: {', '.join(top['cause'] + '+' + p['cause'] for p in chosen)}", quiet)
            pairs = [_entry(r, ic) for r in run_fits(jobs, max_nfev=COMBO_MAX_NFEV)]
            if band_rule:
                band.mark(pairs, spec, case0, settings.lowpass_hz)
        alt = pair_route.route_cause(ranking, MIN_DELTA_BIC) if route and pairs is not None else None
        alt_pairs = None
        if alt is not None:  # session 6: the best single cause by dBIC, ineligible, gets its pairs too
            others = [e for e in ranking if e is not alt and _cause_of(e["key"], spec).model
                      == _cause_of(alt["key"], spec).model]
            jobs = [(alt["key"] + p["key"], [alt["unit_params"] + p["unit_params"]]) for p in others]
            _progress(f"pair route: {', '.join(alt['cause'] + '+' + p['cause'] for p in others)}", quiet)
            alt_pairs = [_entry(r, ic) for r in run_fits(jobs, max_nfev=COMBO_MAX_NFEV)] if jobs else []
            if band_rule:
                band.mark(alt_pairs, spec, case0, settings.lowpass_hz)
    finally:
        if pool is not None:
            pool.shutdown()
    secondary_gate, ext_model = secondary_decision(ranking, band.in_band(pairs))
    route_rec = None
    if alt is not None:
        new, route_rec, gate_b = pair_route.decide(
            ranking, ext_model, alt, band.in_band(alt_pairs), min_delta_bic=MIN_DELTA_BIC, min_gain=MIN_GAIN,
            min_secondary_gain=MIN_SECONDARY_GAIN)
        _progress(f"pair route: {route_rec['why']}", quiet)
        if new is not None:
            ranking, top, secondary_gate = new, new[0], gate_b
            ext_model = next(p for p in alt_pairs if p["cause"] == top["cause"] + "+" + ranking[1]["cause"])
        pairs = pairs + alt_pairs
    if top:
        top["extended_score"] = ext_model["score"]
        top["eligible"] = extended_eligible(top, ext_model)
    named = bool(top and top["eligible"])
    art = _score_artefact(artefact, n, n_eff, sigma2, bic0, aic0, base, base_val)
    if named and art and (art["delta_bic"] >= ext_model["delta_bic"]
                          or art["score"] >= ext_model["score"] - ARTEFACT_MARGIN):
        named = False
        top["vetoed_by"] = "sensor_lowpass"
    ext = ext_model if named else None
    order = None
    routed = bool(route_rec and route_rec["taken"])  # a routed pair keeps the BIC order
    if pair_order != "bic" and named and not routed and len(ranking) > 1 and ranking[1].get("secondary"):
        order = order_supported_pair(pair_order, ranking, ext_model, ev, spec)
        _progress(f"pair order ({order['rule']}): {order['order']}", quiet)
    first = ranking[0] if named else None
    sep = compete.separability(ev, ranking, spec, _cause_of, SEPARABLE_DELTA_BIC) if named else None
    doc = {
        "cause": first["cause"] if named else None,
        "form": first.get("form") if named else None,
        "order": order,
        "secondary": (ranking[1]["cause"] if named and ranking[1].get("secondary") else None)
        if len(ranking) > 1 else None,
        "ranking": ranking,
        "pairs": pairs or [],
        "separability": sep,
        "baseline": {"calibrate_error": base.error,
                     "validate_error": base_val.error if base_val else None,
                     "validate_excess_error": base_val.excess_error if base_val else None},
        "extended": {"calibrate_error": ext["calibrate_error"] if ext else base.error,
                     "validate_error": (ext["validate_error"] if ext else
                                        (base_val.error if base_val else None)),
                     "validate_excess_error": (ext["validate_excess_error"] if ext else
                                               (base_val.excess_error if base_val else None))},
        "extended_model": ext["cause"] if ext else None,
        "gain": float(ext["score"]) if named else 0.0,
        "gain_raw": float(ext["score_raw"]) if named else 0.0,
        "gain_definition": "relative reduction of the validate error beyond the measurement noise "
                           "(per channel sqrt(max(MSE - sigma_f^2, 0)), sigma_f the filtered noise "
                           "estimated from the pre-touchdown samples); gain_raw: of the plain NRMSE",
        "decision": {"min_delta_bic": MIN_DELTA_BIC, "min_gain": MIN_GAIN,
                     "artefact_margin": ARTEFACT_MARGIN, "thresholds_from": THRESHOLDS_FROM,
                     "min_secondary_gain": MIN_SECONDARY_GAIN, "secondary_gain_from": SECONDARY_GAIN_FROM,
                     "secondary_gate": secondary_gate, "pair_order": pair_order,
                     "pair_route": route_rec, "route": route, "band_rule": band_rule,
                     "analysis_lowpass_hz": settings.lowpass_hz,
                     "n_residuals": n, "autocorrelation_samples": tau, "n_effective": n_eff,
                     "criterion": ("eligible (dBIC and score) first, then dBIC; score = reduction of the "
                                   + ("validate" if has_val else "calibrate") + " error"),
                     "reason": _reason(ranking[0] if order and order["swapped"] else top, named, art)
                     + _order_note(order) + pair_route.note(route_rec if named else None)
                     + _gate_note(secondary_gate, named) + band.note(ranking, settings.lowpass_hz)},
        "nuisance": {"offsets_s": {**base.offsets_s, **(base_val.offsets_s if base_val else {})},
                     "gains": base.gains, "noise": ev.noise_estimates(),
                     "note": "touchdown instant in data time per run, gauge gain per channel "
                             "(baseline fit) and per-channel noise estimated from the pre-touchdown "
                             "samples; sensor artefacts, not causes"},
        "artefacts": [art] if art else [],
        "signatures": feats,
        "not_applicable": not_applicable(spec),
        "settings": {"lowpass_hz": settings.lowpass_hz, "window_s": settings.window_s,
                     "max_offset_s": settings.max_offset_s, "workers": workers},
        "campaign": str(campaign_dir),
    }
    doc["wall_time_s"] = time.perf_counter() - t_start
    _progress(f"cause: {doc['cause'] or 'null'} ({doc['decision']['reason']}); "
              f"{doc['wall_time_s']:.1f} s", quiet)
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        if report:
            doc["metrics"] = write_report(out, camp, ev, doc, base, base_val, iso=iso)
        write_json(out / "diagnosis.json", doc)
    return doc


def extended_eligible(top: dict, ext_model: dict) -> bool:
    """May the top cause be named on its extended model: dBIC > MIN_DELTA_BIC, the extended
    model's validate score >= MIN_GAIN, and (band rule) no fitted mode above the analysis band
    (before session 8's fix this recheck left the band out: one null of its study was named)."""
    return bool(top["delta_bic"] > MIN_DELTA_BIC and ext_model["score"] >= MIN_GAIN
                and not top.get("above_band") and not ext_model.get("above_band"))


def secondary_decision(ranking: list, pairs) -> tuple:
    """(secondary gate record or None, extended model) from the ranked single fits and the
    pair fits of the top cause: the best pair by BIC names its partner secondary (rank 2) only
    when it beats the top cause alone by MIN_DELTA_BIC and raises its validate gain by
    MIN_SECONDARY_GAIN; the extended model is then that pair, else the top cause alone."""
    top = ranking[0] if ranking else None
    gate = compete.rank_secondary(ranking, pairs, MIN_DELTA_BIC, MIN_SECONDARY_GAIN) if top and pairs else None
    ext = top
    if top and len(ranking) > 1 and ranking[1].get("secondary"):
        ext = next(p for p in pairs if p["cause"] == top["cause"] + "+" + ranking[1]["cause"])
    return gate, ext


def order_supported_pair(rule: str, ranking: list, ext_model: dict, ev, spec) -> dict:
    """Relabel a supported pair (ranks 1-2, BIC order) after the naming decision (the extended
    model and its gain are unchanged). ``rule``: ``"validate"`` (single-fit validate scores,
    session 5c), ``"effect"`` (each part's own effect in the pair fit, session 5) or
    ``"element"`` (session 7: the effect order when both causes change the same model element
    (``CauseModel.element``, e.g. two terms of the buffer's force law), else the validate
    order). Both orders are computed and recorded (``alternatives``), so that each rule's
    outcome can be read from one diagnosis."""
    a, b = ranking[0], ranking[1]
    by_bic = [a["cause"], b["cause"]]
    by_score = _score_order(a, b)
    by_effect = compete.order_pair(by_bic, compete.pair_part_effects(
        ev, a["key"] + b["key"], ext_model["params"], _cause_of, spec))
    element = compete.shared_element(spec, *by_bic)
    chosen = {"validate": by_score, "effect": by_effect,
              "element": by_effect if element else by_score}[rule]
    order = dict(chosen, rule=rule, shared_element=element,
                 alternatives={k: {"order": o["order"], "swapped": o["swapped"],
                                   **({"effects": o["effects"]} if "effects" in o else {"scores": o["scores"]})}
                               for k, o in (("validate", by_score), ("effect", by_effect))})
    compete.apply_order(ranking, order)
    ranking[0]["extended_score"] = ext_model["score"]
    return order


def _score_order(a: dict, b: dict) -> dict:
    """The validate-score order of ranks 1-2 (:func:`compete.order_by_score`, tie ORDER_TIE)."""
    return compete.order_by_score([a["cause"], b["cause"]], {a["cause"]: a["score"], b["cause"]: b["score"]},
                                  ORDER_TIE)


def validate_order(ranking: list, ext_model: dict) -> dict:
    """Relabel a supported pair (ranks 1-2, BIC order) by the members' single-fit validate
    scores (:func:`compete.order_by_score`, tie ORDER_TIE); the naming decision, the extended
    model and its gain are made before and unchanged."""
    order = _score_order(ranking[0], ranking[1])
    compete.apply_order(ranking, order)
    ranking[0]["extended_score"] = ext_model["score"]
    return order


def _log_fit(r: dict, quiet: bool) -> None:
    form = f" [{r['form']}]" if r.get("form") else ""
    _progress(f"fitted {r['cause']}{form} in {r['wall_time_s']:.1f} s "
              f"({r['n_evaluations']} evaluations)", quiet)


def _entry(r: dict, ic) -> dict:
    """A fit result scored: errors, validate score, dBIC/dAIC against the baseline."""
    n, n_eff, sigma2, bic0, aic0, base, base_val = ic
    bic, aic = fit.information_criteria(r["rss"], n, r["n_params"], n_eff, sigma2)
    cal_err = r["calibrate"].error
    val_err = r["validate"].error if "validate" in r else None
    gain, gain_raw = _gains(r["calibrate"], r.get("validate"), base, base_val)
    return {"cause": r["cause"], "form": r.get("form", ""), "key": r["key"], "params": r["params"],
            "unit_params": r["unit_params"], "n_params": r["n_params"], "score": float(gain),
            "score_raw": float(gain_raw), "calibrate_error": cal_err, "validate_error": val_err,
            "validate_excess_error": r["validate"].excess_error if "validate" in r else None,
            "delta_bic": float(bic0 - bic), "delta_aic": float(aic0 - aic),
            "bic": float(bic), "aic": float(aic), "at_bound": r["at_bound"],
            "offsets_s": r["calibrate"].offsets_s, "gains": r["calibrate"].gains,
            "n_evaluations": r["n_evaluations"], "wall_time_s": r["wall_time_s"]}


def _gains(cal, val, base, base_val) -> tuple[float, float]:
    """(score, raw score): relative reduction of the validate error (calibrate error without
    validate runs) beyond the noise, and of the plain error. Noise-limited data cap the raw
    reduction at 1 - noise/error; the model error beyond noise has no such cap."""
    new, old = (val, base_val) if val is not None and base_val is not None else (cal, base)
    raw = 1.0 - new.error / old.error if old.error > 0 else 0.0
    exc = 1.0 - new.excess_error / old.excess_error if old.excess_error > 0 else 0.0
    return exc, raw


def _score_artefact(a, n, n_eff, sigma2, bic0, aic0, base, base_val) -> dict | None:
    if not a:
        return None
    bic, aic = fit.information_criteria(a["rss"], n, a["n_params"], n_eff, sigma2)
    use_val = base_val is not None and "validate_error" in a
    new, old = ((a["validate_error"], base_val.error) if use_val else (a["calibrate_error"], base.error))
    new_x, old_x = ((a["validate_excess_error"], base_val.excess_error) if use_val
                    else (a["calibrate_excess_error"], base.excess_error))
    return dict(a, delta_bic=float(bic0 - bic), delta_aic=float(aic0 - aic),
                score=float(1.0 - new_x / old_x) if old_x > 0 else 0.0,
                score_raw=float(1.0 - new / old) if old > 0 else 0.0)


def _gate_note(gate, named: bool) -> str:
    if not (named and gate) or gate["failed_on"] != "validate_gain":
        return ""
    return (f"; no secondary: the pair with {gate['partner']} (dBIC {gate['delta_bic_over_top']:+.0f} over the top "
            f"cause alone) raises the validate gain by {gate['score_over_top']:+.3f} < {MIN_SECONDARY_GAIN:g}")


def _order_note(order) -> str:
    if not order:
        return ""
    if order["from"] == "validate":
        (a, sa), (b, sb) = order["scores"].items()
        return (f"; order by single-fit validate score: {order['order'][0]} first ({a} {sa:.3f}, {b} {sb:.3f}; "
                + ("swapped from the BIC order" if order["swapped"] else "as the BIC order") + ")")
    (a, ea), (b, eb) = order["effects"].items()
    same = (f"both change the {order['shared_element']}: " if order.get("shared_element") else "")
    return (f"; order from the pair fit: {same}{order['order'][0]} first by its own effect ({a} {ea:.1f}, "
            f"{b} {eb:.1f} noise sigmas; " + ("swapped from the BIC order" if order["swapped"]
                                             else "as the BIC order") + ")")


def _reason(top, named: bool, art=None) -> str:
    if top is None:
        return "no applicable cause"
    if top.get("vetoed_by"):
        cut = ", ".join(f"{k.split('.')[0]} {v:.0f} Hz" for k, v in art["params"].items())
        return (f"best cause {top['cause']} ({100 * top.get('extended_score', top['score']):.0f} %) is matched by an unstated "
                f"sensor low-pass ({cut}: {100 * art['score']:.0f} %): a sensor artefact, not a cause")
    if named:
        return (f"{top['cause']} ({top.get('form') or 'single form'}) reduces the validate error beyond noise "
                f"by {100 * top.get('extended_score', top['score']):.0f} % with dBIC {top['delta_bic']:.0f}")
    if top["delta_bic"] <= MIN_DELTA_BIC:
        return f"best cause {top['cause']}: dBIC {top['delta_bic']:.1f} <= {MIN_DELTA_BIC:g} (noise explains it)"
    if top.get("above_band"):
        return f"best cause {top['cause']}: its fitted mode lies above the analysis band (below)"
    return (f"best cause {top['cause']}: error reduction {100 * top.get('extended_score', top['score']):.0f} % < "
            f"{100 * MIN_GAIN:.0f} %")


def _segments(ev: fit.Evaluator, e: fit.Evaluation) -> list:
    segs, i = [], 0
    for run in ev.campaign.by_role("calibrate"):
        if run.is_peaks:
            i += len(run.peaks)
            continue
        rd = ev.prepared[run.name]
        for c in rd.y:
            m = len(rd.y[c])
            segs.append(e.residuals[i:i + m])
            i += m
    return segs


def default_workers() -> int:
    return min(2, os.cpu_count() or 1)
