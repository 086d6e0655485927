"""Calibration of the secondary-cause gate of :mod:`flexland.validation.diagnose`
(``MIN_SECONDARY_GAIN``, session 5b): for every study campaign where a secondary cause was
named, how much the pair raised the validate gain over the BIC-top cause alone
(``dgain`` = extended score - the top cause's own score), from the committed rows of the
session-4 and session-5 studies; the threshold table counts, per threshold X, the spurious
secondaries of the single-cause campaigns that would survive (dgain >= X) and the correct
secondaries of the two-effect campaigns that would be kept.

``python -m benchmarks.bench_diagnose secondary-calibration`` writes
``benchmarks/results/diagnose/secondary_calibration.json``.
"""
from __future__ import annotations

import json
from pathlib import Path

DIR = Path(__file__).parent / "results" / "diagnose"
STUDIES = {  # study -> its streamed rows files (a study run in two parts)
    "session4": ("diagnose_study_session4_rows.jsonl", "diagnose_study_session4_rows_rev.jsonl"),
    "session5": ("diagnose_study_session5a_rows.jsonl", "diagnose_study_session5a_rows_rev.jsonl"),
}
THRESHOLDS = (None, 0.05, 0.08, 0.10, 0.12, 0.15, 0.20)
ORDER_STUDIES = {**STUDIES, "session5b": ("diagnose_study_session5b_rows.jsonl",
                                          "diagnose_study_session5b_rows_rev.jsonl")}
ORDER_TIE = 0.01  # validate scores closer than this keep the BIC order (the session-5c rule)


def load_rows(files, directory: Path = DIR) -> list:
    """The rows of one study, each (scenario, campaign seed) once, not-sized rows left out."""
    seen, out = set(), []
    for name in files:
        for line in (directory / name).read_text().splitlines():
            r = json.loads(line)
            if (r["scenario"], r["seed"]) in seen or r.get("not_sized"):
                continue
            seen.add((r["scenario"], r["seed"]))
            out.append(r)
    return out


def bic_pair(row) -> tuple:
    """(BIC top, BIC secondary) of a row with a named secondary: the order rule of session 5
    undone (``order.by_bic``), else the row's named order."""
    o = row.get("order")
    if o and o.get("swapped"):
        return tuple(o["by_bic"])
    return row["named"], row["named_secondary"]


def dgain(row) -> float:
    """Validate gain of the extended (pair) model minus that of the BIC-top cause alone."""
    top = bic_pair(row)[0]
    e = next(c for c in row["causes"] if c["cause"] == top)
    return float(e["extended_score"] - e["score"])


def calibration_rows(studies: dict) -> list:
    out = []
    for study, rows in studies.items():
        for r in rows:
            if not (r["expected"] and r.get("named_secondary")) or r["named"] == "error":
                continue
            top, sec = bic_pair(r)
            kind = "two" if r["secondary"] else "single"
            out.append({"study": study, "scenario": r["scenario"], "kind": kind, "bic_top": top,
                        "bic_secondary": sec, "true_main": r["expected"], "true_secondary": r["secondary"],
                        "correct_secondary": bool(kind == "two" and (top, sec) == (r["expected"], r["secondary"])),
                        "correct_pair": bool(kind == "two" and {top, sec} == {r["expected"], r["secondary"]}),
                        "dgain": dgain(r)})
    return sorted(out, key=lambda x: -x["dgain"])


def table(rows: list, n_single: int, thresholds=THRESHOLDS) -> list:
    spurious = [r["dgain"] for r in rows if r["kind"] == "single"]
    correct = [r["dgain"] for r in rows if r["correct_secondary"]]
    pair = [r["dgain"] for r in rows if r["correct_pair"]]
    wrong = [r["dgain"] for r in rows if r["kind"] == "two" and not r["correct_pair"]]
    def kept(ds, x):  # x None: no gate (the session-4/5 rule)
        return sum(x is None or d >= x for d in ds)
    return [{"min_secondary_gain": x,
             "false_secondary": kept(spurious, x), "n_single": n_single,
             "correct_secondary_kept": kept(correct, x), "n_correct_secondary": len(correct),
             "correct_pair_kept": kept(pair, x), "n_correct_pair": len(pair),
             "wrong_pair_kept": kept(wrong, x), "n_wrong_pair": len(wrong)} for x in thresholds]


def secondary_calibration(directory: Path = DIR) -> dict:
    studies = {k: load_rows(v, directory) for k, v in STUDIES.items()}
    n_single = sum(1 for rows in studies.values() for r in rows if r["expected"] and not r["secondary"])
    n_two = sum(1 for rows in studies.values() for r in rows if r["secondary"])
    rows = calibration_rows(studies)
    spurious = [r["dgain"] for r in rows if r["kind"] == "single"]
    correct = [r["dgain"] for r in rows if r["correct_secondary"]]
    return {
        "what": "dgain = validate gain (score beyond noise) of the extended pair model minus that of the "
                "BIC-top cause alone, over every campaign of the session-4 and session-5 studies where a "
                "secondary cause was named (the session-5 order rule undone: BIC order); threshold table of "
                "the secondary gate MIN_SECONDARY_GAIN (a secondary is kept when dgain >= X)",
        "command": "python -m benchmarks.bench_diagnose secondary-calibration",
        "rows_files": {k: list(v) for k, v in STUDIES.items()},
        "n_single_cause_campaigns": n_single, "n_two_effect_campaigns": n_two,
        "definitions": {"false_secondary": "single-cause campaign with a named secondary",
                        "correct_secondary": "two-effect campaign whose BIC-order pair is (hidden main, hidden "
                                             "smaller cause)",
                        "correct_pair": "two-effect campaign whose pair is the hidden two causes, either order"},
        "largest_spurious_dgain": sorted(spurious, reverse=True)[:6],
        "smallest_correct_secondary_dgain": sorted(correct)[:4],
        "table": table(rows, n_single),
        "rows": rows,
    }


def write(directory: Path = DIR) -> dict:
    doc = secondary_calibration(directory)
    (directory / "secondary_calibration.json").write_text(json.dumps(doc, indent=2))
    return doc


def order_by(row, pair: tuple, how: str) -> tuple:
    """The pair (BIC order) reordered by ``how``: "bic" keeps it; "validate" names first the
    member with the larger single-fit validate score (``score`` of the row's ``causes``),
    a tie within ORDER_TIE keeping the BIC order."""
    if how == "bic":
        return pair
    s = {c["cause"]: c["score"] for c in row["causes"]}
    a, b = pair
    return (b, a) if s[b] > s[a] + ORDER_TIE else (a, b)


def order_calibration(directory: Path = DIR) -> dict:
    """Over the two-effect campaigns of the committed studies whose named pair is the hidden
    two causes (either order): how often each order rule names the hidden main cause first."""
    per, rows = {}, []
    for study, files in ORDER_STUDIES.items():
        cnt = {"n": 0, "bic": 0, "validate": 0, "bic_strict": 0, "validate_no_tie": 0}
        for r in load_rows(files, directory):
            if not (r["secondary"] and r.get("named_secondary")) or r["named"] == "error":
                continue
            pair = bic_pair(r)
            if set(pair) != {r["expected"], r["secondary"]}:
                continue
            sc = {c["cause"]: c["score"] for c in r["causes"]}
            db = {c["cause"]: c["delta_bic"] for c in r["causes"]}
            row = {"study": study, "scenario": r["scenario"], "true_main": r["expected"],
                   "true_secondary": r["secondary"], "bic_order": list(pair),
                   "scores": {k: sc[k] for k in pair}, "validate_order": list(order_by(r, pair, "validate"))}
            row["bic_right"] = pair[0] == r["expected"]
            row["validate_right"] = row["validate_order"][0] == r["expected"]
            row["bic_strict_right"] = max(pair, key=lambda k: db[k]) == r["expected"]
            row["validate_no_tie_right"] = max(pair, key=lambda k: sc[k]) == r["expected"]
            row["delta_bic"] = {k: db[k] for k in pair}
            cnt["bic_strict"] += row["bic_strict_right"]
            cnt["validate_no_tie"] += row["validate_no_tie_right"]
            cnt["n"] += 1
            cnt["bic"] += row["bic_right"]
            cnt["validate"] += row["validate_right"]
            rows.append(row)
        per[study] = cnt
    tot = {k: sum(c[k] for c in per.values()) for k in ("n", "bic", "validate", "bic_strict", "validate_no_tie")}
    return {"what": "two-effect campaigns whose named pair is the hidden two causes (either order; the session-5 "
                    "effect order undone): main cause first by (a) the BIC order (the members' single-fit "
                    "calibrate dBIC, the session-5b rule) or (b) the members' single-fit validate score (held-out "
                    f"gain beyond noise; a tie within {ORDER_TIE} keeps the BIC order). bic = the diagnosis' BIC "
                    "order (eligible causes first, then dBIC: session 5b); bic_strict = the larger single-fit dBIC "
                    "regardless of eligibility; validate_no_tie = the larger score without the tie rule",
            "command": "python -m benchmarks.bench_diagnose order-calibration",
            "rows_files": {k: list(v) for k, v in ORDER_STUDIES.items()},
            "per_study": per, "total": tot, "rows": rows}


def write_order(directory: Path = DIR) -> dict:
    doc = order_calibration(directory)
    (directory / "order_calibration.json").write_text(json.dumps(doc, indent=2))
    return doc
