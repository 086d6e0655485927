"""Does `flexland diagnose` find adapter friction different from the case's in long roll
records of the seed-002 sea-launch deck, and only there?

Synthetic roll campaigns of ``cases/sealaunch_mode3.toml`` (14 s from the vessel's start at
rest: one ramp period and one steady period, as the friction surface study) come from the
independent truth model, engine scipy ``rigid`` (flexland/engine/scipy_ref/sealaunch.py:
quaternion Newton-Euler, BDF, the contact laws summed in numpy), never the exudyn fit model.
The *effect* campaigns hide other adapter friction: mu_d and mu_s, and in some also the eq-15
transition speeds V_s / V_d, which the catalog's extension (``footpad_friction`` on this
system: adapter mu_d and mu_s - mu_d) does not fit. The *null* campaigns keep the case's
friction (one with 5 % gauge-gain errors on four adapter load cells: a sensor artefact). Runs
differ in the vessel's roll phase and amplitude (``SystemSpec.campaign_conditions``): phases 0
and 45 deg calibrate, 90 deg (mode 1) and 22.5 deg at 2.2 deg amplitude validate.
Sensors (flexland.validation.synth, seeded): roll angle and the 12 adapter load cells, causal
Butterworth anti-alias at an unknown 15-40 Hz, 100 Hz sampling, gain N(1, 1 %), 1 % noise,
record start at the vessel's start (the validation aligns at record start, ``SystemSpec.record``).

    python cases/studies/sealaunch_diagnose_campaigns.py --out cases/studies/results/sealaunch_diagnosis [--smoke]
"""
from __future__ import annotations

import json
import shutil
from pathlib import Path

from flexland.api import diagnose, synth_campaign
from flexland.validation.campaign_study import chosen_names, confusion_counts, run_study, study_parser
from flexland.validation.synth import SensorModel

CASE = "sealaunch_mode3"
TRUTH = "rigid"  # of the scipy engine (synth_campaign's variant engine)
CAUSE = "footpad_friction"
RECORD_S = 14.0
_SLOW = {"adapters.static_transition_velocity_m_s": 0.5e-3,
         "adapters.dynamic_transition_velocity_m_s": 0.6e-3}
# name -> (hidden overrides or None, sensor seed, gauge-gain errors)
CAMPAIGNS = {
    "adapter_mu_high": ({"adapters.dynamic_coefficient": 0.25, "adapters.static_excess": 0.08, **_SLOW},
                        31, {}),
    "null_a": (None, 41, {}),
    "adapter_mu_low": ({"adapters.dynamic_coefficient": 0.05, "adapters.static_excess": 0.02, **_SLOW},
                       33, {}),
    "null_gain": (None, 43, {f"adapter_force_{i}": 1.05 for i in (1, 2, 3, 4)}),
    "adapter_mu_mid": ({"adapters.dynamic_coefficient": 0.17, "adapters.static_excess": 0.03}, 32, {}),
    "null_b": (None, 42, {}),
}
SMOKE = ("adapter_mu_high", "null_a")
N_RUNS = 3  # phases 0 and 45 deg calibrate, 90 deg validate (the scipy truth costs ~1-4 min a run)
# CI size (tests/validation/test_sealaunch_diagnosis.py): one calibrate and one validate run of
# 4 s with the vessel's ramp shortened to 1.5 s (a stated run condition, truth and fit alike)
CI = {"ci_friction": (CAMPAIGNS["adapter_mu_high"][0], 51, {}), "ci_null": (None, 52, {})}
CI_RECORD_S, CI_RAMP_S = 4.0, 1.5


def sensor(gain_errors: dict, record_s: float = RECORD_S) -> SensorModel:
    return SensorModel(sample_hz=100.0, lowpass_hz_range=(15.0, 40.0), pre_trigger_s_range=(0.0, 0.0),
                       record_s=record_s, gain_errors=dict(gain_errors))


def make_campaign(name: str, out: Path) -> Path:
    ci = name in CI
    hidden, seed, gain_errors = (CI if ci else CAMPAIGNS)[name]
    d = out / "campaigns" / name
    if d.exists():
        shutil.rmtree(d)
    params = dict(hidden or {})
    if ci:
        params[RAMP_KEY] = CI_RAMP_S
    d = synth_campaign(CASE, d, params=params, seed=seed, n_runs=2 if ci else N_RUNS,
                       sensor=sensor(gain_errors, CI_RECORD_S if ci else RECORD_S), variant=TRUTH)
    if ci:  # the shortened ramp is a known condition of every run, not a hidden effect
        toml = d / "campaign.toml"
        toml.write_text(toml.read_text().replace("[run.condition]\n",
                                                 f'[run.condition]\n"{RAMP_KEY}" = {CI_RAMP_S}\n'))
    return d


RAMP_KEY = "vessel.ramp_time_s"


def main(argv=None) -> int:
    ap = study_parser(__doc__, SMOKE, tuple(CI))
    args = ap.parse_args(argv)
    names = chosen_names(ap, args, CAMPAIGNS, CI, SMOKE)
    out = Path(args.out)
    fname = ("sealaunch_diagnosis_ci.json" if args.ci else "sealaunch_diagnosis_smoke.json" if args.smoke
             else "sealaunch_diagnosis.json")
    record_s = CI_RECORD_S if args.ci else RECORD_S
    run_study(names, out, make_campaign=make_campaign,
              diagnose_campaign=lambda name, d, dd: diagnose(d, dd, workers=args.workers, iso=False),
              row=lambda name, doc, d, t: row(name, doc, (CI if args.ci else CAMPAIGNS)[name][0], t),
              write_summary=lambda rows: write_summary(out / fname, rows, record_s),
              reuse=args.reuse, collect=args.collect, make_only=args.make_only)
    return 0


def row(name: str, doc: dict, hidden, t_synth) -> dict:
    fc = {e["cause"]: e for e in doc["ranking"]}.get(CAUSE, {})
    return {"campaign": name, "hidden": CAUSE if hidden else None, "truth": hidden,
            "named": doc["cause"], "gain": doc["gain"], "reason": doc["decision"]["reason"],
            "baseline_validate_error": doc["baseline"]["validate_error"],
            "extended_validate_error": doc["extended"]["validate_error"],
            CAUSE: {"params": fc.get("params"), "score": fc.get("score"), "delta_bic": fc.get("delta_bic")},
            "artefact_score": doc["artefacts"][0]["score"] if doc["artefacts"] else None,
            "clock_offsets_s": doc["nuisance"]["offsets_s"],
            "synth_s": None if t_synth is None else round(t_synth, 1),
            "diagnose_s": round(doc["wall_time_s"], 1)}


def write_summary(path: Path, rows: list, record_s: float) -> dict:
    summary = {**confusion_counts(rows),
               "truth_model": f"scipy {TRUTH}", "fit_model": "exudyn rigid", "case": CASE,
               "record_s": record_s}
    path.write_text(json.dumps({"summary": summary, "campaigns": rows}, indent=2) + "\n")
    return summary


if __name__ == "__main__":
    raise SystemExit(main())
