"""Flexible sea-landing Monte Carlo (issue 16 item 3): the 200 samples of the rigid study
cases/studies/rlv_sea_mc.toml with --model flexible, each over its own impact window.

    python cases/studies/rlv_sea_mc_flexible.py --workers 2            # resumes if rerun
    python cases/studies/rlv_sea_mc_flexible.py --post-only            # tables from what is done
    python cases/studies/rlv_sea_mc_flexible.py --smoke --out DIR      # 2 samples, 0.01 s (CI)

Inputs (results under cases/studies/results/rlv_sea_mc_flexible/):
- ``rigid_window/``: the rigid window study (cases/studies/rlv_sea_mc_window.toml: the same
  samples, rigid, first 2.0 s, with the TIME of every headline peak);
- ``../rlv_sea_mc/rigid/summary.csv``: the committed rigid study (runs to the outcome).

Window of sample i: W_i = min(2.0, t_last + max(0.1 s, 0.1 t_last)), t_last = the latest of the
rigid peak times of accel, strut load and stroke (envelopes over the legs). The 0.1 s margin
covers the flexible peaks' shift against the rigid ones (nominal case: +6 ms accel, +22 ms
strut load, -16 ms stroke). Checks written to ``flexible_tables.md``: the rigid 2.0 s peaks
equal the full-run peaks (so the rigid peaks lie in 2.0 s), and every flexible peak lies
before W_i - 0.01 s (a peak at the window's end is counted and listed, not hidden).
Outcome (settled / tipped) and the stability margin come from the rigid long runs.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
STUDY = HERE / "rlv_sea_mc_flexible.toml"
RESULTS = HERE / "results" / "rlv_sea_mc_flexible"
RIGID_FULL = HERE / "results" / "rlv_sea_mc" / "rigid" / "summary.csv"
WINDOW_MAX_S = 2.0       # length of the rigid window runs (rlv_sea_mc_window.toml)
MARGIN_S, MARGIN_REL = 0.1, 0.1
SAME_PEAK = 1e-3         # rigid 2.0 s peak = full-run peak within this (relative)
END_GUARD_S = 0.01       # a flexible peak later than W_i - this is "at the window's end"
PEAKS = ("peak_accel_g", "peak_strut_force_n", "max_stroke_m")
TIMES = {"peak_accel_g": "tmax_accel", "peak_strut_force_n": "tmax_strut_force",
         "max_stroke_m": "tmax_stroke"}
LIMITS = {"peak_accel_g": (4.0, ">=", "accel >= 4 g"),
          "peak_strut_force_n": (1.8e5, ">=", "strut load >= 180 kN"),
          "max_stroke_m": (0.185, ">", "stroke > 185 mm (end stop)")}


def read_rows(path: Path) -> dict[int, dict]:
    with path.open() as fh:
        return {int(r["sample"]): r for r in csv.DictReader(fh)}


def read_journal(path: Path) -> dict[int, dict]:
    """Rows (metrics + inputs + status + times) of a study's journal: readable while the study
    runs or after it was stopped (summary.csv is written at the end)."""
    rows = {}
    for line in path.read_text().splitlines():
        try:
            rec = json.loads(line)
        except ValueError:
            continue  # a line cut by a kill
        if isinstance(rec, dict) and "sample" in rec:
            rows[int(rec["sample"])] = {**{k: str(v) for k, v in rec.get("inputs", {}).items()},
                                        **{k: str(v) for k, v in rec.get("metrics", {}).items()},
                                        "status": rec["status"], "reason": rec.get("reason", ""),
                                        "wall_time_s": str(rec.get("wall_time_s")),
                                        "cpu_time_s": str(rec.get("cpu_time_s"))}
    return rows


def windows_from_rigid(window_rows: dict, full_rows: dict, n: int) -> tuple[np.ndarray, list]:
    """Per-sample window W_i and, per sample, whether its rigid 2.0 s peaks equal the full-run
    peaks (relative SAME_PEAK; the 2.0 s and the full runs take different adaptive-step paths,
    which moves equal peaks by up to ~1e-4): then every rigid peak lies inside 2.0 s. A
    larger difference means that peak comes after 2.0 s in the rigid run (a later rocking
    impact): that sample's flexible value is the window's, listed as such."""
    w, inside = np.full(n, WINDOW_MAX_S), []
    for i in range(n):
        r, f = window_rows.get(i), full_rows.get(i)
        if r is None or r["status"] != "ok":
            raise SystemExit(f"rigid window study: sample {i} missing or failed; run "
                             "flexland sweep --study cases/studies/rlv_sea_mc_window.toml first")
        t_last = max(float(r[TIMES[k]]) for k in PEAKS)
        w[i] = min(WINDOW_MAX_S, t_last + max(MARGIN_S, MARGIN_REL * t_last))
        same = f is not None and f["status"] == "ok" and all(
            abs(float(r[k]) / float(f[k]) - 1.0) <= SAME_PEAK for k in PEAKS)
        inside.append(bool(same))
    return np.round(w, 4), inside


def flexible_spec(windows: np.ndarray | None, smoke: bool, sets=()):
    """The study of rlv_sea_mc_flexible.toml with the per-sample window as a design column."""
    from flexland.study import design as D
    from flexland.study.spec import build_spec

    spec = build_spec(study=str(STUDY), sets=list(sets), mc=2 if smoke else None)
    des = spec.design
    if windows is None:
        windows = np.full(des.n_samples, 0.01)
    des = D.Design(des.method, des.keys + ("simulation.end_time_s",),
                   np.column_stack([des.values, windows[:des.n_samples]]), des.seed,
                   {**des.description, "simulation.end_time_s": "impact window of the sample "
                    "(rigid peak times + margin, rlv_sea_mc_flexible.py)"})
    return dataclasses.replace(spec, design=des)


def wilson_text(k: int, n: int) -> str:
    from flexland.study.stats import wilson

    lo, hi = wilson(k, n)
    return f"{k} / {n} | {k / n:.3f} | {lo:.3f}-{hi:.3f}"


def exceeds(v: float, key: str) -> bool:
    lim, op, _ = LIMITS[key]
    return v >= lim if op == ">=" else v > lim


def tables(out: Path, full_rows: dict, inside: list | None, wall_s: float | None,
           n_design: int) -> str:
    flex = read_journal(out / "flexible" / "journal.jsonl")
    ok = sorted(i for i, r in flex.items() if r["status"] == "ok")
    failed = sorted(i for i, r in flex.items() if r["status"] == "failed")
    n_all = n_design
    lines = [f"# Flexible sea Monte Carlo (rlv_sea_mc_flexible): {len(ok)} of {n_all} samples ok, "
             f"{len(failed)} failed, {n_all - len(ok) - len(failed)} not run", ""]
    if not ok:
        return "\n".join(lines)
    fv = {k: np.array([float(flex[i][k]) for i in ok]) for k in PEAKS}
    rv = {k: np.array([float(full_rows[i][k]) for i in ok]) for k in PEAKS}
    win = np.array([float(flex[i]["simulation.end_time_s"]) for i in ok])
    wall = np.array([float(flex[i]["wall_time_s"]) for i in ok])
    cpu = np.array([float(flex[i]["cpu_time_s"]) for i in ok])
    at_end = {k: [i for i, t, w in zip(ok, (float(flex[j][TIMES[k]]) for j in ok), win)
                  if t > w - END_GUARD_S] for k in PEAKS}
    lines += [f"Windows: median {np.median(win):.3f} s, p05-p95 {np.percentile(win, 5):.3f}-"
              f"{np.percentile(win, 95):.3f} s, max {win.max():.3f} s; sample CPU time median "
              f"{np.median(cpu):.1f} s (sum {cpu.sum():.0f} s), wall time median {np.median(wall):.1f} s"
              + (f"; study wall time {wall_s:.0f} s" if wall_s else "") + ".", ""]
    if inside is not None:
        n_in = sum(inside[i] for i in ok)
        lines.append(f"Rigid 2.0 s peaks equal to the full-run peaks (rel. 1e-3): {n_in} / {len(ok)} "
                     "samples (their rigid peaks lie inside the 2.0 s runs that set the windows); "
                     "not equal (a rigid peak after 2.0 s): samples "
                     f"{[i for i in ok if not inside[i]]}.")
    lines += ["Flexible peaks later than W_i - 0.01 s (at the window's end): "
              + ", ".join(f"{k} {len(v)}" + (f" (samples {v[:8]})" if v else "")
                          for k, v in at_end.items()), "",
              "| metric | flexible p05 | median | p95 | max | rigid (same samples) median | p95 | max "
              "| flexible / rigid - 1, median of pairs | p05-p95 of pairs |", "|---" * 10 + "|"]
    scale = {"peak_accel_g": 1.0, "peak_strut_force_n": 1e-3, "max_stroke_m": 1e3}
    unit = {"peak_accel_g": "g", "peak_strut_force_n": "kN", "max_stroke_m": "mm"}
    for k in PEAKS:
        s, f, r = scale[k], fv[k], rv[k]
        d = f / r - 1.0
        lines.append(f"| {k} [{unit[k]}] | {s * np.percentile(f, 5):.3g} | {s * np.median(f):.4g} | "
                     f"{s * np.percentile(f, 95):.4g} | {s * f.max():.4g} | {s * np.median(r):.4g} | "
                     f"{s * np.percentile(r, 95):.4g} | {s * r.max():.4g} | {100 * np.median(d):+.1f} % | "
                     f"{100 * np.percentile(d, 5):+.1f} to {100 * np.percentile(d, 95):+.1f} % |")
    late = {i for v in at_end.values() for i in v}
    clean = np.array([(inside is None or inside[i]) and i not in late for i in ok])
    for title, mask in (("all ok samples", np.ones(len(ok), bool)),
                        ("samples whose rigid and flexible peaks all lie inside the windows", clean)):
        m = int(mask.sum())
        lines += ["", f"Exceedance, {title} (N = {m}; rigid = the committed full-run rigid study):", "",
                  "| event | flexible: exceeded | P | 95 % Wilson | rigid, same samples: exceeded | P "
                  "| 95 % Wilson | flexible only | rigid only |", "|---" * 9 + "|"]
        if not m:
            continue
        for k in PEAKS:
            ef = np.array([exceeds(v, k) for v in fv[k][mask]])
            er = np.array([exceeds(v, k) for v in rv[k][mask]])
            lines.append(f"| {LIMITS[k][2]} | {wilson_text(int(ef.sum()), m)} | "
                         f"{wilson_text(int(er.sum()), m)} | {int((ef & ~er).sum())} | "
                         f"{int((er & ~ef).sum())} |")
    doc = {"n_ok": len(ok), "n_failed": len(failed), "n_design": n_all, "samples_ok": ok,
           "windows_s": win.tolist(), "cpu_time_s": cpu.tolist(), "peak_at_window_end": at_end,
           "flexible": {k: fv[k].tolist() for k in PEAKS}, "rigid_full_run": {k: rv[k].tolist() for k in PEAKS},
           "rigid_peaks_inside_2s": None if inside is None else [inside[i] for i in ok],
           "study_wall_time_s": wall_s}
    (out / "flexible_tables.json").write_text(json.dumps(doc, indent=1))
    scatter(out / "flexible_vs_rigid.png", fv, rv, scale, unit, len(ok))
    text = "\n".join(lines) + "\n"
    (out / "flexible_tables.md").write_text(text)
    return text


def scatter(path: Path, fv: dict, rv: dict, scale: dict, unit: dict, n: int) -> None:
    """Flexible vs rigid peak of every sample, with the design limit of each metric."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for ax, k in zip(axes, PEAKS):
        r, f = scale[k] * rv[k], scale[k] * fv[k]
        lo, hi = min(r.min(), f.min()), max(r.max(), f.max())
        ax.plot([lo, hi], [lo, hi], "k-", lw=0.8, label="flexible = rigid")
        ax.scatter(r, f, s=10)
        lim = scale[k] * LIMITS[k][0]
        ax.axhline(lim, color="r", lw=0.8, ls="--", label="design limit")
        ax.axvline(lim, color="r", lw=0.8, ls="--")
        ax.set_xlabel(f"rigid (full run) {k} [{unit[k]}]")
        ax.set_ylabel(f"flexible (window) [{unit[k]}]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Sea Monte Carlo, same samples (N = {n}): flexible vs rigid peaks", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(RESULTS))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--smoke", action="store_true", help="2 samples, 0.01 s windows (CI)")
    ap.add_argument("--post-only", action="store_true", help="only the tables of finished samples")
    ap.add_argument("--set", action="append", default=[], help="extra KEY=VALUE for every sample")
    a = ap.parse_args(argv)
    from flexland.study.run import run_study

    out = Path(a.out)
    full_rows = read_rows(RIGID_FULL)
    windows = inside = None
    if not a.smoke:
        window_rows = read_rows(out / "rigid_window" / "summary.csv")
        windows, inside = windows_from_rigid(window_rows, full_rows, 200)
    spec = flexible_spec(windows, a.smoke, a.set)
    wall = None
    if not a.post_only:
        t0, load0, start = time.perf_counter(), os.getloadavg(), time.strftime("%H:%M:%S")
        run_study(spec, out / "flexible", workers=a.workers, progress=not a.smoke)
        wall = time.perf_counter() - t0
        (out / "flexible" / "last_call.json").write_text(json.dumps(
            {"start_utc": start, "end_utc": time.strftime("%H:%M:%S"), "wall_s": wall,
             "load_average_start": load0, "load_average_end": os.getloadavg(),
             "workers": a.workers, "exudyn_module": os.environ.get("EXUDYN_MODULE", "")}))
    last = out / "flexible" / "last_call.json"
    if wall is None and last.is_file():
        wall = json.loads(last.read_text())["wall_s"]
    text = tables(out, full_rows, inside, wall, spec.design.n_samples)
    if not a.smoke:
        print(text)
    return 0


if __name__ == "__main__":
    # exudyn's module without range checks: same results, ~18 % less CPU (the workers inherit it)
    os.environ.setdefault("EXUDYN_MODULE", "fast")
    sys.exit(main())
