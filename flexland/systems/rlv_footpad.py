"""Footpad model of the seed-000 lander (case section ``[footpad]``, issue 14 item 1).

``model``:
* ``"rigid"`` -- the footpad is a rigid disc, contact and friction at its sole centre (the
  legacy ``leg.pad_tangential_stiffness_n_m`` > 0 still adds a tangential sole spring);
* ``"compliance"`` -- a light sole plate on a spring-damper to the rigid pad: tangential
  ``tangential_stiffness_n_m`` in the pad plane, normal ``normal_stiffness_n_m`` along the pad
  axis (0: rigid normal); contact and friction act on the sole plate. Its stiffnesses are the
  meshed pad's static ones (``cases/studies/rlv_footpad.py``);
* ``"meshed"`` -- the pad part file ``part`` (``fem_meshes/rlv_footpad.toml``: gmsh tet10,
  Craig-Bampton, FFRF body with a joint interface at F and a contact patch on the sole,
  ``flexland.fem.footpad``); needs ``--model flexible``. Its radius and height are replaced
  by ``leg.footpad_radius_m`` / ``leg.footpad_height_m``; its mass comes from the FE model.
"""
from __future__ import annotations

from dataclasses import dataclass

from flexland.schema import quantity

FOOTPAD_MODELS = ("rigid", "compliance", "meshed")


@dataclass(frozen=True, kw_only=True)
class Footpad:
    model: str = quantity("rigid", choices=FOOTPAD_MODELS, doc="rigid disc, spring-damper "
                          "sole plate ('compliance') or CB/FFRF meshed pad ('meshed')")
    part: str = quantity("", doc="'meshed': footpad part file (shape 'footpad')")
    n_modes: int = quantity(8, ge=0, le=24, doc="'meshed': fixed-interface CB modes of the pad "
                            "(on top of the 6 static modes of the contact patch)")
    tangential_stiffness_n_m: float = quantity(0.0, ge=0, le=1e12, doc="'compliance': sole "
                                               "plate spring in the pad plane (> 0)")
    normal_stiffness_n_m: float = quantity(0.0, ge=0, le=1e12, doc="'compliance': sole plate "
                                           "spring along the pad axis (0: rigid normal)")
    tangential_damping_n_s_m: float = quantity(0.0, ge=0, le=1e8, doc="'compliance': damper "
                                               "beside the tangential spring")
    normal_damping_n_s_m: float = quantity(0.0, ge=0, le=1e8, doc="'compliance': damper beside "
                                           "the normal spring")
    sole_mass_kg: float = quantity(1.0, gt=0, le=50, doc="'compliance': sole plate mass (taken "
                                   "from leg.footpad_mass_kg)")

    @property
    def deflects(self) -> bool:
        """The pad has a deflection between joint and sole (pad channels are written)."""
        return self.model != "rigid"

    def validate(self) -> str | None:
        if self.model == "meshed" and not self.part:
            return "key 'footpad.part' is empty: expected a footpad part file for footpad.model 'meshed'"
        if self.model == "compliance" and not self.tangential_stiffness_n_m:
            return ("key 'footpad.tangential_stiffness_n_m' = 0.0: expected > 0 for footpad.model "
                    "'compliance'")
        return None


def check_footpad_case(case) -> str | None:
    """Cross-section checks of the lander case (called from LanderCase.validate)."""
    fp, lg = case.footpad, case.leg
    if fp.model != "rigid" and lg.pad_tangential_stiffness_n_m:
        return (f"key 'leg.pad_tangential_stiffness_n_m' = {lg.pad_tangential_stiffness_n_m!r}: "
                f"expected 0 with footpad.model {fp.model!r} (use footpad.tangential_stiffness_n_m)")
    if fp.model == "compliance" and fp.sole_mass_kg >= lg.footpad_mass_kg:
        return (f"key 'footpad.sole_mass_kg' = {fp.sole_mass_kg!r}: expected < "
                f"leg.footpad_mass_kg ({lg.footpad_mass_kg!r})")
    return None


def sole_compliance(case) -> dict | None:
    """The sole plate's spring-damper (pad frame: x, y in the pad plane, z along the axis) and
    mass, or None when the pad has no sole plate (rigid or meshed)."""
    fp, lg = case.footpad, case.leg
    if fp.model == "compliance":
        return {"stiffness_n_m": (fp.tangential_stiffness_n_m,) * 2 + (fp.normal_stiffness_n_m,),
                "damping_n_s_m": (fp.tangential_damping_n_s_m,) * 2 + (fp.normal_damping_n_s_m,),
                "mass_kg": fp.sole_mass_kg}
    if fp.model == "rigid" and lg.pad_tangential_stiffness_n_m:  # legacy tangential sole spring
        k, c = lg.pad_tangential_stiffness_n_m, lg.pad_tangential_damping_n_s_m
        return {"stiffness_n_m": (k, k, 0.0), "damping_n_s_m": (c, c, 0.0),
                "mass_kg": lg.pad_sole_mass_kg}
    return None
