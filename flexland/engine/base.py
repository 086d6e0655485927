"""The contract a simulator backend fulfils: ``simulate(case, model) -> Result``.

Engines are selected by name; today only exudyn is built. Everything above this layer
(metrics, reports, validation, studies) sees only :class:`flexland.results.Result`.
"""
from __future__ import annotations

import importlib

from flexland.errors import UserInputError
from flexland.results import Result

MODELS = ("rigid", "flexible")
ENGINES = {"exudyn": "flexland.engine.exudyn"}


def simulate(case, model: str = "rigid", engine: str = "exudyn", progress: bool = False) -> Result:
    """Build and run ``case`` with ``model`` ('rigid' or 'flexible') on ``engine``."""
    if model not in MODELS:
        raise UserInputError(f"--model {model!r}: expected one of {', '.join(MODELS)}")
    if engine not in ENGINES:
        raise UserInputError(f"engine {engine!r}: expected one of {', '.join(ENGINES)}")
    backend = importlib.import_module(ENGINES[engine])
    return backend.simulate(case, model=model, progress=progress)
