"""The one list of mechanisms. Adding a system is one line here plus its own files
(``systems/<name>.py`` declaring ``SYSTEM = SystemSpec(...)``, ``engine/<engine>/<name>.py``,
its cases and tests); no other shared module names it."""
from __future__ import annotations

import difflib
import importlib

from flexland.errors import UserInputError

SYSTEM_MODULES = (
    "flexland.systems.drop_rig",
    "flexland.systems.rlv_lander",
    "flexland.systems.lslg_gear",
    "flexland.systems.sealaunch",
    "flexland.systems.vrd_lander",
)


def all_systems() -> dict:
    """name -> SystemSpec of every registered system (in registry order)."""
    out = {}
    for module_name in SYSTEM_MODULES:
        spec = importlib.import_module(module_name).SYSTEM
        out[spec.name] = spec
    return out


def system_names() -> tuple:
    return tuple(all_systems())


def get_system(name, where: str = "<case>"):
    """The SystemSpec called ``name``; a one-line UserInputError otherwise."""
    systems = all_systems()
    if not isinstance(name, str) or name not in systems:
        close = difflib.get_close_matches(str(name), systems, n=1) if isinstance(name, str) else []
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise UserInputError(
            f"{where}: key 'system' = {name!r}: expected one of {', '.join(systems)}{hint}")
    return systems[name]


def system_of(case):
    """The SystemSpec of a loaded case."""
    return get_system(getattr(case, "system", None))
