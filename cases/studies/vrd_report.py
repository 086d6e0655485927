"""Seed-001 VRD lander report: analytic vs multibody, rigid vs flexible PLA legs, with the
paper's figures as the (labelled) reference column.

Runs, on the flat case (``cases/vrd_flat.toml``): the analytic models ``analytic_lc`` and
``analytic_lm`` (engine scipy, eqs 7-10), the multibody model with rigid legs with and without
ratchets, and with flexible PLA legs; on the 1:5 incline (``cases/vrd_incline.toml``) the rigid
and flexible multibody models. The paper compares only the first stroke ("the figures refer
only to the first bounce"), on "slightly filtered" curves: the stroke figures here are the
ranges of the ``*_lowpass`` channels (``output.lowpass_hz``) from the end of the pad-impact
transient (``--settle-ms`` after the first contact) to the maximum leg rotation; raw peaks,
which include the pad impact on the sand, are listed apart.

    python cases/studies/vrd_report.py [--out cases/studies/vrd_report_results] [--skip-flexible]

Writes ``report.md``, ``comparison.json``, ``flat.png``, ``incline.png``.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from flexland.api import load_case, simulate
from flexland.analysis.metrics import headline_metrics
from flexland.systems.registry import get_system

HERE = Path(__file__).resolve().parent
CASES = HERE.parent
G0 = 9.80665
SPEC = get_system("vrd_lander")

# the paper's figures (seed 001 Secs. 5.1-5.3); reference column only
PAPER = {
    "analytic_lc": {"accel_g": (3.1, 4.5), "contact_force_n": (5.4, 10.0), "rotation_deg": "slightly below 30"},
    "analytic_lm": {"accel_g": (2.7, 4.0), "contact_force_n": (5.4, 10.0), "rotation_deg": "slightly below 30"},
    "rigid": {"accel_g": (3.0, 3.5), "contact_force_n": (5.0, 8.7), "rotation_deg": "~30"},
    "rigid_no_ratchet": {"accel_g": (3.0, 3.5), "contact_force_n": (5.0, 8.7), "rotation_deg": "> ADAMS-R"},
    "flexible": {"accel_g": None, "contact_force_n": None, "rotation_deg": "(rigid legs only in the paper)"},
}
FLAT_RUNS = {"analytic_lc": ("scipy", "analytic_lc", {}), "analytic_lm": ("scipy", "analytic_lm", {}),
             "rigid": ("exudyn", "rigid", {}), "rigid_no_ratchet": ("exudyn", "rigid", {"ratchet.enabled": False}),
             "flexible": ("exudyn", "flexible", {})}


def stroke_window(res, settle_s: float) -> slice:
    # after every leg's first contact (on the incline the downstream legs land later)
    i0 = max(int(np.argmax(res[f"contact_force_{i}"] > 0)) for i in (1, 2, 3))
    t = res.time_s
    i1 = int(np.argmax(t >= t[i0] + settle_s))
    rot = np.max([res[f"leg_rotation_{i}"] for i in (1, 2, 3)], axis=0)
    # first maximum of the leg rotation (the end of the first stroke)
    i_top = int(np.argmax(rot))
    return slice(i1, max(i_top, i1 + 1))


def stroke_figures(res, settle_s: float) -> dict:
    w = stroke_window(res, settle_s)
    acc = res["accel_lowpass"][w] / G0
    force = np.max([res[f"contact_force_lowpass_{i}"][w] for i in (1, 2, 3)], axis=0)
    return {"stroke_accel_g": [float(acc.min()), float(acc.max())],
            "stroke_contact_force_n": [float(force.min()), float(force.max())],
            "stroke_end_s": float(res.time_s[w.stop - 1]),
            "stroke_contact_force_max_per_leg_n": [float(res[f"contact_force_lowpass_{i}"][w].max()) for i in (1, 2, 3)],
            "max_leg_rotation_deg": [float(np.degrees(res[f"leg_rotation_{i}"].max())) for i in (1, 2, 3)],
            "final_leg_rotation_deg": [float(np.degrees(res[f"leg_rotation_{i}"][-1])) for i in (1, 2, 3)],
            "min_structure_height_m": float(np.min(res["structure_height"])),
            "max_structure_height_after_stroke_m": float(np.max(res["structure_height"][w.stop:]))
            if w.stop < len(res.time_s) else None}


def run_all(case_path: Path, runs: dict, settle_s: float, log) -> tuple[dict, dict]:
    out, results = {}, {}
    for name, (engine, model, ov) in runs.items():
        case = load_case(case_path, ov)
        log(f"[report] {case.name}: {name} ...")
        res = simulate(case, model=model, engine=engine)
        results[name] = res
        fig = stroke_figures(res, settle_s)
        fig["headline"] = {k: float(v) for k, v in headline_metrics(res, SPEC).items()}
        fig["energy_error_relative"] = float(np.max(np.abs(res["energy_error"])) / SPEC.impact_energy_j(case))
        fig["wall_time_s"] = float(res.meta.get("wall_time_s") or 0.0)
        out[name] = fig
        log(f"[report]   {name}: rotation {max(fig['max_leg_rotation_deg']):.1f} deg, stroke accel "
            f"{fig['stroke_accel_g'][0]:.2f}-{fig['stroke_accel_g'][1]:.2f} g, {fig['wall_time_s']:.1f} s")
    return out, results


def plot(results: dict, path: Path, title: str, legs=(1,)) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(9, 10), sharex=True)
    for name, res in results.items():
        t = res.time_s
        ax[0].plot(t, res["accel_lowpass"] / G0, label=name, lw=1)
        for i in legs:
            tag = f"{name} leg {i}" if len(legs) > 1 else name
            ax[1].plot(t, res[f"contact_force_lowpass_{i}"], lw=1, label=tag)
            ax[2].plot(t, np.degrees(res[f"leg_rotation_{i}"]), lw=1, label=tag)
    ax[0].set_ylabel("vertical accel, low-passed [g]")
    ax[1].set_ylabel("pad-soil force, low-passed [N]")
    ax[2].set_ylabel("leg rotation [deg]")
    ax[2].set_xlabel("time after first contact [s]")
    ax[0].set_ylim(-3, 10)
    ax[1].set_ylim(0, 25)
    for a in ax:
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    ax[2].legend(fontsize=7, ncol=2)
    ax[0].set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _rng(v) -> str:
    return f"{v[0]:.2f} – {v[1]:.2f}"


def _ref(v) -> str:
    if v is None:
        return "–"
    return f"{v[0]:g} – {v[1]:g}" if isinstance(v, tuple) else str(v)


def write_report(out: Path, doc: dict) -> None:
    flat, inc = doc["flat"], doc.get("incline", {})
    lp = doc["lowpass_hz"]
    lines = ["# Seed-001 VRD lander: analytic vs multibody, rigid vs flexible PLA legs", "",
             f"Flat drop from 0.45 m (3.0 m/s at touchdown). Stroke figures: ranges of the {lp:g} Hz "
             f"low-passed channels from {doc['settle_ms']:g} ms after the first contact (past the pad "
             "impact on the sand) to the maximum leg rotation (the paper's first bounce, 'slightly "
             "filtered'). Paper values: reference column only.", "",
             "| model | stroke accel [g] | paper accel [g] | stroke pad force [N] | paper force [N] | "
             "max rotation [deg] | paper rotation [deg] | raw peak accel [g] | energy error |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, f in flat.items():
        p = PAPER.get(name, {})
        lines.append(f"| {name} | {_rng(f['stroke_accel_g'])} | {_ref(p.get('accel_g'))} | "
                     f"{_rng(f['stroke_contact_force_n'])} | {_ref(p.get('contact_force_n'))} | "
                     f"{max(f['max_leg_rotation_deg']):.1f} | {p.get('rotation_deg', '–')} | "
                     f"{f['headline']['peak_accel_g']:.0f} | {100 * f['energy_error_relative']:.2g} % |")
    lines += ["", "Paper: analytic 3.1-4.5 g (l_c), 2.7-4.0 g (l_m), 5.4-10 N; ADAMS 3-3.5 g, 5.0-8.7 N, "
              "~30 deg (Secs. 5.1-5.2).", ""]
    if "rigid" in flat and "rigid_no_ratchet" in flat:
        r, n = flat["rigid"], flat["rigid_no_ratchet"]
        lines += ["## Ratchets", "",
                  f"- max rotation {max(r['max_leg_rotation_deg']):.2f} deg with, {max(n['max_leg_rotation_deg']):.2f} "
                  "deg without ratchets (the pawl drag opens the legs less, Sec. 5.1)",
                  f"- final rotation {r['final_leg_rotation_deg'][0]:.1f} deg (held by the pawl) vs "
                  f"{n['final_leg_rotation_deg'][0]:.1f} deg (spring discharged)",
                  f"- highest rebound of the structure COM after the stroke: {r['max_structure_height_after_stroke_m']:.3f} m "
                  f"with, {n['max_structure_height_after_stroke_m']:.3f} m without ratchets", ""]
    if "rigid" in flat and "flexible" in flat:
        r, f = flat["rigid"], flat["flexible"]
        ratio = f["wall_time_s"] / r["wall_time_s"] if r["wall_time_s"] else float("nan")
        lines += ["## Rigid vs flexible PLA legs (flat)", "",
                  "| quantity | rigid | flexible | change |", "|---|---|---|---|"]
        for label, key, k in (("max leg rotation [deg]", "max_leg_rotation_deg", None),
                              ("stroke accel max [g]", "stroke_accel_g", 1),
                              ("stroke pad force max [N]", "stroke_contact_force_n", 1)):
            a = max(r[key]) if k is None else r[key][k]
            b = max(f[key]) if k is None else f[key][k]
            lines.append(f"| {label} | {a:.3g} | {b:.3g} | {100 * (b - a) / a:+.1f} % |")
        for label, key in (("peak accel, low-passed [g]", "peak_accel_lowpass_g"),
                           ("peak pad force, low-passed [N]", "peak_contact_force_lowpass_n"),
                           ("raw peak accel [g]", "peak_accel_g")):
            a, b = r["headline"][key], f["headline"][key]
            lines.append(f"| {label} | {a:.3g} | {b:.3g} | {100 * (b - a) / a:+.1f} % |")
        lines += [f"| lowest structure COM above the sand [m] | {r['min_structure_height_m']:.3f} | "
                  f"{f['min_structure_height_m']:.3f} | |",
                  f"| wall time [s] | {r['wall_time_s']:.2f} | {f['wall_time_s']:.1f} | x {ratio:.0f} |", "",
                  doc.get("verdict", ""), ""]
    if inc:
        lines += ["## 1:5 incline (leg 1 upstream)", "",
                  "| model | max rotation leg 1/2/3 [deg] | stroke accel [g] | stroke pad force max leg 1/2/3 [N] "
                  "| peak pad force incl. impacts (low-passed) [N] | energy error |",
                  "|---|---|---|---|---|---|"]
        for name, f in inc.items():
            rot = "/".join(f"{v:.1f}" for v in f["max_leg_rotation_deg"])
            lines.append(f"| {name} | {rot} | {_rng(f['stroke_accel_g'])} | "
                         f"{'/'.join(f'{v:.1f}' for v in f['stroke_contact_force_max_per_leg_n'])} | "
                         f"{'/'.join(f'{v:.1f}' for v in f['peak_force_lowpass_per_leg_n'])} | "
                         f"{100 * f['energy_error_relative']:.2g} % |")
        lines += ["", "Paper (Sec. 5.3, reference): upstream leg ~0 deg, downstream ~42 deg; pad forces "
                  "~5 N (leg 1) and ~10 N (legs 2, 3); |a| 2.1-3 g.", ""]
    lines += ["## Figures", "", "![flat](flat.png)", "", "![incline](incline.png)", "",
              "## Notes", "", *[f"- {n}" for n in doc.get("notes", [])], ""]
    (out / "report.md").write_text("\n".join(lines))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(HERE / "vrd_report_results"))
    ap.add_argument("--settle-ms", type=float, default=10.0)
    ap.add_argument("--skip-flexible", action="store_true")
    ap.add_argument("--from-json", action="store_true",
                    help="rewrite report.md from the stored comparison.json (no simulation)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.from_json:
        doc = json.loads((out / "comparison.json").read_text())
        doc["notes"] = NOTES
        if "flexible" in doc["flat"]:
            doc["flat"]["flexible"]["belly_rotation_deg"] = belly_rotation_deg(load_case(CASES / "vrd_flat.toml"))
            doc["verdict"] = verdict(doc["flat"]["rigid"], doc["flat"]["flexible"])
        (out / "comparison.json").write_text(json.dumps(doc, indent=2, default=str) + "\n")
        write_report(out, doc)
        return 0

    def log(m):
        print(m, file=sys.stderr, flush=True)

    settle = args.settle_ms * 1e-3
    flat_runs = {k: v for k, v in FLAT_RUNS.items() if not (args.skip_flexible and v[1] == "flexible")}
    flat, flat_res = run_all(CASES / "vrd_flat.toml", flat_runs, settle, log)
    plot(flat_res, out / "flat.png", "vrd_flat: analytic vs multibody (low-passed)")
    inc_runs = {"rigid": ("exudyn", "rigid", {})}
    if not args.skip_flexible:
        inc_runs["flexible"] = ("exudyn", "flexible", {})
    inc, inc_res = run_all(CASES / "vrd_incline.toml", inc_runs, settle, log)
    for name, res in inc_res.items():
        inc[name]["peak_force_lowpass_per_leg_n"] = [float(res[f"contact_force_lowpass_{i}"].max()) for i in (1, 2, 3)]
    plot(inc_res, out / "incline.png", "vrd_incline (1:5): legs 1 (upstream), 2, 3", legs=(1, 2, 3))
    case = load_case(CASES / "vrd_flat.toml")
    doc = {"lowpass_hz": case.output.lowpass_hz, "settle_ms": args.settle_ms, "flat": flat, "incline": inc,
           "reference": {"source": "seed 001 Secs. 5.1-5.3 (paper figures, reference only)",
                         "values": {k: {kk: vv for kk, vv in v.items()} for k, v in PAPER.items()}},
           "command": "python cases/studies/vrd_report.py " + " ".join(argv if argv is not None else sys.argv[1:]),
           "notes": NOTES}
    if "flexible" in flat:
        r, f = flat["rigid"], flat["flexible"]
        f["belly_rotation_deg"] = belly_rotation_deg(case)
        doc["flexible_over_rigid_wall_ratio"] = f["wall_time_s"] / r["wall_time_s"]
        doc["verdict"] = verdict(r, f)
    (out / "comparison.json").write_text(json.dumps(doc, indent=2, default=str) + "\n")
    write_report(out, doc)
    log(f"[report] wrote {out}/report.md")
    return 0


def belly_rotation_deg(case) -> float:
    """Leg rotation at which the structure COM reaches the sand surface (round-pad geometry)."""
    import math

    from scipy.optimize import brentq

    from flexland.systems.vrd_lander import pad_geometry

    g = pad_geometry(case)

    def height(th):
        return (g["centre_distance_m"] * math.sin(g["axis_rest_angle_rad"] - th) + g["radius_m"]
                + case.structure.joint_height_m)
    return math.degrees(brentq(height, 0.0, 1.5))


def verdict(r: dict, f: dict) -> str:
    dr = max(f["max_leg_rotation_deg"]) - max(r["max_leg_rotation_deg"])
    da = (f["stroke_accel_g"][1] - r["stroke_accel_g"][1]) / r["stroke_accel_g"][1]
    text = (f"Verdict: the flexible PLA legs change the maximum leg rotation by {dr:+.1f} deg and the "
            f"stroke deceleration maximum by {100 * da:+.0f} % relative to rigid legs; "
            + ("the rigid-leg model is adequate for the landing loads" if abs(da) < 0.1 and abs(dr) < 2
               else "leg flexibility matters for this lander (see the notes on the pad chatter)") + ".")
    if f.get("min_structure_height_m", 1.0) < 0.0 <= r.get("min_structure_height_m", 1.0):
        text += (f" With flexible legs the structure COM sinks to {f['min_structure_height_m'] * 1e3:.0f} mm, "
                 "i.e. the structure reaches the sand (no belly contact is modelled): the flexible "
                 "figures after that instant are not physical (the structure COM is at the sand "
                 f"surface when the legs have turned {f.get('belly_rotation_deg', float('nan')):.1f} deg), "
                 "and a PLA leg of this section would need an end stop below that.")
    return text


NOTES = [
    "Model choices (cases/vrd_flat.toml documents each value's source): leg.rest_angle_deg = 33.55 deg "
    "is calibrated so that the rigid multibody model with ratchets reaches 30 deg (Sec. 5.2); the "
    "analytic models use the same contact line with a point pad at l_c or l_m, eq 1 and the paper's "
    "friction, and open less.",
    "The paper's ADAMS torque cubic (Sec. 3) equals, within 0.4 %, the constant-pad-force torque "
    "M0 cos(41.7 deg - theta): its drum was synthesised for a pad lever 41.7 deg below the "
    "horizontal at rest. With that rest angle and the paper's mu_s = 0.804 / mu_k = 0.563 the pad "
    "friction nearly locks a radially splaying leg (cos phi - mu sin phi small), so the paper's "
    "figures (30 deg, 3-4.5 g) cannot all hold with radial legs sliding on the sand; the calibrated "
    "rest angle is the consistent compromise.",
    "Raw peaks include the pad impact on the sand (c_eq = 700 N s/m at 3 m/s): a sub-millisecond "
    "spike of hundreds of g that is not converged in the step size (the low-passed and stroke "
    "figures are: 5e-5 vs 2.5e-5 s changes them < 1 %).",
    "The eq-11 exponent (not given) is 1 (k_eq in N/mm); the ADAMS damper ramp (0.1 mm) and the "
    "friction transition velocities (0.1 / 1 m/s) are ADAMS defaults, not stated in the paper.",
    "Flexible PLA legs (fem_meshes/vrd_leg.toml: solid 8 x 12 mm bar, E = 3.5 GPa, 6 CB modes; pad "
    "and hub masses so that mass, COM and joint inertia equal the rigid leg's): the pad friction "
    "drags the compliant bar, the pad hops on the sand (stick-slip chatter: contact on ~30 % of the "
    "first 30 ms), so less energy goes into friction and the legs open further; the chatter also "
    "breaks the mirror symmetry of the downstream legs on the incline. A quasi-rigid check "
    "(E x 100) still chatters: the coupling of the pad lever (72 mm) with the bar-tip rotation, "
    "not the modulus alone, drives it.",
    "The analytic-vs-multibody differences have the paper's causes (Sec. 5.1): the round pad's "
    "longer lever at the start, the cubic torque (1.15 N m at rest vs M0 = 1.54 N m of eq 1), the "
    "ramped (ADAMS) vs linear soil damper, the ratchets; our analytic model's stroke ranges "
    "(2.87-4.30 g l_c, 2.63-4.01 g l_m, 6.8-9.9 N) fall on the paper's analytic ranges.",
]


if __name__ == "__main__":
    raise SystemExit(main())
