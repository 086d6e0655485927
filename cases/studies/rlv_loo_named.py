"""``rlv_loo.py --set NAME``: leave-one-condition-out with a named physical knob set
(``rlv_calib.py``), tilt reading of conditions 2-3, rigid fits, optional flexible predictions
at the rigid-fitted point (multi-fidelity), ~95 % intervals from the fit covariance.

The fit is a bounded Gauss-Newton with the frozen reference-point Jacobian of the committed
sensitivity study (``rlv_loo_sensitivity.py``; chord method: every residual is a nonlinear
rigid run, 2 per iteration), which keeps a fit to a handful of runs on this shared machine.
Protocols: hold out each condition (fit the set on the other two); condition 1 only (fit the
set's first two non-rig knobs on condition 1 -- the rig knobs do not act on a level drop and
stay at 3 deg / 20 mm -- and predict conditions 2-3). ``--flexible-predict``: one flexible run
of each predicted condition at the rigid-fitted point, with the rigid prediction's interval
half-width (the covariance is of the rigid fit); the fit never sees the flexible model.
Writes ``loo.json``, ``loo.md`` and ``loo.png``.
"""
from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import numpy as np

import rlv_calib as rc

LABEL = {"peak_accel_g": "accel", "peak_strut_force_n": "strut 1", "max_stroke_m": "stroke 1"}
SHOW = {"peak_accel_g": (1.0, "g", 3), "peak_strut_force_n": (1e-5, "1e5 N", 4), "max_stroke_m": (1e3, "mm", 1)}


SENSITIVITY = Path(__file__).resolve().parent / "results" / "rlv_loo_sensitivity" / "sensitivity.json"


def load_jacobian(path: Path, knob_names) -> tuple[dict, np.ndarray]:
    """Reference-point knob values and the 9 x k Jacobian d(relative error)/du of the committed
    sensitivity study (rows: condition-major, channels in rc.CHANNELS order)."""
    doc = json.loads(Path(path).read_text())
    names = [k["name"] for k in doc["knobs"]]
    missing = [n for n in knob_names if n not in names]
    if missing:
        raise SystemExit(f"{path}: no Jacobian column for {missing}; rerun rlv_loo_sensitivity.py")
    ju = np.array(doc["analysis"]["jacobian_u"])[:, [names.index(n) for n in knob_names]]
    return {n: doc["base_values"][n] for n in knob_names}, ju


def chord_fit(conditions, knob_names, ref_values, ju_all, extra, iterations, progress=True) -> dict:
    """Bounded Gauss-Newton with the frozen reference-point Jacobian (chord method): each
    iteration runs the nonlinear model on the fit conditions and solves the bounded linear
    step; the covariance s^2 (J^T J)^-1 uses the same Jacobian (s^2 = SSR / dof)."""
    from scipy.optimize import lsq_linear

    ks = [rc.KNOBS[n] for n in knob_names]
    rows = [rc.NAMES.index(c) * 3 + i for c in conditions for i in range(3)]
    jac = ju_all[rows]
    refs = {c: rc.reference_values(c) for c in conditions}
    u_ref = np.array([k.to_u(ref_values[k.name]) for k in ks])
    lo = np.array([k.to_u(k.lower) for k in ks])
    hi = np.array([k.to_u(k.upper) for k in ks])
    span = hi - lo
    u = u_ref.copy()
    best, history, n_sim = None, [], 0
    for it in range(iterations):
        vals = {k.name: k.from_u(x) for k, x in zip(ks, u)}
        res = []
        for c in conditions:
            m = rc.evaluate(c, vals, extra)
            n_sim += 1
            res += [(m[k] - refs[c][k]) / refs[c][k] for k in rc.CHANNELS]
        res = np.array(res)
        rms = float(np.sqrt(np.mean(res ** 2)))
        history.append({"values": vals, "rms": rms})
        if progress:
            print(f"[chord] {','.join(c[4:] for c in conditions)} it {it}: rms {rms * 100:.2f} % "
                  + ", ".join(f"{n.split('.')[-1]}={v:.4g}" for n, v in vals.items()), flush=True)
        if best is None or rms < best[0]:
            best = (rms, u.copy(), res)
        step = lsq_linear(jac, -res, bounds=(lo - u, hi - u)).x
        if np.max(np.abs(step) / span) < 2e-3:
            break
        u = u + step
    rms, u, res = best
    dof = res.size - len(ks)
    s2 = float(res @ res) / max(dof, 1)
    cov = s2 * np.linalg.pinv(jac.T @ jac)
    return {"knobs": list(knob_names), "values": {k.name: k.from_u(x) for k, x in zip(ks, u)},
            "u": u.tolist(), "covariance_u": cov.tolist(), "sigma_u": np.sqrt(np.diag(cov)).tolist(),
            "residual_variance": s2, "degrees_of_freedom": dof, "residuals": res.tolist(),
            "at_bound": [bool(x - a < 1e-3 * w or b - x < 1e-3 * w) for x, a, b, w in zip(u, lo, hi, span)],
            "n_simulations": n_sim, "history": history,
            "singular_values": np.linalg.svd(jac * span, compute_uv=False).tolist()}


def chord_predict(held, fitted, ju_all, extra, model="rigid", z=1.96, half_from=None) -> dict:
    """Held-out peaks at the fitted knobs (one run of ``model``) with a linearised ~95 %
    interval: var = g cov g^T + s^2 y^2, g = the reference-point Jacobian rows x test value.
    ``half_from``: reuse another prediction's half-widths (flexible at the rigid fit)."""
    pred = rc.evaluate(held, fitted["values"], extra, model)
    ref = rc.reference_values(held)
    i0 = rc.NAMES.index(held) * 3
    cov = np.asarray(fitted["covariance_u"])
    out = {}
    for i, c in enumerate(rc.CHANNELS):
        if half_from is None:
            g = ju_all[i0 + i] * ref[c]
            half = z * np.sqrt(float(g @ cov @ g) + fitted["residual_variance"] * pred[c] ** 2)
        else:
            half = 0.5 * (half_from[c]["upper"] - half_from[c]["lower"])
        y = pred[c]
        out[c] = {"predicted": y, "lower": y - half, "upper": y + half, "reference": ref[c],
                  "relative_error": (y - ref[c]) / ref[c], "reference_inside": bool(y - half <= ref[c] <= y + half)}
    return out


def _flexible_job(job):
    held, fitted, extra, rigid = job
    t0 = time.time()
    out = chord_predict(held, fitted, None, extra, model="flexible", half_from=rigid)
    return held, out, time.time() - t0


def protocols(knob_names):
    runs = [(f"hold out {h}", [c for c in rc.NAMES if c != h], [h], list(knob_names)) for h in rc.NAMES]
    cond1 = [n for n in knob_names if n not in rc.RIG_KNOBS and n != rc.SENSOR_KNOB][:2]
    runs.append(("condition 1 only", [rc.NAMES[0]], list(rc.NAMES[1:]), cond1))
    return runs


def markdown(doc, paper) -> str:
    flex = doc["flexible_predict"]
    lines = ["# Leave-one-condition-out calibration, named physical set (seed 000)", "",
             f"Set `{doc['set']}`, fitted with the **rigid** model; conditions 2-3 as the tilt reading "
             "(Table 1's pitch, floor shims leaving the group step between touchdown groups). Peaks of "
             f"accel and strut load after the {doc['lowpass_hz']:g} Hz low-pass, stroke raw. Intervals: "
             "linearised ~95 % (fit covariance + residual scatter)."
             + " Fit: bounded Gauss-Newton with the frozen reference-point Jacobian of "
               f"`{doc['jacobian_from']}` (chord method; every residual is a nonlinear model run)."
             + (" **Flexible** predictions (multi-fidelity): one flexible run of the held-out "
                "condition at the rigid-fitted point, with the rigid prediction's interval half-width; "
                "the fit itself never saw the flexible model." if flex else ""),
             f"Command: `{doc['command']}`" + (" (smoke size: not a result)" if doc["smoke"] else ""),
             f"Wall time {doc['wall_time_s'] / 60:.1f} min."]
    if "flexible_rerun" in doc:
        lines.append(f"Flexible predictions rerun at these committed fits (no refit): "
                     f"`{doc['flexible_rerun']['command']}`, {doc['flexible_rerun']['wall_time_s'] / 60:.1f} min"
                     f" ({doc['flexible_rerun'].get('date_utc', 'date not recorded')}, "
                     f"{doc['flexible_rerun']['workers']} worker(s)).")
    lines += [""]
    lines += [
             "## Knobs", "", "| knob | bounds | meaning | why these bounds |", "|---|---|---|---|"]
    for k in doc["knobs"]:
        lines.append(f"| `{k['name']}` | {k['lower']:.3g} – {k['upper']:.3g} | {k['meaning']} | {k['bounds']} |")
    count = {"rigid": [0, 0], "flexible": [0, 0]}
    for pr in doc["protocols"]:
        fit = pr["fit"]
        lines += ["", f"## {pr['name']}: fit on {', '.join(pr['fit_on'])}", "",
                  "| knob | fitted | 1 sigma (fit coordinate) | at bound |", "|---|---|---|---|"]
        for n, s, b in zip(fit["knobs"], fit["sigma_u"], fit["at_bound"]):
            unit = "ln" if rc.KNOBS[n].log else "abs"
            lines.append(f"| `{n}` | {fit['values'][n]:.4g} | {s:.3g} ({unit}) | {'yes' if b else 'no'} |")
        rms = np.sqrt(np.mean(np.square(fit["residuals"]))) * 100
        lines += ["", f"Fit: {fit['n_simulations']} simulations, residual rms {rms:.2f} %, "
                  f"{fit['degrees_of_freedom']} degrees of freedom; singular values of the span-scaled "
                  "Jacobian " + ", ".join(f"{v:.3g}" for v in fit["singular_values"]) + ".", "",
                  "| predicted | channel | test | rigid [95 %] | rigid error |"
                  + (" flexible at the rigid fit [95 %] | flexible error |" if flex else "")
                  + " paper flexible error (reference) | below paper (rigid" + (" / flexible)" if flex else ")") + " |",
                  "|---|---|---|---|---|" + ("---|---|" if flex else "") + "---|---|"]
        for held in pr["predictions"]:
            for i, c in enumerate(rc.CHANNELS):
                s, unit, nd = SHOW[c]
                p = paper[held][c]
                cells = []
                marks = []
                for model in ("rigid", "flexible") if flex else ("rigid",):
                    v = pr["predictions" if model == "rigid" else "flexible_predictions"][held][c]
                    below = abs(v["relative_error"]) * 100 < p
                    marks.append("yes" if below else "no")
                    if pr["name"].startswith("hold out"):
                        count[model][0] += below
                        count[model][1] += 1
                    cells.append(f"{v['predicted'] * s:.{nd}f} [{v['lower'] * s:.{nd}f}, {v['upper'] * s:.{nd}f}] | "
                                 f"{v['relative_error'] * 100:+.1f} %")
                ref = pr["predictions"][held][c]["reference"]
                lines.append(f"| {held} | {LABEL[c]} | {ref * s:.{nd}f} {unit} | " + " | ".join(cells)
                             + f" | {p:.1f} % | {' / '.join(marks)} |")
    lines += ["", f"Leave-one-out channels below the paper's flexible-model error: rigid "
              f"**{count['rigid'][0]} of {count['rigid'][1]}**"
              + (f", flexible at the rigid fit **{count['flexible'][0]} of {count['flexible'][1]}**" if flex else "")
              + ".", ""]
    doc["loo_channels_below_paper"] = {m: v for m, v in count.items() if v[1]}
    return "\n".join(lines)


def figure(doc, paper, path):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 4))
    labels, rig, flx, pap = [], [], [], []
    for pr in doc["protocols"][:3]:
        held = next(iter(pr["predictions"]))
        for c in rc.CHANNELS:
            labels.append(f"{held.replace('rlv_', '')}\n{LABEL[c]}")
            rig.append(abs(pr["predictions"][held][c]["relative_error"]) * 100)
            flx.append(abs(pr["flexible_predictions"][held][c]["relative_error"]) * 100
                       if doc["flexible_predict"] else np.nan)
            pap.append(paper[held][c])
    x = np.arange(len(labels))
    ax.bar(x - 0.27, rig, 0.27, label="LOO rigid (fit and predict)")
    if doc["flexible_predict"]:
        ax.bar(x, flx, 0.27, label="LOO flexible at the rigid fit")
    ax.bar(x + 0.27, pap, 0.27, label="paper flexible model (reference)", color="0.6")
    ax.set_xticks(x, labels, fontsize=7)
    ax.set_ylabel("|error| vs test [%]")
    ax.set_title(f"Held-out prediction errors, set {doc['set']}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run(args, knob_names, paper) -> int:
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    t0 = time.time()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    extra = {"simulation.end_time_s": 0.02} if args.smoke else {}
    iterations = 2 if args.smoke else max(args.max_simulations // 8, 2)
    jac_path = Path(args.jacobian) if args.jacobian else SENSITIVITY
    ref_values, ju = load_jacobian(jac_path, list(knob_names))
    doc = {"set": args.set, "model": "rigid", "lowpass_hz": rc.KNOBS[rc.SENSOR_KNOB].base,
           "flexible_predict": bool(args.flexible_predict), "smoke": args.smoke,
           "jacobian_from": str(jac_path.relative_to(rc.REPO)) if jac_path.is_relative_to(rc.REPO) else str(jac_path),
           "reference_point": ref_values,
           "knobs": [{"name": n, "lower": rc.KNOBS[n].lower, "upper": rc.KNOBS[n].upper,
                      "log": rc.KNOBS[n].log, "meaning": rc.KNOBS[n].meaning,
                      "bounds": rc.KNOBS[n].bounds} for n in knob_names],
           "overrides": extra, "protocols": []}
    doc["command"] = (f"python cases/studies/rlv_loo.py --set {args.set} --max-simulations "
                      f"{args.max_simulations}" + (" --flexible-predict" if args.flexible_predict else "")
                      + (" --smoke" if args.smoke else "") + f" --out {args.out}")
    jobs = []
    pool = (ProcessPoolExecutor(max_workers=args.workers, mp_context=get_context("spawn"))
            if args.flexible_predict else None)  # flexible runs start as each fit ends
    for name, fit_on, held, knobs in protocols(knob_names):
        cols = [knob_names.index(n) for n in knobs]
        fitted = chord_fit(fit_on, knobs, {n: ref_values[n] for n in knobs}, ju[:, cols], extra, iterations)
        preds = {h: chord_predict(h, fitted, ju[:, cols], extra) for h in held}
        doc["protocols"].append({"name": name, "fit_on": fit_on, "fit": fitted, "predictions": preds})
        if pool is not None:
            jobs += [(len(doc["protocols"]) - 1, pool.submit(_flexible_job, (h, fitted, extra, preds[h])))
                     for h in held]
        (out / "loo.partial.json").write_text(json.dumps(doc, indent=1, default=float))
    collect_flexible(doc, [(k, fut.result()) for k, fut in jobs])
    if pool is not None:
        pool.shutdown()
    (out / "loo.partial.json").unlink(missing_ok=True)
    doc["wall_time_s"] = time.time() - t0
    return write_outputs(doc, paper, out)


def collect_flexible(doc, results) -> None:
    """Store flexible predictions ((protocol index, ``_flexible_job`` result) pairs) in ``doc``."""
    for k, (held, pred, wall) in results:
        doc["protocols"][k].setdefault("flexible_predictions", {})[held] = pred
        doc["protocols"][k].setdefault("flexible_wall_s", {})[held] = wall
        print(f"[flexible] {doc['protocols'][k]['name']}: {held} {wall:.0f} s", flush=True)


def write_outputs(doc, paper, out: Path) -> int:
    text = markdown(doc, paper)
    (out / "loo.md").write_text(text)
    (out / "loo.json").write_text(json.dumps(doc, indent=1, default=float))
    figure(doc, paper, out / "loo.png")
    print(f"wrote {out / 'loo.md'}")
    return 0


def rerun_flexible(args, paper) -> int:
    """``--flexible-only``: the flexible predictions again at the rigid fits committed in
    ``OUT/loo.json`` (same held-out conditions, same interval half-widths); fits untouched."""
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    out = Path(args.out)
    path = out / "loo.json"
    doc = json.loads(path.read_text()) if path.is_file() else None
    if doc is None or doc["set"] != args.set or doc["smoke"] != args.smoke:
        found = "no file" if doc is None else f"set {doc['set']!r} (smoke {doc['smoke']})"
        print(f"--flexible-only: {path}: {found}, expected the committed fits of set {args.set!r} "
              f"(smoke {args.smoke}); run without --flexible-only first", file=sys.stderr)
        raise SystemExit(2)
    t0 = time.time()
    jobs = [(k, (h, pr["fit"], doc["overrides"], pr["predictions"][h]))
            for k, pr in enumerate(doc["protocols"]) for h in pr["predictions"]]
    if args.workers > 1:
        with ProcessPoolExecutor(max_workers=args.workers, mp_context=get_context("spawn")) as pool:
            futures = [(k, pool.submit(_flexible_job, job)) for k, job in jobs]
            results = []
            for k, fut in futures:
                results.append((k, fut.result()))
                print(f"[flexible] done {results[-1][1][0]} ({results[-1][1][2]:.0f} s)", flush=True)
    else:
        results = [(k, _flexible_job(job)) for k, job in jobs]
    for pr in doc["protocols"]:
        pr.pop("flexible_predictions", None)
        pr.pop("flexible_wall_s", None)
    collect_flexible(doc, results)
    doc["flexible_predict"] = True
    doc["flexible_rerun"] = {"command": f"python cases/studies/rlv_loo.py --set {args.set} --flexible-only"
                                        + (" --smoke" if args.smoke else "") + f" --out {args.out}",
                             "wall_time_s": time.time() - t0, "workers": args.workers,
                             "date_utc": time.strftime("%Y-%m-%d", time.gmtime()),
                             "exudyn_module": os.environ.get("EXUDYN_MODULE", "")}
    return write_outputs(doc, paper, out)
