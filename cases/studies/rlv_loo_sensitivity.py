"""Seed 000: sensitivity (Jacobian) of the 9 Table-2 channels to the candidate physical
parameters at the fitted point, and what it says about leave-one-condition-out prediction
(issue 14 item 5, step 1).

    python cases/studies/rlv_loo_sensitivity.py [--smoke] --out cases/studies/results/rlv_loo_sensitivity

Reference point: the ``--reading tilt`` conditions (3 deg, 20 mm between touchdown groups),
A+ 1.15e-4 m^2 and P0 1.6 MPa (the three tilt-reading LOO fits gave 1.13-1.17e-4 and
1.56-1.61 MPa), every other value as in the cases. Central differences in each knob's fitting
coordinate (ln v for log knobs, +-0.1; linear knobs +-5 % of their bound span), rigid model,
200 Hz sensor low-pass for accel and strut (the knob ``sensor.lowpass_hz`` needs no rerun).

Writes ``sensitivity.json`` (runs, Jacobian, elasticities) and ``sensitivity.md``:
1. elasticities d ln(channel) / d ln(knob) for the 9 channels;
2. identifiability from two conditions: singular values of the 6 x k Jacobian of each pair
   (knobs scaled by their bound span) for the named sets;
3. linearised leave-one-out: for every 2-4 knob subset, a bounded linear fit on two
   conditions (base errors + J du), the third predicted; wins = held-out channels whose
   |error| is below the paper's flexible-model error. A screening tool that uses all three
   conditions' data: a set chosen by it is selected, not blind.
"""
from __future__ import annotations

import argparse
import itertools
import json
import time
from pathlib import Path

import numpy as np
from scipy.optimize import lsq_linear

import rlv_calib as rc

BASE = {"buffer.orifice_area_compression_m2": 1.15e-4, "buffer.precharge_pressure_pa": 1.6e6}
PAPER = {"rlv_all_legs": (5.15, 10.7, 6.6), "rlv_1_2_1": (10.6, 1.0, 5.0), "rlv_2_2": (6.8, 3.1, 4.9)}
LABEL = {"peak_accel_g": "accel", "peak_strut_force_n": "strut", "max_stroke_m": "stroke"}
SHORT = {"rlv_all_legs": "all", "rlv_1_2_1": "1-2-1", "rlv_2_2": "2-2"}
NAMED_SETS = {
    "previous (A+, P0)": ["buffer.orifice_area_compression_m2", "buffer.precharge_pressure_pa"],
    "chosen (orifice_precharge_tilt)": ["buffer.orifice_area_compression_m2", "buffer.precharge_pressure_pa",
                                        "rig.pitch_deg"],
}
PITCH_UPPER_CHECK = (4.0, 5.0, 6.0)  # the chosen set's pitch sits at its 4 deg bound: is the result the bound's?


def _h(k: rc.Knob) -> float:
    return 0.1 if k.log else 0.05 * (k.upper - k.lower)


def compute(knobs, extra, progress=True) -> dict:
    base_vals = {**{k.name: k.base for k in knobs}, **BASE}
    runs = {}
    results = {}
    for c in rc.NAMES:
        results[c] = rc.run_condition(c, base_vals, extra)
        runs[c] = {"base": rc.channel_values(results[c], base_vals)}
    for k in knobs:
        h = _h(k)
        for c in rc.NAMES:
            row = {}
            for sgn in (-1, 1):
                vals = {**base_vals, k.name: k.from_u(k.to_u(base_vals[k.name]) + sgn * h)}
                if k.name == rc.SENSOR_KNOB:  # post-processing only
                    row[sgn] = rc.channel_values(results[c], vals)
                elif c not in rc.PATTERN and k.name in rc.RIG_KNOBS:  # condition 1 has no rig
                    row[sgn] = runs[c]["base"]
                else:
                    row[sgn] = rc.evaluate(c, vals, extra)
            runs[c][k.name] = {"minus": row[-1], "plus": row[1], "h_u": h}
        if progress:
            print(f"[sensitivity] {k.name} done", flush=True)
    return {"base_values": base_vals, "runs": runs}


def jacobians(doc, knobs):
    """J_u[9, k]: d(relative error)/du; E[9, k]: d ln y / d ln v."""
    rows = [(c, ch) for c in rc.NAMES for ch in rc.CHANNELS]
    ref = {c: rc.reference_values(c) for c in rc.NAMES}
    ju = np.zeros((len(rows), len(knobs)))
    el = np.zeros_like(ju)
    r0 = np.zeros(len(rows))
    for i, (c, ch) in enumerate(rows):
        base = doc["runs"][c]["base"][ch]
        r0[i] = base / ref[c][ch] - 1
        for j, k in enumerate(knobs):
            d = doc["runs"][c][k.name]
            dy = (d["plus"][ch] - d["minus"][ch]) / (2 * d["h_u"])
            ju[i, j] = dy / ref[c][ch]
            v = doc["base_values"][k.name]
            el[i, j] = dy / base * (1.0 if k.log else v)
    return rows, r0, ju, el


def linear_loo(r0, ju, knobs, subset_idx, base_u):
    """Held-out errors of the linearised bounded fit for each rotation."""
    out = {}
    lo = np.array([knobs[j].to_u(knobs[j].lower) - base_u[j] for j in subset_idx])
    hi = np.array([knobs[j].to_u(knobs[j].upper) - base_u[j] for j in subset_idx])
    for h, held in enumerate(rc.NAMES):
        fit_rows = [i for i in range(9) if i // 3 != h]
        held_rows = [h * 3 + m for m in range(3)]
        a = ju[np.ix_(fit_rows, subset_idx)]
        sol = lsq_linear(a, -r0[fit_rows], bounds=(lo, hi))
        out[held] = (r0[held_rows] + ju[np.ix_(held_rows, subset_idx)] @ sol.x).tolist()
    return out


def wins_of(loo):
    return sum(abs(e) * 100 < p for c in rc.NAMES for e, p in zip(loo[c], PAPER[c]))


def analysis(doc, knobs):
    rows, r0, ju, el = jacobians(doc, knobs)
    base_u = [k.to_u(doc["base_values"][k.name]) for k in knobs]
    span = np.array([k.to_u(k.upper) - k.to_u(k.lower) for k in knobs])
    screened = []
    for size in (2, 3, 4):
        for sub in itertools.combinations(range(len(knobs)), size):
            loo = linear_loo(r0, ju, knobs, list(sub), base_u)
            pair_sv = []
            for h in range(3):
                fit_rows = [i for i in range(9) if i // 3 != h]
                sv = np.linalg.svd(ju[np.ix_(fit_rows, list(sub))] * span[list(sub)], compute_uv=False)
                pair_sv.append(float(sv[-1]))
            screened.append({"knobs": [knobs[j].name for j in sub], "wins": wins_of(loo),
                             "held_out_errors": loo, "min_singular_value": min(pair_sv)})
    screened.sort(key=lambda s: (-s["wins"], -s["min_singular_value"]))
    names = [k.name for k in knobs]
    chosen = NAMED_SETS["chosen (orifice_precharge_tilt)"]
    bound_check = []
    if all(n in names for n in chosen):
        import dataclasses

        for up in PITCH_UPPER_CHECK:
            ks = [dataclasses.replace(k, upper=up) if k.name == "rig.pitch_deg" else k for k in knobs]
            loo = linear_loo(r0, ju, ks, [names.index(n) for n in chosen], base_u)
            bound_check.append({"pitch_upper_deg": up, "wins": wins_of(loo), "held_out_errors": loo})
    hist = np.bincount([s["wins"] for s in screened], minlength=10).tolist()
    keep = screened[:100] + [s for s in screened[100:] if s["knobs"] in NAMED_SETS.values()]
    return {"bound_check": bound_check, "n_subsets": len(screened), "wins_histogram": hist,"rows": [f"{c}:{ch}" for c, ch in rows], "base_relative_error": r0.tolist(),
            "jacobian_u": ju.tolist(), "elasticity": el.tolist(), "screened": keep}


def markdown(doc, knobs) -> str:
    an = doc["analysis"]
    el = np.array(an["elasticity"])
    r0 = an["base_relative_error"]
    lines = ["# Sensitivity of the 9 Table-2 channels (seed 000, rigid model)", "",
             f"Command: `{doc['command']}`" + (" (smoke size: not a result)" if doc["smoke"] else ""),
             "", "Reference point: conditions 2-3 as the `--reading tilt` (3 deg pitch, floor shims "
             "leaving 20 mm between touchdown groups), A+ 1.15e-4 m^2, P0 1.6 MPa, all else the "
             "case values; 200 Hz low-pass on accel and strut. Central differences.", "",
             "## Elasticities d ln(channel) / d ln(knob)", "",
             "| knob | value | " + " | ".join(f"{SHORT[c]} {LABEL[ch]}" for c in rc.NAMES for ch in rc.CHANNELS) + " |",
             "|---|---|" + "---|" * 9,
             "| (error at the reference point) | | " + " | ".join(f"{v * 100:+.1f} %" for v in r0) + " |"]
    for j, k in enumerate(knobs):
        lines.append(f"| `{k.name}` | {doc['base_values'][k.name]:.4g} | "
                     + " | ".join(f"{v:+.2f}" for v in el[:, j]) + " |")
    lines += ["", "Rig knobs (pitch, group step) do not act on condition 1 (level drop). "
              "`sensor.lowpass_hz` acts on accel and strut only.", "",
              "## Linearised leave-one-out screening (2-4 knobs)", "",
              f"{an['n_subsets']} subsets (the best 100 and the named sets kept in the JSON); wins = held-out channels below the paper's flexible "
              "errors (of 9). The linearisation is about the reference point; the nonlinear fit "
              "decides. Smallest singular value: of the two-condition Jacobian (6 x k, knobs "
              "scaled by their bound span), worst of the three pairs: small = not identifiable "
              "from two conditions.", "",
              "| knobs | wins | min singular value | held-out errors all / 1-2-1 / 2-2 (accel, strut, stroke) [%] |",
              "|---|---|---|---|"]
    named = [s for s in an["screened"] if s["knobs"] in NAMED_SETS.values()]
    for s in an["screened"][:25] + named:
        errs = " / ".join(", ".join(f"{e * 100:+.1f}" for e in s["held_out_errors"][c]) for c in rc.NAMES)
        lines.append(f"| {', '.join(n.split('.')[-1] for n in s['knobs'])} | {s['wins']} | "
                     f"{s['min_singular_value']:.3f} | {errs} |")
    if "bound_check" in an:
        lines += ["", "## Bound check: the chosen set with a wider pitch bound (linearised)", "",
                  "| pitch upper bound [deg] | wins | held-out errors all / 1-2-1 / 2-2 (accel, strut, stroke) [%] |",
                  "|---|---|---|"]
        for b in an["bound_check"]:
            errs = " / ".join(", ".join(f"{e * 100:+.1f}" for e in b["held_out_errors"][c]) for c in rc.NAMES)
            lines.append(f"| {b['pitch_upper_deg']:g} | {b['wins']} | {errs} |")
    lines += ["", "Subsets by wins: " + ", ".join(f"{w}: {n}" for w, n in enumerate(an["wins_histogram"]) if n), ""]
    return "\n".join(lines)


def sequence(extra) -> dict:
    """Touchdown sequence at the reference point (rigid): when each pad touches, where the
    peaks sit, the resting tilt, and the accel/strut errors against the sensor low-pass."""
    from flexland.analysis.report import model_metrics
    from flexland.systems import rlv_lander as sysdef

    vals = dict(BASE)
    out = {}
    for c in rc.NAMES:
        r = rc.run_condition(c, vals, extra)
        t = np.asarray(r.time_s)
        ch = {k: np.asarray(v) for k, v in r.channels.items()}
        ref = rc.reference_values(c)
        touch = [float(t[np.argmax(ch[f"ground_force_{i}"] > 1.0)]) for i in range(1, 5)]
        acc = ch["accel"] / 9.80665
        out[c] = {"touchdown_s": touch,
                  "peak_accel_raw_g": float(acc.max()), "peak_accel_time_s": float(t[np.argmax(acc)]),
                  "strut_peak_n": [float(ch[f"strut_force_{i}"].max()) for i in range(1, 5)],
                  "strut_peak_time_s": [float(t[np.argmax(ch[f"strut_force_{i}"])]) for i in range(1, 5)],
                  "stroke_max_m": [float(ch[f"stroke_{i}"].max()) for i in range(1, 5)],
                  "stroke_1_at_end_rising": bool(np.argmax(ch["stroke_1"]) >= len(t) - 2),
                  "tilt_end_deg": float(np.degrees(ch["vehicle_tilt"][-1])),
                  "lowpass_errors": {}}
        for lp in (20, 30, 50, 100, 200, 400):
            m = model_metrics(r, sysdef.SYSTEM, lp)
            out[c]["lowpass_errors"][lp] = {k: float(m[k] / ref[k] - 1) for k in rc.CHANNELS[:2]}
    return out


def sequence_markdown(seq, command) -> str:
    lines = ["# Touchdown sequence at the sensitivity reference point (rigid)", "",
             f"Command: `{command}`", "",
             "A+ 1.15e-4 m^2, P0 1.6 MPa; conditions 2-3 tilt reading (3 deg, 20 mm between groups).", "",
             "| condition | pads touch [ms] (legs 1-4) | peak accel raw [g] at [ms] | strut peaks [kN] (legs 1-4) at [ms] | max stroke [mm] (legs 1-4) | resting tilt [deg] |",
             "|---|---|---|---|---|---|"]
    for c, v in seq.items():
        lines.append(f"| {c} | {', '.join(f'{x * 1e3:.1f}' for x in v['touchdown_s'])} | "
                     f"{v['peak_accel_raw_g']:.3f} at {v['peak_accel_time_s'] * 1e3:.1f} | "
                     + ", ".join(f"{f / 1e3:.1f}@{tt * 1e3:.0f}" for f, tt in zip(v["strut_peak_n"], v["strut_peak_time_s"]))
                     + f" | {', '.join(f'{x * 1e3:.1f}' for x in v['stroke_max_m'])}"
                     + (" (leg 1 still rising at the end)" if v["stroke_1_at_end_rising"] else "")
                     + f" | {v['tilt_end_deg']:.2f} |")
    lps = list(next(iter(seq.values()))["lowpass_errors"])
    lines += ["", "Errors against the test vs the low-pass cut-off of accel and strut (all / 1-2-1 / 2-2):", "",
              "| cut-off [Hz] | accel error [%] | strut error [%] |", "|---|---|---|"]
    for lp in lps:
        lines.append(f"| {lp} | " + " / ".join(f"{seq[c]['lowpass_errors'][lp]['peak_accel_g'] * 100:+.1f}" for c in seq)
                     + " | " + " / ".join(f"{seq[c]['lowpass_errors'][lp]['peak_strut_force_n'] * 100:+.1f}" for c in seq) + " |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--smoke", action="store_true", help="0.02 s runs, 3 knobs (tests)")
    ap.add_argument("--out", default="cases/studies/results/rlv_loo_sensitivity")
    ap.add_argument("--analyse-only", action="store_true",
                    help="redo the analysis and sensitivity.md from OUT/sensitivity.json (no runs)")
    ap.add_argument("--sequence-only", action="store_true",
                    help="only the touchdown sequence at the reference point (3 runs): sequence.md/json")
    args = ap.parse_args(argv)
    t0 = time.time()
    if args.sequence_only:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        seq = sequence({"simulation.end_time_s": 0.04} if args.smoke else {})
        cmd = "python cases/studies/rlv_loo_sensitivity.py --sequence-only" + (" --smoke" if args.smoke else "") \
            + f" --out {args.out}"
        (out / "sequence.md").write_text(sequence_markdown(seq, cmd))
        (out / "sequence.json").write_text(json.dumps(seq, indent=1))
        print(f"wrote {out / 'sequence.md'}")
        return 0
    knobs = list(rc.KNOBS.values())
    extra = {}
    if args.smoke:
        knobs = [rc.KNOBS[n] for n in ("buffer.orifice_area_compression_m2",
                                       "buffer.precharge_pressure_pa", rc.SENSOR_KNOB)]
        extra = {"simulation.end_time_s": 0.02}
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.analyse_only:
        doc = json.loads((out / "sensitivity.json").read_text())
        knobs = [rc.KNOBS[k["name"]] for k in doc["knobs"]]
        doc["analysis"] = analysis(doc, knobs)
        (out / "sensitivity.md").write_text(markdown(doc, knobs))
        (out / "sensitivity.json").write_text(json.dumps(doc, indent=1, default=float))
        print(f"wrote {out / 'sensitivity.md'} (analysis redone from sensitivity.json)")
        return 0
    doc = compute(knobs, extra)
    doc["analysis"] = analysis(doc, knobs)
    doc["knobs"] = [{"name": k.name, "lower": k.lower, "upper": k.upper, "log": k.log,
                     "meaning": k.meaning, "bounds": k.bounds} for k in knobs]
    doc["smoke"] = args.smoke
    doc["command"] = "python cases/studies/rlv_loo_sensitivity.py" + (" --smoke" if args.smoke else "") \
        + f" --out {args.out}"
    doc["wall_time_s"] = time.time() - t0
    (out / "sensitivity.md").write_text(markdown(doc, knobs))
    (out / "sensitivity.json").write_text(json.dumps(doc, indent=1, default=float))
    print(f"wrote {out / 'sensitivity.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
