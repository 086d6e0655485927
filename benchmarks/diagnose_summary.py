"""Summary figures of the diagnosis study rows (:mod:`benchmarks.bench_diagnose`): confusion
matrix, rates with exact binomial intervals, the pair order rule's changes and its BIC-order
counterfactual, the study figure."""
from __future__ import annotations

import statistics

from tests.support.diagnosis_scenarios import CAUSE_IDS, DOMINANCE, MIN_SNR


def confusion(rows) -> dict:
    """{hidden cause: {named cause or 'null': count}} over the single-cause campaigns."""
    table: dict = {}
    for r in rows:
        if r["expected"] and not r["secondary"]:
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


def clopper_pearson(k: int, n: int, level: float = 0.95) -> list:
    """Exact two-sided binomial interval of k/n."""
    from scipy.stats import beta
    a = (1.0 - level) / 2.0
    lo = float(beta.ppf(a, k, n - k + 1)) if k > 0 else 0.0
    hi = float(beta.ppf(1.0 - a, k + 1, n - k)) if k < n else 1.0
    return [lo, hi]


def order_changes(rows) -> list:
    """Rows whose pair was reordered by each part's own effect (diagnose's order rule), and
    whether the order after the change names the hidden main cause."""
    out = []
    for r in rows:
        o = r.get("order")
        if o and o.get("swapped"):
            out.append({"scenario": r["scenario"], "by_bic": o["by_bic"], "order": o["order"],
                        "effects": o.get("effects"), "scores": o.get("scores"), "expected": r["expected"], "secondary": r["secondary"],
                        "right": r["named"] == r["expected"]})
    return out


def gate_removals(rows) -> list:
    """Rows whose best pair passed the BIC test but failed the secondary gate on the validate
    gain (session 5b): the partner dropped, and whether dropping it was right (it was not the
    hidden secondary)."""
    out = []
    for r in rows:
        g = r.get("secondary_gate")
        if g and g.get("failed_on") == "validate_gain" and r.get("named") not in (None, "error"):
            out.append({"scenario": r["scenario"], "partner": g["partner"],
                        "score_over_top": g["score_over_top"], "delta_bic_over_top": g["delta_bic_over_top"],
                        "secondary": r["secondary"], "right": g["partner"] != r["secondary"]})
    return out


def route_changes(rows) -> list:
    """Rows where the pair route (session 6) fitted the pairs of the ineligible best single
    fit, whether it was taken, and whether the outcome names the hidden main cause."""
    out = []
    for r in rows:
        pr = r.get("pair_route")
        if pr:
            out.append({"scenario": r["scenario"], "route_cause": pr["cause"], "taken": pr["taken"],
                        "why": pr.get("why"), "pair": pr.get("pair"), "named": r["named"],
                        "named_secondary": r.get("named_secondary"), "expected": r["expected"],
                        "secondary": r["secondary"], "right": r["named"] == r["expected"]})
    return out


def _bic_order(effects, two) -> dict:
    """The same rows named in the BIC order (the order rule undone: exact, the rule is a
    relabelling recorded in ``order.by_bic``): the rule's net effect, not another study."""
    def named(r):
        o = r.get("order")
        return o["by_bic"][0] if o and o.get("swapped") else r["named"]

    def rank2(r):
        o = r.get("order")
        return o["by_bic"][1] if o and o.get("swapped") else r["rank2"]
    return {"top1_accuracy": sum(named(r) == r["expected"] for r in effects) / max(len(effects), 1),
            "top1_correct": sum(named(r) == r["expected"] for r in effects),
            "top1_two_effect": sum(named(r) == r["expected"] for r in two) / max(len(two), 1),
            "secondary_second": sum(rank2(r) == r["secondary"] for r in two) / max(len(two), 1),
            "secondary_second_count": sum(rank2(r) == r["secondary"] for r in two)}


def _alternative_order(effects, two, rule: str) -> dict | None:
    """The same rows with a supported pair named in the order of ``rule`` (``"validate"`` or
    ``"effect"``, recorded for every supported pair in ``order.alternatives`` since session 7:
    exact, the order is a relabelling); None when no row records alternatives."""
    rows = [r for r in effects if (r.get("order") or {}).get("alternatives")]
    if not rows:
        return None

    def names(r):
        o = r.get("order")
        if o and o.get("alternatives"):
            first, second = o["alternatives"][rule]["order"]
            return first, second
        return r["named"], r["rank2"]
    return {"rule": rule,
            "top1_correct": sum(names(r)[0] == r["expected"] for r in effects),
            "top1_accuracy": sum(names(r)[0] == r["expected"] for r in effects) / max(len(effects), 1),
            "secondary_second_count": sum(names(r)[1] == r["secondary"] for r in two),
            "secondary_second": sum(names(r)[1] == r["secondary"] for r in two) / max(len(two), 1)}


def summarise(rows) -> dict:
    not_sized = [r["scenario"] for r in rows if r.get("not_sized")]
    rows = [r for r in rows if not r.get("not_sized")]
    effects = [r for r in rows if r["expected"]]
    single = [r for r in effects if not r["secondary"]]
    two = [r for r in effects if r["secondary"]]
    nulls = [r for r in rows if not r["expected"]]
    gains = [r["gain"] for r in effects if r["named"] == r["expected"]]
    n_fp = sum(r["named"] is not None for r in nulls)
    false_sec = [r["scenario"] for r in single if r.get("named_secondary")]
    return {
        "null_false_positives": n_fp, "null_false_positive_ci95": clopper_pearson(n_fp, len(nulls)),
        "false_secondary_rate": len(false_sec) / max(len(single), 1),
        "false_secondary": false_sec, "false_secondary_ci95": clopper_pearson(len(false_sec), len(single)),
        "order_changes": order_changes(rows),
        "gate_removals": gate_removals(rows),
        "route": route_changes(rows),
        "n_ordered": sum(bool(r.get("order")) for r in rows),
        "not_sized": not_sized, "errors": [r["scenario"] for r in rows if r.get("error")],
        "bic_order": _bic_order(effects, two),
        "validate_order": _alternative_order(effects, two, "validate"),
        "effect_order": _alternative_order(effects, two, "effect"),
        "top1_accuracy": sum(r["named"] == r["expected"] for r in effects) / max(len(effects), 1),
        "top1_single": sum(r["named"] == r["expected"] for r in single) / max(len(single), 1),
        "null_false_positive_rate": sum(r["named"] is not None for r in nulls) / max(len(nulls), 1),
        "median_gain": statistics.median(gains) if gains else 0.0,
        "gains": sorted(gains),
        "secondary_second": sum(r["rank2"] == r["secondary"] for r in two) / max(len(two), 1),
        "secondary_named": sum(r.get("named_secondary") == r["secondary"] for r in two) / max(len(two), 1),
        "top1_two_effect": sum(r["named"] == r["expected"] for r in two) / max(len(two), 1),
        "sizing_draws": {"median": statistics.median([r["sizing"]["draws"] for r in effects if r.get("sizing")] or [0]),
                         "max": max([r["sizing"]["draws"] for r in effects if r.get("sizing")] or [0]),
                         "not_reached": [r["scenario"] for r in effects if r.get("sizing")
                                         and r["snr_weakest_run"] < MIN_SNR]},
        "min_snr": MIN_SNR, "dominance": DOMINANCE,
        "n_effect": len(effects), "n_single": len(single), "n_two": len(two), "n_null": len(nulls),
        "wall_s_median": statistics.median(r["wall_s"] for r in rows),
        "wall_s_max": max(r["wall_s"] for r in rows),
        "snr_weakest_min": min((r["snr_weakest_run"] for r in effects), default=0.0),
        "confusion": confusion(rows),
    }


def _figure(rows, summ, path) -> None:
    import matplotlib.pyplot as plt

    fig_, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    eff = [r for r in rows if r["expected"]]
    ok = [r for r in eff if r["named"] == r["expected"]]
    bad = [r for r in eff if r["named"] != r["expected"]]
    a.scatter([r["snr_weakest_run"] for r in ok], [r["gain"] for r in ok], label="named correctly")
    a.scatter([r["snr_weakest_run"] for r in bad], [r["gain"] for r in bad], marker="x", label="missed")
    a.set_xscale("log")
    a.set_xlabel("effect RMS / noise sigma, weakest run")
    a.set_ylabel("validate-error reduction")
    a.legend()
    a.set_title(f"top-1 {100 * summ['top1_accuracy']:.0f} %, median gain {summ['median_gain']:.2f}")
    nulls = [r for r in rows if not r["expected"]]
    b.scatter([r["causes"][0]["delta_bic"] for r in nulls], [r["causes"][0]["score"] for r in nulls],
              label="null campaigns: best cause")
    b.scatter([r["causes"][0]["delta_bic"] for r in eff], [r["causes"][0]["score"] for r in eff],
              marker=".", label="effect campaigns: top cause")
    b.set_xscale("symlog")
    b.set_xlabel("dBIC vs baseline")
    b.set_ylabel("score")
    b.legend()
    b.set_title(f"null false positives {100 * summ['null_false_positive_rate']:.0f} %")
    fig_.tight_layout()
    fig_.savefig(path, dpi=110)
    plt.close(fig_)
