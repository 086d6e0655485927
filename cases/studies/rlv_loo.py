"""Seed 000: leave-one-condition-out calibration of the lander (issue 14 item 5).

    python cases/studies/rlv_loo.py [--model rigid] [--smoke] --out cases/studies/results/rlv_loo

Three named parameters are fitted on the Table-2 test peaks (accel, leg-1 strut load, leg-1
stroke) of two conditions, and the third is predicted with a ~95 % interval (parameter
covariance from the fit's Gauss-Newton Jacobian + the fit's residual scatter), for all
three rotations; plus the condition-1-only protocol of ``cases/rlv_table2.py`` (fit A+ and
P0 on condition 1, predict 2 and 3 with the case's leg step). Errors per channel sit next to
the paper's own flexible-model errors (reference column only). Peaks of accel and strut load
after the 200 Hz sensor low-pass of the comparison reports; stroke raw.
Writes ``loo.json`` and ``loo.md``.

``--reading tilt``: conditions 2-3 as the vehicle tilted by Table 1's 3 deg pitch *and* the
floor under the later legs raised so that each touchdown group still falls 20 mm before the
next (the differential leg height compensating most of the tilt's 204 / 289 mm height gap).
The vehicle then rests tilted, its CG offset toward the first legs raises their static load,
and the heavily damped buffers settle to the larger static stroke (the test's 120-128 mm);
the short lag keeps the impact peaks of a near-simultaneous landing. The step parameter is
dropped (fixed 20 mm, as the cases); orifice and precharge are fitted. The variant cases are
written to OUT/cases/ (``extends`` the committed ones).

``--set NAME`` (``rlv_loo_named.py``): a named set of physical knobs (``rlv_calib.py``) chosen
from the sensitivity study ``rlv_loo_sensitivity.py``, tilt reading, fitted by a chord
Gauss-Newton on the committed Jacobian; ``--flexible-predict`` adds one flexible run of each
held-out condition at the rigid-fitted point. Result of record:

    python cases/studies/rlv_loo.py --set orifice_precharge_tilt --max-simulations 40 \
        --flexible-predict --out cases/studies/results/rlv_loo_named

``--flexible-only`` (with ``--set``): only the flexible predictions again, at the rigid fits
committed in ``OUT/loo.json`` (after a change of the flexible model; the fits stay).
"""
from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import sys

import numpy as np

from flexland.analysis.calibration import Parameter, leave_one_out
from flexland.case import load_case
from flexland.systems import rlv_lander as sysdef

sys.path.insert(0, str(Path(__file__).resolve().parent))  # sibling study modules
REPO = Path(__file__).resolve().parents[2]
CASES = [REPO / "cases" / f"{n}.toml" for n in ("rlv_all_legs", "rlv_1_2_1", "rlv_2_2")]
PARAMETERS = [
    Parameter("buffer.orifice_area_compression_m2", 0.6e-4, 2.0e-4, log=True,
              meaning="compression orifice A+: oil damping peak"),
    Parameter("buffer.precharge_pressure_pa", 1.0e6, 2.4e6,
              meaning="gas precharge P0: air spring, final stroke"),
    Parameter("touchdown.leg_height_step_m", 0.003, 0.15, log=True, cases=("rlv_1_2_1", "rlv_2_2"),
              meaning="differential leg height of the asymmetric forms (one value for both)"),
]
# seed 000 Table 2: flexible-model relative errors against the test [%] (reference only)
PAPER_FLEX_ERR = {"rlv_all_legs": {"peak_accel_g": 5.15, "peak_strut_force_n": 10.7, "max_stroke_m": 6.6},
                  "rlv_1_2_1": {"peak_accel_g": 10.6, "peak_strut_force_n": 1.0, "max_stroke_m": 5.0},
                  "rlv_2_2": {"peak_accel_g": 6.8, "peak_strut_force_n": 3.1, "max_stroke_m": 4.9}}
LABEL = {"peak_accel_g": "accel", "peak_strut_force_n": "strut 1", "max_stroke_m": "stroke 1"}
SHOW = {"peak_accel_g": (1.0, "g", 3), "peak_strut_force_n": (1e-5, "1e5 N", 4), "max_stroke_m": (1e3, "mm", 1)}


# --set: named physical sets of cases/studies/rlv_calib.py knobs (see rlv_loo_named.py)
NAMED_SETS = {
    # orifice (damping peak), precharge (air spring, settled stroke), Table 1's pitch at
    # touchdown with the group step held (the resting tilt that loads the first legs)
    "orifice_precharge_tilt": ("buffer.orifice_area_compression_m2", "buffer.precharge_pressure_pa",
                               "rig.pitch_deg"),
    # its twin (a check of the choice): the CG height, the lever of the same resting tilt
    "orifice_precharge_cg": ("buffer.orifice_area_compression_m2", "buffer.precharge_pressure_pa",
                             "vehicle.cg_height_m"),
}


def markdown(doc) -> str:
    lines = ["# Leave-one-condition-out calibration (seed 000)", "",
             f"Model: {doc['model']}; peaks of accel and strut load after a {doc['lowpass_hz']:g} Hz "
             "low-pass, stroke raw. Intervals: linearised ~95 % (parameter covariance + residual "
             "scatter of the fit). The paper's flexible-model errors are the reference column.",
             f"Command: `{doc['command']}`" + (" (smoke size: not a result)" if doc["smoke"] else ""),
             "", "Conditions 2-3: " + ("Table 1's 3 deg tilt with a compensating floor leaving 20 mm "
                                       "between touchdown groups (case files in the output folder, cases/)"
                                       if doc.get("reading") == "tilt" else "level drop, leg step"),
             "", "## Parameters", "", "| key | bounds | meaning |", "|---|---|---|"]
    for p in doc["parameters"]:
        lines.append(f"| `{p['key']}` | {p['lower']:.3g} – {p['upper']:.3g} | {p['meaning']} |")
    wins = total = 0
    for pr in doc["protocols"]:
        fit = pr["fit"]
        lines += ["", f"## {pr['name']}: fit on " + ", ".join(Path(s).stem for s in pr["fit_on"]), "",
                  "| parameter | fitted | 1 sigma | at bound |", "|---|---|---|---|"]
        for key, sig, b in zip(pr["parameters"], fit["sigma"], fit["at_bound"]):
            lines.append(f"| `{key}` | {fit['params'][key]:.4g} | {sig:.3g} | {'yes' if b else 'no'} |")
        lines += ["", f"Fit: {fit['n_simulations']} simulations, residual rms "
                  f"{(sum(r * r for r in fit['residuals']) / len(fit['residuals'])) ** 0.5 * 100:.2f} %, "
                  f"{fit['degrees_of_freedom']} degrees of freedom.", "",
                  "| predicted case | channel | test | predicted [95 % interval] | error | paper flexible error (reference) | below paper |",
                  "|---|---|---|---|---|---|---|"]
        for src, pred in pr["predictions"].items():
            stem = Path(src).stem
            for k, v in pred.items():
                s, unit, nd = SHOW[k]
                paper = PAPER_FLEX_ERR[stem][k]
                below = abs(v["relative_error"]) * 100 < paper
                if pr["name"].startswith("hold out"):
                    wins += below
                    total += 1
                lines.append(f"| {stem} | {LABEL[k]} | {v['reference'] * s:.{nd}f} {unit} | "
                             f"{v['predicted'] * s:.{nd}f} [{v['lower'] * s:.{nd}f}, {v['upper'] * s:.{nd}f}] | "
                             f"{v['relative_error'] * 100:+.1f} % | {paper:.1f} % | {'yes' if below else 'no'} |")
    lines += ["", f"Leave-one-out channels with |error| below the paper's flexible-model error: "
              f"{wins} of {total}.", ""]
    doc["loo_channels_below_paper"] = [wins, total]
    return "\n".join(lines)


# --reading tilt --fit-pitch: the vehicle's pitch at touchdown fitted with the floor shims of
# the 3 deg / 20 mm rig fixed, so one angle sets both the resting tilt (static stroke of the
# first legs) and the touchdown lag (1-2-1: 20 mm + 68 mm/deg, 2-2: 20 mm + 96 mm/deg above 3 deg)
PITCH = Parameter("touchdown.pitch_deg", 2.8, 3.6, cases=("rlv_1_2_1", "rlv_2_2"),
                  meaning="vehicle pitch at touchdown (floor shims fixed): resting tilt and lag")
PATTERN = {"rlv_1_2_1": (0, 1, 2, 1), "rlv_2_2": (0, 0, 1, 1)}


def tilt_offsets(path: Path, pitch_deg: float, step_m: float) -> list[float]:
    """Floor offsets (legs 1..4, >= 0, min 0) that leave ``step_m`` between the touchdown
    groups of the vehicle tilted by ``pitch_deg``."""
    case = load_case(path, {"touchdown.pitch_deg": pitch_deg, "touchdown.leg_height_step_m": 0.0})
    rot, _ = sysdef.vehicle_pose(case)
    z = np.array([(rot @ s)[2] for s in sysdef.pad_sole_points_vehicle(case)])
    floor = z - z.min() - step_m * np.array(PATTERN[path.stem], dtype=float)
    return [float(v) for v in floor.max() - floor]


def _part_keys(src: Path, folder: Path) -> str:
    """The flexible part files restated relative to ``folder`` (relative paths in a case
    resolve from the directory of the case being loaded, not of the parent that set them)."""
    from flexland.case import resolve_case_raw

    leg = resolve_case_raw(src)[0]["leg"]
    keys = [(k, os.path.relpath((src.parent / leg[k]).resolve(), folder.resolve()))
            for k in ("strut_part", "aux_beam_part")]
    return "[leg]\n" + "".join(f'{k} = "{v}"\n' for k, v in keys)


def tilt_cases(out: Path, pitch_deg: float = 3.0, step_m: float = 0.02) -> list[Path]:
    """The --reading tilt variants of conditions 2-3, written to ``out``/cases."""
    folder = out / "cases"
    folder.mkdir(parents=True, exist_ok=True)
    paths = [CASES[0]]
    for src in CASES[1:]:
        off = tilt_offsets(src, pitch_deg, step_m)
        dst = folder / src.name
        parent = os.path.relpath(src, folder)
        dst.write_text(f'# --reading tilt variant of {src.name} (cases/studies/rlv_loo.py): Table 1 pitch '
                       f'{pitch_deg:g} deg, floor raised under the later legs to leave {step_m * 1e3:g} mm '
                       f'between touchdown groups\nextends = "{parent}"\n[touchdown]\npitch_deg = {pitch_deg!r}\n'
                       f'leg_height_step_m = 0.0\nleg_height_offsets_m = {off!r}\n' + _part_keys(src, folder))
        paths.append(dst)
    return paths


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="rigid")
    ap.add_argument("--smoke", action="store_true", help="0.05 s runs, minimal budget (tests)")
    ap.add_argument("--max-simulations", type=int, default=48, help="per fit")
    ap.add_argument("--lowpass-hz", type=float, default=200.0)
    ap.add_argument("--reading", choices=("step", "tilt"), default="step",
                    help="conditions 2-3: level drop with the fitted leg step (step), or Table 1's "
                         "3 deg tilt with a compensating floor leaving 20 mm steps (tilt)")
    ap.add_argument("--fit-pitch", action="store_true",
                    help="with --reading tilt: also fit the touchdown pitch (shims fixed)")
    ap.add_argument("--set", choices=sorted(NAMED_SETS), default=None,
                    help="fit a named physical set (cases/studies/rlv_calib.py knobs, tilt reading; "
                         "chosen from cases/studies/results/rlv_loo_sensitivity) instead")
    ap.add_argument("--flexible-predict", action="store_true",
                    help="with --set: also predict each held-out condition with the flexible model "
                         "at the rigid-fitted point (multi-fidelity; one flexible run per prediction)")
    ap.add_argument("--flexible-only", action="store_true",
                    help="with --set: keep the rigid fits committed in OUT/loo.json and rerun only the "
                         "flexible predictions at them (no refit)")
    ap.add_argument("--jacobian", default=None, help="with --set: sensitivity.json giving the "
                    "reference-point Jacobian (default: cases/studies/results/rlv_loo_sensitivity)")
    ap.add_argument("--workers", type=int, default=3, help="with --flexible-predict: parallel flexible runs")
    ap.add_argument("--out", default="cases/studies/results/rlv_loo")
    args = ap.parse_args(argv)
    if args.set:
        import rlv_loo_named

        if args.flexible_only:
            return rlv_loo_named.rerun_flexible(args, PAPER_FLEX_ERR)
        return rlv_loo_named.run(args, NAMED_SETS[args.set], PAPER_FLEX_ERR)
    overrides = {"simulation.end_time_s": 0.02} if args.smoke else {}
    budget = 8 if args.smoke else args.max_simulations
    t0 = time.time()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cases, params = CASES, PARAMETERS
    if args.reading == "tilt":
        cases, params = tilt_cases(out), PARAMETERS[:2] + ([PITCH] if args.fit_pitch else [])
    protocols = [("condition 1 only", [cases[0]], cases[1:], PARAMETERS[:2])]
    doc = leave_one_out(cases, params, model=args.model, overrides=overrides,
                        max_simulations=budget, lowpass_hz=args.lowpass_hz, protocols=protocols)
    doc["command"] = (f"python cases/studies/rlv_loo.py --model {args.model} "
                      f"--max-simulations {args.max_simulations} --reading {args.reading}"
                      + (" --fit-pitch" if args.fit_pitch else "")
                      + (" --smoke" if args.smoke else "") + f" --out {args.out}")
    doc["reading"] = args.reading
    doc["smoke"] = args.smoke
    doc["wall_time_s"] = time.time() - t0
    text = markdown(doc)
    (out / "loo.md").write_text(text)
    (out / "loo.json").write_text(json.dumps(doc, indent=2, default=float))
    print(f"wrote {out / 'loo.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
