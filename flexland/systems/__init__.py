"""One module per mechanism. Each declares its case schema (frozen dataclasses) and how the
case maps to bodies, forces and sensors; engines build it."""
from __future__ import annotations

import importlib

from flexland.errors import UserInputError

# system name -> (module, case class name)
SYSTEMS = {
    "drop_rig": ("flexland.systems.drop_rig", "DropRigCase"),
    "rlv_lander": ("flexland.systems.rlv_lander", "LanderCase"),
}


def case_class_for(system: str, where: str = "<case>"):
    if system not in SYSTEMS:
        import difflib

        close = difflib.get_close_matches(str(system), SYSTEMS, n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise UserInputError(
            f"{where}: key 'system' = {system!r}: expected one of {', '.join(SYSTEMS)}{hint}")
    module_name, cls_name = SYSTEMS[system]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError:
        raise UserInputError(f"{where}: key 'system' = {system!r}: not built yet") from None
    return getattr(module, cls_name)
