"""Seed 004's 30-condition sweep and NSF surface for the three-mass, rigid-lever and
flexible-lever models, against the paper's MBDS surface (reference only). One command:

    python cases/studies/lslg_nsf.py --out cases/results/lslg_nsf [--workers 2]

Each model runs through the studies module (``cases/studies/lslg_sweep.toml``; the rigid and
flexible lever on ``cases/lslg_multibody.toml``), resumable per model directory. The NSF
form F = A [W, W^2, W^3]^T + B [v, v^2, v^3]^T + C (kN, t, m/s) is fitted with
``flexland.study.fit_surface`` (R^2 and 5-fold hold-out error). The paper's reconstructed
coefficients (A = [-42.77, 6.846, -0.2634], B = [0.3938, 4.281, 0.07878], C = 118.93,
R^2 0.9893) give the reference surface; nothing of it enters a result.
"""
from __future__ import annotations

import argparse
import csv
import json
import time
from pathlib import Path

import numpy as np

from flexland.study import build_spec, run_study
from flexland.study.response_surface import fit_surface

HERE = Path(__file__).resolve().parent
STUDY = HERE / "lslg_sweep.toml"
CASES = {"three_mass": HERE.parent / "lslg_simulink.toml", "rigid": HERE.parent / "lslg_multibody.toml",
         "flexible": HERE.parent / "lslg_multibody.toml"}
PAPER = {"A": [-42.77, 6.846, -0.2634], "B": [0.3938, 4.281, 0.07878], "C": 118.93, "r2": 0.9893,
         "source": "seed 004 §3.4.2 eq 22 (MBDS-NSF, coefficients as reconstructed in the issue)"}
W_KEY, V_KEY = "landing.landing_weight_kg", "landing.sink_velocity_m_s"


def paper_surface_kn(w_t, v):
    a, b = PAPER["A"], PAPER["B"]
    w_t, v = np.asarray(w_t, float), np.asarray(v, float)
    return PAPER["C"] + a[0] * w_t + a[1] * w_t**2 + a[2] * w_t**3 + b[0] * v + b[1] * v**2 + b[2] * v**3


def read_summary(path: Path) -> dict:
    with open(path) as fh:
        rows = [r for r in csv.DictReader(fh) if r["status"] == "ok"]
    out = {k: np.array([float(r[k]) for r in rows]) for k in (W_KEY, V_KEY, "peak_ground_force_n",
                                                               "max_overload_factor", "max_leg_bending_stress",
                                                               "wall_time_s")}
    order = np.lexsort((out[V_KEY], out[W_KEY]))
    return {k: v[order] for k, v in out.items()}


def nsf_coefficients(fit) -> dict:
    pc = fit.physical_coefficients()
    return {"A": [pc.get((p, 0), 0.0) for p in (1, 2, 3)], "B": [pc.get((0, p), 0.0) for p in (1, 2, 3)],
            "C": pc.get((0, 0), 0.0)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/lslg_nsf")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--models", default="three_mass,rigid,flexible")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    data, fits, walls = {}, {}, {}
    for model in args.models.split(","):
        spec = build_spec(str(CASES[model]), study=str(STUDY), model=model)
        t0 = time.perf_counter()
        res = run_study(spec, out / model, workers=args.workers, progress=False)
        walls[model] = {"sweep_wall_s": time.perf_counter() - t0, "n_computed": res.n_run, "workers": args.workers}
        d = read_summary(out / model / "summary.csv")
        data[model] = d
        x = np.column_stack([d[W_KEY] / 1e3, d[V_KEY]])
        fits[model] = fit_surface(x, d["peak_ground_force_n"] / 1e3, form="nsf", keys=("W_t", "v_m_s"),
                                  response="peak_ground_force_kn", folds=5)
        print(f"[nsf] {model}: {len(d[W_KEY])} samples, R^2 {fits[model].r2:.5f}, 5-fold RMSE "
              f"{fits[model].cv_rmse:.3f} kN ({walls[model]['sweep_wall_s']:.1f} s)", flush=True)
    doc = _document(data, fits, walls)
    (out / "nsf.json").write_text(json.dumps(doc, indent=2))
    _figures(out, data, fits)
    _report(out / "report.md", doc)
    print(f"wrote {out / 'report.md'}")
    return 0


def _document(data, fits, walls) -> dict:
    models = list(data)
    ref = next(iter(data.values()))
    w_t, v = ref[W_KEY] / 1e3, ref[V_KEY]
    paper = paper_surface_kn(w_t, v)
    doc = {"conditions": [{"W_t": float(a), "v_m_s": float(b)} for a, b in zip(w_t, v)],
           "paper_reference": {**PAPER, "peak_ground_force_kn_at_conditions": paper.tolist()},
           "models": {}, "wall_time": walls}
    for m in models:
        d, f = data[m], fits[m]
        F = d["peak_ground_force_n"] / 1e3
        n = d["max_overload_factor"]
        grid_w = np.unique(d[W_KEY])
        grid_v = np.unique(d[V_KEY])
        N = n.reshape(len(grid_w), len(grid_v))
        doc["models"][m] = {
            "peak_ground_force_kn": F.tolist(), "max_overload_factor": n.tolist(),
            "max_leg_bending_stress_mpa": (d["max_leg_bending_stress"] / 1e6).tolist(),
            "nsf": {**nsf_coefficients(f), "r2": f.r2, "rmse_kn": f.rmse, "cv5_rmse_kn": f.cv_rmse, "cv5_r2": f.cv_r2},
            "relative_to_paper_surface": (F / paper - 1).tolist(),
            "overload_range_over_weight_at_each_v": (N.max(axis=0) - N.min(axis=0)).tolist(),
            "overload_range_over_velocity_at_each_w": (N.max(axis=1) - N.min(axis=1)).tolist(),
            "sample_wall_s_mean": float(np.mean(d["wall_time_s"])),
        }
    if "three_mass" in data and "flexible" in data:
        r = data["three_mass"]["peak_ground_force_n"] / data["flexible"]["peak_ground_force_n"] - 1
        doc["three_mass_over_flexible"] = r.tolist()
    if "rigid" in data and "flexible" in data:
        doc["rigid_over_flexible"] = (data["rigid"]["peak_ground_force_n"] / data["flexible"]["peak_ground_force_n"] - 1).tolist()
    return doc


def _figures(out, data, fits):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    wg, vg = np.linspace(5.0, 7.35, 60), np.linspace(0.5, 3.0, 60)
    Wm, Vm = np.meshgrid(wg, vg)
    panels = [(m, fits[m].predict(np.column_stack([Wm.ravel(), Vm.ravel()])).reshape(Wm.shape)) for m in fits]
    panels.append(("paper MBDS-NSF (reference)", paper_surface_kn(Wm, Vm)))
    lo = min(p.min() for _, p in panels)
    hi = max(p.max() for _, p in panels)
    fig, axes = plt.subplots(1, len(panels), figsize=(4.8 * len(panels), 4.2), squeeze=False)
    fig.subplots_adjust(wspace=0.32)
    for ax, (name, Z) in zip(axes[0], panels):
        cs = ax.contourf(Wm, Vm, Z, levels=np.linspace(lo, hi, 21), cmap="viridis")
        ax.contour(Wm, Vm, Z, levels=np.linspace(lo, hi, 11), colors="k", linewidths=0.4)
        if name in data:
            d = data[name]
            ax.scatter(d[W_KEY] / 1e3, d[V_KEY], c="w", edgecolors="k", s=14)
            ax.set_title(f"{name}: NSF, R² = {fits[name].r2:.4f}")
        else:
            ax.set_title(name)
        ax.set(xlabel="landing weight [t]", ylabel="sink velocity [m/s]")
    fig.colorbar(cs, ax=axes[0].tolist(), label="peak ground force [kN]")
    fig.savefig(out / "nsf_contours.png", dpi=110, bbox_inches="tight")
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for m, d in data.items():
        for w in np.unique(d[W_KEY]):
            sel = d[W_KEY] == w
            axes[0].plot(d[V_KEY][sel], d["max_overload_factor"][sel], "o-" if m == "three_mass" else "s--",
                         ms=3, lw=0.8, label=f"{m} {w / 1e3:.2f} t")
    axes[0].set(xlabel="sink velocity [m/s]", ylabel="peak overload factor [g]", title="overload vs sink velocity")
    axes[0].legend(fontsize=6, ncol=3)
    if "three_mass" in data and "flexible" in data:
        r = (data["three_mass"]["peak_ground_force_n"] / data["flexible"]["peak_ground_force_n"] - 1) * 100
        d = data["flexible"]
        sc = axes[1].scatter(d[W_KEY] / 1e3, d[V_KEY], c=r, cmap="magma", s=90)
        fig.colorbar(sc, ax=axes[1], label="three-mass over flexible [%]")
        axes[1].set(xlabel="landing weight [t]", ylabel="sink velocity [m/s]",
                    title="rigid three-mass model over the flexible-lever model")
    fig.tight_layout()
    fig.savefig(out / "overload_and_flexibility.png", dpi=110)
    plt.close(fig)


def _report(path, doc):
    L = ["# Seed 004: 30-condition sweep and NSF surfaces", "",
         "Landing weight 5.00-7.35 t (Table 4) x sink velocity 0.5-3.0 m/s; three-mass model on "
         "`cases/lslg_simulink.toml`, rigid and flexible lever on `cases/lslg_multibody.toml`; studies module "
         "(`cases/studies/lslg_sweep.toml`). NSF: F = A [W, W², W³] + B [v, v², v³] + C (kN, t, m/s), "
         "least squares with `flexland.study.fit_surface`.", "",
         "## Fits", "", "| model | A | B | C | R² | 5-fold hold-out RMSE [kN] | hold-out R² |", "|---|---|---|---|---|---|---|"]
    fmt = lambda xs: "[" + ", ".join(f"{x:.4g}" for x in xs) + "]"  # noqa: E731
    for m, d in doc["models"].items():
        n = d["nsf"]
        L.append(f"| {m} | {fmt(n['A'])} | {fmt(n['B'])} | {n['C']:.4g} | {n['r2']:.5f} | {n['cv5_rmse_kn']:.3f} | "
                 f"{n['cv5_r2']:.5f} |")
    p = doc["paper_reference"]
    L.append(f"| paper MBDS (reference) | {fmt(p['A'])} | {fmt(p['B'])} | {p['C']:.5g} | {p['r2']} | – | – |")
    cond = doc["conditions"]
    L += ["", "## Peak ground force [kN] at the corners and the paper's surface there (reference)", "",
          "| W [t] | v [m/s] | " + " | ".join(doc["models"]) + " | paper surface |", "|---|---|" + "---|" * (len(doc["models"]) + 1)]
    for i, c in enumerate(cond):
        if c["W_t"] in (5.0, 7.35) and c["v_m_s"] in (0.5, 1.5, 3.0):
            L.append(f"| {c['W_t']:.2f} | {c['v_m_s']:.1f} | " + " | ".join(
                f"{d['peak_ground_force_kn'][i]:.1f} ({d['relative_to_paper_surface'][i] * 100:+.1f} %)"
                for d in doc["models"].values()) + f" | {p['peak_ground_force_kn_at_conditions'][i]:.1f} |")
    L += ["", "## Findings against the paper's", ""]
    for m, d in doc["models"].items():
        rw = max(d["overload_range_over_weight_at_each_v"])
        rv = min(d["overload_range_over_velocity_at_each_w"])
        L.append(f"- {m}: the overload factor grows with sink velocity by at least {rv:.2f} g over 0.5-3.0 m/s at every "
                 f"weight, and varies with weight by at most {rw:.2f} g at any velocity (paper: overload grows "
                 "with sink velocity, hardly with weight).")
    if "three_mass_over_flexible" in doc:
        r = np.array(doc["three_mass_over_flexible"])
        i_hf = next(i for i, c in enumerate(cond) if c["W_t"] == 7.35 and c["v_m_s"] == 3.0)
        L.append(f"- The rigid three-mass model predicts {r.min() * 100:+.1f} .. {r.max() * 100:+.1f} % relative to the "
                 f"flexible-lever model ({r[i_hf] * 100:+.1f} % at 7.35 t, 3.0 m/s). The paper's three-mass model "
                 "is up to 13.6 % above its drop test at heavy, fast landings (reference).")
    if "rigid_over_flexible" in doc:
        r = np.array(doc["rigid_over_flexible"])
        L.append(f"- Leg flexibility alone (rigid vs flexible lever, same mass distribution) moves the peak by "
                 f"{-r.max() * 100:.2f} .. {-r.min() * 100:.2f} % (flexible lower): the 40CrNiMo tube is ~35x stiffer (beam estimate) than the "
                 "ESA + tyre series spring at the wheel, so it cannot move the surface the way the paper's MBDS moves it.")
    for m, d in doc["models"].items():
        rel = np.array(d["relative_to_paper_surface"])
        L.append(f"- {m} vs the paper's MBDS surface: {rel.min() * 100:+.1f} .. {rel.max() * 100:+.1f} % over the 30 "
                 "conditions (the paper's surface is a reference, not a target).")
    wt = doc["wall_time"]
    L += ["", "## Cost", "", "| model | sweep wall time [s] | samples computed | workers | mean sample wall [s] |", "|---|---|---|---|---|"]
    for m, w in wt.items():
        L.append(f"| {m} | {w['sweep_wall_s']:.1f} | {w['n_computed']} | {w['workers']} | "
                 f"{doc['models'][m]['sample_wall_s_mean']:.2f} |")
    L += ["", "(a rerun resumes: samples already in a model directory are not recomputed, so the wall time "
          "of a resumed run is not the sweep's cost)", "",
          "![NSF contours](nsf_contours.png)", "", "![overload and flexibility](overload_and_flexibility.png)", "",
          "Made by `python cases/studies/lslg_nsf.py --out cases/results/lslg_nsf`."]
    path.write_text("\n".join(L) + "\n")


if __name__ == "__main__":
    raise SystemExit(main())
