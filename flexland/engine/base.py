"""The contract a simulator backend fulfils: ``simulate(case, model) -> Result``.

An engine is a package ``flexland.engine.<package>`` with one builder module per system,
found by the system's name (``flexland.engine.exudyn.drop_rig``); each such module has
``simulate(case, model, progress, options) -> Result``. Which models an engine offers for
a system is the system's own declaration (``SystemSpec.engines``). The result comes back
with the spec's units and meanings attached, so everything above this layer (metrics,
reports, validation, studies) reads declared channels only.
"""
from __future__ import annotations

import importlib

from flexland.errors import UserInputError
from flexland.results import Result
from flexland.systems.registry import system_of

ENGINES = {"exudyn": "flexland.engine.exudyn", "scipy": "flexland.engine.scipy_ref"}


def engine_module(engine: str, system: str):
    """The builder module of ``system`` in ``engine``."""
    if engine not in ENGINES:
        raise UserInputError(f"engine {engine!r}: expected one of {', '.join(ENGINES)}")
    return importlib.import_module(f"{ENGINES[engine]}.{system}")


def simulate(case, model: str = "rigid", engine: str = "exudyn", progress: bool = False,
             options: dict | None = None) -> Result:
    """Build and run ``case`` with ``model`` (one of the system's models) on ``engine``."""
    spec = system_of(case)
    if engine not in ENGINES:
        raise UserInputError(f"engine {engine!r}: expected one of {', '.join(ENGINES)}")
    offered = spec.engines.get(engine, ())
    if model not in offered:
        raise UserInputError(f"--model {model!r}: expected one of {', '.join(offered) or '(none)'} "
                             f"for system {spec.name!r} on engine {engine!r}")
    result = engine_module(engine, spec.name).simulate(case, model=model, progress=progress,
                                                       options=dict(options or {}))
    return attach_specs(result, spec)


def attach_specs(result: Result, spec) -> Result:
    """Units and meanings from the system's declaration; an undeclared channel is a bug."""
    undeclared = [n for n in result.channels if n not in spec.channel_units()]
    if undeclared:
        raise RuntimeError(f"system {spec.name}: engine wrote undeclared channels {undeclared}")
    result.units = {n: spec.channel_units()[n] for n in result.channels}
    result.specs = {n: spec.channel_spec(n) for n in result.channels}
    result.meta.setdefault("system", spec.name)
    return result
