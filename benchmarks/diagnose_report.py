"""Markdown of a committed diagnosis study (``benchmarks/results/diagnose/diagnose_study.json``)
for docs/diagnosis.md: ``python -m benchmarks.diagnose_report [PATH]``."""
from __future__ import annotations

import json
import sys
from pathlib import Path

from benchmarks.bench_diagnose import CAUSE_IDS, RESULTS, confusion_markdown
from tests.support.diagnosis_scenarios import MAX_DRAWS


def _pct(x: float) -> str:
    return f"{100 * x:.1f} %"


def markdown(doc: dict) -> str:
    s = doc["summary"]
    not_sized = [r for r in doc["rows"] if r.get("not_sized")]
    rows = [r for r in doc["rows"] if not r.get("not_sized")]
    eff = [r for r in rows if r["expected"]]
    two = [r for r in eff if r["secondary"]]
    nulls = [r for r in rows if not r["expected"]]
    n_ok = sum(r["named"] == r["expected"] for r in eff)
    n_fp = sum(r["named"] is not None for r in nulls)
    g = s["gains"]
    q = (g[len(g) // 4], g[(3 * len(g)) // 4]) if g else (0.0, 0.0)
    lines = [
        f"{len(rows)} of {doc.get('n_planned', len(rows))} planned campaigns; study wall time "
        f"{doc.get('study_wall_s', float('nan')) / 60:.0f} min; 1-min load average at the end of each campaign "
        f"{min(r['load_avg_1min'] for r in rows):.0f}–{max(r['load_avg_1min'] for r in rows):.0f}.",
        "",
        "| figure | value | goal |", "|---|---|---|",
        f"| top-1 over {len(eff)} effect campaigns | {_pct(s['top1_accuracy'])} ({n_ok}/{len(eff)}) | ≥ 95 % |",
        f"| top-1, single-cause only | {_pct(s['top1_single'])} | |",
        f"| top-1, two-effect (main cause) | {_pct(s['top1_two_effect'])} | |",
        f"| null false positives | {_pct(s['null_false_positive_rate'])} ({n_fp}/{len(nulls)}"
        + (f"; 95 % interval {_pct(s['null_false_positive_ci95'][0])}–{_pct(s['null_false_positive_ci95'][1])}"
           if "null_false_positive_ci95" in s else "") + ") | ≤ 5 % |",
        f"| median gain (validate error beyond noise, correctly named) | {s['median_gain']:.2f} "
        f"(quartiles {q[0]:.2f}–{q[1]:.2f}, min {min(g) if g else 0:.2f}) | ≥ 0.8 |",
        f"| secondary cause ranked 2nd (two-effect) | {_pct(s['secondary_second'])} "
        f"({sum(r['rank2'] == r['secondary'] for r in two)}/{len(two)}) | ≥ 80 % |",
        f"| secondary named by the pair fit (dBIC > 10 over the main alone) | {_pct(s['secondary_named'])} | |",
        *([f"| false secondary (a secondary named in a single-cause campaign) | {_pct(s['false_secondary_rate'])} "
           f"({len(s['false_secondary'])}/{s['n_single']}; 95 % interval {_pct(s['false_secondary_ci95'][0])}–"
           f"{_pct(s['false_secondary_ci95'][1])}) | reported |",
           *([f"| pair order changed by the order rule | {len(s['order_changes'])} of {s['n_ordered']} "
              f"ordered pairs ({sum(c['right'] for c in s['order_changes'])} to the hidden main cause) | |"]
             if s.get("n_ordered") else [])]
          + ([f"| pair partners dropped by the secondary gate | {len(s['gate_removals'])} "
              f"({sum(c['right'] for c in s['gate_removals'])} not the hidden secondary) | |"]
             if "gate_removals" in s else [])
          if "false_secondary" in s else []),
        f"| wall time per 3-run campaign (median / max) | {s['wall_s_median']:.0f} s / {s['wall_s_max']:.0f} s | |",
        f"| wall time, 5-run campaign as the CLI runs it (report, figures; no ISO) | "
        f"{doc['wall_5run_campaign_s']:.0f} s at load {doc.get('load_avg_1min_before_5run', float('nan')):.1f} | ≤ 120 s |",
        *([f"| the same rows in the BIC order (order rule undone; exact) | top-1 {s['bic_order']['top1_correct']}/"
           f"{len(eff)}, secondary 2nd {s['bic_order']['secondary_second_count']}/{len(two)} | |"]
          if "bic_order" in s else []),
        *[f"| the same rows in the {alt['rule']} order (recorded for every supported pair; exact) | top-1 "
           f"{alt['top1_correct']}/{len(eff)}, secondary 2nd {alt['secondary_second_count']}/{len(two)} | |"
          for alt in (s.get("validate_order"), s.get("effect_order")) if alt],
        f"| weakest effect (SNR, weakest run) | {s['snr_weakest_min']:.1f} | ≥ 5 by design |",
        f"| effects that did not reach 5σ within {MAX_DRAWS} draws | "
        f"{', '.join(s['sizing_draws']['not_reached']) or 'none'} | |",
        *([f"| effects no draw could size within {MAX_DRAWS} draws (no campaign; not in the rates) | "
           + ", ".join(f"{r['scenario']} (last draw: main alone {max(r['sizing']['snr'].values()):.1f}σ)"
                       for r in not_sized) + " | |"] if not_sized else []),
        "", "Confusion (single-cause campaigns, hidden × named):", "",
        confusion_markdown(s["confusion"]), "",
    ]
    forms: dict = {}
    for r in eff:
        if not r["secondary"]:
            forms.setdefault((r["expected"], r["form"]), []).append(r["named"] == r["expected"])
    lines += ["Per hidden form: " + "; ".join(f"{c} {f}: {sum(v)}/{len(v)}" for (c, f), v in sorted(forms.items())), ""]
    lines += ["Two-effect campaigns (main + secondary → named, rank 2, SNRs):", ""]
    for r in two:
        sn = r.get("sizing", {}).get("snr", {}) if r.get("sizing") else {}
        lines.append(f"- {r['scenario']}: named {r['named']}, 2nd {r['rank2']}"
                     + (" (pair fit)" if r.get("named_secondary") == r["secondary"] else "")
                     + ", SNR " + ", ".join(f"{k} {v:.1f}" for k, v in sn.items()))
    if s.get("order_changes"):
        lines += ["", "Pair order changed by the order rule (parts' own effects in noise sigmas, or single-fit "
                  "validate scores):", ""]
        lines += [f"- {c['scenario']}: BIC order {' + '.join(c['by_bic'])} → named {c['order'][0]} first ("
                  + ", ".join(f"{k} {v:.3g}" for k, v in (c.get("scores") or c.get("effects") or {}).items())
                  + "); hidden main "
                  f"{c['expected']}" + (f", secondary {c['secondary']}" if c["secondary"] else "")
                  + (": right" if c["right"] else ": wrong") for c in s["order_changes"]]
    if s.get("gate_removals"):
        lines += ["", "Pair partner dropped by the secondary gate (dBIC > 10 over the top alone, validate gain "
                  "raised by < MIN_SECONDARY_GAIN):", ""]
        lines += [f"- {c['scenario']}: {c['partner']} (dBIC {c['delta_bic_over_top']:+.0f}, gain "
                  f"{c['score_over_top']:+.3f}); hidden secondary {c['secondary']}"
                  + (": right" if c["right"] else ": wrong") for c in s["gate_removals"]]
    if "route" in s:
        lines += ["", f"Pair route (session 6): the ineligible best single fit got its pairs in {len(s['route'])} "
                  f"campaigns, taken in {sum(c['taken'] for c in s['route'])}:", ""]
        lines += [f"- {c['scenario']}: {c['route_cause']} → " + ("taken" if c["taken"] else "not taken")
                  + f" ({c['why']}); named {c['named']} + {c['named_secondary']}, hidden {c['expected']}"
                  + (f" + {c['secondary']}" if c["secondary"] else "") + (": right" if c["right"] else ": wrong")
                  for c in s["route"]]
    if s.get("false_secondary"):
        lines += ["", "Secondary named in single-cause campaigns:", ""]
        lines += [f"- {r['scenario']}: {r['named']} + {r['named_secondary']}" for r in rows
                  if r["scenario"] in s["false_secondary"]]
    miss = [r for r in eff if r["named"] != r["expected"]]
    lines += ["", "Misses:" if miss else "Misses: none.", ""]
    lines += [f"- {r['scenario']} (SNR {r['snr_weakest_run']:.1f}) → {r['named']}: {r['reason']}" for r in miss]
    fps = [r for r in nulls if r["named"] is not None]
    lines += ["", "False positives:" if fps else "False positives: none.", ""]
    lines += [f"- {r['scenario']} → {r['named']}: {r['reason']}" for r in fps]
    sec_miss = [r for r in two if r["rank2"] != r["secondary"]]
    if sec_miss:
        lines += ["", "Secondary not ranked 2nd:", ""]
        lines += [f"- {r['scenario']}: 2nd {r['rank2']}; "
                  + ", ".join(f"{c['cause']} dBIC {c['delta_bic']:.0f}" for c in r["causes"][:4]) for r in sec_miss]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else RESULTS / "diagnose" / "diagnose_study.json"
    assert CAUSE_IDS
    print(markdown(json.loads(path.read_text())))
