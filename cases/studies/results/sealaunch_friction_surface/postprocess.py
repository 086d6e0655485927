"""Extremes and contour maps of the seed-002 friction study (after the sweep has run).

    python cases/studies/results/sealaunch_friction_surface/postprocess.py [STUDY_DIR]

Reads STUDY_DIR/summary.csv (default: this folder), writes ``extremes.json`` and
``roll_map.png`` here: the simulated grid as a filled contour of each response, the fitted
full cubic's contour lines over it, the grid's minimum and maximum, and the paper's Fig. 16
extremes as a labelled reference (never a result).
"""
from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import numpy as np

from flexland.study.response_surface import fit_surface

HERE = Path(__file__).resolve().parent
K1, K2 = "pad.dynamic_coefficient", "adapters.dynamic_coefficient"
RESPONSES = {"residual_roll_deg": "roll after the 14 s window [deg]",
             "roll_drift_deg_s": "roll drift over the steady period [deg/s]"}
PAPER = {"min": {"mu_1": 0.05, "mu_2": 0.40, "roll_deg": 0.08},
         "max": {"mu_1": 0.20, "mu_2": 0.14, "roll_deg": 0.14}}   # seed 002 Sec. 4.3.3


def load(study_dir: Path):
    with open(study_dir / "summary.csv") as fh:
        rows = [r for r in csv.DictReader(fh) if r["status"] == "ok"]
    x = np.array([[float(r[K1]), float(r[K2])] for r in rows])
    return x, {k: np.array([float(r[k]) for r in rows]) for k in RESPONSES}, rows


def extremes(x, y) -> dict:
    i, j = int(np.argmin(y)), int(np.argmax(y))
    return {"min": {"mu_1": x[i, 0], "mu_2": x[i, 1], "value": y[i]},
            "max": {"mu_1": x[j, 0], "mu_2": x[j, 1], "value": y[j]},
            "mean": float(y.mean()), "std": float(y.std()),
            "max_over_min": float(y[j] / y[i]) if y[i] != 0 else None}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    study_dir = Path(argv[0]) if argv else HERE
    x, ys, rows = load(study_dir)
    out = {"n_ok": len(rows), "paper_fig16_reference": PAPER, "responses": {}}
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(RESPONSES), figsize=(13, 5))
    for ax, (key, label) in zip(axes, RESPONSES.items()):
        y = ys[key]
        fit = fit_surface(x, y, "cubic", (K1, K2), key)
        ex = extremes(x, y)
        g1, g2 = np.unique(x[:, 0]), np.unique(x[:, 1])
        grid = np.full((g2.size, g1.size), np.nan)
        for (a, b), v in zip(x, y):
            grid[np.searchsorted(g2, b), np.searchsorted(g1, a)] = v
        A, B = np.meshgrid(g1, g2)
        cs = ax.contourf(A, B, grid, levels=24, cmap="viridis")
        fig.colorbar(cs, ax=ax, label=label)
        Z = fit.predict(np.column_stack([A.ravel(), B.ravel()])).reshape(A.shape)
        ax.contour(A, B, Z, levels=10, colors="w", linewidths=0.6)
        ax.plot(ex["min"]["mu_1"], ex["min"]["mu_2"], "bv", ms=9, label="min (this model)")
        ax.plot(ex["max"]["mu_1"], ex["max"]["mu_2"], "r^", ms=9, label="max (this model)")
        ax.plot(PAPER["min"]["mu_1"], PAPER["min"]["mu_2"], "wv", mfc="none", ms=11,
                label="paper's min (reference)")
        ax.plot(PAPER["max"]["mu_1"], PAPER["max"]["mu_2"], "w^", mfc="none", ms=11,
                label="paper's max (reference)")
        ax.set_xlabel("mu_1 launchpad-vehicle (dynamic)")
        ax.set_ylabel("mu_2 adapters-guideways (dynamic)")
        ax.set_title(f"{key}: simulated grid, cubic fit R2 = {fit.r2:.3f}")
        ax.legend(fontsize=7, loc="center right", framealpha=0.6)
        out["responses"][key] = {**ex, "cubic_r2": fit.r2, "cubic_cv_r2": fit.cv_r2,
                                 "cubic_rmse": fit.rmse, "equation": fit.equation()}
    fig.tight_layout()
    fig.savefig(HERE / "roll_map.png", dpi=110)
    (HERE / "extremes.json").write_text(json.dumps(out, indent=1, default=float))
    print(json.dumps(out["responses"], indent=1, default=float))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
