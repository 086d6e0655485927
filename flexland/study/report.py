"""``DIR/report.md`` of a study: what ran, metric statistics, failures, response surfaces."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from flexland.errors import UserInputError
from flexland.study.response_surface import fit_surface, plot_surface
from flexland.study.stats import exceedance, plot_distributions
from flexland.study.store import METRIC_UNITS, _atomic_write_text, metric_names, metric_units


def surface_data(spec, records: dict, keys, response: str):
    """(x, y) of the ok samples for ``response`` over ``keys``."""
    idx = [spec.design.keys.index(k) for k in keys]
    rows = [(spec.design.values[i, idx], r["metrics"].get(response, np.nan))
            for i, r in sorted(records.items()) if r["status"] == "ok"]
    if not rows:
        return np.zeros((0, len(idx))), np.zeros(0)
    return np.array([r[0] for r in rows], float), np.array([r[1] for r in rows], float)


def fit_study_surfaces(spec, records: dict, out_dir: Path, surfaces) -> list[dict]:
    """Fit and plot every requested surface; a surface that cannot be fitted is reported."""
    out = []
    for n, s in enumerate(surfaces):
        keys = tuple(s.keys) or tuple(k for k in spec.design.keys if k != spec.seed_key)
        x, y = surface_data(spec, records, keys, s.response)
        entry = {"form": s.form, "response": s.response, "keys": list(keys)}
        try:
            if s.response not in metric_names(records.values()):
                raise UserInputError(f"unknown response {s.response!r}")
            fit = fit_surface(x, y, s.form, keys, s.response, seed=spec.design.seed or 0)
        except UserInputError as exc:
            entry["error"] = str(exc)
            out.append(entry)
            continue
        fig = f"surface_{n}_{s.response}_{s.form}.png"
        plot_surface(fit, x, y, out_dir / fig, unit=metric_units(records.values()).get(s.response, ""))
        entry.update(fit.summary())
        entry["figure"] = fig
        out.append(entry)
    return out


def write_report(outcome, spec) -> dict:
    out_dir = Path(outcome.out_dir)
    records = outcome.records
    n = spec.design.n_samples
    metrics = metric_names(records.values())
    lines = [f"# Study `{spec.name}`", "",
             f"- base case: `{spec.case_path}`, model `{spec.model}`",
             f"- design: {spec.design.method}, {n} samples"
             + (f", seed {spec.design.seed}" if spec.design.seed is not None else ""),
             f"- status: {outcome.n_ok} ok, {outcome.n_failed} failed, "
             f"{n - len(records)} pending; {outcome.n_run} computed in the last call "
             f"({outcome.executor} executor, {outcome.wall_time_s:.1f} s)",
             f"- fixed overrides: `{json.dumps(spec.fixed)}`" if spec.fixed else "- fixed "
             "overrides: none", "", "## Varied keys", "", "| key | design |", "|---|---|"]
    lines += [f"| `{k}` | {spec.design.description.get(k, '')} |" for k in spec.design.keys]
    ref = spec.reference
    lines += ["", "## Metrics over ok samples", "",
              "| metric | unit | min | p05 | median | mean | p95 | max | std |"
              + (" reference |" if ref else ""),
              "|---" * (9 + bool(ref)) + "|"]
    ok = [r for r in records.values() if r["status"] == "ok"]
    units = metric_units(records.values())
    columns = {}
    for m in metrics:
        v = np.array([r["wall_time_s"] if m == "wall_time_s" else r["metrics"].get(m, np.nan)
                      for r in ok], float)
        v = v[np.isfinite(v)]
        if not v.size:
            continue
        columns[m] = v
        q = np.percentile(v, [5, 50, 95])
        lines.append(f"| {m} | {units.get(m, '')} | {v.min():.5g} | {q[0]:.5g} | {q[1]:.5g} | "
                     f"{v.mean():.5g} | {q[2]:.5g} | {v.max():.5g} | {v.std():.3g} |"
                     + (f" {ref[m]:.5g} |" if m in ref else (" |" if ref else "")))
    files = {}
    if spec.limits or spec.design.method in ("mc", "lhs"):
        files.update(_distribution_section(lines, spec, columns, outcome, units, out_dir))
    failed = sorted((i, r) for i, r in records.items() if r["status"] == "failed")
    if failed:
        lines += ["", f"## Failed samples ({len(failed)})", ""]
        lines += [f"- sample {i} `{json.dumps(r.get('inputs', {}))}`: {r['reason']}"
                  for i, r in failed[:20]]
        if len(failed) > 20:
            lines.append(f"- … {len(failed) - 20} more in summary.csv")
    if spec.surfaces:
        fits = fit_study_surfaces(spec, records, out_dir, spec.surfaces)
        lines += ["", "## Response surfaces", ""]
        for f in fits:
            if "error" in f:
                lines.append(f"- {f['form']} fit of {f['response']}: not fitted ({f['error']})")
                continue
            cv = (f"{f['folds']}-fold hold-out RMSE {f['cv_rmse']:.4g} (Q² {f['cv_r2']:.4f})"
                  if f["folds"] else "too few samples for a hold-out")
            lines += [f"### {f['response']} — {f['form']} over {', '.join(f['keys'])}", "",
                      f"R² = {f['r2']:.5f}, RMSE {f['rmse']:.4g}, {cv}; {f['n_samples']} "
                      f"samples, {f['n_terms']} terms.", "", f"`{f['equation']}`", "",
                      f"![{f['response']}]({f['figure']})", ""]
        files["surfaces_json"] = out_dir / "surfaces.json"
        _atomic_write_text(files["surfaces_json"], json.dumps(fits, indent=1))
    lines += ["", "Files: `summary.csv`, `results.nc` (xarray/NetCDF4), `journal.jsonl` "
              "(per-sample records), `study.json`.", ""]
    files["report_md"] = out_dir / "report.md"
    _atomic_write_text(files["report_md"], "\n".join(lines))
    return files


def _distribution_section(lines, spec, columns, outcome, units, out_dir) -> dict:
    """Exceedance probabilities of the design limits and the metric histograms."""
    shown = [m for m in columns if m != "wall_time_s"]
    limits = list(spec.limits)
    stats = {"n_samples": spec.design.n_samples, "n_ok": outcome.n_ok,
             "n_failed": outcome.n_failed, "limits": []}
    lines += ["", "## Distributions and design limits", ""]
    if limits:
        lines += ["| limit (acceptable) | exceeded | P(exceed) | 95 % interval | "
                  "P if failed samples exceed |", "|---|---|---|---|---|"]
        for lim in limits:
            if lim.metric not in columns:
                lines.append(f"| {lim.text()} | metric not computed | | | |")
                continue
            e = exceedance(lim, columns[lim.metric], outcome.n_failed)
            stats["limits"].append(e)
            lines.append(f"| {e['limit']} | {e['n_exceed']} of {e['n_ok']} | "
                         f"{e['p_exceed']:.4f} | {e['ci95'][0]:.4f}–{e['ci95'][1]:.4f} | "
                         f"{e['p_exceed_if_failed']:.4f} |")
        lines.append("")
    fig = "distributions.png"
    if shown:
        plot_distributions({m: columns[m] for m in shown}, limits, out_dir / fig, units,
                           spec.reference)
        lines += [f"![metric distributions]({fig})", ""]
    path = out_dir / "statistics.json"
    _atomic_write_text(path, json.dumps(stats, indent=1))
    return {"statistics_json": path, "distributions_png": out_dir / fig}
