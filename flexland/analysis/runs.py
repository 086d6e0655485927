"""The simulate call every layer above the engines uses: the engine run, with the flexible
model's Craig-Bampton mode count chosen by convergence first when the case asks for it
(the spec's ``auto_modes_key``; :mod:`flexland.analysis.convergence`)."""
from __future__ import annotations

from flexland.analysis.convergence import resolve_auto_modes
from flexland.engine.base import simulate as engine_simulate
from flexland.results import Result
from flexland.systems.registry import system_of


def simulate(case, model: str = "rigid", engine: str = "exudyn", progress: bool = False,
             options: dict | None = None) -> Result:
    """Build and run ``case`` with ``model`` on ``engine`` (see :mod:`flexland.engine.base`)."""
    spec = system_of(case)
    rows = None
    if model == "flexible" and spec.auto_modes_key:
        case, rows = resolve_auto_modes(case, spec)
    result = engine_simulate(case, model=model, engine=engine, progress=progress, options=options)
    if rows is not None:
        result.meta["mode_convergence"] = rows
    return result
