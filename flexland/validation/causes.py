"""Cause catalog: the stable cause ids, what each means physically, and how its evidence
reads from the signature features of a baseline misfit.

Whether a cause applies to a system, and as which model extension (bounded parameters that
become dotted case overrides, fit starts from signatures, or a switch to another model), is
the system's own declaration: ``SystemSpec.causes`` (cause id ->
:class:`~flexland.systems.spec.CauseModel`), with the reason a cause does not apply in
``SystemSpec.cause_notes``. :func:`cause_for` joins the two.
To add a cause: one entry in :func:`catalog` (the single registry) and, in each system it
applies to, one ``CauseModel``.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

import numpy as np

from flexland.errors import UserInputError
from flexland.systems.registry import get_system

ALL_IDS = ("gas_polytropic_exponent", "orifice_damping", "seal_friction", "structural_flexibility",
           "ground_compliance", "footpad_friction", "elastomer_hysteresis")


@dataclass(frozen=True)
class Cause:
    """A catalog cause; from :func:`cause_for` also the model extension of one system."""

    id: str
    meaning: str  # one line: the physics
    explain: Callable | None = None  # (features) -> one-line evidence from signatures
    params: tuple = ()  # of flexland.systems.spec.Param
    to_overrides: Callable | None = None  # (case, {param: value}) -> {dotted key: value}
    model: str = "rigid"  # the model simulate() builds for this cause
    seeds: Callable | None = None  # (features, case) -> list of {param: value} starts
    form: str = ""  # model form name (nested forms: BIC chooses)
    forms: tuple = ()  # wider nested forms of this cause (Cause each)

    def all_forms(self) -> tuple:
        """This form first, then the nested ones."""
        return (self,) + tuple(self.forms)

    def overrides(self, case, values: dict) -> dict:
        return self.to_overrides(case, values) if self.to_overrides is not None else {}

    def starts(self, features: dict, case, n_grid: int = 3) -> list:
        """Unit-cube starts: a small grid plus signature seeds."""
        k = len(self.params)
        if k == 1:
            grid = [[u] for u in np.linspace(0.1, 0.9, max(n_grid, 2) + 1)]
        else:
            pts = np.linspace(0.2, 0.8, n_grid)
            grid = [list(u) for u in np.array(np.meshgrid(*([pts] * k))).reshape(k, -1).T]
            if k >= 3 and n_grid == 2:  # half fraction of the 2^k corners (resolution III)
                grid = [u for u in grid if sum(x > 0.5 for x in u) % 2 == 0]
        if self.seeds is not None:
            for s in self.seeds(features, case) or []:
                grid.append([p.unit_of(min(max(s[p.name], p.lo), p.hi)) for p in self.params])
        return grid


# --- evidence from signature features (generic feature names, see diagnose) -------------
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
              "faster with stroke", _explain_stroke),
        Cause("orifice_damping",
              "orifice flow resistance (discharge coefficient or effective area) differs: "
              "velocity-squared damping force scaled by a factor", _explain_stroke),
        Cause("seal_friction",
              "seal/bearing friction force in the strut is larger than modelled (Coulomb-like)",
              _explain_rebound),
        Cause("structural_flexibility",
              "the structure between mass and buffer is not rigid: series compliance with "
              "modal mass and structural damping", _explain_structure),
        Cause("ground_compliance",
              "the ground (floor, soil, load cell mount) is softer than modelled: contact "
              "stiffness, exponent and damping", _explain_ground),
        Cause("footpad_friction",
              "footpad-ground friction differs (surface, contamination): both friction "
              "coefficients scaled by a factor"),
        Cause("elastomer_hysteresis", "hysteresis of an elastomer buffer element"),
    ]
    reg = {c.id: c for c in causes}
    assert tuple(reg) == ALL_IDS, "catalog ids drifted from ALL_IDS"
    return reg


def system_spec(system):
    """A SystemSpec, or the registered one of that name."""
    return get_system(system) if isinstance(system, str) else system


def _declared(spec) -> dict:
    unknown = sorted(set(spec.causes) - set(ALL_IDS))
    if unknown:
        raise ValueError(f"system {spec.name} declares causes not in the catalog: {unknown}")
    return spec.causes


def is_applicable(cause_id: str, system) -> bool:
    return cause_id in _declared(system_spec(system))


def not_applicable_reason(cause_id: str, system) -> str:
    spec = system_spec(system)
    return spec.cause_notes.get(cause_id) or f"system {spec.name} declares no model extension for it"


def not_applicable(system) -> dict:
    """Catalog id -> why it does not apply, for every cause the system does not extend."""
    spec = system_spec(system)
    return {cid: not_applicable_reason(cid, spec) for cid in ALL_IDS if cid not in _declared(spec)}


def cause_for(cause_id: str, system) -> Cause:
    """The catalog cause ``cause_id`` as the model extension ``system`` declares for it."""
    spec = system_spec(system)
    reg = catalog()
    if cause_id not in reg:
        raise UserInputError(f"cause {cause_id!r}: expected one of {', '.join(reg)}")
    cm = _declared(spec).get(cause_id)
    if cm is None:
        raise UserInputError(f"cause {cause_id}: not applicable to system {spec.name}: "
                             f"{not_applicable_reason(cause_id, spec)}")
    return _as_cause(reg[cause_id], cm)


def _as_cause(base: Cause, cm) -> Cause:
    return dataclasses.replace(base, params=tuple(cm.params), to_overrides=cm.to_overrides,
                               model=cm.model, seeds=cm.seeds, form=cm.form,
                               forms=tuple(_as_cause(base, f) for f in cm.forms))


def cause_from_key(key, system) -> Cause:
    """A fit key ((cause id, form index), ...) -> the Cause (combined when several)."""
    parts = [cause_for(cid, system).all_forms()[i] for cid, i in key]
    return parts[0] if len(parts) == 1 else combined(parts)


def combined(causes) -> Cause:
    """Several causes fitted together: the union of their parameters and overrides (all on
    the same model)."""
    models = {c.model for c in causes}
    switches = {c.model for c in causes if not c.params and c.model != Cause.model}
    if len(models) != 1 and len(switches) == 1 and models - switches == {Cause.model}:
        models = switches  # a model switch (e.g. flexible legs) with the others' overrides on it
    if len(models) != 1:
        raise ValueError(f"causes {[c.id for c in causes]} need different models: {models}")

    def to_ov(case, values):
        ov = {}
        for c in causes:
            ov.update(c.overrides(case, {p.name: values[p.name] for p in c.params}))
        return ov

    return Cause("+".join(c.id for c in causes), " and ".join(c.meaning for c in causes),
                 params=tuple(p for c in causes for p in c.params), to_overrides=to_ov,
                 model=models.pop(), form=" + ".join(c.form or c.id for c in causes))


def applicable_causes(system, only=None) -> list:
    """The causes ``system`` extends (catalog order), optionally restricted to ids ``only``."""
    spec = system_spec(system)
    return [cause_for(cid, spec) for cid in ALL_IDS
            if cid in _declared(spec) and (not only or cid in only)]
