"""Synthetic campaigns with a hidden effect and a realistic sensor model.

Truth: the case with hidden overrides (cause parameters, any dotted case key) or a model
variant (:mod:`flexland.validation.variants`), simulated from touchdown, free fall before.
Sensors (seeded): per-channel causal Butterworth anti-alias low-pass (cut-off drawn in
[300, 800] Hz, not written to the campaign), gauge gains N(1, 1 %) plus optional stated gain
errors, white noise (about 1 % of the channel range), 2 kHz sampling, and an unknown
pre-trigger so that data time zero is 20-60 ms before touchdown. Runs differ in touchdown
velocity and carriage mass; the first ~60 % calibrate, the rest validate.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from flexland.api import load_case, simulate
from flexland.errors import UserInputError
from flexland.validation import align
from flexland.validation.causes import catalog

CHANNELS = ("accel", "strut_force", "stroke", "ground_force")
VELOCITIES_M_S = (2.0, 1.5, 2.5, 1.75, 2.25, 1.25, 2.75, 1.6, 2.4, 1.9)
MASSES_KG = (1300.0, 1100.0, 1500.0, 1200.0, 1400.0)


@dataclass
class SensorModel:
    sample_hz: float = 2000.0
    noise_rel: float = 0.01  # noise sigma / channel range
    lowpass_hz_range: tuple = (300.0, 800.0)
    gain_sigma: float = 0.01
    gain_errors: dict = field(default_factory=dict)  # channel -> extra gain factor
    pre_trigger_s_range: tuple = (0.02, 0.06)
    record_s: float = 0.56  # after touchdown


def split_params(causes: list, params: dict) -> tuple[dict, dict]:
    """Assign ``--param`` keys to causes (by parameter name) or keep them as plain dotted
    case keys. Returns ({cause id: values}, plain overrides)."""
    reg = catalog()
    per_cause: dict = {c: {} for c in causes}
    plain = {}
    for key, v in params.items():
        owner = [c for c in causes if any(p.name == key for p in reg[c].params)]
        if owner:
            per_cause[owner[0]][key] = v
        elif "." in key:
            plain[key] = v
        else:
            raise UserInputError(f"--param {key}: not a parameter of {', '.join(causes) or 'any cause'}"
                                 f" and not a dotted case key")
    for c, vals in per_cause.items():
        cause = reg[c]
        for p in cause.params:
            if p.name not in vals:
                raise UserInputError(f"--cause {c}: missing --param {p.name}=VALUE "
                                     f"(bounds {p.lo:g}..{p.hi:g})")
    return per_cause, plain


def truth_overrides(case, per_cause: dict, plain: dict) -> dict:
    reg = catalog()
    ov = {}
    for c, vals in per_cause.items():
        ov.update(reg[c].overrides(case, vals))
    ov.update(plain)
    return ov


def conditions(n_runs: int, vary_mass: bool = True) -> list:
    out = []
    for i in range(n_runs):
        cond = {"drop.touchdown_velocity_m_s": VELOCITIES_M_S[i % len(VELOCITIES_M_S)]}
        if vary_mass:
            cond["carriage.mass_kg"] = MASSES_KG[(i * 2) % len(MASSES_KG)]
        out.append(cond)
    return out


def _truth(case_source, cond: dict, hidden: dict, variant, variant_params, record_s: float):
    base = load_case(case_source, dict(cond))
    ov = dict(cond)
    ov.update(hidden)
    ov["simulation.end_time_s"] = record_s
    case = load_case(case_source, ov)
    if variant:
        from flexland.engine.scipy_ref.drop_rig_variants import simulate_variant

        return case, simulate_variant(case, variant, variant_params or {})
    return base, simulate(case)


def _measure(res, gravity: float, sensor: SensorModel, rng) -> tuple[np.ndarray, dict, dict]:
    t = np.asarray(res.time_s, float)
    dt = float(np.median(np.diff(t)))
    pre = rng.uniform(*sensor.pre_trigger_s_range)
    n_pre = int(round(pre / dt))
    tt = np.concatenate([t[0] - dt * np.arange(n_pre, 0, -1), t]) + n_pre * dt  # data time
    step = int(round(1.0 / (sensor.sample_hz * dt)))
    idx = np.arange(0, len(tt), step)
    data, hidden = {}, {}
    for ch in CHANNELS:
        y = np.asarray(res.channels[ch], float)
        y = np.concatenate([np.full(n_pre, -gravity if ch == "accel" else 0.0), y])
        fc = rng.uniform(*sensor.lowpass_hz_range)
        y = align.lowpass(y, 1.0 / dt, fc, order=2, zero_phase=False)
        gain = rng.normal(1.0, sensor.gain_sigma) * sensor.gain_errors.get(ch, 1.0)
        ys = gain * y[idx]
        ys = ys + rng.normal(0.0, sensor.noise_rel * float(np.ptp(ys)), size=ys.shape)
        data[ch] = ys
        hidden[ch] = {"lowpass_hz": fc, "gain": gain}
    return tt[idx], data, {"touchdown_at_s": n_pre * dt, "sensors": hidden}


def synth_campaign(case_source, out_dir, causes=(), params=None, seed: int = 0, n_runs: int = 5,
                   sensor: SensorModel | None = None, variant: str | None = None,
                   variant_params: dict | None = None, n_validate: int | None = None,
                   vary_mass: bool = True) -> Path:
    """Write ``campaign.toml`` + ``run_NN.csv`` (+ ``truth.json``, which diagnose ignores)
    into ``out_dir``; return the directory."""
    causes = [c for c in causes if c and c != "none"]
    reg = catalog()
    for c in causes:
        if c not in reg:
            raise UserInputError(f"--cause {c!r}: expected one of {', '.join(reg)} or none")
        if not reg[c].applicable(load_case(case_source).system):
            raise UserInputError(f"--cause {c}: not applicable: {reg[c].not_applicable_reason}")
    if n_runs < 2:
        raise UserInputError(f"--runs {n_runs}: expected >= 2 (calibrate and validate runs)")
    per_cause, plain = split_params(causes, dict(params or {}))
    sensor = sensor or SensorModel()
    rng = np.random.default_rng(seed)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    n_val = n_validate if n_validate is not None else max(1, round(0.4 * n_runs))
    conds = conditions(n_runs, vary_mass)
    lines = [f'case = "{case_source}"',
             f'description = "synthetic campaign (seed {seed}); truth in truth.json"', ""]
    truth_runs = []
    for i, cond in enumerate(conds, start=1):
        base = load_case(case_source, dict(cond))
        hidden = truth_overrides(base, per_cause, plain)
        case, res = _truth(case_source, cond, hidden, variant, variant_params,
                           sensor.record_s)
        t, data, meta = _measure(res, case.drop.gravity_m_s2, sensor, rng)
        name = f"run_{i:02d}"
        header = ",".join(("time",) + CHANNELS)
        np.savetxt(out / f"{name}.csv", np.column_stack([t] + [data[c] for c in CHANNELS]),
                   delimiter=",", header=header, comments="", fmt="%.8g")
        role = "validate" if i > n_runs - n_val else "calibrate"
        lines += ["[[run]]", f'file = "{name}.csv"', f'role = "{role}"', "[run.condition]"]
        lines += [f'"{k}" = {v!r}' for k, v in cond.items()] + [""]
        truth_runs.append({"name": name, "role": role, "hidden_overrides": hidden, **meta})
    (out / "campaign.toml").write_text("\n".join(lines))
    truth = {"causes": causes, "params": {c: v for c, v in per_cause.items()}, "plain": plain,
             "variant": variant, "variant_params": variant_params, "seed": seed,
             "gain_errors": sensor.gain_errors, "runs": truth_runs}
    (out / "truth.json").write_text(json.dumps(truth, indent=2))
    return out
