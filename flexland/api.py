"""Public Python API: what case scripts and the CLI call."""
from __future__ import annotations

from flexland.analysis.calibration import calibrate_and_predict as _cp
from flexland.analysis.compare import compare_case
from flexland.analysis.metrics import summarize
from flexland.analysis.runs import impact_energy_j, run_case, simulate
from flexland.case import load_case
from flexland.fem.cache import build_reduced_body as _build
from flexland.results import Result
from flexland.systems.registry import all_systems, get_system, system_of
from flexland.validation.diagnose import diagnose as _diagnose
from flexland.validation.synth import synth_campaign as _synth

__all__ = ["load_case", "simulate", "run_case", "compare_case", "impact_energy_j", "summarize",
           "Result", "diagnose", "synth_campaign", "build_reduced_body", "calibrate_and_predict",
           "get_system", "system_of", "all_systems"]


def diagnose(campaign_dir, out_dir=None, workers: int = 2, causes=None, **kwargs) -> dict:
    """Measured campaign -> what the model gets wrong, the named cause, the gain
    (``flexland.validation.diagnose``)."""
    return _diagnose(campaign_dir, out_dir, workers=workers, causes=causes, **kwargs)


def synth_campaign(case_source, out_dir, causes=(), params=None, seed: int = 0, **kwargs):
    """A synthetic campaign with a hidden effect and a sensor model (``flexland.validation``)."""
    return _synth(case_source, out_dir, causes=causes, params=params, seed=seed, **kwargs)


def build_reduced_body(part, n_modes: int = 8, **kwargs):
    """gmsh -> FE -> Craig-Bampton ReducedBody, cached by content hash (``flexland.fem``)."""
    return _build(part, n_modes, **kwargs)


def calibrate_and_predict(*args, **kwargs) -> dict:
    """Calibrate named parameters on one case's reference peaks, predict others."""
    return _cp(*args, **kwargs)


