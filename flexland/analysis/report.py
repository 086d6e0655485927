"""Rigid-vs-flexible comparison: numbers (comparison.json), words and figures (report.md)."""
from __future__ import annotations

from pathlib import Path

from flexland.analysis.metrics import headline_metrics
from flexland.analysis.plots import plot_channels
from flexland.results import Result, write_json
from flexland.systems.registry import get_system

def model_metrics(result: Result, spec, lowpass_hz: float | None = None) -> dict:
    """The spec's headline metrics of one run (leg No. 1 for landers) with their times and
    onset times; with ``lowpass_hz`` the filterable ones (accelerations, loads) first pass
    the sensor low-pass a drop test applies (``flexland.analysis.metrics.lowpass``)."""
    return headline_metrics(result, spec, lowpass_hz)


def table_metrics(spec) -> list:
    return [m for m in spec.headline if m.in_table]


def relative_errors(models: dict, reference: dict | None, spec) -> dict | None:
    if not reference:
        return None
    keys = [m.key for m in spec.headline]
    return {name: {k: (m[k] - reference[k]) / reference[k] for k in keys
                   if reference.get(k) not in (None, 0) and k in m}
            for name, m in models.items()}


def build_comparison(case_name: str, models: dict, reference: dict | None, spec, extra=None) -> dict:
    """comparison.json: models, the labelled reference column, relative errors."""
    ref = {m.key: reference.get(m.key) for m in table_metrics(spec)} if reference else None
    doc = {"case": case_name, "models": models, "reference": ref,
           "relative_error": relative_errors(models, ref, spec)}
    if reference:
        doc["reference_source"] = reference.get("source", "")
        doc["reference_note"] = reference.get("note", "")
    if extra:
        doc.update(extra)
    return doc


def fmt_metric(metric, value: float | None) -> str:
    if value is None:
        return "–"
    return f"{value * metric.display_scale:.3g}"


def table_markdown(doc: dict, spec) -> list[str]:
    names = list(doc["models"])
    ref = doc["reference"]
    head = "| quantity | " + " | ".join(names) + (" | test (reference) |" if ref else " |")
    lines = [head, "|---|" + "---|" * (len(names) + (1 if ref else 0))]
    for m in table_metrics(spec):
        cells = []
        for n in names:
            v = doc["models"][n][m.key]
            err = (doc["relative_error"] or {}).get(n, {}).get(m.key)
            cells.append(fmt_metric(m, v) + (f" ({err * 100:+.1f} %)" if err is not None else ""))
        row = f"| {m.label} [{m.shown_unit}] | " + " | ".join(cells)
        lines.append(row + (f" | {fmt_metric(m, ref.get(m.key))} |" if ref else " |"))
    return lines


def limit_lines(models: dict, limits: dict, spec) -> list[str]:
    """``limits``: {[limits] key: max allowed value in the metric's unit}."""
    lines = []
    for key, lim in limits.items():
        metric = spec.headline_metric(spec.limits[key])
        shown = metric.display_scale if metric.unit != "N" else 1e-3
        unit = metric.shown_unit if metric.unit != "N" else "kN"
        for n, m in models.items():
            ok = m[metric.key] <= lim
            lines.append(f"- {metric.label} ({n}): {m[metric.key] * shown:.4g} {unit} vs limit "
                         f"{lim * shown:.4g} {unit}: {'OK' if ok else 'EXCEEDED'}")
    return lines


def verdict(models: dict, spec) -> str:
    if "rigid" not in models or "flexible" not in models:
        return ""
    r, f = models["rigid"], models["flexible"]
    parts = []
    for m in table_metrics(spec):
        change = (f[m.key] - r[m.key]) / r[m.key]
        parts.append(f"{m.label.lower()} {change * 100:+.1f} %")
    text = "Flexibility changes " + ", ".join(parts) + " relative to the rigid model"
    onset = next((m for m in spec.headline if m.onset), None)
    key = f"{onset.key}_rise_time_s" if onset else None
    if key and key in r and key in f:
        d = (f[key] - r[key]) * 1e3
        text += (f"; the {onset.label.lower().replace('peak ', '')} onset (time to half peak) is "
                 f"{abs(d):.1f} ms {'later' if d >= 0 else 'earlier'} with flexible structure")
    return text + "."


def write_report(out_dir: str | Path, doc: dict, results: dict, spec, *, title: str,
                 limits: dict | None = None, notes: list[str] = (), sections: list[str] = (),
                 t_max_s: float | None = None, channels=None) -> Path:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    channels = channels or [c for c in spec.plot_channels
                            if all(c in r.channels for r in results.values())]
    t_end = max(float(r.time_s[-1]) for r in results.values())
    plot_channels(results, out / "comparison.png", channels, title=title, t_max_s=t_max_s,
                  zoom_s=0.1 if t_end > 0.3 else None)
    lines = [f"# {title}", "", *table_markdown(doc, spec), ""]
    if doc.get("reference_source"):
        lines += [f"Reference column: {doc['reference_source']} (measured values, used only as "
                  "the reference; never as a result).", ""]
    v = verdict(doc["models"], spec)
    if v:
        lines += ["## Verdict", "", v, ""]
    if limits:
        lines += ["## Design limits", "", *limit_lines(doc["models"], limits, spec), ""]
    for s in sections:
        lines += [s, ""]
    if notes:
        lines += ["## Notes", "", *[f"- {n}" for n in notes], ""]
    lines += ["## Time histories", "", "![rigid vs flexible](comparison.png)", ""]
    write_json(out / "comparison.json", doc)
    path = out / "report.md"
    path.write_text("\n".join(lines))
    return path


def write_calibration_report(out_dir: str | Path, doc: dict) -> Path:
    """report.md + calibration.json for a calibrate-on-one / predict-the-others study."""
    spec = get_system(doc["system"])
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "calibration.json", doc)
    cal = doc["calibration"]
    lp = doc.get("lowpass_hz")
    lines = [f"# Calibrated on {Path(doc['calibration_case']).stem}, predicted the others "
             f"({doc['model']} model)", "",
             (f"Model peaks of acceleration and strut load after a {lp:g} Hz sensor low-pass "
              "(the same conditioning assumed for the test); stroke unfiltered." if lp else
              "Model peaks from raw samples."), "", "## Fitted parameters", "",
             "| key | fitted | bounds | meaning |", "|---|---|---|---|"]
    for p in doc["parameters"]:
        lines.append(f"| `{p['key']}` | {p['fitted']:.4g} | {p['lower']:.3g} – {p['upper']:.3g} "
                     f"| {p['meaning']} |")
    lines += ["", f"Calibration used {cal['n_simulations']} simulations.", "",
              "## Errors against the test (reference) values", "",
              "| case | quantity | test | nominal model (error) | calibrated model (error) |",
              "|---|---|---|---|---|"]
    rows = [(Path(doc["calibration_case"]).stem + " (calibration)", cal["reference"],
             cal["nominal"], cal["nominal_relative_error"], cal["fitted"],
             cal["fitted_relative_error"])]
    for src, p in doc["predictions"].items():
        rows.append((Path(src).stem + " (prediction)", p["reference"], p["nominal"],
                     p["nominal_relative_error"], p["predicted"], p["predicted_relative_error"]))
    for name, ref, nom, nerr, fit, ferr in rows:
        for m in table_metrics(spec):
            key = m.key
            if key not in ref:
                continue
            n = f"{fmt_metric(m, nom[key])} " if nom else ""
            f = f"{fmt_metric(m, fit[key])} " if fit else ""
            lines.append(f"| {name} | {m.label} [{m.shown_unit}] | {fmt_metric(m, ref[key])} | "
                         f"{n}({nerr[key] * 100:+.1f} %) | {f}({ferr[key] * 100:+.1f} %) |")
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path
