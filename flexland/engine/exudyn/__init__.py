"""exudyn backend: the only package of flexland that imports exudyn."""
from __future__ import annotations

from flexland.errors import UserInputError


def simulate(case, model: str = "rigid", progress: bool = False):
    system = getattr(case, "system", None)
    if system == "drop_rig":
        if model == "rigid":
            from flexland.engine.exudyn.drop_rig import simulate_drop_rig

            return simulate_drop_rig(case, progress=progress)
        try:
            from flexland.engine.exudyn.drop_rig_flexible import simulate_drop_rig_flexible
        except ImportError:
            raise UserInputError("--model flexible for drop_rig: not built yet") from None
        return simulate_drop_rig_flexible(case, progress=progress)
    if system == "rlv_lander":
        try:
            from flexland.engine.exudyn.rlv_lander import simulate_lander
        except ImportError:
            raise UserInputError("system 'rlv_lander': not built yet") from None
        return simulate_lander(case, model=model, progress=progress)
    raise UserInputError(f"system {system!r}: the exudyn engine has no builder for it")
