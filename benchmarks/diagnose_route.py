"""Exploratory counterfactual for the session-6 pre-registration (docs/diagnosis.md): the
pair route (:mod:`flexland.validation.pair_route`) on the OLD study seeds (sessions 5a, 5b,
5c). The route fits extra pairs only when the single cause of the largest dBIC is ineligible
while another cause is eligible; the single fits are deterministic, so the campaigns where it
can change anything are found from the committed rows (:func:`triggered`) and only those are
rebuilt (exactly as their study built them) and diagnosed again with the route on; where the
route is taken, once more with it off (``no_route``: the current rule without the route, the
clean before/after, since the old rows were made under older order/gate rules). Every other
row keeps its outcome exactly.

``python -m benchmarks.diagnose_route [tags or sessions]`` (tags ``5a:s303:NAME`` as listed by
:func:`all_triggered`; a session ``5a``/``5b``/``5c``/``6`` = all its triggered rows; default the
three old sessions) appends to ``benchmarks/results/diagnose/route_counterfactual.json``.
Session 6 (the fresh study, made with the route): its rows record the route (``pair_route``);
only the rows where it was taken are rebuilt and diagnosed once, with the route off
(``route_session6_no_route.json``); a row where the route was not taken has the same decision
without it (the route's extra pair fits change nothing then), so it needs no rerun.
"""
from __future__ import annotations

import fcntl
import json
import sys
import tempfile
import time
from pathlib import Path

from benchmarks.bench_diagnose import N_RUNS, RECORD_S, RESULTS, make_scenario
from benchmarks.diagnose_summary import summarise
from flexland.validation.diagnose import MIN_DELTA_BIC, MIN_GAIN, diagnose
from tests.support.diagnosis_scenarios import build

OUT = RESULTS / "diagnose" / "route_counterfactual.json"
OUT6 = RESULTS / "diagnose" / "route_session6_no_route.json"
# rows file suffix and campaign seed offsets (single +10s+i, two +s, null +s) per study
SESSIONS = {"5a": ("_session5a", 1000, 500, 2000), "5b": ("_session5b", 1000, 500, 2000),
            "5c": ("_session5c", 1000, 600, 2000), "6": ("_session6", 1000, 600, 2000)}
OLD = ("5a", "5b", "5c")


def rows_of(session: str) -> dict:
    suffix = SESSIONS[session][0]
    rows = {}
    for f in sorted((RESULTS / "diagnose").glob(f"diagnose_study{suffix}_rows*.jsonl")):
        for line in f.read_text().splitlines():
            r = json.loads(line)
            rows[r["scenario"]] = r
    return rows


def triggered(row) -> dict | None:
    """The route cause of a committed row (the largest single dBIC, ineligible, while another
    cause is eligible), or None: the rule cannot change this row."""
    cs = [c for c in row.get("causes") or [] if c["cause"] != "error"]
    if row.get("not_sized") or not cs:
        return None
    eligible = [c for c in cs if c["delta_bic"] > MIN_DELTA_BIC and c["score"] >= MIN_GAIN]
    best = max(cs, key=lambda c: c["delta_bic"])
    if eligible and best not in eligible and best["delta_bic"] > MIN_DELTA_BIC:
        return best
    return None


def spec_of(session: str, row) -> tuple:
    _, c_single, c_two, c_null = SESSIONS[session]
    name = row["scenario"]
    s = int(name.rsplit("_s", 1)[1])
    if name.startswith("two_"):
        return ("two", None, s, c_two + s)
    if name.startswith("null_"):
        return ("null", None, s, c_null + s)
    from tests.support.diagnosis_scenarios import CAUSE_IDS
    i, cause = next((i, c) for i, c in enumerate(CAUSE_IDS) if name.startswith(c + "_"))
    return ("single", cause, s, c_single + 10 * s + i)


def _taken(row) -> bool:
    return bool(row.get("pair_route") and row["pair_route"].get("taken"))


def all_triggered(sessions=OLD) -> list:
    return [f"{sess}:{name.rsplit('_', 1)[1]}:{name}" for sess in sessions
            for name, r in sorted(rows_of(sess).items()) if (_taken(r) if sess == "6" else triggered(r))]


def _brief(doc) -> dict:
    return {"named": doc["cause"], "secondary": doc["secondary"], "gain": doc["gain"],
            "reason": doc["decision"]["reason"], "pair_route": doc["decision"].get("pair_route"),
            "order": doc.get("order"),
            "ranking": [{k: e.get(k) for k in ("cause", "delta_bic", "score", "extended_score", "secondary")}
                        for e in doc["ranking"]],
            "pairs": [{k: p.get(k) for k in ("cause", "delta_bic", "score")} for p in doc["pairs"]],
            "artefact": ({"delta_bic": doc["artefacts"][0]["delta_bic"], "score": doc["artefacts"][0]["score"]}
                         if doc["artefacts"] else None)}


def run(tag: str, tmp) -> dict:
    sess, _, name = tag.split(":", 2)
    row = rows_of(sess)[name]
    spec = spec_of(sess, row)
    scn, seed, sizing = make_scenario(spec)
    assert scn.name == name and seed == row["seed"], (scn.name, seed, row["seed"])
    d = build(scn, Path(tmp) / scn.name, seed, N_RUNS, RECORD_S)
    if sess == "6":
        return _run6(row, spec, d)
    t0 = time.process_time()
    doc = diagnose(d, None, workers=1, report=False, quiet=True, route=True)
    cpu_route = time.process_time() - t0
    pr = doc["decision"].get("pair_route")
    doc0 = diagnose(d, None, workers=1, report=False, quiet=True, route=False) if pr and pr["taken"] else None
    singles = {e["cause"]: e["delta_bic"] for e in doc["ranking"]}
    return {"session": sess, "scenario": name, "spec": list(spec), "expected": row["expected"],
            "hidden_secondary": row["secondary"], "route_cause": triggered(row)["cause"],
            "old": {"named": row["named"], "secondary": row["named_secondary"], "gain": row["gain"],
                    "order": row.get("order"), "reason": row["reason"]},
            "new": _brief(doc), "no_route": _brief(doc0) if doc0 else "as new (route not taken)",
            "cpu_s": cpu_route, **_reproduced(row, singles)}


def _reproduced(row, singles: dict) -> dict:
    """Whether the rebuilt campaign's single fits are the study row's (dBIC to 1e-2; the fits
    are deterministic up to floating-point summation order, <= 1.4e-3 seen)."""
    diff = max((abs(singles[c["cause"]] - c["delta_bic"]) for c in row["causes"] if c["cause"] in singles),
               default=0.0)
    return {"singles_reproduced": bool(diff < 1e-2), "singles_max_dbic_diff": float(diff)}


def _run6(row, spec, d) -> dict:
    """A fresh-study row whose route was taken: the same campaign diagnosed without it."""
    t0 = time.process_time()
    doc0 = diagnose(d, None, workers=1, report=False, quiet=True, route=False)
    return {"session": "6", "scenario": row["scenario"], "spec": list(spec), "expected": row["expected"],
            "hidden_secondary": row["secondary"], "route_cause": row["pair_route"]["cause"],
            "old": {"named": row["named"], "secondary": row["named_secondary"], "gain": row["gain"],
                    "order": row.get("order"), "reason": row["reason"], "pair_route": row["pair_route"]},
            "new": {"named": row["named"], "secondary": row["named_secondary"], "gain": row["gain"],
                    "pair_route": row["pair_route"], "note": "the study row (route on)"},
            "no_route": _brief(doc0), "cpu_s": time.process_time() - t0,
            **_reproduced(row, {e["cause"]: e["delta_bic"] for e in doc0["ranking"]})}


def _store(r) -> None:
    """Add one campaign to its file (locked: two processes may share it)."""
    out = OUT6 if r["session"] == "6" else OUT
    with open(Path(tempfile.gettempdir()) / (out.stem + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        prev = json.loads(out.read_text())["campaigns"] if out.exists() else {}
        prev[f"{r['session']}:{r['scenario']}"] = r
        doc = {"command": "python -m benchmarks.diagnose_route" + (" 6" if r["session"] == "6" else ""),
               "what": __doc__.split("\n\n")[0], "campaigns": dict(sorted(prev.items()))}
        if r["session"] == "6":
            doc["summary_no_route"] = no_route_summary(prev)
        out.write_text(json.dumps(doc, indent=2, default=str))


def no_route_summary(done: dict) -> dict:
    """The study's figures with the route undone: every fresh row, those where the route was
    taken replaced by their no-route diagnosis (``done``: the stored campaigns); exact for the
    others (the route, not taken, changes no decision)."""
    rows = []
    for name, row in rows_of("6").items():
        c = done.get(f"6:{name}")
        if c and isinstance(c["no_route"], dict):
            nr = c["no_route"]
            row = dict(row, named=nr["named"], named_secondary=nr["secondary"], gain=nr["gain"] if nr["named"] else 0.0,
                       rank2=nr["ranking"][1]["cause"] if len(nr["ranking"]) > 1 else None,
                       order=nr["order"], pair_route=None)
        rows.append(row)
    s = summarise(rows)
    keys = ("top1_accuracy", "top1_single", "top1_two_effect", "secondary_second", "secondary_named",
            "null_false_positives", "null_false_positive_rate", "false_secondary", "false_secondary_rate",
            "median_gain", "bic_order")
    effects = [r for r in rows if r["expected"] and not r.get("not_sized")]
    return {"n_rows": len(rows), "n_replaced": sum(1 for k in done if k.startswith("6:")),
            "top1_correct": sum(r["named"] == r["expected"] for r in effects), "n_effects": len(effects),
            **{k: s[k] for k in keys}}


def main(args) -> None:
    tags = [t for a in args for t in (all_triggered((a,)) if a in SESSIONS else [a])] or all_triggered()
    with tempfile.TemporaryDirectory() as tmp:
        for tag in tags:
            r = run(tag, tmp)
            _store(r)
            print(f"{tag}: old {r['old']['named']}+{r['old']['secondary']} -> new {r['new']['named']}+"
                  f"{r['new']['secondary']} (route {r['new']['pair_route'] and r['new']['pair_route'].get('why')}), "
                  + (f"no route {r['no_route']['named']}+{r['no_route']['secondary']}, "
                     if isinstance(r["no_route"], dict) else "")
                  + f"reproduced {r['singles_reproduced']}", file=sys.stderr, flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
