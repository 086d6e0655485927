"""Cause catalog: each cause is a model extension with named, bounded parameters.

A cause maps its parameter values to dotted case overrides for one run's case (so it can use
the run's nominal values, e.g. scale the orifice areas), says which systems it applies to,
and may propose fit starts from cheap signature features of the baseline residual.
To add a cause: write one ``Cause(...)`` entry in :func:`catalog` (the single registry).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

BUFFER_SYSTEMS = ("drop_rig", "rlv_lander")  # systems with the oleo buffer and eq-6 ground keys
ALL_IDS = ("gas_polytropic_exponent", "orifice_damping", "seal_friction", "structural_flexibility",
           "ground_compliance", "footpad_friction", "elastomer_hysteresis")


@dataclass(frozen=True)
class Param:
    name: str  # a dotted case key, or a transform name (e.g. "orifice_force_scale")
    lo: float
    hi: float
    log: bool = False
    unit: str = ""

    def value(self, u: float) -> float:
        """Map u in [0, 1] to the physical value (log-uniform when ``log``)."""
        u = min(max(float(u), 0.0), 1.0)
        if self.log:
            return float(math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo))))
        return float(self.lo + u * (self.hi - self.lo))

    def unit_of(self, v: float) -> float:
        if self.log:
            return (math.log(v) - math.log(self.lo)) / (math.log(self.hi) - math.log(self.lo))
        return (v - self.lo) / (self.hi - self.lo)


@dataclass(frozen=True)
class Cause:
    id: str
    meaning: str  # one line: the physics
    params: tuple = ()
    to_overrides: Callable | None = None  # (case, {param: value}) -> {dotted key: value}
    systems: tuple = ("drop_rig",)  # systems where the cause is a model extension
    seeds: Callable | None = None  # (features, case) -> list of {param: value} starts
    explain: Callable | None = None  # (features) -> one-line evidence from signatures
    not_applicable_reason: str = ""
    model: str = "rigid"  # the model simulate() builds for this cause
    model_systems: tuple = ()  # systems where the cause is the model switch to "flexible"

    def applicable(self, system: str) -> bool:
        return (system in self.systems and self.to_overrides is not None) or \
            system in self.model_systems

    def for_system(self, system: str) -> "Cause":
        """The cause as it applies to ``system``: on a ``model_systems`` system it is the
        rigid -> flexible model switch with nothing to fit."""
        if system in self.model_systems:
            return dataclasses.replace(self, params=(), to_overrides=_no_overrides,
                                       model="flexible", seeds=None)
        return self

    def overrides(self, case, values: dict) -> dict:
        return self.to_overrides(case, values)

    def starts(self, features: dict, case, n_grid: int = 3) -> list:
        """Unit-cube starts: a small grid plus signature seeds."""
        k = len(self.params)
        if k == 1:
            grid = [[u] for u in np.linspace(0.1, 0.9, max(n_grid, 2) + 1)]
        else:
            pts = np.linspace(0.2, 0.8, n_grid)
            grid = [list(u) for u in np.array(np.meshgrid(*([pts] * k))).reshape(k, -1).T]
        if self.seeds is not None:
            for s in self.seeds(features, case) or []:
                grid.append([p.unit_of(min(max(s[p.name], p.lo), p.hi)) for p in self.params])
        return grid


# --- overrides ---------------------------------------------------------------------------
def _no_overrides(case, values: dict) -> dict:
    return {}


def _direct(case, values: dict) -> dict:
    return dict(values)


def _orifice(case, values: dict) -> dict:
    s = values["orifice_force_scale"]  # F_h ~ 1/A_o^2: scale both areas by 1/sqrt(s)
    b = case.buffer
    return {"buffer.orifice_area_compression_m2": b.orifice_area_compression_m2 / math.sqrt(s),
            "buffer.orifice_area_extension_m2": b.orifice_area_extension_m2 / math.sqrt(s)}


def _footpad_friction(case, values: dict) -> dict:
    s = values["friction_coefficient_scale"]  # both coefficients, so dynamic <= static holds
    f = case.friction
    return {"friction.static_coefficient": min(f.static_coefficient * s, 2.0),
            "friction.dynamic_coefficient": min(f.dynamic_coefficient * s, 2.0)}


def _structure(case, values: dict) -> dict:
    return {"structure.compliance_m_n": values["structure.compliance_m_n"],
            "structure.damping_ratio": values["structure.damping_ratio"]}


# --- signature seeds ---------------------------------------------------------------------
def _seed_structure(features: dict, case) -> list:
    f = features.get("residual_frequency_hz")
    if not f:
        return []
    k = case.carriage.mass_kg * (2 * math.pi * f) ** 2
    return [{"structure.compliance_m_n": 1.0 / k, "structure.damping_ratio": z} for z in (0.05, 0.2)]


def _seed_friction(features: dict, case) -> list:
    return [{"buffer.seal_friction_n": case.buffer.seal_friction_n * 5}]


def _explain_structure(features: dict) -> str:
    f = features.get("residual_frequency_hz")
    r = features.get("rise_time_ratio")
    parts = []
    if r:
        parts.append(f"measured accel rise time {r:.2g}x the rigid model's")
    if f:
        parts.append(f"residual oscillation near {f:.3g} Hz")
    return "; ".join(parts)


def _explain_ground(features: dict) -> str:
    r = features.get("rise_time_ratio")
    return f"measured accel rise time {r:.2g}x the model's (soft contact slows the onset)" if r else ""


def _explain_stroke(features: dict) -> str:
    s = features.get("stroke_peak_ratio")
    return f"measured max stroke {s:.3g}x the model's (raw gauge)" if s else ""


def _explain_rebound(features: dict) -> str:
    r = features.get("late_residual_share")
    return (f"{100 * r:.0f} % of the residual energy lies after max stroke (rebound)"
            if r is not None else "")


def catalog() -> dict:
    """The registry of causes, id -> Cause (built fresh: no module-level mutable state)."""
    causes = [
        Cause("gas_polytropic_exponent",
              "gas compression is more (or less) adiabatic than modelled: air spring stiffens "
              "faster with stroke",
              (Param("buffer.polytropic_exponent", 1.0, 1.6),), _direct, systems=BUFFER_SYSTEMS,
              explain=_explain_stroke),
        Cause("orifice_damping",
              "orifice flow resistance (discharge coefficient or effective area) differs: "
              "velocity-squared damping force scaled by a factor",
              (Param("orifice_force_scale", 0.3, 3.0, log=True),), _orifice, systems=BUFFER_SYSTEMS,
              explain=_explain_stroke),
        Cause("seal_friction",
              "seal/bearing friction force in the strut is larger than modelled (Coulomb-like)",
              (Param("buffer.seal_friction_n", 0.0, 8000.0, unit="N"),), _direct,
              systems=BUFFER_SYSTEMS, seeds=_seed_friction, explain=_explain_rebound),
        Cause("structural_flexibility",
              "the structure between mass and buffer is not rigid: series compliance with "
              "modal mass and structural damping",
              (Param("structure.compliance_m_n", 1e-8, 3e-6, log=True, unit="m/N"),
               Param("structure.damping_ratio", 0.005, 0.5, log=True)), _structure,
              seeds=_seed_structure, explain=_explain_structure,
              model_systems=("rlv_lander",)),  # the lander: rigid -> flexible (FFRF) legs
        Cause("ground_compliance",
              "the ground (floor, soil, load cell mount) is softer than modelled: contact "
              "stiffness, exponent and damping",
              (Param("ground.stiffness_n_m_r", 1e6, 1e10, log=True, unit="N/m^r"),
               Param("ground.exponent", 1.0, 2.5),
               Param("ground.max_damping_n_s_m", 1e3, 2e6, log=True, unit="N s/m")),
              _direct, systems=BUFFER_SYSTEMS, explain=_explain_ground),
        Cause("footpad_friction",
              "footpad-ground friction differs (surface, contamination): both friction "
              "coefficients scaled by a factor",
              (Param("friction_coefficient_scale", 0.2, 3.0, log=True),), _footpad_friction,
              systems=("rlv_lander",),
              not_applicable_reason="the drop rig moves vertically only: no footpad sliding"),
        Cause("elastomer_hysteresis",
              "hysteresis of an elastomer buffer element",
              systems=(),
              not_applicable_reason="no elastomer element in the modelled buffers"),
    ]
    reg = {c.id: c for c in causes}
    assert tuple(reg) == ALL_IDS, "catalog ids drifted from ALL_IDS"
    return reg


def applicable_causes(system: str, only=None) -> list:
    return [c.for_system(system) for c in catalog().values()
            if c.applicable(system) and (not only or c.id in only)]


def cause_for(cause_id: str, system: str) -> Cause:
    return catalog()[cause_id].for_system(system)
