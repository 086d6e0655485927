"""Exploratory, not a committed study: the same hidden truth (sized as its study sized it, on
3 runs) measured with a longer campaign. Each listed campaign of an earlier study is rebuilt
from its spec, written with ``--runs`` runs (the system's campaign conditions in their order:
2.0 m/s 1300 kg, 1.5/1500, 2.5/1400, 1.75/1100, 2.25/1200; the last round(0.4 n) validate) and
diagnosed with the current default rule. It asks whether the two-effect misses are a property
of the 3-run design (two calibrate runs, one validate run outside their speed range) rather
than of the rule.

    python -m benchmarks.diagnose_design OUT.json RUNS SPEC [SPEC ...] [--order RULE]

``--order RULE``: diagnose's pair order rule (default: its default); every row records the
validate and the effect orders of a supported pair either way (``order.alternatives``).

SPEC: ``two:S`` (two-effect scenario seed S, campaign seed 600 + S), ``null:S`` (campaign seed
2000 + S) or ``single:CAUSE:S:I`` (campaign seed 1000 + 10 S + I).
"""
from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

from benchmarks.bench_diagnose import (
    NULL_CSEED,
    RECORD_S,
    SINGLE_CSEED,
    TWO_CSEED,
    make_scenario,
    run_campaign,
)


def parse_spec(text: str) -> tuple:
    parts = text.split(":")
    if parts[0] == "two" and len(parts) == 2:
        s = int(parts[1])
        return ("two", None, s, TWO_CSEED + s)
    if parts[0] == "null" and len(parts) == 2:
        s = int(parts[1])
        return ("null", None, s, NULL_CSEED + s)
    if parts[0] == "single" and len(parts) == 4:
        s, i = int(parts[2]), int(parts[3])
        return ("single", parts[1], s, SINGLE_CSEED + 10 * s + i)
    raise SystemExit(f"error: SPEC {text!r}: expected two:S, null:S or single:CAUSE:S:I")


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    rule = None
    if "--order" in argv:
        i = argv.index("--order")
        rule = argv[i + 1] if i + 1 < len(argv) else None
        if rule not in ("element", "validate", "effect", "bic"):
            raise SystemExit(f"error: --order {rule!r}: expected element, validate, effect or bic")
        del argv[i:i + 2]
    if len(argv) < 3:
        raise SystemExit("usage: python -m benchmarks.diagnose_design OUT.json RUNS SPEC [SPEC ...]")
    out, n_runs, specs = Path(argv[0]), int(argv[1]), [parse_spec(a) for a in argv[2:]]
    rows = json.loads(out.read_text())["rows"] if out.is_file() else []
    done = {(r["scenario"], r["n_runs"], r.get("pair_order")) for r in rows}
    for spec in specs:
        scn, seed, sizing = make_scenario(spec)
        if (scn.name, n_runs, rule) in done:
            continue
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory() as tmp:
            row = run_campaign(scn, seed, tmp, n_runs=n_runs, record_s=RECORD_S, sizing=sizing, workers=1,
                               pair_order=rule)
        row["n_runs"], row["spec"], row["pair_order"] = n_runs, list(spec), rule
        rows.append(row)
        print(f"{scn.name} ({n_runs} runs): expected {row['expected']} + {row['secondary']}, named "
              f"{row['named']} + {row['named_secondary']}, 2nd {row['rank2']}, gain {row['gain']:.2f}, "
              f"{time.perf_counter() - t0:.0f} s", flush=True)
        out.write_text(json.dumps({"what": __doc__.splitlines()[0], "command":
                                   "python -m benchmarks.diagnose_design " + " ".join(argv), "rows": rows},
                                  indent=1, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
