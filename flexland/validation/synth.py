"""Synthetic campaigns with a hidden effect and a realistic sensor model.

Truth: the case with hidden overrides (cause parameters, any dotted case key) or a model of
the independent scipy engine (``--variant``, e.g. a physics variant the catalog does not
parameterise), simulated from touchdown, free fall before (each channel's declared
``free_fall_g``). Sensors (seeded): per-channel causal Butterworth anti-alias low-pass
(cut-off drawn in [300, 800] Hz, not written to the campaign), gauge gains N(1, 1 %) plus
optional stated gain errors, white noise (about 1 % of the channel range), 2 kHz sampling,
and an unknown pre-trigger so that data time zero is 20-60 ms before touchdown. The
channels are those the system declares ``measured``; runs differ in the conditions the
system declares for campaigns (``SystemSpec.campaign_conditions``: run i takes value
i mod n of each key); the first ~60 % calibrate, the rest validate.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from flexland.analysis.runs import simulate
from flexland.case import load_case
from flexland.errors import UserInputError
from flexland.systems.registry import system_of
from flexland.validation import align
from flexland.validation.causes import catalog, cause_for, is_applicable, not_applicable_reason

VARIANT_ENGINE = "scipy"  # the independent engine whose models serve as ``--variant`` truths


@dataclass
class SensorModel:
    sample_hz: float = 2000.0
    noise_rel: float = 0.01  # noise sigma / channel range
    lowpass_hz_range: tuple = (300.0, 800.0)
    gain_sigma: float = 0.01
    gain_errors: dict = field(default_factory=dict)  # channel -> extra gain factor
    pre_trigger_s_range: tuple = (0.02, 0.06)
    record_s: float = 0.56  # after touchdown


def split_params(causes: list, params: dict, spec) -> tuple[dict, dict]:
    """Assign ``--param`` keys to causes (by parameter name, as system ``spec`` declares
    them) or keep them as plain dotted case keys. Returns ({cause id: values}, plain
    overrides)."""
    reg = {c: cause_for(c, spec) for c in causes}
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
        for p in reg[c].params:
            if p.name not in vals:
                raise UserInputError(f"--cause {c}: missing --param {p.name}=VALUE "
                                     f"(bounds {p.lo:g}..{p.hi:g})")
    return per_cause, plain


def truth_overrides(case, per_cause: dict, plain: dict, spec) -> dict:
    ov = {}
    for c, vals in per_cause.items():
        ov.update(cause_for(c, spec).overrides(case, vals))
    ov.update(plain)
    return ov


def conditions(spec, n_runs: int, vary_all: bool = True) -> list:
    """Run i's condition: value i mod n of each campaign condition key of the system
    (only the first key with ``vary_all`` false)."""
    items = list(spec.campaign_conditions.items())
    if not vary_all:
        items = items[:1]
    return [{k: vals[i % len(vals)] for k, vals in items} for i in range(n_runs)]


def _truth(case_source, cond: dict, hidden: dict, variant, variant_params, record_s: float):
    base = load_case(case_source, dict(cond))
    ov = dict(cond)
    ov.update(hidden)
    ov["simulation.end_time_s"] = record_s
    case = load_case(case_source, ov)
    if variant:
        return case, simulate(case, model=variant, engine=VARIANT_ENGINE,
                              options=dict(variant_params or {}))
    return base, simulate(case)


def _measure(res, channels, gravity: float, sensor: SensorModel, rng) -> tuple[np.ndarray, dict, dict]:
    t = np.asarray(res.time_s, float)
    dt = float(np.median(np.diff(t)))
    pre = rng.uniform(*sensor.pre_trigger_s_range)
    n_pre = int(round(pre / dt))
    tt = np.concatenate([t[0] - dt * np.arange(n_pre, 0, -1), t]) + n_pre * dt  # data time
    step = int(round(1.0 / (sensor.sample_hz * dt)))
    idx = np.arange(0, len(tt), step)
    data, hidden = {}, {}
    for ch in channels:
        y = np.asarray(res.channels[ch], float)
        y = np.concatenate([np.full(n_pre, align.free_fall_value(res.specs[ch], gravity)), y])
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
                   vary_all: bool = True) -> Path:
    """Write ``campaign.toml`` + ``run_NN.csv`` (+ ``truth.json``, which diagnose ignores)
    into ``out_dir``; return the directory. ``vary_all`` false: runs differ in the first
    campaign condition of the system only."""
    causes = [c for c in causes if c and c != "none"]
    spec = system_of(load_case(case_source))
    reg = catalog()
    for c in causes:
        if c not in reg:
            raise UserInputError(f"--cause {c!r}: expected one of {', '.join(reg)} or none")
        if not is_applicable(c, spec):
            raise UserInputError(f"--cause {c}: not applicable: {not_applicable_reason(c, spec)}")
    if variant and not spec.supports(variant, VARIANT_ENGINE):
        offered = spec.engines.get(VARIANT_ENGINE, ())
        raise UserInputError(f"--variant {variant!r}: expected one of {', '.join(offered) or '(none)'}"
                             f" (models of the {VARIANT_ENGINE} engine for system {spec.name})")
    if n_runs < 2:
        raise UserInputError(f"--runs {n_runs}: expected >= 2 (calibrate and validate runs)")
    per_cause, plain = split_params(causes, dict(params or {}), spec)
    channels = spec.measured_channels()
    sensor = sensor or SensorModel()
    rng = np.random.default_rng(seed)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    n_val = n_validate if n_validate is not None else max(1, round(0.4 * n_runs))
    conds = conditions(spec, n_runs, vary_all)
    lines = [f'case = "{case_source}"',
             f'description = "synthetic campaign (seed {seed}); truth in truth.json"', ""]
    truth_runs = []
    for i, cond in enumerate(conds, start=1):
        base = load_case(case_source, dict(cond))
        hidden = truth_overrides(base, per_cause, plain, spec)
        case, res = _truth(case_source, cond, hidden, variant, variant_params,
                           sensor.record_s)
        t, data, meta = _measure(res, channels, spec.gravity_m_s2(case), sensor, rng)
        name = f"run_{i:02d}"
        header = ",".join(("time",) + channels)
        np.savetxt(out / f"{name}.csv", np.column_stack([t] + [data[c] for c in channels]),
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
