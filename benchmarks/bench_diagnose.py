"""diagnose on synthetic drop-rig campaigns: confusion matrix (hidden cause x named cause),
null false-positive rate (nominal physics, and a gauge gain error alone), model-variant and
two-effect campaigns, median validate-error reduction, and the wall time of a 5-run,
5-cause diagnosis on both cores."""
from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

from benchmarks.figures import fig as _fig
from flexland.validation.diagnose import diagnose
from tests.support.diagnosis_scenarios import (CAUSE_IDS, build, gain_error_scenario,
                                               lowpass_artefact_scenario, modal_mass_scenario,
                                               null_scenario, single_cause, two_effect_scenario,
                                               variant_scenario)


def fig(name, value, unit, definition, target=None, kind="accuracy", limit=None):
    return _fig(name, value, unit, definition, target, kind, limit)


def _scenarios(seeds) -> list:
    out = []
    for seed in seeds:
        out += [(single_cause(c, seed), seed) for c in CAUSE_IDS]
        out += [(null_scenario(seed), seed), (gain_error_scenario(seed), seed),
                (lowpass_artefact_scenario(seed), seed),
                (variant_scenario(seed), seed), (modal_mass_scenario(seed), seed),
                (two_effect_scenario(seed), seed)]
    return out


def study(seeds, n_runs: int = 5, record_s: float = 0.56, workers: int = 2, log=None) -> list:
    """Diagnose every scenario; one row per campaign."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for scn, seed in _scenarios(seeds):
            d = build(scn, Path(tmp) / f"{scn.name}", seed, n_runs, record_s)
            t0 = time.perf_counter()
            doc = diagnose(d, None, workers=workers, report=False, quiet=True)
            row = {"scenario": scn.name, "expected": scn.expected, "named": doc["cause"],
                   "top": doc["ranking"][0]["cause"] if doc["ranking"] else None,
                   "gain": doc["gain"], "wall_s": time.perf_counter() - t0,
                   "kind": ("single" if scn.expected and len(scn.causes) == 1 and not
                            scn.name.startswith("variant") else scn.name.split("_s")[0])}
            rows.append(row)
            if log:
                log(f"{scn.name}: expected {scn.expected}, named {doc['cause']}, "
                    f"gain {100 * doc['gain']:.0f} %, {row['wall_s']:.0f} s")
    return rows


def confusion(rows) -> dict:
    """{hidden cause: {named cause or 'null': count}} over the single-cause campaigns."""
    table: dict = {}
    for r in rows:
        if r["kind"] != "single":
            continue
        named = r["named"] or "null"
        table.setdefault(r["expected"], {}).setdefault(named, 0)
        table[r["expected"]][named] += 1
    return table


def confusion_markdown(table: dict) -> str:
    cols = list(CAUSE_IDS) + ["null"]
    lines = ["| hidden \\ named | " + " | ".join(cols) + " |", "|---" * (len(cols) + 1) + "|"]
    for c in CAUSE_IDS:
        row = table.get(c, {})
        lines.append(f"| {c} | " + " | ".join(str(row.get(k, 0)) for k in cols) + " |")
    return "\n".join(lines)


def _timing(workers: int = 2) -> float:
    scn = single_cause("structural_flexibility", 7)
    with tempfile.TemporaryDirectory() as tmp:
        d = build(scn, Path(tmp) / "timing", 7, 5)
        t0 = time.perf_counter()
        diagnose(d, Path(tmp) / "out", workers=workers, quiet=True, iso=True)
        return time.perf_counter() - t0


def run(smoke: bool) -> list[dict]:
    figs = []
    if smoke:
        scn = single_cause("seal_friction", 0)
        with tempfile.TemporaryDirectory() as tmp:
            d = build(scn, Path(tmp) / "smoke", 0, 3, 0.38)
            t0 = time.perf_counter()
            doc = diagnose(d, None, workers=2, report=False, quiet=True)
            wall = time.perf_counter() - t0
        figs.append(fig("diagnose_smoke_3run_wall_s", wall, "s",
                        "wall time of diagnose on a 3-run (2 calibrate) drop-rig campaign, 5 causes, "
                        "2 workers, 0.38 s records", None, kind="speed"))
        figs.append(fig("diagnose_smoke_correct", float(doc["cause"] == "seal_friction"), "1",
                        "1 if a hidden seal friction is named (smoke campaign, seed 0)", 1.0,
                        limit={"min": 1.0}))
        return figs
    wall = _timing()
    figs.append(fig("diagnose_5run_5cause_wall_s", wall, "s",
                    "wall time of `diagnose` as the CLI runs it (fits, report, figures, ISO 18571 ratings) on a 5-run drop-rig campaign "
                    "(3 calibrate, 2 validate) with 5 candidate causes, 2 workers", 300.0,
                    kind="speed"))
    rows = study(seeds=(0, 1, 2))
    table = confusion(rows)
    single = [r for r in rows if r["kind"] == "single"]
    acc = sum(r["named"] == r["expected"] for r in single) / len(single)
    nulls = [r for r in rows if r["expected"] is None]
    fp = sum(r["named"] is not None for r in nulls) / len(nulls)
    gains = [r["gain"] for r in single if r["named"] == r["expected"]]
    others = [r for r in rows if r["kind"] not in ("single",) and r["expected"]]
    figs += [
        fig("diagnose_top1_accuracy", acc, "1",
            "fraction of single-cause campaigns (5 causes x 3 seeds, random magnitudes) whose "
            "named cause is the hidden one. Confusion (hidden x named):\n" + confusion_markdown(table),
            1.0, limit={"min": 0.8}),
        fig("diagnose_null_false_positive_rate", fp, "1",
            "fraction of campaigns without a physical effect (nominal physics, one gauge gain "
            "8-12 % off, or unstated 80-120 Hz sensor filters) where a cause is named", 0.0,
            limit={"max": 0.34}),
        fig("diagnose_median_validate_gain", statistics.median(gains) if gains else 0.0, "1",
            "median relative reduction of the validate error over correctly named single-cause "
            "campaigns", 0.5, limit={"min": 0.5}),
        fig("diagnose_variant_and_two_effect_correct",
            sum(r["named"] == r["expected"] for r in others) / max(len(others), 1), "1",
            "fraction correct over model-variant (rate-dependent gas exponent, heavy modal mass) "
            "and two-effect (larger first) campaigns", 1.0),
        fig("diagnose_study_mean_wall_s", statistics.mean(r["wall_s"] for r in rows), "s",
            "mean wall time per campaign of the study (5 runs, 5 causes, 2 workers)", None,
            kind="speed"),
    ]
    return figs


if __name__ == "__main__":  # the study alone, with its confusion table
    import sys

    res = study(seeds=tuple(int(s) for s in sys.argv[1:]) or (0, 1, 2),
                log=lambda m: print(m, file=sys.stderr, flush=True))
    print(confusion_markdown(confusion(res)))
