"""Flexible PLA legs of the VRD lander (``--model flexible``): each leg is a Craig-Bampton/FFRF
beam from the joint (``end_a``, the floating-frame interface) to the pad centre (``end_b``),
reduced from the part file ``leg.part`` (gmsh -> quadratic tets -> CB, cached by content).

* Geometry: the part's ``length_m`` is REPLACED by the case's joint-to-pad-centre distance;
  part x is the splay (joint) axis, part z the leg axis, so the part's ``height_m`` (y) bends in
  the leg plane.
* Modulus: ``leg.youngs_modulus_pa`` (PLA, a case key) replaces the part file's; the FE
  stiffness is scaled by E_case / E_part (the CB modes do not change with a uniform E).
* Mass properties (:func:`mass_split`): the FE bar, a compact rigid pad body (a disc of the pad radius) fixed to
  ``end_b`` (it carries the soil contact) and a hub (pulley, drum-side parts) clamped at the
  joint, merged exactly into the FFRF invariants (``with_frame_payload``). Pad and hub masses
  and the hub inertia make total mass, COM and inertia about the joint equal the rigid leg's
  (Table 2), so rigid and flexible legs differ by their elasticity only.
* Modal damping ``leg.damping_ratio``; ``leg.n_modes`` of ``leg.reduction_modes`` cached modes.
* Second-order terms (issue axial, ``ffrf_stiffening_setup``): ``leg.axial_stiffening`` adds
  the axial-force (stress-stiffening) term of each leg's centre line and ``leg.free_free_damping``
  puts the damping on the free-free modes (benchmarks/results/2026-12-25-axial).
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from flexland.engine.exudyn.ffrf import add_flexible_body, prepare_flexible_body
from flexland.engine.exudyn.ffrf_invariants import with_frame_payload
from flexland.engine.exudyn.ffrf_stiffening_setup import attach_beam_stiffening, beam_stiffening, with_free_free_damping
from flexland.engine.exudyn.lander_flexible import flexible_energy_operator, truncated_body
from flexland.engine.exudyn.lander_parts import Part, add_rigid_part
from flexland.errors import UserInputError
from flexland.fem.cache import build_reduced_body
from flexland.fem.part import load_part
from flexland.systems import vrd_lander as sysdef


def leg_part(case: sysdef.VrdCase):
    value = case.leg.part
    if not value:
        raise UserInputError("key 'leg.part' is empty: --model flexible needs a part file")
    p = Path(value)
    if not p.is_absolute():
        p = Path(case.source_dir or ".") / p
    if not p.exists():
        raise UserInputError(f"key 'leg.part' = {value!r}: file {p} not found")
    part = load_part(p)
    if tuple(part.interfaces[:2]) != ("end_a", "end_b"):
        raise UserInputError(f"key 'leg.part': part {p.name} interfaces must start with end_a, end_b")
    length = round(float(sysdef.pad_geometry(case)["centre_distance_m"]), 9)
    return dataclasses.replace(part, length_m=length, interfaces=("end_a", "end_b"))


def mass_split(case: sysdef.VrdCase, invariants, length_m: float) -> dict:
    """Split ``leg.mass_kg`` into the FE bar (its mass from the mesh), the pad (a disc of the pad
    radius in the leg plane) at the bar's end and a hub clamped at the joint, so that total mass, COM (``leg.com_distance_m``) and the
    inertia about the joint equal the rigid leg's (Table 2 about the COM). Hub inertia about the
    joint (part axes x: joint axis, y: in-plane, z: along the leg) closes the inertia."""
    lg = case.leg
    a, m, d = lg.com_distance_m, lg.mass_kg, length_m
    m_fe = float(invariants.mass_kg)
    com_fe = float(invariants.center_of_mass_m[2])
    m_pad = max((m * a - m_fe * com_fe) / d, 0.0)
    m_hub = m - m_fe - m_pad
    if m_hub < 0:
        raise UserInputError(f"key 'leg.part': the FE leg weighs {m_fe:.4g} kg, more than "
                             f"leg.mass_kg ({m:.4g} kg) with its pad; expected a lighter section")
    rigid = np.array([lg.inertia_normal_kg_m2 + m * a * a, lg.inertia_in_plane_kg_m2 + m * a * a,
                      lg.inertia_axial_kg_m2])
    # the pad: a disc of the pad radius in the leg plane (normal = joint axis = part x)
    rho = sysdef.pad_geometry(case)["radius_m"]
    j_pad_own = m_pad * rho * rho * np.array([0.5, 0.25, 0.25])
    pad_joint = np.array([m_pad * d * d, m_pad * d * d, 0.0]) + j_pad_own
    hub = rigid - np.diag(invariants.inertia_ref_kg_m2) - pad_joint
    if np.any(hub < -1e-12):
        raise UserInputError("key 'leg.part': the FE leg and its pad exceed the Table-2 leg "
                             f"inertia about the joint by {(-hub).max():.3g} kg m^2")
    return {"hub_mass_kg": m_hub, "hub_inertia_kg_m2": np.diag(np.maximum(hub, 0.0)),
            "pad_mass_kg": m_pad, "pad_inertia_kg_m2": np.diag(j_pad_own),
            "fe_mass_kg": m_fe, "point_m": np.zeros(3)}


@dataclasses.dataclass
class FlexibleLegFactory:
    """Builds the three FFRF legs from one reduction."""

    case: sysdef.VrdCase
    _prep: dict = dataclasses.field(default_factory=dict)

    def prepared(self):
        if not self._prep:
            lg = self.case.leg
            part = leg_part(self.case)
            n_red = max(int(lg.reduction_modes), int(lg.n_modes))
            full = build_reduced_body(part, n_modes=n_red, n_free_free=0)
            scale = lg.youngs_modulus_pa / part.material.youngs_modulus_pa
            body = truncated_body(full, lg.n_modes, scale)
            prep = prepare_flexible_body(body, damping_ratio=lg.damping_ratio,
                                         interface_names=["end_a", "end_b"])
            if lg.free_free_damping:
                prep = with_free_free_damping(prep, body, lg.damping_ratio)
            pl = mass_split(self.case, prep.invariants, part.length_m)
            inv = with_frame_payload(prep.invariants, pl["hub_mass_kg"], pl["point_m"],
                                     pl["hub_inertia_kg_m2"])
            prep = dataclasses.replace(prep, invariants=inv)
            self._prep = {"prepared": prep, "payload": pl, "energy_operator": flexible_energy_operator(body),
                          "stiffening": beam_stiffening(body, part, scale),
                          "p_a": body.interface("end_a").reference_point_m,
                          "p_b": body.interface("end_b").reference_point_m,
                          "frequencies_hz": [float(f) for f in body.fixed_interface_frequencies_hz]}
        return self._prep

    def __call__(self, mbs, case, lay: dict, velocity, gravity, i: int) -> Part:
        data = self.prepared()
        prep = data["prepared"]
        length = float(np.linalg.norm(lay["pad"] - lay["joint"]))
        part_len = float(np.linalg.norm(data["p_b"] - data["p_a"]))
        if abs(part_len / length - 1.0) > 1e-6:
            raise UserInputError(f"key 'leg.part': the part is {part_len:.6g} m between end_a and "
                                 f"end_b, the leg needs {length:.6g} m")
        rot = lay["leg_frame"]  # part x, y, z -> splay axis, in-plane, leg axis
        origin = lay["joint"] - rot @ data["p_a"]
        h = add_flexible_body(mbs, prep, position_m=origin, rotation_matrix=rot, velocity_m_s=velocity,
                              gravity_m_s2=gravity, name=f"leg_{i + 1}")
        st = data["stiffening"]
        attach_beam_stiffening(mbs, h, st, self.case.leg.axial_stiffening)
        stiff_extra = {}
        if self.case.leg.axial_stiffening:
            stiff_extra = {"geometric_stiffness": st.geometric_stiffness, "axial_force_row": st.axial_force_row,
                           "axial_stiffness_n_m": st.axial_stiffness_n_m}  # U_G in flexible_part_energies
        pl = data["payload"]
        pad = add_rigid_part(mbs, f"pad_{i + 1}", mass_kg=pl["pad_mass_kg"],
                             inertia_kg_m2=pl["pad_inertia_kg_m2"], com_m=lay["pad"], rotation=rot,
                             velocity_m_s=velocity, gravity_m_s2=gravity, interfaces={"pad": lay["pad"]})
        mbs.CreateGenericJoint(itemNumbers=[h.marker("end_b"), pad.markers["pad"]], position=[],
                               constrainedAxes=[1] * 6, show=False)
        payload = {"mass_kg": pl["hub_mass_kg"], "inertia_kg_m2": pl["hub_inertia_kg_m2"],
                   "point_m": pl["point_m"]}
        return Part(f"leg_{i + 1}", {"joint": h.marker("end_a"), "pad": pad.markers["pad"]},
                    float(prep.invariants.mass_kg) + pl["pad_mass_kg"], node=h.rigid_node,
                    body=h.object_number,
                    extra={"handle": h, "energy_operator": data["energy_operator"],
                           "payload": payload, "frame0": rot, "pad_part": pad,
                           "frequencies_hz": data["frequencies_hz"], **stiff_extra})
