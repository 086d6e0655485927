"""`flexland diagnose` (the shared diagnosis, unchanged) on the gear's committed synthetic
campaigns (independent Bouc-Wen truth model, cases/studies/lslg_hysteresis.py): which cause
does it name on the hysteresis campaigns, and does it stay silent on the null ones?

    python cases/studies/lslg_diagnose_campaigns.py --out cases/results/lslg_hysteresis/flexland_diagnose.json
"""
from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from flexland.api import diagnose

HERE = Path(__file__).resolve().parent
CAMPAIGNS = HERE.parent / "results" / "lslg_hysteresis" / "campaigns"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    rows = []
    for camp in sorted(p for p in CAMPAIGNS.iterdir() if (p / "campaign.toml").is_file()):
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory() as tmp:
            doc = diagnose(camp, tmp, workers=args.workers)
        rows.append({"campaign": camp.name, "hidden": "elastomer_hysteresis"
                     if camp.name.startswith("truth") else None, "named": doc["cause"],
                     "gain": doc["gain"], "second": (doc["ranking"][1]["cause"]
                                                    if len(doc["ranking"]) > 1 else None),
                     "wall_s": time.perf_counter() - t0})
        print(json.dumps(rows[-1]), flush=True)
    truth = [r for r in rows if r["hidden"]]
    null = [r for r in rows if not r["hidden"]]
    summary = {"correct": sum(r["named"] == r["hidden"] for r in truth), "n_truth": len(truth),
               "false_alarms": sum(r["named"] is not None for r in null), "n_null": len(null),
               "median_gain_correct": sorted(r["gain"] for r in truth if r["named"] == r["hidden"])[
                   len([r for r in truth if r["named"] == r["hidden"]]) // 2] if truth else None}
    Path(args.out).write_text(json.dumps({"summary": summary, "campaigns": rows}, indent=2) + "\n")
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
