"""Are the results of two revisions the same? Runs every case of ``cases/`` (rigid model for
the whole case, flexible for the first 0.06 s) in both revisions and writes the largest
relative channel difference per case and model.

    .venv/bin/python tools/compare_revisions.py OLD_REV NEW_REV --out FILE.json

Each revision is checked out in a temporary git worktree and run in a subprocess with that
tree first on the path; both share one Craig-Bampton cache directory, so the flexible runs use
the same reduced bodies (a fresh gmsh mesh differs by ~1e-10 m between runs).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
FLEX_END_S = 0.06
DUMP = r'''
import sys, numpy as np
root, out, names = sys.argv[1], sys.argv[2], sys.argv[3].split(",")
sys.path.insert(0, root)
from flexland.case import load_case
try:
    from flexland.analysis.runs import simulate
except ImportError:   # revisions before the registry
    from flexland.engine.base import simulate
data = {}
for c in names:
    for model, ov in (("rigid", {}), ("flexible", {"simulation.end_time_s": %r})):
        r = simulate(load_case(f"{root}/cases/{c}.toml", ov), model=model)
        data[f"{c}|{model}|time"] = r.time_s
        for k, v in r.channels.items():
            data[f"{c}|{model}|{k}"] = np.asarray(v)
np.savez(out, **data)
''' % FLEX_END_S


def dump(rev: str, names: list[str], tmp: Path, env: dict) -> dict:
    tree = tmp / f"tree_{rev}"
    subprocess.run(["git", "-C", str(REPO), "worktree", "add", "-q", "--detach", str(tree), rev], check=True)
    try:
        out = tmp / f"{rev}.npz"
        subprocess.run([sys.executable, "-c", DUMP, str(tree), str(out), ",".join(names)],
                       check=True, cwd=tree, env={**env, "PYTHONPATH": str(tree)})
        return dict(np.load(out))
    finally:
        subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force", str(tree)], check=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--out", required=True)
    ap.add_argument("--cases", default="drop_rig,rlv_all_legs,rlv_1_2_1,rlv_2_2,rlv_sea_1_2_1")
    args = ap.parse_args(argv)
    names = args.cases.split(",")
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "FLEXLAND_CACHE_DIR": str(Path(tmp) / "cb"), "MPLBACKEND": "Agg"}
        old = dump(args.old, names, Path(tmp), env)
        new = dump(args.new, names, Path(tmp), env)
    rows = {}
    for key, a in old.items():
        case_model = "|".join(key.split("|")[:2])
        row = rows.setdefault(case_model, {"max_relative_difference": 0.0, "channels_compared": 0,
                                           "channels_missing_in_new": []})
        b = new.get(key)
        if b is None or b.shape != a.shape:
            row["channels_missing_in_new"].append(key.split("|")[2])
            continue
        scale = max(float(np.abs(a).max()), 1e-30)
        row["max_relative_difference"] = max(row["max_relative_difference"],
                                             float(np.abs(a - b).max()) / scale)
        row["channels_compared"] += 1
    doc = {"old": args.old, "new": args.new, "flexible_end_time_s": FLEX_END_S,
           "definition": "max over channels and samples of |new - old| / max |old|", "cases": rows}
    Path(args.out).write_text(json.dumps(doc, indent=2) + "\n")
    worst = max(r["max_relative_difference"] for r in rows.values())
    print(f"{len(rows)} case/model pairs, worst relative difference {worst:.3g}; wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
