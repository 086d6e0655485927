"""A "real" four-leg lander for diagnosis test data: the truth variant of the seed-000 lander.

The fit model of a campaign is the case's rigid lander; the catalog's ``structural_flexibility``
cause on this system switches to the case's flexible model (CB/FFRF main struts and auxiliary
beams, the case's part meshes, ``leg.n_modes`` modes, the case's damping scheme). The truth
must not be that model with a catalog override, so it differs where a real leg and test rig
differ from their model, in ways no cause parameterises:

* **another discretisation of the legs** (flexible truth): part meshes ``mesh_factor`` times
  the case's element size (other nodes, other Craig-Bampton modes), ``n_modes`` modes instead
  of the case's, a *constant* modal damping ratio instead of the case's scheme, and a leg
  modulus ``stiffness_scale`` times the data sheet (alloy temper, bolted joints);
* **an unknown small leg-height offset** per leg (0-2 mm floor steps, the drop test's
  levelling tolerance): the legs touch a few ms apart and load unevenly;
* **another time step**: ``simulation.step_s`` of the truth (1e-4 s) vs the fit's 2e-4 s.

The null truth is the *rigid* lander with the same kind of nuisance differences (leg-height
offsets, step). Same engine (exudyn, generalized-alpha) as the fit model: this truth is a
variant, not a separately written formulation (the drop rig's truth,
:mod:`flexland.engine.scipy_ref.drop_rig_truth`, is one); the sensor chain of
:mod:`flexland.validation.sensors` (filters of random kind, order and cut-off, gauge gains,
trigger offsets, noise) is applied by the caller.
"""
from __future__ import annotations

import tomllib
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from flexland.case import load_case
from flexland.engine.base import attach_specs
from flexland.engine.exudyn import rlv_lander as builder
from flexland.systems import rlv_lander as sysdef
from flexland.systems.spec import get_dotted

PART_KEYS = ("leg.strut_part", "leg.aux_beam_part")


@dataclass(frozen=True)
class LanderTruth:
    """Hidden physics and rig state of one truth campaign."""

    flexible: bool = True
    mesh_factor: float = 0.8  # truth part element size / the case's (flexible only)
    n_modes: int = 16  # CB modes per part (the case: leg.n_modes = 12)
    damping_ratio: float = 0.03  # constant modal damping on every mode
    stiffness_scale: float = 0.95  # leg modulus / data sheet
    leg_height_offsets_m: tuple = (0.0, 0.0, 0.0, 0.0)  # floor step under legs 1..4
    step_s: float = 1e-4

    def as_dict(self) -> dict:
        return asdict(self)


def draw_truth(rng, flexible: bool) -> LanderTruth:
    """A random truth: offsets 0-2 mm (the smallest 0); flexible: 16 or 20 modes, damping
    2-5 %, modulus scale 0.90-0.98 on the 0.8x mesh (one refined mesh for every campaign:
    each mesh costs its own CB reduction)."""
    off = rng.uniform(0.0, 2e-3, sysdef.N_LEGS)
    off = tuple(float(round(x, 6)) for x in off - off.min())
    if not flexible:
        return LanderTruth(flexible=False, leg_height_offsets_m=off)
    return LanderTruth(flexible=True, mesh_factor=0.8, n_modes=int(rng.choice([16, 20])),
                       damping_ratio=float(round(rng.uniform(0.02, 0.05), 4)),
                       stiffness_scale=float(round(rng.uniform(0.90, 0.98), 4)),
                       leg_height_offsets_m=off)


def refined_parts(case, factor: float, out_dir) -> dict:
    """Copies of the case's part files with the element size times ``factor`` (same section
    and material) in ``out_dir``; returns {part key: path}."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    out = {}
    for key in PART_KEYS:
        value = get_dotted(case, key)
        src = Path(value) if Path(value).is_absolute() else Path(case.source_dir) / value
        text = src.read_text()
        size = tomllib.loads(text)["mesh_size_m"]
        lines = [f"mesh_size_m = {round(size * factor, 6)!r}  # truth: {factor:g} x the case's"
                 if ln.split("=")[0].strip() == "mesh_size_m" else ln for ln in text.splitlines()]
        dst = out_dir / f"truth_{src.stem}_{factor:g}.toml"
        dst.write_text("\n".join(lines) + "\n")
        out[key] = str(dst.resolve())
    return out


def truth_overrides(case, truth: LanderTruth, part_dir) -> dict:
    """Dotted case keys of the truth variant (applied on top of the run's condition)."""
    ov = {"touchdown.leg_height_offsets_m": tuple(truth.leg_height_offsets_m),
          "simulation.step_s": truth.step_s, "simulation.output_step_s": truth.step_s}
    if truth.flexible:
        ov.update(refined_parts(case, truth.mesh_factor, part_dir))
        ov.update({"leg.n_modes": truth.n_modes,
                   "leg.reduction_modes": max(truth.n_modes, case.leg.reduction_modes),
                   "leg.damping_scheme": "constant", "leg.damping_ratio": truth.damping_ratio,
                   "leg.flexible_stiffness_scale": truth.stiffness_scale})
    return ov


def simulate_truth(case_source, condition: dict, truth: LanderTruth, end_time_s: float,
                   part_dir, progress: bool = False):
    """(truth case, Result) of one run: the case at ``condition`` with the truth variant,
    simulated from touchdown for ``end_time_s``."""
    base = load_case(case_source, dict(condition))
    ov = dict(condition, **truth_overrides(base, truth, part_dir))
    ov["simulation.end_time_s"] = end_time_s
    case = load_case(case_source, ov)
    model = "flexible" if truth.flexible else "rigid"
    res = attach_specs(builder.simulate(case, model=model, progress=progress), sysdef.SYSTEM)
    res.meta["truth"] = dict(truth.as_dict(), model=model)
    if not np.all(np.isfinite(np.asarray(res.channels[sysdef.CHANNELS[0].name], float))):
        raise RuntimeError("truth run produced non-finite channels")
    return case, res
