"""Seeded drop-rig campaigns from the independent truth model
(:mod:`flexland.engine.scipy_ref.drop_rig_truth`) through a random sensor chain
(:mod:`flexland.validation.sensors`), shared by the tests (``tests/validation``) and the
study (``benchmarks/bench_diagnose.py``). No campaign here is made with the fit model or a
catalog override: the truth has its own formulation, integrator and model forms.

Every campaign draws the nominal rig's own leg mode (20-40 kg at 350-500 Hz, above the
analysis band) and its sensors; an effect scenario adds one (or two) hidden effects with a
random magnitude and model form.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from flexland.case import load_case
from flexland.engine.scipy_ref.drop_rig_truth import TruthParams, simulate_truth
from flexland.systems.registry import get_system
from flexland.validation.sensors import SensorChain, draw_sensors, sensor_signal, write_campaign
from flexland.validation.synth import conditions

SYSTEM = "drop_rig"
CAUSE_IDS = ("gas_polytropic_exponent", "orifice_damping", "seal_friction",
             "structural_flexibility", "ground_compliance")
CHANNELS = ("accel", "strut_force", "stroke", "ground_force")


@dataclass
class Scenario:
    name: str
    expected: str | None  # the cause diagnose must name (None: must name nothing)
    truth: dict = field(default_factory=dict)  # TruthParams fields of the hidden effect(s)
    secondary: str | None = None  # two-effect campaigns: the smaller effect
    form: str = ""  # model form of the hidden effect (report only)
    chain: dict = field(default_factory=dict)  # SensorChain overrides (null artefacts)
    parts: dict = field(default_factory=dict)  # two-effect: cause -> its own truth fields


def _logu(rng, lo, hi):
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def effect_truth(cause: str, rng, form: str | None = None) -> tuple[dict, str]:
    """Hidden physics for ``cause`` with a random magnitude and model form."""
    if cause == "gas_polytropic_exponent":
        form = form or ("constant" if rng.random() < 0.5 else "thermal")
        if form == "constant":
            return {"gas_exponent": float(rng.uniform(1.17, 1.4))}, form
        return {"gas_model": "thermal", "gas_tau_s": _logu(rng, 0.03, 0.4)}, form
    if cause == "orifice_damping":
        up = rng.random() < 0.5
        sc = float(rng.uniform(0.68, 0.85) if up else rng.uniform(1.2, 1.5))
        return {"cd_scale_compression": sc, "cd_scale_extension": sc * float(rng.uniform(0.9, 1.1))}, \
            "cd_up" if not up else "cd_down"
    if cause == "seal_friction":
        form = form or ("constant" if rng.random() < 0.5 else "pressure")
        if form == "constant":
            return {"seal_constant_n": float(rng.uniform(900.0, 3000.0))}, form
        return {"seal_pressure_area_m2": float(rng.uniform(2e-4, 6e-4))}, form
    if cause == "structural_flexibility":
        return {"leg_mass_kg": float(rng.uniform(20.0, 80.0)),
                "leg_frequency_hz": _logu(rng, 35.0, 90.0),
                "leg_damping_ratio": float(rng.uniform(0.03, 0.12))}, "leg_mode"
    if cause == "ground_compliance":
        return {"ground_model": "hunt_crossley", "ground_stiffness": _logu(rng, 1e7, 6e7),
                "ground_exponent": float(rng.uniform(1.3, 1.7)),
                "ground_alpha_s_m": _logu(rng, 0.5, 3.0)}, "hunt_crossley"
    raise KeyError(cause)


def single_cause(cause: str, seed: int, form: str | None = None, attempt: int = 0) -> Scenario:
    """One hidden effect of ``cause``; ``attempt`` > 0 redraws it (sized study)."""
    base = 1000 + 17 * seed + CAUSE_IDS.index(cause)
    rng = np.random.default_rng(base if attempt == 0 else [base, attempt])
    truth, form = effect_truth(cause, rng, form)
    return Scenario(f"{cause}_{form}_s{seed}", cause, truth, form=form)


TWO_EFFECT_PAIRS = (("seal_friction", "gas_polytropic_exponent"), ("orifice_damping", "seal_friction"),
                    ("gas_polytropic_exponent", "orifice_damping"), ("structural_flexibility", "seal_friction"),
                    ("seal_friction", "orifice_damping"), ("ground_compliance", "seal_friction"),
                    ("gas_polytropic_exponent", "seal_friction"), ("orifice_damping", "gas_polytropic_exponent"))
# the secondary effect's deviation from the data sheet, linear in a size d (sized by SNR)
SECONDARY_START = {"seal_friction": 600.0, "gas_polytropic_exponent": 0.05, "orifice_damping": 0.1}


def secondary_truth(sec: str, size: float, sign: float = 1.0) -> dict:
    """Truth fields of a secondary effect of size ``size``: seal friction data sheet + size
    [N]; gas exponent data sheet + size; orifice discharge coefficients x (1 + size)^sign."""
    if sec == "seal_friction":
        return {"seal_constant_n": 300.0 + size}
    if sec == "gas_polytropic_exponent":
        return {"gas_exponent": 1.10 + size}
    if sec == "orifice_damping":
        f = (1.0 + size) ** sign
        return {"cd_scale_compression": f, "cd_scale_extension": f}
    raise KeyError(sec)


def two_effect(seed: int) -> Scenario:
    """A dominant effect plus a smaller one of another cause (pairs cycle with the seed)."""
    pairs = (("seal_friction", "gas_polytropic_exponent"), ("orifice_damping", "seal_friction"),
             ("gas_polytropic_exponent", "orifice_damping"), ("structural_flexibility", "seal_friction"),
             ("seal_friction", "orifice_damping"))
    main, sec = pairs[seed % len(pairs)]
    rng = np.random.default_rng(5000 + seed)
    t_main, f_main = effect_truth(main, rng, "constant" if main != "orifice_damping" else None)
    small = {"seal_friction": {"seal_constant_n": float(rng.uniform(700.0, 1000.0))},
             "gas_polytropic_exponent": {"gas_exponent": float(rng.uniform(1.15, 1.18))},
             "orifice_damping": {"cd_scale_compression": 0.85, "cd_scale_extension": 0.85}}[sec]
    return Scenario(f"two_{main}+{sec}_s{seed}", main, {**t_main, **small}, secondary=sec,
                    form=f_main)


def null_scenario(seed: int) -> Scenario:
    """Nominal physics; the sensor side varies with the seed: clean chain, a gauge gain
    8-12 % off on one channel, unstated 60-140 Hz filters, or wide trigger offsets."""
    rng = np.random.default_rng(2000 + seed)
    kind = ("plain", "gain", "lowpass", "trigger")[seed % 4]
    chain: dict = {}
    if kind == "gain":
        ch = CHANNELS[int(rng.integers(0, 3))]
        g = float(rng.uniform(1.08, 1.12) if rng.random() < 0.5 else rng.uniform(0.88, 0.92))
        chain = {"gain_errors": {ch: g}}
    elif kind == "lowpass":
        chain = {"cutoff_hz_range": (60.0, 140.0)}
    elif kind == "trigger":
        chain = {"pre_trigger_s_range": (0.005, 0.09)}
    return Scenario(f"null_{kind}_s{seed}", None, form=kind, chain=chain)


def nominal_truth(rng) -> dict:
    """The real rig's own leg mode (stiff: above the analysis band)."""
    return {"leg_mass_kg": float(rng.uniform(20.0, 40.0)),
            "leg_frequency_hz": float(rng.uniform(350.0, 500.0)),
            "leg_damping_ratio": float(rng.uniform(0.02, 0.05))}


def build(scn: Scenario, out_dir, seed: int, n_runs: int = 3, record_s: float = 0.4,
          n_validate: int | None = None, with_snr: bool = False):
    """Write the campaign of ``scn``; return its directory (and the effect SNR of the
    weakest run with ``with_snr``: RMS over the record of truth-with-effect minus nominal
    truth, over the channel's noise sigma, best channel, weakest run)."""
    rng = np.random.default_rng(10_000 + seed)
    nominal = TruthParams(**nominal_truth(rng))
    truth = replace(nominal, **scn.truth)
    chain = SensorChain(**scn.chain)
    sensors = draw_sensors(chain, CHANNELS, rng)
    spec = get_system(SYSTEM)
    n_val = n_validate if n_validate is not None else max(1, round(0.4 * n_runs))
    runs, snrs = [], []
    for i, cond in enumerate(conditions(spec, n_runs)):
        case = load_case(SYSTEM, dict(cond))
        res = simulate_truth(case, truth, record_s)
        runs.append((cond, "validate" if i >= n_runs - n_val else "calibrate", res))
        if with_snr:
            r0 = simulate_truth(case, nominal, record_s)
            snrs.append(max(float(np.sqrt(np.mean((sensor_signal(res, c, sensors[c])
                                                   - sensor_signal(r0, c, sensors[c])) ** 2)))
                            / (sensors[c]["noise_rel"] * float(np.ptp(sensor_signal(r0, c, sensors[c]))))
                            for c in CHANNELS))
    doc = {"expected": scn.expected, "secondary": scn.secondary, "form": scn.form,
           "truth": truth.as_dict(), "seed": seed}
    d = write_campaign(out_dir, SYSTEM, runs, CHANNELS, sensors, doc, chain, rng,
                       f"independent-truth campaign {scn.name}")
    return (d, min(snrs)) if with_snr else d


# --- sized study: effects at or above a detection floor -----------------------------------
MIN_SNR = 5.0  # effect RMS / noise sigma, best channel, weakest run (the study's floor)
DOMINANCE = 1.5  # two-effect: main effect SNR >= DOMINANCE x the secondary SNR
MAX_DRAWS = 20


def _draw(seed: int, scn: Scenario):
    rng = np.random.default_rng(10_000 + seed)
    nominal = TruthParams(**nominal_truth(rng))
    sensors = draw_sensors(SensorChain(**scn.chain), CHANNELS, rng)
    return nominal, sensors


def effect_snrs(scn: Scenario, seed: int, n_runs: int = 3, record_s: float = 0.4,
                stop=None, cache: dict | None = None) -> dict:
    """SNR (as in :func:`build`) of the whole hidden effect (``"all"``) and, for two-effect
    scenarios, of each part alone (cause id -> SNR), without writing a campaign; ``stop``
    (SNRs so far -> bool) ends the run loop early (a draw already rejected)."""
    nominal, sensors = _draw(seed, scn)
    spec = get_system(SYSTEM)
    variants = {"all": scn.truth, **scn.parts}
    worst = {k: math.inf for k in variants}
    for cond in conditions(spec, n_runs):
        case = load_case(SYSTEM, dict(cond))
        key = (seed, tuple(sorted(cond.items())), record_s)
        if cache is not None and key in cache:
            base = cache[key]
        else:
            r0 = simulate_truth(case, nominal, record_s)
            base = {c: sensor_signal(r0, c, sensors[c]) for c in CHANNELS}
            if cache is not None:
                cache[key] = base
        for k, fields in variants.items():
            r = simulate_truth(case, replace(nominal, **fields), record_s)
            snr = max(float(np.sqrt(np.mean((sensor_signal(r, c, sensors[c]) - base[c]) ** 2)))
                      / (sensors[c]["noise_rel"] * float(np.ptp(base[c]))) for c in CHANNELS)
            worst[k] = min(worst[k], snr)
        if stop is not None and stop(worst):
            break
    return worst


def two_effect_sized(seed: int, cseed: int, n_runs: int = 3, record_s: float = 0.4,
                     min_snr: float = MIN_SNR, dominance: float = DOMINANCE, max_draws: int = MAX_DRAWS):
    """A dominant effect (drawn from the single-cause ranges and forms) plus a smaller one of
    another cause (pairs cycle with ``seed``), sized: the main effect alone must reach
    ``dominance * min_snr``; the secondary's size is then scaled (linear SNR model, two
    corrections) to a target SNR drawn log-uniformly in [min_snr, main SNR / dominance].
    Returns (scenario, campaign seed, SNRs, draws used)."""
    main, sec = TWO_EFFECT_PAIRS[seed % len(TWO_EFFECT_PAIRS)]
    cache: dict = {}
    for attempt in range(max_draws):
        rng = np.random.default_rng([7000 + seed, attempt])
        cs = cseed + 100_000 * attempt
        t_main, f_main = effect_truth(main, rng)
        sign = 1.0 if rng.random() < 0.5 else -1.0
        floor = dominance * min_snr
        snr_main = effect_snrs(Scenario("m", main, t_main), cs, n_runs, record_s,
                               stop=lambda w, f=floor: w["all"] < f, cache=cache)["all"]
        if snr_main < floor:
            continue
        hi = snr_main / dominance
        target = _logu(rng, min_snr, hi)
        size = SECONDARY_START[sec]
        for _ in range(4):
            snr_sec = effect_snrs(Scenario("s", sec, secondary_truth(sec, size, sign)), cs, n_runs,
                                  record_s, cache=cache)["all"]
            if min_snr <= snr_sec <= hi and abs(snr_sec / target - 1.0) < 0.2:
                break
            size *= target / max(snr_sec, 1e-3 * target)
        if not min_snr <= snr_sec <= hi:
            continue
        t_sec = secondary_truth(sec, size, sign)
        scn = Scenario(f"two_{main}+{sec}_s{seed}", main, {**t_main, **t_sec}, secondary=sec,
                       form=f_main, parts={main: t_main, sec: t_sec})
        return scn, cs, {main: snr_main, sec: snr_sec}, attempt + 1
    return scn if "scn" in locals() else None, cs, {main: snr_main}, max_draws


def sized(make, seed: int, n_runs: int = 3, record_s: float = 0.4, min_snr: float = MIN_SNR,
          dominance: float = DOMINANCE, max_draws: int = MAX_DRAWS):
    """Redraw a scenario (``make(attempt)``) and its campaign seed until the effect reaches
    ``min_snr`` in the weakest run (two-effect: the secondary alone reaches ``min_snr`` and
    the main alone ``dominance`` x the secondary's SNR). Returns (scenario, campaign seed,
    SNRs, draws used); after ``max_draws`` the last draw, flagged by its SNRs."""
    for attempt in range(max_draws):
        scn = make(attempt)
        cseed = seed + 100_000 * attempt

        def accepted(snr, scn=scn):
            if scn.secondary:
                return snr[scn.secondary] >= min_snr and snr[scn.expected] >= dominance * snr[scn.secondary]
            return snr["all"] >= min_snr

        # the minimum over runs only falls: a run below the floor rejects the draw
        snr = effect_snrs(scn, cseed, n_runs, record_s,
                          stop=lambda w, scn=scn: (w[scn.secondary] < min_snr) if scn.secondary
                          else (w["all"] < min_snr))
        if accepted(snr):
            break
    return scn, cseed, snr, attempt + 1
