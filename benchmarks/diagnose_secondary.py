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
