"""Seeded hidden-effect scenarios of the drop rig, shared by the tests
(``tests/validation/test_diagnose.py``) and the benchmark (``benchmarks/bench_diagnose.py``).

Each scenario draws a random magnitude for its hidden effect (large enough to be a real
model error, well inside the catalog bounds) and builds a synthetic campaign with
:func:`flexland.validation.synth.synth_campaign`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from flexland.validation.synth import SensorModel, synth_campaign

CAUSE_IDS = ("gas_polytropic_exponent", "orifice_damping", "seal_friction",
             "structural_flexibility", "ground_compliance")


@dataclass
class Scenario:
    name: str
    expected: str | None  # the cause diagnose must name (None: must name nothing)
    causes: tuple = ()
    params: dict = field(default_factory=dict)
    variant: str | None = None
    variant_params: dict = field(default_factory=dict)
    gain_errors: dict = field(default_factory=dict)
    lowpass_hz_range: tuple = (300.0, 800.0)  # unstated sensor anti-alias cut-offs


def _log_uniform(rng, lo, hi):
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def cause_params(cause: str, rng) -> dict:
    """A random hidden magnitude for ``cause`` (catalog parameter names)."""
    if cause == "gas_polytropic_exponent":
        return {"buffer.polytropic_exponent": float(rng.uniform(1.25, 1.45))}
    if cause == "orifice_damping":
        up = rng.random() < 0.5
        return {"orifice_force_scale": float(rng.uniform(1.5, 2.2) if up else rng.uniform(0.45, 0.65))}
    if cause == "seal_friction":
        return {"buffer.seal_friction_n": float(rng.uniform(1500.0, 4000.0))}
    if cause == "structural_flexibility":
        return {"structure.compliance_m_n": _log_uniform(rng, 1e-7, 6e-7),
                "structure.damping_ratio": float(rng.uniform(0.03, 0.15))}
    if cause == "ground_compliance":
        return {"ground.stiffness_n_m_r": _log_uniform(rng, 1e7, 5e7), "ground.exponent": 1.5,
                "ground.max_damping_n_s_m": 2.0e5}
    raise KeyError(cause)


def single_cause(cause: str, seed: int) -> Scenario:
    rng = np.random.default_rng(1000 + seed)
    return Scenario(f"{cause}_s{seed}", cause, (cause,), cause_params(cause, rng))


def null_scenario(seed: int) -> Scenario:
    return Scenario(f"null_s{seed}", None)


def gain_error_scenario(seed: int) -> Scenario:
    """Nominal physics, one gauge reading 8-12 % off: a sensor artefact, not a cause."""
    rng = np.random.default_rng(2000 + seed)
    ch = ("strut_force", "accel", "stroke")[seed % 3]
    g = float(rng.uniform(1.08, 1.12) if rng.random() < 0.5 else rng.uniform(0.88, 0.92))
    return Scenario(f"gain_{ch}_s{seed}", None, gain_errors={ch: g})


def lowpass_artefact_scenario(seed: int) -> Scenario:
    """Nominal physics seen through unstated 80-120 Hz sensor filters (below the analysis
    low-pass): the slowed onset looks like a compliance but is a sensor artefact."""
    return Scenario(f"lowpass_artefact_s{seed}", None, lowpass_hz_range=(80.0, 120.0))


def variant_scenario(seed: int) -> Scenario:
    """Rate-dependent polytropic exponent (scipy model variant): the catalog has a
    constant exponent only; it must still name gas_polytropic_exponent."""
    rng = np.random.default_rng(3000 + seed)
    vp = {"gamma_static": float(rng.uniform(1.2, 1.3)), "gamma_dynamic": float(rng.uniform(1.4, 1.5)),
          "rate_scale_m_s": float(rng.uniform(0.3, 0.8))}
    return Scenario(f"variant_rate_gas_s{seed}", "gas_polytropic_exponent",
                    variant="rate_dependent_gas", variant_params=vp)


def modal_mass_scenario(seed: int) -> Scenario:
    """Structure with a heavier, more damped modal mass (40-80 kg) than the catalog's fixed
    5 kg: structural_flexibility must still be named (different parameterisation)."""
    rng = np.random.default_rng(4000 + seed)
    params = {"structure.compliance_m_n": _log_uniform(rng, 1.5e-7, 5e-7),
              "structure.damping_ratio": float(rng.uniform(0.05, 0.15)),
              "structure.modal_mass_kg": float(rng.uniform(40.0, 80.0))}
    return Scenario(f"variant_modal_mass_s{seed}", "structural_flexibility",
                    ("structural_flexibility",), params)


def two_effect_scenario(seed: int) -> Scenario:
    """A large seal friction with a small gas-exponent shift: friction must rank first."""
    rng = np.random.default_rng(5000 + seed)
    params = {"buffer.seal_friction_n": float(rng.uniform(3000.0, 4000.0)),
              "buffer.polytropic_exponent": float(rng.uniform(1.13, 1.16))}
    return Scenario(f"two_effects_s{seed}", "seal_friction",
                    ("seal_friction", "gas_polytropic_exponent"), params)


def build(scn: Scenario, out_dir, seed: int, n_runs: int = 5, record_s: float = 0.56):
    """``record_s``: measured duration after touchdown (shorter = faster diagnosis)."""
    sensor = SensorModel(gain_errors=dict(scn.gain_errors), record_s=record_s,
                         lowpass_hz_range=scn.lowpass_hz_range)
    return synth_campaign("drop_rig", out_dir, causes=scn.causes, params=scn.params, seed=seed,
                          n_runs=n_runs, sensor=sensor, variant=scn.variant,
                          variant_params=scn.variant_params or None)
