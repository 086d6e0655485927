"""``report.md`` and figures of a diagnosis: measured vs baseline vs extended per channel and
run, residuals, ranking table, per-channel metrics (NRMSE, peaks, Sprague-Geers, ISO 18571)."""
from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from flexland.validation.causes import cause_for, cause_from_key
from flexland.validation.metrics import channel_metrics


def _display(spec, ch: str) -> tuple[str, float]:
    """(panel title, scale from SI) from the channel's declaration (``ChannelSpec.display``;
    SI unit when it declares none)."""
    c = spec.channel_spec(ch)
    if c.display:
        label, scale = c.display
        return f"{ch}: {label}", scale
    return f"{ch} [{c.unit}]", 1.0


def _series(ev, e, name: str):
    rd = ev.prepared[name]
    tq = rd.t - e.offsets_s[name]
    return tq, {c: e.traces[name][c].at(tq) * e.gains.get(c, 1.0) for c in rd.y}


def _plot_run(path: Path, ev, name: str, role: str, base, ext, ext_label: str) -> None:
    rd = ev.prepared[name]
    spec = ev.campaign.spec()
    chans = list(rd.y)
    fig = Figure(figsize=(4.2 * len(chans), 6.0))
    axes = fig.subplots(2, len(chans), sharex=True, squeeze=False,
                        gridspec_kw={"height_ratios": [2, 1]})
    tb, mb = _series(ev, base, name)
    te, me = _series(ev, ext, name) if ext is not None else (None, None)
    for j, c in enumerate(chans):
        title, f = _display(spec, c)
        ax, axr = axes[0, j], axes[1, j]
        ax.plot(tb * 1e3, rd.y[c] * f, "k.", ms=1.5, label="measured (filtered)")
        ax.plot(tb * 1e3, mb[c] * f, "C0-", lw=1.2, label="baseline")
        axr.plot(tb * 1e3, (mb[c] - rd.y[c]) * f, "C0-", lw=0.8)
        if ext is not None:
            ax.plot(te * 1e3, me[c] * f, "C3--", lw=1.2, label=ext_label)
            axr.plot(te * 1e3, (me[c] - rd.y[c]) * f, "C3-", lw=0.8)
        ax.set_title(title)
        axr.set_xlabel("time from touchdown [ms]")
        axr.axhline(0, color="0.6", lw=0.5)
        ax.grid(alpha=0.3)
        axr.grid(alpha=0.3)
    axes[1, 0].set_ylabel("model - measured")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{name} ({role})")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def _plot_ranking(path: Path, doc: dict) -> None:
    rk = doc["ranking"]
    if not rk:
        return
    fig = Figure(figsize=(6, 0.5 + 0.45 * len(rk)))
    ax = fig.subplots()
    names = [e["cause"] for e in rk][::-1]
    vals = [100 * e["score"] for e in rk][::-1]
    ax.barh(names, vals, color=["C3" if n == doc["cause"] else "C0" for n in names])
    ax.axvline(100 * doc["decision"]["min_gain"], color="k", ls=":", lw=1)
    ax.set_xlabel("error reduction vs baseline [%]")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def _metrics(ev, e, iso: bool) -> dict:
    out = {}
    for name in e.traces:
        tq, m = _series(ev, e, name)
        sel = tq >= 0
        out[name] = {c: channel_metrics(tq[sel], m[c][sel], ev.prepared[name].y[c][sel], iso)
                     for c in m}
    return out


def write_report(out: Path, camp, ev, doc: dict, base, base_val, iso: bool = True) -> dict:
    """Write figures and report.md; return the per-run, per-channel metrics."""
    spec = camp.spec()
    top = doc["ranking"][0] if doc["ranking"] else None
    ext = None
    if doc.get("extended_model"):
        ext = next((e for e in doc["ranking"] + doc.get("pairs", []) if e["cause"] == doc["extended_model"]), None)
    ext = ext or top
    ext_id = ext["cause"] if ext else None
    ext_label = (f"extended: {ext_id}" if doc["cause"] else f"best (not named): {ext_id}")
    ext_cal = ext_val = None
    if ext_id:
        params = ext["params"]
        cause = cause_from_key(ext["key"], spec) if "key" in ext else cause_for(ext_id, spec)
        ext_cal = ev.evaluate(cause, params, "calibrate", keep_traces=True)
        if base_val is not None:
            ext_val = ev.evaluate(cause, params, "validate", gains=ext_cal.gains,
                                  keep_traces=True)
    # ISO/TS 18571 (10 kHz resampling, DTW: ~1.5 s per curve pair) on the held-out runs only,
    # where it rates the extended model; calibrate runs get NRMSE, peaks and Sprague-Geers
    iso_cal = iso and base_val is None
    metrics = {"baseline": _metrics(ev, base, iso_cal)}
    if base_val is not None:
        metrics["baseline"].update(_metrics(ev, base_val, iso))
    if ext_cal is not None:
        metrics["extended"] = _metrics(ev, ext_cal, iso_cal)
        if ext_val is not None:
            metrics["extended"].update(_metrics(ev, ext_val, iso))
    figs = []
    for role, b, x in (("calibrate", base, ext_cal), ("validate", base_val, ext_val)):
        if b is None:
            continue
        for name in b.traces:
            p = out / f"run_{name}.png"
            _plot_run(p, ev, name, role, b, x, ext_label)
            figs.append(p.name)
    _plot_ranking(out / "ranking.png", doc)
    lines = [f"# Diagnosis of `{camp.directory}`", "",
             f"**Named cause: {doc['cause'] or 'none (null)'}** — {doc['decision']['reason']}.", ""]
    b, x = doc["baseline"], doc["extended"]
    fmt = lambda v: "n/a" if v is None else f"{v:.4f}"  # noqa: E731
    lines += ["| model | calibrate error | validate error |", "|---|---|---|",
              f"| baseline (nominal case) | {fmt(b['calibrate_error'])} | {fmt(b['validate_error'])} |",
              f"| extended ({doc['cause'] or '-'}) | {fmt(x['calibrate_error'])} | "
              f"{fmt(x['validate_error'])} |", "",
              f"Gain (relative reduction of the validate error beyond noise): {100 * doc['gain']:.1f} %. "
              "Errors are mean NRMSE over runs and channels after alignment (fitted trigger "
              f"offset), per-channel gauge gains and the same {doc['settings']['lowpass_hz']:g} Hz "
              "zero-phase low-pass on model and data.", "",
              f"Gain definition: {doc.get('gain_definition', 'relative reduction of the validate error')}"
              f". Plain-NRMSE reduction: {100 * doc.get('gain_raw', doc['gain']):.1f} %.", ""]
    if top and top.get("form_choice"):
        lines += [f"Model form of {top['cause']}: {top['form_choice']}.", ""]
    if doc.get("secondary"):
        sec = doc["ranking"][1]
        lines += [f"Secondary cause: **{doc['secondary']}** (the pair {top['cause']} + {doc['secondary']} "
                  f"lowers BIC by {sec['pair']['delta_bic_over_top']:.1f} below {top['cause']} alone).", ""]
    elif doc.get("pairs"):
        lines += ["No secondary cause: no two-cause fit (" + ", ".join(p["cause"] for p in doc["pairs"])
                  + ") lowers BIC beyond the threshold.", ""]
    sep = doc.get("separability")
    if sep and not sep.get("separable") and sep.get("note"):
        lines += [f"Separability: {sep['note']}.", ""]
    noise = doc["nuisance"].get("noise") or {}
    if noise:
        lines += ["Noise estimated from the pre-touchdown samples (sigma per channel, SI): "
                  + ", ".join(f"{c} {v['sigma']:.3g}" for c, v in noise.items()) + ".", ""]
    lines += ["## Ranking", "", "![ranking](ranking.png)", "",
              "| # | cause | form | score (error reduction) | dBIC | dAIC | validate error | fitted parameters | evidence |",
              "|---|---|---|---|---|---|---|---|---|"]
    for i, e in enumerate(doc["ranking"], start=1):
        ps = ", ".join(f"{k} = {v:.4g}" for k, v in e["params"].items())
        lines.append(f"| {i} | {e['cause']} | {e.get('form') or '-'} | {100 * e['score']:.1f} % | "
                     f"{e['delta_bic']:.1f} | {e['delta_aic']:.1f} | {fmt(e['validate_error'])} | {ps} | "
                     f"{e['evidence']} |")
    for p in doc.get("pairs", []):
        lines.append(f"| pair | {p['cause']} | {p.get('form') or '-'} | {100 * p['score']:.1f} % | "
                     f"{p['delta_bic']:.1f} | {p['delta_aic']:.1f} | {fmt(p['validate_error'])} | | |")
    for cid, why in doc["not_applicable"].items():
        lines.append(f"| - | {cid} | | not applicable | | | | | {why} |")
    for a in doc.get("artefacts", []):
        cut = ", ".join(f"{k} = {v:.0f} Hz" for k, v in a["params"].items())
        lines += ["", f"Sensor-artefact hypothesis `{a['artefact']}` (unstated sensor low-pass, "
                  f"not a cause): {cut}; score {100 * a['score']:.1f} %, dBIC {a['delta_bic']:.1f}. "
                  "A cause is named only when it beats this hypothesis."]
    lines += ["", "## Nuisance parameters (sensor artefacts, not causes)", "",
              "| run | touchdown in data time [ms] |", "|---|---|"]
    lines += [f"| {k} | {1e3 * v:.2f} |" for k, v in doc["nuisance"]["offsets_s"].items()]
    lines += ["", "Gauge gains (baseline fit): " + ", ".join(
        f"{k} {v:.3f}" for k, v in doc["nuisance"]["gains"].items()), "",
        "## Metrics per run and channel", "",
        ("ISO 18571 is rated on the validate (held-out) runs; n/a on calibrate runs." if iso else
         "ISO 18571: not rated (`flexland diagnose ... --iso` rates the held-out runs)."), "",
        "| run | channel | model | NRMSE | peak error | peak-time error [ms] | S&G M | S&G P | S&G C | ISO 18571 |",
        "|---|---|---|---|---|---|---|---|---|---|"]
    for model, per_run in metrics.items():
        for run, chans in per_run.items():
            for c, m in chans.items():
                sg = m["sprague_geers"]
                iso_v = m.get("iso18571")
                lines.append(f"| {run} | {c} | {model} | {m['nrmse']:.4f} | "
                             f"{100 * m['peak_rel_error']:+.2f} % | {1e3 * m['peak_time_error_s']:+.2f} | "
                             f"{sg['magnitude']:+.4f} | {sg['phase']:.4f} | {sg['comprehensive']:.4f} | "
                             f"{'n/a' if iso_v is None else f'{iso_v:.3f}'} |")
    lines += ["", "## Figures (measured vs baseline vs extended; residuals below)", ""]
    lines += [f"![{f}]({f})" for f in figs]
    (out / "report.md").write_text("\n".join(lines) + "\n")
    return metrics
