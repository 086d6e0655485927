"""Rigid-vs-flexible comparison: numbers (comparison.json), words and figures (report.md)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from flexland.metrics import G0, lowpass, peak
from flexland.plots import plot_channels
from flexland.results import Result, write_json

METRICS = {  # comparison key -> (channel, scale SI->display, display unit, label)
    "peak_accel_g": ("accel", 1.0, "g", "Peak vertical acceleration"),
    "peak_strut_force_n": ("strut_force", 1e-5, "1e5 N", "Peak main-strut load"),
    "max_stroke_m": ("stroke", 1e3, "mm", "Maximum buffer stroke"),
}


def model_metrics(result: Result, lowpass_hz: float | None = None) -> dict:
    """Table-2 metrics (leg No. 1 for landers) plus further channel peaks; with
    ``lowpass_hz`` the acceleration and strut load are first passed through the same sensor
    low-pass a drop test applies (no-overshoot Gaussian, ``flexland.metrics.lowpass``)."""
    t = result.time_s

    def sig(name):
        y = result[name]
        return y if lowpass_hz is None else lowpass(t, y, lowpass_hz)

    m = {"peak_accel_g": peak(t, sig("accel"))[0] / G0,
         "peak_strut_force_n": peak(t, sig("strut_force"))[0],
         "max_stroke_m": peak(t, result["stroke"])[0]}
    if "ground_force" in result.channels:
        m["peak_ground_force_n"] = peak(t, result["ground_force"])[0]
    m["time_of_peak_accel_s"] = peak(t, result["accel"])[1]
    m["accel_rise_time_s"] = rise_time_s(t, result["accel"])
    m["strut_force_rise_time_s"] = rise_time_s(t, result["strut_force"])
    return m


def rise_time_s(t, y) -> float:
    """Time from touchdown until the signal first reaches half of its peak (onset)."""
    y = np.asarray(y)
    i = int(np.argmax(y >= 0.5 * np.max(y)))
    return float(t[i])


def relative_errors(models: dict, reference: dict | None) -> dict | None:
    if not reference:
        return None
    out = {}
    for name, m in models.items():
        out[name] = {k: (m[k] - reference[k]) / reference[k] for k in METRICS
                     if reference.get(k) not in (None, 0)}
    return out


def build_comparison(case_name: str, models: dict, reference: dict | None, extra=None) -> dict:
    ref = {k: reference.get(k) for k in METRICS} if reference else None
    doc = {"case": case_name, "models": models, "reference": ref,
           "relative_error": relative_errors(models, ref)}
    if reference:
        doc["reference_source"] = reference.get("source", "")
        doc["reference_note"] = reference.get("note", "")
    if extra:
        doc.update(extra)
    return doc


def _fmt(key: str, value: float | None) -> str:
    if value is None:
        return "–"
    _, scale, _, _ = METRICS[key]
    return f"{value * scale:.3g}" if key != "peak_accel_g" else f"{value:.3g}"


def table_markdown(doc: dict) -> list[str]:
    names = list(doc["models"])
    ref = doc["reference"]
    head = "| quantity | " + " | ".join(names) + (" | test (reference) |" if ref else " |")
    lines = [head, "|---|" + "---|" * (len(names) + (1 if ref else 0))]
    for key, (_, _, unit, label) in METRICS.items():
        cells = []
        for n in names:
            v = doc["models"][n][key]
            err = (doc["relative_error"] or {}).get(n, {}).get(key)
            cells.append(_fmt(key, v) + (f" ({err * 100:+.1f} %)" if err is not None else ""))
        row = f"| {label} [{unit}] | " + " | ".join(cells)
        lines.append(row + (f" | {_fmt(key, ref.get(key))} |" if ref else " |"))
    return lines


def limit_lines(models: dict, limits: dict) -> list[str]:
    """``limits``: {metric key: max allowed SI value}."""
    shown = {"peak_accel_g": (1.0, "g"), "peak_strut_force_n": (1e-3, "kN"),
             "max_stroke_m": (1e3, "mm")}
    lines = []
    for key, lim in limits.items():
        label = METRICS[key][3]
        scale, unit = shown[key]
        for n, m in models.items():
            ok = m[key] <= lim
            lines.append(f"- {label} ({n}): {m[key] * scale:.4g} {unit} vs limit "
                         f"{lim * scale:.4g} {unit}: {'OK' if ok else 'EXCEEDED'}")
    return lines


def verdict(models: dict) -> str:
    if "rigid" not in models or "flexible" not in models:
        return ""
    r, f = models["rigid"], models["flexible"]
    parts = []
    for key, (_, _, _, label) in METRICS.items():
        change = (f[key] - r[key]) / r[key]
        parts.append(f"{label.lower()} {change * 100:+.1f} %")
    onset = (f["accel_rise_time_s"] - r["accel_rise_time_s"]) * 1e3
    return ("Flexibility changes " + ", ".join(parts) + " relative to the rigid model; the "
            f"acceleration onset (time to half peak) is {abs(onset):.1f} ms "
            f"{'later' if onset >= 0 else 'earlier'} with flexible structure.")


def write_report(out_dir: str | Path, doc: dict, results: dict, *, title: str,
                 limits: dict | None = None, notes: list[str] = (), sections: list[str] = (),
                 t_max_s: float | None = None, channels=None) -> Path:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    channels = channels or [c for c in ("accel", "strut_force", "stroke", "ground_force")
                            if all(c in r.channels for r in results.values())]
    t_end = max(float(r.time_s[-1]) for r in results.values())
    plot_channels(results, out / "comparison.png", channels, title=title, t_max_s=t_max_s,
                  zoom_s=0.1 if t_end > 0.3 else None)
    lines = [f"# {title}", "", *table_markdown(doc), ""]
    if doc.get("reference_source"):
        lines += [f"Reference column: {doc['reference_source']} (measured values, used only as "
                  "the reference; never as a result).", ""]
    v = verdict(doc["models"])
    if v:
        lines += ["## Verdict", "", v, ""]
    if limits:
        lines += ["## Design limits", "", *limit_lines(doc["models"], limits), ""]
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
        for key, (_, scale, unit, label) in METRICS.items():
            if key not in ref:
                continue
            n = f"{nom[key] * (1 if key == 'peak_accel_g' else scale):.3g} " if nom else ""
            f = f"{fit[key] * (1 if key == 'peak_accel_g' else scale):.3g} " if fit else ""
            lines.append(f"| {name} | {label} [{unit}] | {_fmt(key, ref[key])} | "
                         f"{n}({nerr[key] * 100:+.1f} %) | {f}({ferr[key] * 100:+.1f} %) |")
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path
