"""Footpad models of the seed-000 lander (``footpad.model``, :mod:`flexland.systems.rlv_footpad`).

* rigid: :func:`lander_legs.rigid_footpad` (contact and friction at the sole centre);
* compliance: :func:`compliant_sole` adds a light sole plate under the rigid pad, held by a
  joint that locks its rotations (and its normal translation when ``normal_stiffness_n_m`` is 0)
  and by a Cartesian spring-damper (:func:`add_sole_spring`, world axes: exact for a vertical pad
  axis, the all-legs form; with the vehicle pitched the spring axes stay world-fixed);
* meshed: :class:`MeshedFootpadFactory` builds the pad part file (``flexland.fem.footpad``: gmsh
  tet10 -> Craig-Bampton with interfaces "joint" at F and the contact patch "sole") as an FFRF
  body, frame on the joint interface (node markers: the piston revolute and the aux-beam fixed
  joint attach there), contact and friction on the patch centroid's position marker. The pad
  carries the legs' modal damping scheme (``leg.damping_scheme``) on its own free-free modes.

Pad channels (``pad_normal_deflection_i``, ``pad_tangential_deflection_i``): sole relative to
the joint, from the sole spring's displacement (compliance) or from the modal coordinates
through the patch's rigid-motion rows (meshed).
"""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import exudyn.itemInterface as eii
import numpy as np

from flexland.engine.exudyn import runner
from flexland.engine.exudyn.ffrf import add_flexible_body, prepare_flexible_body, recentred_body
from flexland.engine.exudyn.ffrf_invariants import fit_interface_rigid_motion
from flexland.engine.exudyn.lander_parts import Part, add_rigid_part, disc_inertia, frame_from_axis
from flexland.errors import UserInputError
from flexland.fem.cache import cached_by_tag
from flexland.fem.footpad import build_footpad_body, footpad_cache_key, load_footpad
from flexland.systems.rlv_footpad import sole_compliance

PREPARED_VERSION = 1
SOLE_PLATE_THICKNESS_M = 0.01  # inertia of the compliance model's sole plate (a thin disc)


# ------------------------------------------------------------------------ compliance model
def compliant_sole(mbs, case, lay, velocity, gravity, i: int) -> Part | None:
    """The sole plate of a compliant pad (interface 'sole'), or None without compliance."""
    comp = sole_compliance(case)
    if comp is None:
        return None
    m = comp["mass_kg"]
    return add_rigid_part(
        mbs, f"sole_{i + 1}", mass_kg=m,
        inertia_kg_m2=disc_inertia(m, case.leg.footpad_radius_m, SOLE_PLATE_THICKNESS_M),
        com_m=lay["sole"], rotation=frame_from_axis(lay["e_z"], lay["e_r"]),
        velocity_m_s=velocity, gravity_m_s2=gravity, interfaces={"sole": lay["sole"]})


def add_sole_spring(mbs, case, lay, pad_marker, sole_marker) -> dict:
    """Joint + spring-damper between the rigid pad's sole point and the sole plate."""
    comp = sole_compliance(case)
    k, c = comp["stiffness_n_m"], comp["damping_n_s_m"]
    normal_free = 0 if k[2] else 1
    mbs.CreateGenericJoint(itemNumbers=[pad_marker, sole_marker], position=[],
                           rotationMatrixAxes=frame_from_axis(lay["e_z"], lay["e_r"]),
                           constrainedAxes=[0, 0, normal_free, 1, 1, 1], show=False)
    spring = mbs.AddObject(eii.ObjectConnectorCartesianSpringDamper(
        markerNumbers=[pad_marker, sole_marker], stiffness=list(k), damping=list(c),
        visualization=eii.VObjectConnectorCartesianSpringDamper(show=False)))
    return {"object": spring, "stiffness_n_m": np.asarray(k, float),
            "damping_n_s_m": np.asarray(c, float)}


# ------------------------------------------------------------------------ meshed model
def footpad_part(case):
    """The case's pad part file with radius and height replaced by the leg geometry."""
    value = case.footpad.part
    p = Path(value)
    if not p.is_absolute():
        p = Path(case.source_dir or ".") / p
    if not p.exists():
        raise UserInputError(f"key 'footpad.part' = {value!r}: file {p} not found")
    pad = load_footpad(p)
    return pad.with_geometry(sole_radius_m=round(case.leg.footpad_radius_m, 9),
                             height_m=round(case.leg.footpad_height_m, 9))


def prepared_pad_body(case) -> dict:
    """FFRF data of the meshed pad (cached on disk like the legs' prepared bodies)."""
    lg, fp = case.leg, case.footpad
    if lg.damping_scheme == "per_mode":
        raise UserInputError("key 'leg.damping_scheme' = 'per_mode': expected 'constant' or "
                             "'adams_default' with footpad.model 'meshed' (the per-mode list "
                             "is sized for the leg parts)")
    pad = footpad_part(case)
    tag = json.dumps({"cb": footpad_cache_key(pad, fp.n_modes), "scheme": lg.damping_scheme,
                      "zeta": float(lg.damping_ratio), "v": PREPARED_VERSION}, sort_keys=True)
    return cached_by_tag(pad.name, tag, lambda: _build_pad(pad, fp.n_modes, lg))


def _build_pad(pad, n_modes: int, lg) -> dict:
    """The reduced pad's prepared FFRF data (cached by :func:`prepared_pad_body`)."""
    from flexland.engine.exudyn.lander_flexible import flexible_energy_operator, part_damping

    body = recentred_body(build_footpad_body(pad, n_modes))
    energy_operator = flexible_energy_operator(body)
    damping = part_damping(lg, energy_operator, body.stiffness_matrix, body.mode_basis)
    sole = body.interface("sole")
    fit = fit_interface_rigid_motion(body.nodes_m, body.mode_basis, sole.node_indices, "sole")
    data = {"name": body.name, "energy_operator": energy_operator, "damping": damping,
            "prepared": prepare_flexible_body(body, damping_ratio=damping["frame_fixed_ratios"],
                                              interface_names=["joint", "sole"]),
            "joint_m": body.interface("joint").reference_point_m,
            "sole_m": sole.reference_point_m, "sole_rows": fit.translation,
            "mass_kg": body.mass_kg}
    return data


def pad_pvd_body(case):
    """The pad's reduced body in the run's part frame (for the .pvd writer)."""
    return recentred_body(build_footpad_body(footpad_part(case), case.footpad.n_modes))


@dataclasses.dataclass
class MeshedFootpadFactory:
    """Builds the meshed pad of each leg; the part is reduced once for the four legs."""

    case: object
    _data: dict | None = None

    def __call__(self, mbs, case, lay, velocity, gravity, i: int) -> Part:
        if self._data is None:
            self._data = prepared_pad_body(self.case)
        data = self._data
        rot = frame_from_axis(lay["e_z"], lay["e_r"])
        origin = np.asarray(lay["F"]) - rot @ data["joint_m"]
        h = add_flexible_body(mbs, data["prepared"], position_m=origin, rotation_matrix=rot,
                              velocity_m_s=velocity, gravity_m_s2=gravity, name=f"footpad_{i + 1}")
        joint = h.marker("joint")
        return Part(f"footpad_{i + 1}", {"joint": joint, "aux": joint, "sole": h.position_marker("sole")},
                    float(data["prepared"].invariants.mass_kg), node=h.rigid_node,
                    body=h.object_number,
                    extra={"handle": h, "energy_operator": data["energy_operator"],
                           "damping": data["damping"], "sole_rows": data["sole_rows"],
                           "pvd_body": lambda: pad_pvd_body(self.case),
                           "sole_point_m": origin + rot @ data["sole_m"]})


def meshed_footpad_factory(case, model: str):
    """The meshed-pad factory for ``FlexibleLegFactory`` (None for the other pad models)."""
    if case.footpad.model != "meshed":
        return None
    if model != "flexible":
        raise UserInputError(f"key 'footpad.model' = 'meshed': expected --model flexible "
                             f"(got --model {model}; the rigid model has rigid parts only)")
    footpad_part(case)  # a bad part file fails here, before any leg part is reduced
    return MeshedFootpadFactory(case)


# ------------------------------------------------------------------------ channels
def pad_channels(mbs, sens, handles) -> tuple[dict, object, object]:
    """Pad deflection channels, sole-spring potential energy and damper power (arrays, or 0)."""
    chans, potential, power = {}, 0.0, 0.0
    for i, leg in enumerate(handles["legs"]):
        n = i + 1
        pad = leg["parts"]["footpad"]
        spring = leg.get("pad_spring")
        if spring is not None:
            d = runner.sensor_values(mbs, sens[(f"leg{i}", "tdisp")])[1]
            v = runner.sensor_values(mbs, sens[(f"leg{i}", "tvel")])[1]
            potential = potential + 0.5 * (d * d) @ spring["stiffness_n_m"]
            power = power + (v * v) @ spring["damping_n_s_m"]
            chans[f"pad_normal_deflection_{n}"] = d[:, 2]
            chans[f"pad_tangential_deflection_{n}"] = np.linalg.norm(d[:, :2], axis=1)
        elif "sole_rows" in pad.extra:
            j = sens["_parts"].index(pad)
            u = runner.sensor_values(mbs, sens[(j, "q")])[1] @ pad.extra["sole_rows"].T
            chans[f"pad_normal_deflection_{n}"] = u[:, 2]
            chans[f"pad_tangential_deflection_{n}"] = np.linalg.norm(u[:, :2], axis=1)
    return chans, potential, power
