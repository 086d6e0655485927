"""Elastomer hysteresis on the seed-004 drop rig: is it found where it is, and only there?

Synthetic drop-test campaigns of ``cases/lslg_drop_test.toml`` come from an independent truth
model (scipy engine, model ``bouc_wen_esa``: a rate-independent Bouc-Wen absorber, LSODA)
or, for the null study, from the plain three-mass model integrated by scipy; a sensor model
the fit never sees (causal Butterworth of random order 2 or 4 and cut-off 80-250 Hz, 2 kHz
sampling as Table 3, gauge gain N(1, 0.03), 1 % noise, 2-20 ms pre-trigger) turns them
into ground-force records. The fit model is the exudyn three-mass model; the catalog's
``elastomer_hysteresis`` extension is its standard-linear-solid branch
(``esa.hysteresis_fraction``, ``esa.hysteresis_relaxation_time_s``: another formulation, so
no inverse crime). Trigger offset and gauge gain are nuisances fitted per run.

Decision: the cause is reported when the relative reduction of the validation error (gain)
exceeds a threshold frozen from the null study (the largest null gain plus a margin); below
it the result is null. Each campaign is also written in flexland's campaign format
(``campaign.toml`` + CSV) for ``flexland diagnose``.

    python cases/studies/lslg_hysteresis.py --out cases/results/lslg_hysteresis [--null 8 --truth 6]
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from scipy import signal
from scipy.optimize import least_squares

from flexland.api import get_system, load_case, simulate

HERE = Path(__file__).resolve().parent
CASE = HERE.parent / "lslg_drop_test.toml"
SAMPLE_HZ = 2000.0  # Table 3: force sensors at 2 kHz
RECORD_S = 0.35
COMPARE_LOWPASS_HZ = 60.0  # applied zero-phase to model and data alike
OFFSETS_S = np.arange(0.0, 0.0255, 0.00025)  # trigger-offset search
CONDITIONS = ((7350.0, 3.0, "calibrate"), (6000.0, 2.0, "calibrate"), (7350.0, 1.5, "calibrate"),
              (6000.0, 2.5, "validate"), (7350.0, 2.25, "validate"))
MARGIN = 0.1  # added to the largest null gain


def truth_run(w, v, truth: dict | None):
    ov = {"landing.landing_weight_kg": w, "landing.sink_velocity_m_s": v, "simulation.end_time_s": RECORD_S,
          "simulation.output_step_s": 1e-4}
    case = load_case(CASE, ov)
    if truth:
        return simulate(case, model="bouc_wen_esa", engine="scipy", options=truth)
    return simulate(case, model="three_mass", engine="scipy")


MEASURED = ("ground_force", "stroke")  # force platform (Table 3) + an assumed ESA displacement gauge


def measure(res, rng) -> tuple[np.ndarray, dict, dict]:
    """Sensor model per channel: causal Butterworth (random order/cut-off), 2 kHz, gain,
    noise; one pre-trigger per run."""
    t = res.time_s
    dt = t[1] - t[0]
    pre = rng.uniform(0.002, 0.020)
    n_pre = int(round(pre / dt))
    step = int(round(1.0 / (SAMPLE_HZ * dt)))
    data, hidden = {}, {"pre_trigger_s": pre}
    for ch in MEASURED:
        y = np.concatenate([np.zeros(n_pre), np.asarray(res[ch], float)])
        order, fc = int(rng.choice([2, 4])), float(rng.uniform(80.0, 250.0))
        y = signal.sosfilt(signal.butter(order, fc, fs=1.0 / dt, output="sos"), y)
        gain = float(rng.normal(1.0, 0.03))
        ys = gain * y[::step]
        data[ch] = ys + rng.normal(0.0, 0.01 * np.ptp(ys), ys.shape)
        hidden[ch] = {"order": order, "cutoff_hz": fc, "gain": gain}
    return np.arange(len(data[MEASURED[0]])) / SAMPLE_HZ, data, hidden


def synth_campaign(truth: dict | None, seed: int, out_dir: Path | None = None) -> list[dict]:
    rng = np.random.default_rng(seed)
    runs = []
    for i, (w, v, role) in enumerate(CONDITIONS):
        t, y, hidden = measure(truth_run(w, v, truth), rng)
        runs.append({"name": f"run_{i + 1:02d}", "W": w, "v": v, "role": role, "t": t, "y": y, "hidden": hidden})
    if out_dir is not None:
        write_campaign(out_dir, runs, truth)
    return runs


def write_campaign(out_dir: Path, runs: list[dict], truth) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    lines = ['case = "lslg_drop_test"', ""]
    for r in runs:
        np.savetxt(out_dir / f"{r['name']}.csv", np.column_stack([r["t"]] + [r["y"][c] for c in MEASURED]),
                   delimiter=",", header=",".join(("time",) + MEASURED), comments="", fmt="%.9g")
        lines += ["[[run]]", f'file = "{r["name"]}.csv"', f'role = "{r["role"]}"', "[run.condition]",
                  f'"landing.landing_weight_kg" = {r["W"]}', f'"landing.sink_velocity_m_s" = {r["v"]}', ""]
    (out_dir / "campaign.toml").write_text("\n".join(lines))
    (out_dir / "truth.json").write_text(json.dumps({"truth": truth or "none",
                                                    "sensors": {r["name"]: r["hidden"] for r in runs}}, indent=2))


def model_trace(w, v, overrides: dict):
    ov = {"landing.landing_weight_kg": w, "landing.sink_velocity_m_s": v, "simulation.end_time_s": RECORD_S,
          "simulation.output_step_s": 1.0 / SAMPLE_HZ, **overrides}
    r = simulate(load_case(CASE, ov), model="three_mass")
    return r.time_s, {ch: np.asarray(r[ch], float) for ch in MEASURED}


def _zero_phase(y):
    return signal.sosfiltfilt(signal.butter(2, COMPARE_LOWPASS_HZ, fs=SAMPLE_HZ, output="sos"), y)


def run_residual(run: dict, tm, ym_all: dict) -> np.ndarray:
    """Normalised residuals of one run, all measured channels."""
    return np.concatenate([channel_residual(run["t"], run["y"][ch], tm, ym_all[ch]) for ch in MEASURED])


def channel_residual(td, y, tm, ym) -> np.ndarray:
    """Normalised residual of one channel after the nuisances: trigger offset (grid search) and
    gauge gain (closed form), both signals through the same zero-phase low-pass."""
    yd = _zero_phase(y)
    pre = np.arange(-int(round(OFFSETS_S[-1] * SAMPLE_HZ)) - 2, 0) / SAMPLE_HZ  # free fall: no force
    tm_ext = np.concatenate([pre, tm])
    ym_f = _zero_phase(np.concatenate([np.zeros(len(pre)), ym]))  # filter once, then shift
    best = None
    for off in OFFSETS_S:
        m = np.interp(td - off, tm_ext, ym_f, left=0.0, right=ym_f[-1])
        g = float(m @ yd / max(m @ m, 1e-12))
        r = (g * m - yd) / np.ptp(yd)
        c = float(r @ r)
        if best is None or c < best[0]:
            best = (c, r)
    return best[1]


def campaign_error(runs, overrides, role) -> tuple[float, np.ndarray]:
    res = np.concatenate([run_residual(r, *model_trace(r["W"], r["v"], overrides)) for r in runs if r["role"] == role])
    return float(np.sqrt(np.mean(res**2))), res


CAUSES = ("elastomer_hysteresis", "ground_compliance")  # the catalog causes that apply with parameters


def fit_cause(runs: list[dict], cause_id: str, starts=((0.3, 0.5), (0.6, 0.2))) -> dict:
    """Least-squares fit of one cause's parameters (unit-cube coordinates) on the calibrate runs."""
    cause = get_system("lslg_gear").causes[cause_id]
    P = cause.params
    case = load_case(CASE)
    to_ov = lambda u: cause.to_overrides(case, {p.name: p.value(x) for p, x in zip(P, u)})  # noqa: E731
    best = None
    for u0 in starts:
        sol = least_squares(lambda u: campaign_error(runs, to_ov(u), "calibrate")[1], u0[:len(P)], bounds=(0.0, 1.0),
                            diff_step=1e-2, max_nfev=25, x_scale=0.3)
        if best is None or sol.cost < best.cost:
            best = sol
    params = to_ov(best.x)
    return {"cause": cause_id, "params": params, "calibrate_error": campaign_error(runs, params, "calibrate")[0],
            "validate_error": campaign_error(runs, params, "validate")[0]}


def diagnose(runs: list[dict], threshold: float | None = None, causes=CAUSES, starts=((0.3, 0.5), (0.6, 0.2))) -> dict:
    """Baseline errors, every cause fitted and ranked by validate error; ``cause`` = the top one
    when its gain exceeds ``threshold`` (None: no decision, as in the null study)."""
    base_cal, _ = campaign_error(runs, {}, "calibrate")
    base_val, _ = campaign_error(runs, {}, "validate")
    ranking = sorted((fit_cause(runs, c, starts) for c in causes), key=lambda r: r["validate_error"])
    for r in ranking:
        r["gain"] = 1.0 - r["validate_error"] / base_val
    top = ranking[0]
    decided = threshold is not None and top["gain"] > threshold
    return {"cause": top["cause"] if decided else None, "ranking": ranking,
            "baseline": {"calibrate_error": base_cal, "validate_error": base_val},
            "extended": {"calibrate_error": top["calibrate_error"], "validate_error": top["validate_error"]},
            "gain": top["gain"], "params": top["params"]}


TRUTHS = ({"alpha": 0.6, "yield_displacement_m": 0.02}, {"alpha": 0.75, "yield_displacement_m": 0.01},
          {"alpha": 0.5, "yield_displacement_m": 0.03})


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/lslg_hysteresis")
    ap.add_argument("--null", type=int, default=8, help="null campaigns (no hysteresis)")
    ap.add_argument("--truth", type=int, default=6, help="campaigns with Bouc-Wen hysteresis")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    null = []
    for seed in range(args.null):
        d = diagnose(synth_campaign(None, 100 + seed, out / "campaigns" / f"null_{seed:02d}"))
        null.append({"seed": 100 + seed, **d})
        print(f"[hysteresis] null {seed}: top {d['ranking'][0]['cause']} gain {d['gain']:+.3f}", flush=True)
    threshold = max(n["gain"] for n in null) + MARGIN  # frozen from here on
    truth = []
    for i in range(args.truth):
        tr = TRUTHS[i % len(TRUTHS)]
        d = diagnose(synth_campaign(tr, 200 + i, out / "campaigns" / f"truth_{i:02d}"), threshold)
        truth.append({"seed": 200 + i, "truth": tr, **d})
        print(f"[hysteresis] truth {i} {tr}: gain {d['gain']:+.3f} -> {d['cause']}", flush=True)
    for n in null:
        n["cause"] = n["ranking"][0]["cause"] if n["gain"] > threshold else None
    doc = {"threshold": threshold, "threshold_rule": f"largest null gain + {MARGIN}", "null": null, "truth": truth,
           "correct": sum(t["cause"] == "elastomer_hysteresis" for t in truth), "n_truth": len(truth),
           "false_alarms": sum(n["cause"] is not None for n in null), "n_null": len(null),
           "wall_time_s": time.perf_counter() - t0}
    (out / "hysteresis.json").write_text(json.dumps(doc, indent=2))
    _report(out / "report.md", doc)
    print(f"wrote {out / 'report.md'}")
    return 0


def _report(path, doc):
    L = ["# Seed 004: elastomer hysteresis, found on Bouc-Wen campaigns and silent on null campaigns", "",
         "Truth: scipy Bouc-Wen ESA (independent formulation and integrator) or the plain three-mass model "
         "(null); unknown sensor filter order/cut-off, gain, noise and trigger offset. Fit: exudyn three-mass "
         "model + the catalog's standard-linear-solid branch; trigger offset and gain are nuisances. "
         "Measured channels: ground force (force platform, Table 3) and ESA compression (an assumed displacement "
         "gauge: with the force alone, tyre compliance fits the hysteresis campaigns almost as well). "
         "3 calibrate + 2 validate runs per campaign; gain = 1 - validate error (extended) / validate error "
         "(baseline).", "",
         f"Frozen threshold: {doc['threshold']:.3f} ({doc['threshold_rule']}).", "",
         "| campaign | truth | baseline validate error | ranking (validate error, gain) | fitted parameters of the top cause | decision |",
         "|---|---|---|---|---|---|"]
    for kind in ("null", "truth"):
        for c in doc[kind]:
            tr = "none" if kind == "null" else f"Bouc-Wen alpha {c['truth']['alpha']}, z_y {c['truth']['yield_displacement_m']} m"
            rank = "; ".join(f"{r['cause']} {r['validate_error'] * 100:.2f} % ({r['gain']:+.2f})" for r in c["ranking"])
            pars = ", ".join(f"{k.split('.')[-1]} {v:.4g}" for k, v in c["params"].items())
            L.append(f"| {kind} {c['seed']} | {tr} | {c['baseline']['validate_error'] * 100:.2f} % | {rank} | {pars} | "
                     f"{c['cause'] or 'null'} |")
    L += ["", f"Result: correct {doc['correct']}/{doc['n_truth']} on hysteresis campaigns, false alarms "
          f"{doc['false_alarms']}/{doc['n_null']} on null campaigns (the null campaigns set the threshold, so "
          "this false-alarm count is in-sample; the CI test checks one fresh null and one fresh truth campaign "
          "against the frozen value).", "",
          "The diagnosis here is this script's own least-squares fit with nuisances, not `flexland diagnose`: "
          "the validation layer of this tree is written for the drop rig's keys. The campaigns are written in "
          "the campaign format (`campaigns/*/campaign.toml`) for it.", "",
          f"Wall time {doc['wall_time_s']:.0f} s. Made by `python cases/studies/lslg_hysteresis.py --out "
          "cases/results/lslg_hysteresis`."]
    path.write_text("\n".join(L) + "\n")


if __name__ == "__main__":
    raise SystemExit(main())
