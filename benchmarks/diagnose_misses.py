"""Exploratory, not the committed study: why three two-effect campaigns of the session-5 study
were missed (docs/diagnosis.md, session 5b). Each campaign is rebuilt exactly as the study
built it, diagnosed again (the fits are the study's), and probed with evaluations at the
truth-equivalent fit-model parameters and with fits from other start points:

* s315 (structure 13.2 sigma main + seal): the leg-mode fit reached dBIC 7 only;
* s303 (orifice 9.8 sigma main + gas): the orifice fit worsens the validate error (score -0.47);
* s306 (gas 16.9 sigma main + orifice 9.3 sigma): the gas cause paired with ground compliance;
* s407 of the session-5b study (orifice 11.2 sigma + gas): the s303 pattern again.

``python -m benchmarks.diagnose_misses [s303 s306 s315]`` writes
``benchmarks/results/diagnose/misses_session5a.json``.
"""
from __future__ import annotations

import json
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.bench_diagnose import N_RUNS, RECORD_S, RESULTS, make_scenario
from flexland.validation import fit
from flexland.validation.campaign import load_campaign
from flexland.validation.causes import cause_from_key
from flexland.validation.diagnose import diagnose, signature_features
from tests.support.diagnosis_scenarios import build

SPECS = {"s303": ("two", None, 303, 803), "s306": ("two", None, 306, 806), "s315": ("two", None, 315, 815),
         "s407": ("two", None, 407, 907)}  # s407: the session-5b study's miss of the s303 kind


def _key(doc, cause):
    return next(tuple(e["key"]) for e in doc["ranking"] if e["cause"] == cause)


def _score(ev_val, base_val):
    return 1.0 - ev_val.excess_error / base_val.excess_error


def _probe(ev, doc, base, base_val, system, key, values, label):
    """Calibrate/validate figures of ``key`` (a cause or pair key) at ``values``."""
    key = tuple(tuple(k) for k in key)
    cause = cause_from_key(key, system)
    cal = ev.evaluate(cause, values, "calibrate")
    val = ev.evaluate(cause, values, "validate", gains=cal.gains)
    d = doc["decision"]
    bic0 = doc["ranking"][0]["bic"] + doc["ranking"][0]["delta_bic"]
    bic, _ = fit.information_criteria(float(np.sum(cal.residuals ** 2)), d["n_residuals"], len(cause.params),
                                      d["n_effective"], None)
    return {"label": label, "cause": cause.id, "params": values, "delta_bic": float(bic0 - bic),
            "calibrate_error": cal.error, "validate_error": val.error, "score": float(_score(val, base_val)),
            "calibrate_nrmse": per_channel(ev, cal, "calibrate"), "validate_nrmse": per_channel(ev, val, "validate")}


def per_channel(ev, e, role) -> dict:
    """{run: {channel: NRMSE}} of an evaluation (its residual vector split as fit.run_errors does)."""
    out, i = {}, 0
    for run in ev.campaign.by_role(role):
        if run.is_peaks:
            continue
        rd = ev.prepared[run.name]
        out[run.name] = {}
        for c in rd.y:
            m = len(rd.y[c])
            out[run.name][c] = float(np.sqrt(np.mean(e.residuals[i:i + m] ** 2)))
            i += m
    return out


def _refit(ev, feats, system, key, starts, max_nfev, label, doc, base_val):
    key = tuple(tuple(k) for k in key)
    cause = cause_from_key(key, system)
    r = fit.fit_cause(ev, cause, feats, starts=starts, max_nfev=max_nfev)
    d = doc["decision"]
    bic0 = doc["ranking"][0]["bic"] + doc["ranking"][0]["delta_bic"]
    bic, _ = fit.information_criteria(r["rss"], d["n_residuals"], r["n_params"], d["n_effective"], None)
    return {"label": label, "cause": cause.id, "params": r["params"], "unit_params": r["unit_params"],
            "at_bound": r["at_bound"], "delta_bic": float(bic0 - bic), "n_evaluations": r["n_evaluations"],
            "calibrate_error": r["calibrate"].error, "validate_error": r["validate"].error,
            "score": float(_score(r["validate"], base_val)), "wall_s": r["wall_time_s"]}


def _summary(doc) -> dict:
    return {"named": doc["cause"], "secondary": doc["secondary"], "reason": doc["decision"]["reason"],
            "n_residuals": doc["decision"]["n_residuals"], "n_effective": doc["decision"]["n_effective"],
            "signatures": doc["signatures"],
            "ranking": [{k: e.get(k) for k in ("cause", "form", "delta_bic", "score", "params", "unit_params",
                                                "at_bound", "calibrate_error", "validate_error", "n_evaluations")}
                        for e in doc["ranking"]],
            "pairs": [{k: p.get(k) for k in ("cause", "delta_bic", "delta_bic_over_top", "score", "params",
                                             "calibrate_error", "validate_error")} for p in doc["pairs"]]}


def probe_campaign(name: str, spec, tmp) -> dict:
    scn, seed, sizing = make_scenario(spec)
    d = build(scn, Path(tmp) / scn.name, seed, N_RUNS, RECORD_S)
    doc = diagnose(d, None, workers=1, report=False, quiet=True)
    camp = load_campaign(d)
    settings = fit.settings_for(camp)
    ev = fit.Evaluator(camp, settings)
    system = camp.spec().name
    base = ev.evaluate(None, None, "calibrate")
    base_val = ev.evaluate(None, None, "validate", gains=base.gains)
    feats = signature_features(ev, base, camp.spec())
    case0 = ev.base_case(camp.by_role("calibrate")[0])
    out = {"scenario": scn.name, "campaign_seed": seed, "truth": scn.truth, "sizing": sizing,
           "runs": {r.name: {"role": r.role, "condition": r.condition} for r in camp.runs},
           "diagnosis": _summary(doc), "probes": [],
           "baseline_nrmse": {"calibrate": per_channel(ev, base, "calibrate"),
                              "validate": per_channel(ev, base_val, "validate")}}
    by = {e["cause"]: e for e in doc["ranking"]}
    t = scn.truth
    if name == "s315":  # the hidden leg mode in fit-model parameters
        M = case0.carriage.mass_kg
        m = t["leg_mass_kg"]
        m_red = (M - m) * m / M
        k = m_red * (2 * math.pi * t["leg_frequency_hz"]) ** 2
        sk = _key(doc, "structural_flexibility")
        tv = {"structure.compliance_m_n": 1.0 / k, "structure.damping_ratio": t["leg_damping_ratio"],
              "structure.modal_mass_kg": m}
        out["truth_equivalent"] = dict(tv, note="modal mass = truth leg mass; compliance = 1/(m_red (2 pi f)^2), "
                                                 "m_red = (M - m) m / M, M the case's carriage mass")
        out["probes"].append(_probe(ev, doc, base, base_val, system, sk, tv, "structure at the truth-equivalent mode"))
        cs = cause_from_key((tuple(sk[0]),), system)
        u = [[p.unit_of(min(max(tv[p.name], p.lo), p.hi)) for p in cs.params]]
        out["starts_of_the_study_fit"] = cs.starts(feats, case0, n_grid=2)
        out["probes"].append(_refit(ev, feats, system, sk, u, 20, "structure refit from the truth-equivalent start",
                                    doc, base_val))
        seal = by["seal_friction"]
        pk = (tuple(sk[0]), tuple(_key(doc, "seal_friction")[0]))
        pv = dict(tv, **seal["params"])
        out["probes"].append(_probe(ev, doc, base, base_val, system, pk, pv,
                                    "structure (truth-equivalent) + seal (its single fit)"))
        # the pair fit diagnose runs starts at the two single optima: does that start simulate?
        st = by["structural_flexibility"]
        cp = cause_from_key(pk, system)
        start = dict(st["params"], **seal["params"])
        out["pair_start_at_single_optima"] = {
            "values": start, "failed": bool(ev.evaluate(cp, start, "calibrate").failed),
            "failed_by_modal_mass_kg": {str(m): bool(ev.evaluate(cp, dict(start, **{"structure.modal_mass_kg": m}),
                                                                 "calibrate").failed) for m in (15.0, 30.0)},
            "failed_by_seal_n": {str(f): bool(ev.evaluate(cp, dict(start, **{"buffer.seal_friction_n": f}),
                                                          "calibrate").failed) for f in (1000.0, 2000.0)}}
        u = [[p.unit_of(min(max(pv[p.name], p.lo), p.hi)) for p in cp.params]]
        out["probes"].append(_refit(ev, feats, system, pk, u, 20,
                                    "structure + seal refit from (truth-equivalent mode, seal single fit)", doc, base_val))
        gp = next(p for p in doc["pairs"] if p["cause"] == "seal_friction+ground_compliance")
        out["pair_seal_ground"] = {"delta_bic": gp["delta_bic"], "score": gp["score"], "params": gp["params"]}
    if name in ("s303", "s407"):
        ok = _key(doc, "orifice_damping")
        s_true = 1.0 / (0.5 * (t["cd_scale_compression"] + t["cd_scale_extension"])) ** 2
        out["truth_equivalent"] = {"orifice_force_scale": s_true, "buffer.polytropic_exponent": t["gas_exponent"],
                                   "note": "force scale = 1 / mean(Cd scale)^2 (F ~ 1/(Cd A)^2)"}
        out["probes"].append(_probe(ev, doc, base, base_val, system, ok, {"orifice_force_scale": s_true},
                                    "orifice alone at the truth-equivalent scale"))
        gk = _key(doc, "gas_polytropic_exponent")
        pk = (tuple(ok[0]), tuple(gk[0]))
        pv = {"orifice_force_scale": s_true, "buffer.polytropic_exponent": t["gas_exponent"]}
        if len(cause_from_key((tuple(gk[0]),), system).params) == 1:
            out["probes"].append(_probe(ev, doc, base, base_val, system, pk, pv, "orifice + gas at the truth values"))
            cp = cause_from_key(pk, system)
            u = [[p.unit_of(min(max(pv[p.name], p.lo), p.hi)) for p in cp.params]]
            out["probes"].append(_refit(ev, feats, system, pk, u, 20, "orifice + gas refit from the truth values",
                                        doc, base_val))
            o = by["orifice_damping"]
            u2 = [[o["unit_params"][0], cp.params[1].unit_of(case0.buffer.polytropic_exponent)]]
            out["probes"].append(_refit(ev, feats, system, pk, u2, 10,
                                        "orifice + gas from the orifice single optimum, gas nominal "
                                        "(the pair fit diagnose would run with the orifice on top)", doc, base_val))
    if name == "s306":
        gk, okey = _key(doc, "gas_polytropic_exponent"), _key(doc, "orifice_damping")
        g, o = by["gas_polytropic_exponent"], by["orifice_damping"]
        pk = (tuple(gk[0]), tuple(okey[0]))
        cp = cause_from_key(pk, system)
        s_true = 1.0 / (0.5 * (t["cd_scale_compression"] + t["cd_scale_extension"])) ** 2
        out["truth_equivalent"] = {"orifice_force_scale": s_true,
                                   "gas": "thermal truth (tau %.3f s): no exact fit-model value" % t["gas_tau_s"]}
        pv = dict(g["params"], orifice_force_scale=s_true)
        out["probes"].append(_probe(ev, doc, base, base_val, system, pk, pv,
                                    "gas (single optimum) + orifice at the truth-equivalent scale"))
        u = [[p.unit_of(min(max(pv[p.name], p.lo), p.hi)) for p in cp.params]]
        out["probes"].append(_refit(ev, feats, system, pk, u, 20, "gas + orifice refit from there (20 nfev)",
                                    doc, base_val))
        u0 = [list(g["unit_params"]) + list(o["unit_params"])]
        out["probes"].append(_refit(ev, feats, system, pk, u0, 40, "gas + orifice from the single optima, 40 nfev "
                                    "(diagnose: 10)", doc, base_val))
        # the other gas form in the pair
        gforms = [f for f in g.get("forms", [])]
        out["gas_forms"] = gforms
    return out


def main(names) -> dict:
    path = RESULTS / "diagnose" / "misses_session5a.json"
    prev = json.loads(path.read_text())["campaigns"] if path.exists() else {}
    with tempfile.TemporaryDirectory() as tmp:
        for n in names:
            t0 = time.perf_counter()
            prev[n] = probe_campaign(n, SPECS[n], tmp)
            prev[n]["wall_s"] = time.perf_counter() - t0
            print(f"{n}: done in {prev[n]['wall_s']:.0f} s", file=sys.stderr, flush=True)
            path.write_text(json.dumps({"command": "python -m benchmarks.diagnose_misses " + " ".join(sorted(prev)),
                                        "what": __doc__.split("\n\n")[0], "campaigns": prev}, indent=2, default=str))
    return prev


if __name__ == "__main__":
    main(sys.argv[1:] or list(SPECS))
