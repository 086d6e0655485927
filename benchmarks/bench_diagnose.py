"""The diagnosis study on campaigns from the independent drop-rig truth model
(tests/support/diagnosis_scenarios.py: another formulation and integrator, model-form
variants, a random sensor chain), never from the fit model.

* ``python -m benchmarks.bench_diagnose null-calibration`` runs the null study the frozen
  decision thresholds of :mod:`flexland.validation.diagnose` were derived from (seeds
  100-129) and writes ``benchmarks/results/diagnose_null_calibration.json``.
* ``python -m benchmarks --only diagnose --out DIR`` runs the committed study (fresh seeds):
  single-cause campaigns over all causes, forms and magnitudes, two-effect campaigns, null
  campaigns (nominal physics; gauge gain errors, unstated filters, wide trigger offsets);
  writes confusion matrix, null false-positive rate, gain distribution, secondary rank,
  wall time per campaign to ``DIR/diagnose_study.json`` and ``DIR/diagnose_study.png``.
* ``python -m benchmarks.bench_diagnose secondary-calibration``: the threshold table of the
  secondary gate (MIN_SECONDARY_GAIN) from the session-4/5 study rows
  (:mod:`benchmarks.diagnose_secondary`).
* ``python -m benchmarks.bench_diagnose order-calibration``: the pair order rules (BIC vs
  single-fit validate score) on the right pairs of the session-4/5a/5b rows
  (``benchmarks/results/diagnose/order_calibration.json``).
* ``python -m benchmarks.bench_diagnose timing``: the 5-run CLI-like diagnosis alone, with
  the machine load, to ``benchmarks/results/diagnose/timing_5run.json``.
"""
from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

from benchmarks.figures import fig as _fig
from benchmarks.diagnose_summary import (_figure, clopper_pearson, confusion, confusion_markdown,  # noqa: F401
                                         order_changes, summarise)
from flexland.validation.diagnose import diagnose
from tests.support.diagnosis_scenarios import (CAUSE_IDS, DOMINANCE, MIN_SNR, TWO_EFFECT_PAIRS, build,
                                               null_scenario, single_cause, sized, two_effect_sized)

N_RUNS = 3  # 2 calibrate + 1 validate (CPU budget: 2 cores shared)
RECORD_S = 0.4
CALIBRATION_SEEDS = tuple(range(100, 130))
# session-5c study (fresh: scenario and campaign seeds disjoint from every earlier study;
# session 4 used scenario seeds 0-5 / 0-9 / 0-29 and campaign seeds 1000+10s+i / 500+s / 700+s,
# session 5 scenario seeds 300-305 / 300-315 / 300-329 -> campaign 4000-4054 / 800-815 / 2300-2329,
# session 5b 400-405 / 400-415 / 400-429 -> 5000-5054 / 900-915 / 2400-2429; the null calibration
# 100-129). Session 5c: scenario 500-505 / 500-515 / 500-529 -> campaign 6000-6054 / 1100-1115 /
# 2500-2529 (the two-effect offset moved from 500 to 600: 500 + 500.. would reuse session 4's 1000-1015).
# Session 6: scenario 600-605 / 600-615 / 600-629 -> campaign 7000-7054 / 1200-1215 / 2600-2629.
# Session 7: scenario 700-705 / 700-715 / 700-729 -> campaign 8000-8054 / 1300-1315 / 2700-2729.
# Session 8: scenario 800-805 / 800-815 / 800-829 -> campaign 9000-9054 / 1400-1415 / 2800-2829
STUDY_SINGLE_SEEDS = tuple(range(800, 806))  # x 5 causes
STUDY_TWO_SEEDS = tuple(range(800, 816))  # pairs cycle over 8 (scenarios.TWO_EFFECT_PAIRS): 2 each
STUDY_NULL_SEEDS = tuple(range(800, 830))
SINGLE_CSEED, TWO_CSEED, NULL_CSEED = 1000, 600, 2000  # campaign seed offsets (+10s+i / +s / +s)
RESULTS = Path(__file__).parent / "results"
STUDY_CONCURRENT = 3  # campaigns diagnosed at a time (1 fit process each) on 2 shared cores


def fig(name, value, unit, definition, target=None, kind="accuracy", limit=None):
    return _fig(name, value, unit, definition, target, kind, limit)


def _load() -> float:
    try:
        return float(os.getloadavg()[0])
    except OSError:
        return float("nan")


def run_campaign(scn, seed: int, tmp, n_runs: int = N_RUNS, record_s: float = RECORD_S,
                 sizing: dict | None = None, workers: int = 2, partners: str = "all",
                 pair_order: str | None = None) -> dict:
    """``sizing``: the effect SNRs of a sized scenario (then not recomputed here);
    ``pair_order``: diagnose's pair order rule (None: its default)."""
    if sizing is None:
        d, snr = build(scn, Path(tmp) / scn.name, seed, n_runs, record_s, with_snr=True)
    else:
        d = build(scn, Path(tmp) / scn.name, seed, n_runs, record_s)
        snr = (min(sizing["snr"].values()) if scn.secondary else sizing["snr"]["all"]) if scn.expected else 0.0
    t0 = time.perf_counter()
    try:
        doc = diagnose(d, None, workers=workers, report=False, quiet=True, partners=partners,
                       **({"pair_order": pair_order} if pair_order else {}))
    except Exception as exc:  # a crash is a result of the study, not the end of it
        return {"sizing": sizing, "truth": scn.truth, "workers": workers, "scenario": scn.name, "seed": seed, "expected": scn.expected, "secondary": scn.secondary,
                "form": scn.form, "snr_weakest_run": snr, "named": "error", "named_form": None,
                "named_secondary": None, "rank2": None, "gain": 0.0, "top": None,
                "causes": [{"cause": "error", "delta_bic": 0.0, "score": 0.0, "extended_score": 0.0}],
                "artefact": None, "error": f"{type(exc).__name__}: {exc}", "separability": None,
                "reason": "error", "wall_s": time.perf_counter() - t0, "load_avg_1min": _load()}
    wall = time.perf_counter() - t0
    rk = doc["ranking"]
    order = doc.get("order")
    # the decision's top (by BIC), for recomputing the decision at other thresholds
    dec = next((e for e in rk if e["cause"] == order["by_bic"][0]), rk[0]) if order else (rk[0] if rk else None)
    return {"order": order, "partners": partners, "secondary_gate": doc["decision"].get("secondary_gate"),
            "pair_route": doc["decision"].get("pair_route"),
            "decided": ({"cause": dec["cause"], "delta_bic": dec["delta_bic"], "score": dec["score"],
                         "extended_score": dec.get("extended_score", dec["score"])} if dec else None),
            "sizing": sizing, "truth": scn.truth, "workers": workers, "scenario": scn.name, "seed": seed, "expected": scn.expected, "secondary": scn.secondary,
            "form": scn.form, "snr_weakest_run": snr, "named": doc["cause"],
            "named_form": doc.get("form"), "named_secondary": doc.get("secondary"),
            "rank2": rk[1]["cause"] if len(rk) > 1 else None, "gain": doc["gain"],
            "top": rk[0]["cause"] if rk else None,
            "causes": [{"cause": e["cause"], "form": e.get("form"), "delta_bic": e["delta_bic"],
                        "score": e["score"], "extended_score": e.get("extended_score", e["score"]),
                        "secondary": bool(e.get("secondary")), "vetoed": bool(e.get("vetoed_by")),
                        "mode_frequency_hz": e.get("mode_frequency_hz"), "above_band": bool(e.get("above_band"))}
                       for e in rk],
            "pairs_band": [{"cause": p["cause"], "delta_bic": p["delta_bic"], "score": p["score"],
                            "mode_frequency_hz": p["mode_frequency_hz"], "above_band": bool(p.get("above_band"))}
                           for p in doc["pairs"] if p.get("mode_frequency_hz")],
            "artefact": ({"delta_bic": doc["artefacts"][0]["delta_bic"], "score": doc["artefacts"][0]["score"]}
                         if doc["artefacts"] else None),
            "extended_model": doc.get("extended_model"),
            "extended_delta_bic": (next((p["delta_bic"] for p in doc["pairs"] if p["cause"] == doc["extended_model"]),
                                        rk[0]["delta_bic"] if rk else None)),
            "separability": doc.get("separability"), "reason": doc["decision"]["reason"],
            "wall_s": wall, "load_avg_1min": _load()}


def null_calibration(seeds=CALIBRATION_SEEDS, log=print) -> dict:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in seeds:
            rows.append(run_campaign(null_scenario(seed), seed, tmp))
            r = rows[-1]
            log(f"{r['scenario']}: named {r['named']}; best {r['causes'][0]['cause']} dBIC "
                f"{r['causes'][0]['delta_bic']:.1f} score {r['causes'][0]['score']:.3f}; {r['wall_s']:.0f} s")
    return {"what": "null study for the decision thresholds of flexland.validation.diagnose",
            "command": "python -m benchmarks.bench_diagnose null-calibration",
            "n_runs": N_RUNS, "record_s": RECORD_S, "seeds": list(seeds), "rows": rows}


def null_named(row, t_bic: float, t_gain: float, margin: float) -> bool:
    """Would the decision rule with these thresholds name a cause on this (null) row?
    Recomputed from the stored figures: top cause dBIC > t_bic, its extended score >= t_gain,
    and the sensor-artefact hypothesis neither matches its dBIC nor comes within ``margin``
    of its score."""
    if row.get("error"):
        return False
    top = row.get("decided") or row["causes"][0]
    ext_score = top.get("extended_score", top["score"])
    ext_dbic = row.get("extended_delta_bic") or top["delta_bic"]
    if not (top["delta_bic"] > t_bic and ext_score >= t_gain):
        return False
    art = row.get("artefact")
    return not (art and (art["delta_bic"] >= ext_dbic or art["score"] >= ext_score - margin))


def derive_thresholds(cal: dict, target_fp: float = 0.05) -> dict:
    """The pre-registered derivation (docs/diagnosis.md): keep MIN_DELTA_BIC = 10 and the
    artefact margin 0.1 (their pre-study values) and take the smallest MIN_GAIN on a 0.05
    grid from 0.2 up whose false-positive rate on the calibration nulls is <= target_fp;
    report the false-positive curve around it."""
    rows = cal["rows"]
    curve = []
    for g in [round(0.05 * i, 2) for i in range(0, 21)]:
        for t in (10.0, 50.0, 100.0, 200.0):
            fp = sum(null_named(r, t, g, 0.1) for r in rows) / len(rows)
            curve.append({"min_gain": g, "min_delta_bic": t, "false_positive_rate": fp})
    chosen = next(c for c in curve if c["min_delta_bic"] == 10.0 and c["min_gain"] >= 0.2
                  and c["false_positive_rate"] <= target_fp)
    return {"chosen": chosen, "artefact_margin": 0.1, "n_nulls": len(rows), "curve": curve,
            "max_null_scores": sorted((r["causes"][0].get("extended_score", r["causes"][0]["score"])
                                       for r in rows), reverse=True)[:5]}


def _scenarios() -> list:
    """Picklable scenario specs for :func:`make_scenario`. Effects are sized: single-cause
    draws (effect, nominal rig, sensors) are redrawn until the effect reaches MIN_SNR in the
    weakest run; two-effect campaigns size the secondary to [MIN_SNR, main SNR / DOMINANCE]
    (tests/support/diagnosis_scenarios.py)."""
    single = [("single", c, s, SINGLE_CSEED + 10 * s + i) for s in STUDY_SINGLE_SEEDS
              for i, c in enumerate(CAUSE_IDS)]
    two = [("two", None, s, TWO_CSEED + s) for s in STUDY_TWO_SEEDS]
    null = [("null", None, s, NULL_CSEED + s) for s in STUDY_NULL_SEEDS]
    # interleaved (effects and nulls alternate), so that a study cut short stays balanced
    out, groups = [], [single, null, two]
    while any(groups):
        for g in groups:
            if g:
                out.append(g.pop(0))
    return out


def _spec_of(row) -> tuple:
    """The study spec a row came from (by its scenario name and campaign seed)."""
    for spec in _scenarios():
        kind, cause, s, seed = spec
        name = row["scenario"]
        if kind == "null" and name.startswith("null_") and name.endswith(f"_s{s}"):
            return spec
        if kind == "two" and name.startswith("two_") and name.endswith(f"_s{s}"):
            return spec
        if kind == "single" and name.startswith(cause + "_") and name.endswith(f"_s{s}"):
            return spec
    return ()


def make_scenario(spec):
    """(scenario, campaign seed, sizing or None) of a study spec."""
    kind, cause, s, seed = spec
    if kind == "single":
        scn, cseed, snr, n = sized(lambda a: single_cause(cause, s, attempt=a), seed, N_RUNS, RECORD_S)
        return scn, cseed, {"snr": snr, "draws": n}
    if kind == "two":
        scn, cseed, snr, n = two_effect_sized(s, seed, N_RUNS, RECORD_S)
        return scn, cseed, {"snr": snr, "draws": n}
    return null_scenario(s), seed, None


def study_task(spec, workers: int = 2) -> dict:
    """One study campaign: size, build, diagnose (a process-pool task). A failure outside
    diagnose (sizing, building) is a row with ``error`` too, not the end of the study."""
    try:
        return _study_task(spec, workers)
    except Exception as exc:
        import traceback
        return dict(_spec_row(spec), named="error", error=f"{type(exc).__name__}: {exc}",
                    traceback=traceback.format_exc())


def _spec_row(spec) -> dict:
    """A row of a study spec without a diagnosis (a failure, or an effect not sized)."""
    kind, cause, s, seed = spec
    main, sec = TWO_EFFECT_PAIRS[s % len(TWO_EFFECT_PAIRS)] if kind == "two" else (cause, None)
    return {"scenario": (f"two_{main}+{sec}_s{s}" if kind == "two" else f"{kind}_{cause or ''}_s{s}"),
            "seed": seed, "spec": list(spec), "expected": main, "secondary": sec, "truth": {}, "sizing": None,
                "form": "", "snr_weakest_run": 0.0, "named": "error", "named_form": None,
                "named_secondary": None, "rank2": None, "gain": 0.0, "top": None, "order": None,
                "causes": [{"cause": "error", "delta_bic": 0.0, "score": 0.0, "extended_score": 0.0}],
                "artefact": None, "separability": None, "reason": "error", "wall_s": 0.0,
                "load_avg_1min": _load()}


def _study_task(spec, workers: int) -> dict:
    t0 = time.perf_counter()
    scn, seed, sizing = make_scenario(spec)
    if scn is None:  # no draw met the sizing rules: no campaign (reported, not diagnosed)
        return dict(_spec_row(spec), named=None, not_sized=True, sizing=sizing,
                    reason=f"not sized: no draw met the sizing rules in {sizing['draws']} draws",
                    started_unix=time.time() - (time.perf_counter() - t0), finished_unix=time.time(),
                    wall_s=time.perf_counter() - t0)
    if sizing is not None:
        sizing["sizing_wall_s"] = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        row = run_campaign(scn, seed, tmp, sizing=sizing, workers=workers)
    row["started_unix"], row["finished_unix"] = time.time() - (time.perf_counter() - t0), time.time()
    return row


def _log_row(r, log) -> None:
    if log:
        log(f"{r['scenario']} (snr {r['snr_weakest_run']:.1f}): expected {r['expected']}, named "
            f"{r['named']} [{r['named_form']}], 2nd {r['rank2']}, gain {100 * r['gain']:.0f} %, "
            f"{r['wall_s']:.0f} s (load {r['load_avg_1min']:.1f})")


def study(specs, log=None, concurrent: int = 1, rows_file=None, workers: int = 2) -> list:
    """Rows of the study specs; ``concurrent`` > 1: that many campaigns at a time, each
    diagnosed with one fit process (the same fits, serially: the same results); else one at a
    time with ``workers`` fit processes. ``rows_file``: each row appended as a JSON line when
    it is done."""
    def keep(row):
        _log_row(row, log)
        if rows_file is not None:
            with open(rows_file, "a") as f:
                f.write(json.dumps(row, default=str) + "\n")

    rows = []
    if concurrent <= 1:
        for spec in specs:
            rows.append(study_task(spec, workers))
            keep(rows[-1])
        return rows
    import concurrent.futures as cf

    from flexland.study.executors import process_pool
    pool = process_pool(concurrent)
    try:
        futs = {pool.submit(study_task, spec, 1): i for i, spec in enumerate(specs)}
        done = {}
        for f in cf.as_completed(futs):
            done[futs[f]] = f.result()
            keep(done[futs[f]])
        rows = [done[i] for i in range(len(specs))]
    finally:
        pool.shutdown()
    return rows


def _smoke_figs() -> list:
    figs = []
    with tempfile.TemporaryDirectory() as tmp:
        r = run_campaign(single_cause("seal_friction", 0, "constant"), 0, tmp, 3, 0.38)
    figs.append(fig("diagnose_smoke_3run_wall_s", r["wall_s"], "s",
                    "wall time of diagnose on a 3-run (2 calibrate) independent-truth drop-rig campaign, "
                    "5 causes (7 forms), 2 workers, 0.38 s records", None, kind="speed"))
    figs.append(fig("diagnose_smoke_correct", float(r["named"] == "seal_friction"), "1",
                    "1 if a hidden seal friction (independent truth) is named (smoke campaign, seed 0)", 1.0,
                    limit={"min": 1.0}))
    return figs


def _timing_5run(iso: bool = False) -> float:
    """Wall time of diagnose as ``flexland diagnose CAMP --out DIR`` runs it (fits, pair fits,
    report and figures; ISO 18571 only with ``iso``, the CLI's ``--iso``)."""
    scn = single_cause("structural_flexibility", 9)
    with tempfile.TemporaryDirectory() as tmp:
        d = build(scn, Path(tmp) / "timing", 9, 5, 0.45)
        t0 = time.perf_counter()
        diagnose(d, Path(tmp) / "out", workers=2, quiet=True, iso=iso)
        return time.perf_counter() - t0


def run(smoke: bool, out_dir=None) -> list[dict]:
    if smoke:
        return _smoke_figs()
    t0 = time.perf_counter()
    load0 = _load()
    out = Path(out_dir) if out_dir else RESULTS
    out.mkdir(parents=True, exist_ok=True)
    rows_file = out / "diagnose_study_rows.jsonl"
    rows_file.unlink(missing_ok=True)
    rows = study(_scenarios(), log=lambda m: print(m, file=sys.stderr, flush=True),
                 concurrent=STUDY_CONCURRENT, rows_file=rows_file)
    study_wall = time.perf_counter() - t0
    load5 = _load()
    wall5 = _timing_5run()  # after the study (the CLI timing alone, 2 workers)
    return write_study(out, rows, {"command": "python -m benchmarks --only diagnose --out DIR",
                                   "load_avg_1min_at_start": load0, "study_wall_s": study_wall},
                       wall5, load5)


def write_study(out: Path, rows: list, meta: dict, wall5, load5) -> list:
    """diagnose_study.json and .png from the rows; the benchmark figures."""
    summ = summarise(rows)
    load0 = meta.get("load_avg_1min_at_start", float("nan"))
    doc = {**meta, "seeds": {"single_scenario": list(STUDY_SINGLE_SEEDS), "two_scenario": list(STUDY_TWO_SEEDS),
                             "null_scenario": list(STUDY_NULL_SEEDS),
                             "campaign": {"single": f"{SINGLE_CSEED} + 10 s + cause index",
                                          "two": f"{TWO_CSEED} + s", "null": f"{NULL_CSEED} + s",
                                          "redraws": "+ 100000 x attempt (sizing)"}},
           "rule": "partners='all', secondary gate MIN_SECONDARY_GAIN = 0.10 on the validate gain (session 5b), "
                   "pair order by the members' single-fit validate score, tie 0.01 (session 5c), pair route: the "
                   "ineligible best single fit by dBIC gets its pairs too and is named through its pair when that "
                   "pair passes every gate and beats the top cause's extended model by > 10 BIC (session 6; "
                   "docs/diagnosis.md)",
           "n_runs": N_RUNS, "record_s": RECORD_S, "summary": summ, "wall_5run_campaign_s": wall5,
           "load_avg_1min_before_5run": load5, "study_concurrent_campaigns": STUDY_CONCURRENT,
           "n_planned": len(_scenarios()), "rows": rows}
    (out / "diagnose_study.json").write_text(json.dumps(doc, indent=2, default=str))
    _figure([r for r in rows if not r.get("not_sized")], summ, out / "diagnose_study.png")
    cm = confusion_markdown(summ["confusion"])
    return [
        fig("diagnose_top1_accuracy", summ["top1_accuracy"], "1",
            f"fraction of {summ['n_effect']} effect campaigns (independent truth; {summ['n_single']} single-cause "
            f"over 5 causes and their model forms, {summ['n_two']} two-effect; every effect sized to SNR >= "
            f"{MIN_SNR:g} in the weakest run) whose named cause is the hidden (dominant) one. Confusion, "
            "single-cause (hidden x named):\n" + cm, 0.95),
        fig("diagnose_null_false_positive_rate", summ["null_false_positive_rate"], "1",
            f"fraction of {summ['n_null']} null campaigns (nominal physics; plain, gauge gain 8-12 % off, "
            "unstated 60-140 Hz filters, wide trigger offsets) where a cause is named", 0.05),
        fig("diagnose_median_validate_gain", summ["median_gain"], "1",
            "median relative reduction of the validate error over correctly named effect campaigns", 0.8),
        fig("diagnose_secondary_ranked_second", summ["secondary_second"], "1",
            f"fraction of {summ['n_two']} two-effect campaigns whose smaller cause is ranked 2nd (secondary "
            f"sized to SNR {MIN_SNR:g}..main/{DOMINANCE:g} in the weakest run; named as secondary by the pair "
            f"fit in {100 * summ['secondary_named']:.0f} %)", 0.8),
        fig("diagnose_study_median_wall_s", summ["wall_s_median"], "s",
            f"median wall time per {N_RUNS}-run campaign of the study ({STUDY_CONCURRENT} campaigns at a time, "
            f"1 fit process each; shared machine, " + (f"load {load0:.1f} at start)" if load0 == load0 else
            f"loads {min(r['load_avg_1min'] for r in rows):.0f}-{max(r['load_avg_1min'] for r in rows):.0f} "
            "during the run)"), None, kind="speed"),
        fig("diagnose_study_campaigns", len(rows), "1",
            f"campaigns in the study (of {len(_scenarios())} planned)", None),
        fig("diagnose_5run_wall_s", wall5, "s",
            "wall time of `flexland diagnose CAMP --out DIR` (fits, pair fits, report, figures; ISO 18571 "
            f"only with --iso) on a 5-run independent-truth campaign, 2 workers, load {load5:.1f} at start",
            120.0, kind="speed"),
    ]


if __name__ == "__main__":
    if sys.argv[1:2] == ["null-calibration"]:
        res = null_calibration(log=lambda m: print(m, file=sys.stderr, flush=True))
        res["thresholds"] = derive_thresholds(res)
        RESULTS.mkdir(parents=True, exist_ok=True)
        (RESULTS / "diagnose_null_calibration.json").write_text(json.dumps(res, indent=2, default=str))
    elif sys.argv[1:2] == ["secondary-calibration"]:  # the secondary gate's threshold table
        from benchmarks.diagnose_secondary import write
        print(json.dumps(write()["table"], indent=1))
    elif sys.argv[1:2] == ["order-calibration"]:  # BIC vs validate order of the right pairs, sessions 4-5b
        from benchmarks.diagnose_secondary import write_order
        d = write_order()
        print(json.dumps({"per_study": d["per_study"], "total": d["total"]}, indent=1))
    elif sys.argv[1:2] == ["timing"]:  # the 5-run CLI-like timing alone, with the machine load
        load0 = _load()
        wall = _timing_5run()
        load1 = _load()
        wall_iso = _timing_5run(iso=True) if "--iso" in sys.argv else None
        doc = {"command": "python -m benchmarks.bench_diagnose timing" + (" --iso" if wall_iso else ""),
               "wall_5run_campaign_s": wall, "wall_5run_campaign_with_iso_s": wall_iso,
               "what": "flexland diagnose on a 5-run (3 calibrate, 2 validate) independent-truth campaign, "
                       "2 workers, report and figures; the _with_iso figure adds --iso",
               "load_avg_1min_before": load0, "load_avg_1min_after": load1, "cpu_count": os.cpu_count()}
        (RESULTS / "diagnose" / "timing_5run.json").write_text(json.dumps(doc, indent=2))
        print(json.dumps(doc))
    elif sys.argv[1:2] == ["from-rows"]:  # a study cut short: summarise its streamed rows
        import benchmarks.__main__ as bm
        out = Path(sys.argv[2])
        rows, seen = [], set()  # every streamed rows file of DIR (a study run in parts), once each
        for f in sorted(out.glob("diagnose_study_rows*.jsonl")):
            for line in f.read_text().splitlines():
                r = json.loads(line)
                if (r["scenario"], r["seed"]) not in seen:
                    seen.add((r["scenario"], r["seed"]))
                    rows.append(r)
        order = {spec: i for i, spec in enumerate(_scenarios())}
        rows.sort(key=lambda r: order.get(_spec_of(r), len(order)))
        t5 = json.loads((RESULTS / "diagnose" / "timing_5run.json").read_text())
        meta = {"command": "python -m benchmarks --only diagnose --out DIR (cut short or run in parts; "
                           "summarised by python -m benchmarks.bench_diagnose from-rows DIR)",
                "rows_files": sorted(f.name for f in out.glob("diagnose_study_rows*.jsonl"))}
        stamped = [r for r in rows if r.get("finished_unix")]
        if stamped:  # first campaign start to last campaign end, from the rows' time stamps
            meta["study_wall_s"] = max(r["finished_unix"] for r in stamped) - min(r["started_unix"] for r in stamped)
            meta["study_span_utc"] = [time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime(t)) for t in
                                      (min(r["started_unix"] for r in stamped), max(r["finished_unix"] for r in stamped))]
        figs = write_study(out, rows, meta,
                           t5["wall_5run_campaign_s"], t5["load_avg_1min_before"])
        for f in figs:
            f["benchmark"] = "bench_diagnose"
        doc = {"machine": bm.machine_info(), "versions": bm.versions(), "smoke": False, "figures": figs,
               "failures": [], "durations_s": {}}
        (out / "benchmarks.json").write_text(json.dumps(doc, indent=2, default=str))
        (out / "benchmarks.md").write_text(bm.to_markdown(doc))
    elif sys.argv[1:2] == ["rows"]:  # a part of the study: rows FILE [--reverse] [--concurrent N] [--workers W]
        specs = _scenarios()[::-1] if "--reverse" in sys.argv else _scenarios()
        n = int(sys.argv[sys.argv.index("--concurrent") + 1]) if "--concurrent" in sys.argv else STUDY_CONCURRENT
        w = int(sys.argv[sys.argv.index("--workers") + 1]) if "--workers" in sys.argv else 2  # with --concurrent 1
        study(specs, log=lambda m: print(m, file=sys.stderr, flush=True), concurrent=n, rows_file=Path(sys.argv[2]),
              workers=w)
    elif sys.argv[1:2] == ["whatif-partners"]:  # named study campaigns again: [--partners top|all] NAMES
        args = sys.argv[2:]
        partners = "all"
        if args[:1] == ["--partners"]:
            partners, args = args[1], args[2:]
        want = set(args)
        path = RESULTS / "diagnose" / f"whatif_partners_{partners}.json"
        prev = json.loads(path.read_text())["rows"] if path.exists() else []
        rows = [r for r in prev if r["scenario"] not in want]  # earlier what-if rows are kept
        for spec in [_spec_of({"scenario": n}) for n in sorted(want)]:
            scn, seed, sizing = make_scenario(spec)
            if scn.name in want:
                with tempfile.TemporaryDirectory() as tmp:
                    rows.append(run_campaign(scn, seed, tmp, sizing=sizing, partners=partners))
                print(f"{scn.name}: named {rows[-1]['named']}, 2nd {rows[-1]['rank2']} (secondary "
                      f"{scn.secondary})", file=sys.stderr, flush=True)
        path.write_text(json.dumps(
            {"command": (f"python -m benchmarks.bench_diagnose whatif-partners --partners {partners} "
                         + " ".join(sorted(r["scenario"] for r in rows))),
             "what": (f"exploratory, not the committed study: study campaigns rediagnosed with diagnose(partners="
                      f"'{partners}')" + (" (two-cause fits with every other candidate; session 4's study campaigns)"
                                          if partners == "all" else " (the session-4 partner rule, with the "
                                          "session-5 pair order rule; session 5's study campaigns)")),
             "rows": rows}, indent=2, default=str))
    elif sys.argv[1:2] == ["derive"]:  # re-derive from the committed null study
        path = RESULTS / "diagnose_null_calibration.json"
        res = json.loads(path.read_text())
        res["thresholds"] = derive_thresholds(res)
        path.write_text(json.dumps(res, indent=2, default=str))
        print(json.dumps(res["thresholds"]["chosen"]))
    else:
        rows = study(_scenarios(), log=lambda m: print(m, file=sys.stderr, flush=True))
        print(confusion_markdown(confusion(rows)))
