"""Does `flexland diagnose` name flexibility of the legs on the seed-000 four-leg lander when the
truth has it, and nothing when it does not? (issue 15 item 6)

Synthetic drop campaigns of ``cases/rlv_all_legs.toml`` (fit model: the case's rigid lander;
the catalog's causes compete as usual: gas exponent, orifice, seal, ground, footpad friction,
and ``structural_flexibility`` = the case's flexible model). The truth is the variant of
:mod:`flexland.engine.exudyn.rlv_truth`, never the fit model with a catalog override:

* *effect* campaigns: flexible legs of another discretisation (part meshes 0.8x the case's
  element size, 16 or 20 CB modes instead of the case's 12 (the committed session-4 campaigns:
  12 or 16 against the case's 8 then), constant modal damping 2-5 % instead of the
  ADAMS-default scheme, leg modulus x 0.90-0.98), drawn per campaign from its seed;
* *null* campaigns: the rigid lander;
* both: unknown leg-height offsets 0-2 mm per leg, time step 1e-4 s (fit: 2e-4 s), and the
  sensor chain of :mod:`flexland.validation.sensors` (Butterworth/Bessel anti-alias of order
  1-4 and cut-off 250-1000 Hz, gauge gains N(1, 1.5 %), noise 0.4-1.5 % of range, 20-60 ms
  pre-trigger, 2 kHz); ``null_gain`` has a 6 % gauge error on leg 1's load cell.

Channels a lander drop test measures: body acceleration, strut load and buffer stroke per leg.
Runs: touchdown at 2.0 and 1.5 m/s calibrate, 2.5 m/s validate (``SystemSpec.campaign_conditions``),
records 0.32 s after touchdown (diagnosis window 0.25 s, ``SystemSpec.record``).

    python cases/studies/rlv_diagnose_campaigns.py --out cases/studies/results/rlv_diagnosis [--smoke]
    python cases/studies/rlv_diagnose_campaigns.py --out cases/studies/results/rlv_diagnosis --ci

writes ``campaigns/<name>/`` (campaign.toml, run CSVs, truth.json, which diagnose never reads),
``diagnosis/<name>/`` (diagnosis.json, report) and ``rlv_diagnosis.json`` (summary + one row
per campaign). ``--ci``: the two small campaigns the CI test diagnoses
(tests/validation/test_rlv_diagnosis.py): one calibrate and one validate run of 0.2 s, against
``ci_case.toml`` (the case with coarse copies of the part meshes, so a cold CB cache reduces
them in seconds).
"""
from __future__ import annotations

import json
import os
import shutil
import time
from pathlib import Path

import numpy as np

from flexland.api import diagnose, get_system
from flexland.engine.exudyn.rlv_truth import draw_truth, simulate_truth
from flexland.validation.campaign_study import chosen_names, confusion_counts, run_study, study_parser
from flexland.validation.sensors import SensorChain, draw_sensors, write_campaign

HERE = Path(__file__).resolve().parent
CASE = str((HERE.parent / "rlv_all_legs.toml").resolve())
SPEC = get_system("rlv_lander")
CAUSE = "structural_flexibility"
CHANNELS = ("accel",) + SPEC.family("strut_force") + SPEC.family("stroke")
ROLES = ("calibrate", "calibrate", "validate")
RECORD_S = 0.32
# name -> (truth has flexible legs, seed, gauge-gain errors)
CAMPAIGNS = {
    "flex_a": (True, 61, {}),
    "null_a": (False, 71, {}),
    "flex_b": (True, 62, {}),
    "null_gain": (False, 73, {"strut_force_1": 1.06}),
    "flex_c": (True, 63, {}),
    "null_b": (False, 72, {}),
}
SMOKE = ("flex_a", "null_a")
CI = {"ci_flex": (True, 81, {}), "ci_null": (False, 82, {})}
CI_RECORD_S = 0.2
CI_WINDOW_S = 0.1
CI_CAUSES = ("orifice_damping", CAUSE)


def make_campaign(name: str, out: Path) -> Path:
    ci = name in CI
    flexible, seed, gain_errors = (CI if ci else CAMPAIGNS)[name]
    d = out / "campaigns" / name
    if d.exists():
        shutil.rmtree(d)
    rng = np.random.default_rng(seed)
    truth = draw_truth(rng, flexible)
    chain = SensorChain(gain_errors=dict(gain_errors))
    sensors = draw_sensors(chain, CHANNELS, rng)
    key, values = next(iter(SPEC.campaign_conditions.items()))
    n = 2 if ci else len(ROLES)
    roles = ("calibrate", "validate") if ci else ROLES
    case_src = str((out / "ci_case.toml").resolve()) if ci else CASE
    runs = []
    for i in range(n):
        cond = {key: values[i % len(values)]}
        t0 = time.perf_counter()
        _, res = simulate_truth(case_src, cond, truth, CI_RECORD_S if ci else RECORD_S,
                                out / "truth_parts")
        print(f"{name}: run {i + 1} {cond} truth {'flexible' if flexible else 'rigid'} "
              f"{time.perf_counter() - t0:.0f} s", flush=True)
        runs.append((cond, roles[i], res))
    doc = {"hidden": CAUSE if flexible else None, "truth": truth.as_dict(), "seed": seed,
           "gain_errors": gain_errors, "truth_model": "flexland.engine.exudyn.rlv_truth"}
    rel = os.path.relpath(case_src, d.resolve())  # relative: the committed campaign relocates
    write_campaign(d, rel, runs, CHANNELS, sensors, doc, chain, rng,
                   description=f"synthetic rlv drop campaign {name} (seed {seed}); truth in truth.json")
    if ci:  # CI time: compare the impact window only (both peaks, 5-35 ms); a stated analysis key
        toml = d / "campaign.toml"
        toml.write_text(toml.read_text() + f"\n[analysis]\nwindow_s = {CI_WINDOW_S}\n")
    return d


def main(argv=None) -> int:
    ap = study_parser(__doc__, SMOKE, tuple(CI), f", diagnosed with {', '.join(CI_CAUSES)}")
    args = ap.parse_args(argv)
    names = chosen_names(ap, args, CAMPAIGNS, CI, SMOKE)
    out = Path(args.out)
    table = CI if args.ci else CAMPAIGNS
    fname = ("rlv_diagnosis_ci.json" if args.ci else "rlv_diagnosis_smoke.json" if args.smoke
             else "rlv_diagnosis.json")

    def diagnose_campaign(name, d, dd):
        return diagnose(d, dd, workers=args.workers, iso=False,
                        causes=list(CI_CAUSES) if args.ci else None)

    def make_row(name, doc, d, t_synth):
        return row(name, doc, table[name][0], json.loads((d / "truth.json").read_text()), t_synth)

    run_study(names, out, make_campaign=make_campaign, diagnose_campaign=diagnose_campaign,
              row=make_row, write_summary=lambda rows: write_summary(out / fname, rows),
              reuse=args.reuse, collect=args.collect, make_only=args.make_only)
    return 0


def row(name: str, doc: dict, flexible: bool, truth: dict, t_synth) -> dict:
    return {"campaign": name, "hidden": CAUSE if flexible else None, "truth": truth["truth"],
            "named": doc["cause"], "gain": doc["gain"], "gain_raw": doc["gain_raw"],
            "reason": doc["decision"]["reason"],
            "baseline_validate_error": doc["baseline"]["validate_error"],
            "extended_validate_error": doc["extended"]["validate_error"],
            "causes": {e["cause"]: {"delta_bic": round(e["delta_bic"], 1), "score": round(e["score"], 3),
                                    "validate_error": e["validate_error"], "form": e.get("form"),
                                    "params": e["params"]} for e in doc["ranking"]},
            "ranking": [e["cause"] for e in doc["ranking"]],
            "separability": doc["separability"],
            "artefact": ({"score": round(doc["artefacts"][0]["score"], 3),
                          "delta_bic": round(doc["artefacts"][0]["delta_bic"], 1)}
                         if doc["artefacts"] else None),
            "synth_s": None if t_synth is None else round(t_synth, 1),
            "diagnose_s": round(doc["wall_time_s"], 1)}


def write_summary(path: Path, rows: list) -> dict:
    gains = [r["gain"] for r in rows if r["hidden"] and r["named"] == r["hidden"]]
    summary = {**confusion_counts(rows),
               "median_gain_named": float(np.median(gains)) if gains else None,
               "truth_model": "flexland.engine.exudyn.rlv_truth (flexible: 0.8x mesh, 16-20 modes (session-4 campaigns: 12-16), "
                              "constant damping, modulus x0.90-0.98; null: rigid; both: leg-height "
                              "offsets 0-2 mm, step 1e-4 s) + flexland.validation.sensors",
               "fit_model": "exudyn rigid (structural_flexibility: the case's flexible model)",
               "case": "rlv_all_legs", "channels": list(CHANNELS), "record_s": RECORD_S}
    path.write_text(json.dumps({"summary": summary, "campaigns": rows}, indent=2) + "\n")
    plot_summary(path.with_suffix(".png"), rows)
    return summary


def plot_summary(path: Path, rows: list) -> None:
    """Validate error per cause (and baseline) for every campaign: one bar group each."""
    import matplotlib.pyplot as plt

    causes = sorted({c for r in rows for c in r["causes"]})
    fig, ax = plt.subplots(figsize=(1.6 + 1.5 * len(rows), 4.4))
    w = 0.8 / (len(causes) + 1)
    for j, r in enumerate(rows):
        vals = [r["baseline_validate_error"]] + [r["causes"].get(c, {}).get("validate_error") or 0.0
                                                 for c in causes]
        for k, v in enumerate(vals):
            ax.bar(j + (k - len(causes) / 2) * w, 100 * v, w, color=f"C{k}",
                   label=(["baseline (rigid)"] + causes)[k] if j == 0 else None)
        ax.text(j, 0.2, f"named: {r['named'] or 'null'}", rotation=90, ha="center", va="bottom",
                fontsize=7)
    ax.set_xticks(range(len(rows)), [r["campaign"] for r in rows])
    ax.set_ylabel("validate NRMSE [%]")
    ax.set_title("rlv_all_legs: validate error per cause (truth: rlv_truth + sensor chain)", fontsize=9)
    ax.legend(fontsize=6, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.1))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
