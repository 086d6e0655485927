"""Does `flexland diagnose` find a soil different from the case's on the seed-001 lander, and
only there?

Synthetic drop campaigns of ``cases/vrd_flat.toml`` come from an independent truth model:
engine scipy, model ``reduced_rigid`` (flexland/engine/scipy_ref/vrd_reduced.py: the rigid
multibody lander reduced by its flat-ground symmetry to two Lagrange coordinates, Radau,
ratchet teeth as root-finding events), never the exudyn fit model. The *effect* campaigns hide
a soil other than the case's (k_eq, c_eq and, in two, the exponent delta, which the catalog's
``ground_compliance`` does not fit: it fits k_eq and c_eq in log space at delta = 1, the
case's); the *null* campaigns keep the case's soil under other sensor chains (seeds, a 6 %
gauge-gain error on the pad load cells, slower anti-alias filters, 2.5x the noise, accel and
encoder gain errors with a longer pre-trigger): sensor artefacts the diagnosis must not call a
cause. Sensors (flexland.validation.synth, seeded): causal Butterworth anti-alias at an
unknown cut-off, gain N(1, 1 %), 1 % noise, unknown pre-trigger; the experiment design (which
channels, which rate, which gains are known, which drops) is explained at ``KNOWN_GAIN`` and
``SENSORS`` below. Flat ground only: the reduced truth needs the symmetry.

    python cases/studies/vrd_diagnose_campaigns.py --out cases/studies/results/vrd_diagnosis [--smoke]

writes ``campaigns/<name>/`` (campaign.toml, run CSVs, truth.json), ``diagnosis/<name>/``
and ``vrd_diagnosis.json`` + ``vrd_diagnosis.md`` (confusion table, one row per campaign).
``--ci`` makes the two CI campaigns (tests/validation/test_vrd_diagnosis.py).
"""
from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

from flexland.api import diagnose, get_system, synth_campaign
from flexland.validation import fit
from flexland.validation.campaign_study import chosen_names, confusion_counts, run_study, study_parser
from flexland.validation.synth import SensorModel

CASE = "vrd_flat"
SPEC = get_system("vrd_lander")
TRUTH = "reduced_rigid"
CAUSE = "ground_compliance"
NOMINAL = {"soil.stiffness_n_m_delta": 7.0e4, "soil.damping_n_s_m": 700.0}  # the case's soil
# The experiment. What makes the soil observable on this lander is not the leg stroke (k_eq
# 1e4-3e5 moves the leg rotation by < 0.6 % NRMSE) nor the filtered pad impact alone (shaped by
# the unknown anti-alias filters too) but the pad sinkage: it jumps within ~0.2 ms by about the
# pad momentum / c_eq and relaxes with c_eq / k_eq (10 ms on the case's sand) to the
# quasi-static N / k_eq^(1/delta), all slow enough for a 2 kHz gauge. The pad gauges (laser
# displacement against the sand surface) are calibrated statically (gauge blocks), so their gain
# is stated as known (1 % calibration scatter remains in the data); the pad load cells' and
# accelerometer's gains stay nuisances. A drop from 0.45 m calibrates, one from 0.30 m validates
# (impact speed 2.97 / 2.43 m/s: the jump scales with it, the plateau does not).
KNOWN_GAIN = ("pad_sinkage_1", "pad_sinkage_2", "pad_sinkage_3")
LOADS = ("contact_force_1", "contact_force_2", "contact_force_3")
ROTATIONS = ("leg_rotation_1", "leg_rotation_2", "leg_rotation_3")
# name -> (hidden soil overrides or None, sensor seed, SensorModel changes)
CAMPAIGNS = {
    "soil_soft": ({"soil.stiffness_n_m_delta": 1.0e4, "soil.damping_n_s_m": 150.0}, 12, {}),
    "soil_loose_d13": ({"soil.exponent": 1.3, "soil.stiffness_n_m_delta": 3.0e5,
                        "soil.damping_n_s_m": 60.0}, 11, {}),
    "soil_d15": ({"soil.exponent": 1.5, "soil.stiffness_n_m_delta": 1.0e6,
                  "soil.damping_n_s_m": 250.0}, 13, {}),
    "soil_stiff_damped": ({"soil.stiffness_n_m_delta": 3.0e5, "soil.damping_n_s_m": 2000.0}, 14, {}),
    "soil_k_x2": ({"soil.stiffness_n_m_delta": 1.4e5, "soil.damping_n_s_m": 700.0}, 15, {}),
    "soil_small": ({"soil.stiffness_n_m_delta": 7.7e4, "soil.damping_n_s_m": 630.0}, 16, {}),
    "soil_tiny": ({"soil.stiffness_n_m_delta": 7.35e4, "soil.damping_n_s_m": 665.0}, 17, {}),
    "null_a": (None, 21, {}),
    "null_b": (None, 22, {}),
    "null_gain_loads": (None, 23, {"gain_errors": {c: 1.06 for c in LOADS}}),
    "null_slow_filters": (None, 24, {"lowpass_hz_range": (600.0, 1200.0)}),
    "null_noisy": (None, 25, {"noise_rel": 0.025}),
    "null_mixed": (None, 26, {"gain_errors": {"accel": 0.93, **{c: 1.03 for c in ROTATIONS}},
                              "pre_trigger_s_range": (0.06, 0.1)}),
}
# CI size (tests/validation/test_vrd_diagnosis.py): one calibrate and one validate run
# and a window of 0.05 s (the sinkage relaxation, c_eq / k_eq = 10 ms, and the first half of the
# stroke; CPU), stated in the campaign's [analysis] table
CI = {"ci_soil": ({"soil.stiffness_n_m_delta": 3.5e4, "soil.damping_n_s_m": 350.0}, 51, {}),
      "ci_null": (None, 52, {})}
CI_WINDOW_S = 0.05
SMOKE = ("soil_k_x2", "null_a")
N_RUNS = 2  # 0.45 m calibrates, 0.30 m validates (CPU: a third run doubled the fit cost)
# The data acquisition: an impact test samples at 5 kHz behind 1.0-2.2 kHz anti-alias filters
# (cut-off per channel unknown to the diagnosis). At 2 kHz behind 300-800 Hz the filters' group
# delays (0.28-0.75 ms, one per channel) alone leave 1.6-2.8 % NRMSE on the pad sinkage of a
# nominal-soil campaign (its 0.2 ms jump and 10 ms relaxation), more than the soil differences
# a few sigma above noise; at 5 kHz the delays are 0.10-0.23 ms.
SENSORS = {"sample_hz": 5000.0, "lowpass_hz_range": (1000.0, 2200.0),
           "record_s": 0.2}  # after touchdown: the diagnosis window is 0.12 s (SystemSpec.record)
FIT_STEP_S = SPEC.record.fit_step_s  # 2.5e-5 s: see the system's record window
STUDY_MAX_NFEV, STUDY_STARTS = 8, 1  # least-squares iterations and starts (shared defaults 20, 2; CPU)


def make_campaign(name: str, out: Path) -> Path:
    ci = name in CI
    hidden, seed, changes = (CI if ci else CAMPAIGNS)[name]
    d = out / "campaigns" / name
    if d.exists():
        shutil.rmtree(d)
    sensor = SensorModel(**{**SENSORS, **changes})
    synth_campaign(CASE, d, params=dict(hidden or {}), seed=seed, n_runs=2 if ci else N_RUNS,
                   sensor=sensor, variant=TRUTH)
    toml = (d / "campaign.toml").read_text()
    # the fit model's integration step as a run condition: the evaluator integrates at the
    # coarser of the case's step (5e-5 s) and the system's fit step (SystemSpec.record)
    toml = toml.replace("[run.condition]\n", f'[run.condition]\n"simulation.step_s" = {FIT_STEP_S!r}\n')
    (d / "campaign.toml").write_text(toml)
    with open(d / "campaign.toml", "a") as f:  # what the test engineer states about the sensors
        f.write("[sensors]\n" + "".join(f"{c} = {{gain_known = true}}\n" for c in KNOWN_GAIN))
        if ci:
            f.write(f"\n[analysis]\nwindow_s = {CI_WINDOW_S!r}\n")
    return d


def main(argv=None) -> int:
    ap = study_parser(__doc__, SMOKE, tuple(CI), f", diagnosed with {CAUSE} alone")
    ap.add_argument("--max-nfev", type=int, default=STUDY_MAX_NFEV)
    ap.add_argument("--report", action="store_true", help="also write report.md + figures per diagnosis")
    ap.add_argument("--observability", action="store_true", help="only write OUT/observability.json")
    ap.add_argument("--causes", nargs="*", help="restrict the diagnosis to these cause ids (default: all "
                    "the system declares)")
    args = ap.parse_args(argv)
    names = chosen_names(ap, args, CAMPAIGNS, CI, SMOKE)
    if args.observability:
        print(json.dumps(observability(Path(args.out)), indent=1))
        return 0
    full = fit.settings_for  # settings travel to the worker processes as an argument
    fit.settings_for = lambda camp: dataclasses.replace(full(camp), max_nfev=args.max_nfev,
                                                                  n_starts=STUDY_STARTS)
    out = Path(args.out)
    fname = "vrd_diagnosis_ci.json" if args.ci else "vrd_diagnosis_smoke.json" if args.smoke else "vrd_diagnosis.json"

    def diagnose_campaign(name, d, dd):
        return diagnose(d, dd, workers=args.workers, iso=False,
                        causes=[CAUSE] if args.ci else args.causes, report=args.report)

    run_study(names, out, make_campaign=make_campaign, diagnose_campaign=diagnose_campaign,
              row=lambda name, doc, d, t: row(name, doc, (CI if args.ci else CAMPAIGNS)[name][0], t),
              write_summary=lambda rows: write_summary(out / fname, rows),
              reuse=args.reuse, collect=args.collect, make_only=args.make_only)
    return 0


def observability(out: Path) -> dict:
    """What each soil moves, channel by channel (noise-free truth against the nominal truth),
    and what separates the fit model from the truth on the nominal soil (exudyn rigid at the
    fit step and at the case's step): NRMSE over the diagnosis window, 150 Hz zero phase."""
    import numpy as np

    from flexland.api import load_case, simulate
    from flexland.validation import align

    chans = ("accel", "leg_rotation_1", "contact_force_1", "pad_sinkage_1")
    w = SPEC.record.window_s

    def run(model, engine, extra, step=FIT_STEP_S):
        ov = {"simulation.end_time_s": w + 0.01, "simulation.step_s": step,
              "simulation.output_step_s": 5e-5, "drop.height_m": 0.45, **extra}
        return simulate(load_case(CASE, ov), model=model, engine=engine)

    def nrmse(a, b):
        sel = np.asarray(b.time_s) <= w
        return {c: round(float(np.sqrt(np.mean((align.lowpass(a.channels[c], 2e4, 150.0)[sel]
                                                 - align.lowpass(b.channels[c], 2e4, 150.0)[sel]) ** 2))
                               / np.ptp(align.lowpass(b.channels[c], 2e4, 150.0)[sel])), 4) for c in chans}

    nominal = run(TRUTH, "scipy", {})
    doc = {"window_s": w, "drop_height_m": 0.45, "definition": " ".join(observability.__doc__.split()),
           "fit_vs_truth": {f"exudyn rigid, step {FIT_STEP_S:g} s": nrmse(run("rigid", "exudyn", {}), nominal),
                            "exudyn rigid, step 5e-05 s": nrmse(run("rigid", "exudyn", {}, 5e-5), nominal)},
           "soil_vs_nominal": {}}
    for name, (hidden, _, _) in {**CAMPAIGNS, **CI}.items():
        if hidden:
            doc["soil_vs_nominal"][name] = nrmse(run(TRUTH, "scipy", hidden), nominal)
    (out / "observability.json").write_text(json.dumps(doc, indent=2) + "\n")
    return doc


def row(name: str, doc: dict, hidden, t_synth) -> dict:
    rank = {e["cause"]: e for e in doc["ranking"]}
    gc = rank.get(CAUSE, {})
    changes = (CI if name in CI else CAMPAIGNS)[name][2]
    return {"campaign": name, "hidden": CAUSE if hidden else None, "truth_soil": hidden,
            "sensor_changes": {k: v if not isinstance(v, tuple) else list(v) for k, v in changes.items()},
            "named": doc["cause"], "gain": doc["gain"], "gain_raw": doc.get("gain_raw"),
            "reason": doc["decision"]["reason"],
            "baseline_validate_error": doc["baseline"]["validate_error"],
            "extended_validate_error": doc["extended"]["validate_error"],
            "ground_compliance": {"params": gc.get("params"), "score": gc.get("score"),
                                  "score_raw": gc.get("score_raw"), "delta_bic": gc.get("delta_bic"),
                                  "validate_error": gc.get("validate_error"),
                                  "at_bound": gc.get("at_bound")},
            "ranking": [[e["cause"], round(e["score"], 3), round(e["delta_bic"], 1)]
                        for e in doc["ranking"]],
            "artefact_score": doc["artefacts"][0]["score"] if doc["artefacts"] else None,
            "synth_s": None if t_synth is None else round(t_synth, 1),
            "diagnose_s": round(doc["wall_time_s"], 1)}


def write_summary(path: Path, rows: list) -> dict:
    summary = {**confusion_counts(rows),
               "truth_model": f"scipy {TRUTH}", "fit_model": "exudyn rigid", "case": CASE,
               "sensors": {k: list(v) if isinstance(v, tuple) else v for k, v in SENSORS.items()},
               "known_gain": list(KNOWN_GAIN), "fit_step_s": FIT_STEP_S, "n_runs": N_RUNS,
               "max_nfev": STUDY_MAX_NFEV, "n_starts": STUDY_STARTS}
    path.write_text(json.dumps({"summary": summary, "campaigns": rows}, indent=2) + "\n")
    path.with_suffix(".md").write_text(markdown(summary, rows))
    return summary


def _soil(hidden) -> str:
    if not hidden:
        return "case (7e4, 1, 700)"
    h = {**NOMINAL, "soil.exponent": 1.0, **hidden}
    return f"{h['soil.stiffness_n_m_delta']:.3g}, {h['soil.exponent']:g}, {h['soil.damping_n_s_m']:.3g}"


def markdown(summary: dict, rows: list) -> str:
    """The confusion table and one line per campaign (generated: do not edit)."""
    s = summary
    other_null = sum(r["named"] is not None and r["named"] != CAUSE for r in rows if not r["hidden"])
    gc_null = sum(r["named"] == CAUSE for r in rows if not r["hidden"])
    lines = [f"# VRD soil diagnosis: {s['n_effect']} effect + {s['n_null']} null campaigns "
             f"(generated by cases/studies/vrd_diagnose_campaigns.py)", "",
             f"Truth {s['truth_model']}, fit {s['fit_model']}, case {s['case']}, {s['n_runs']} runs "
             f"per campaign (a 0.45 m drop calibrates, a 0.30 m drop validates).", "",
             "| truth \\ named | ground_compliance | another cause | null |", "|---|---|---|---|",
             f"| soil other than the case's ({s['n_effect']}) | {s['correct']} | {s['wrong_cause']} | {s['missed']} |",
             f"| case soil, nuisance sensors ({s['n_null']}) | {gc_null} | {other_null} | "
             f"{s['n_null'] - s['false_alarms']} |", "",
             "| campaign | hidden k, delta, c | sensor changes | named | gain (raw) | validate base -> ext "
             "| fitted k, c (/ hidden) | dBIC | diagnose s |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        gc = r["ground_compliance"]
        p = gc.get("params") or {}
        k, c = p.get("soil.stiffness_n_m_delta"), p.get("soil.damping_n_s_m")
        h = {**NOMINAL, **(r["truth_soil"] or {})}
        fitted = (f"{k:.3g}, {c:.3g} ({k / h['soil.stiffness_n_m_delta']:.2f}, "
                  f"{c / h['soil.damping_n_s_m']:.2f})") if k else "-"
        ext = r["extended_validate_error"]
        sc = ", ".join(f"{a}={b}" for a, b in r["sensor_changes"].items()) or "-"
        gain = f"{r['gain']:.2f} ({r['gain_raw']:.2f})" if r["named"] else \
            f"{gc.get('score') or 0:.2f} ({gc.get('score_raw') or 0:.2f}) gc"
        lines.append(f"| {r['campaign']} | {_soil(r['truth_soil'])} | {sc} | {r['named'] or 'null'} | {gain} "
                     f"| {r['baseline_validate_error']:.4f} -> "
                     f"{(gc.get('validate_error') or ext):.4f} | {fitted} | {gc.get('delta_bic') or 0:+.0f} "
                     f"| {r['diagnose_s']:.0f} |")
    lines += ["", "gain: relative reduction of the validate error beyond noise (raw: of the plain NRMSE); "
              "for unnamed campaigns the ground_compliance fit's ('gc'). fitted k, c: the "
              "ground_compliance fit (delta fixed at 1) and its ratio to the hidden values.", ""]
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
