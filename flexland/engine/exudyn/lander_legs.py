"""Per-leg layout of the seed-000 lander and its rigid leg parts (main strut, piston rod,
auxiliary beam, footpad), each with the named interfaces the joints attach to; the flexible
model (:mod:`lander_flexible`) swaps strut and auxiliary beam for FFRF parts with the same
interface names."""
from __future__ import annotations

import numpy as np

from flexland.engine.exudyn.lander_parts import (Part, add_rigid_part, disc_inertia,
                                                 frame_from_axis, rod_inertia)
from flexland.systems import rlv_lander as sysdef
from flexland.systems.rlv_footpad import sole_compliance


def leg_layout(case: sysdef.LanderCase, i: int, rot: np.ndarray, trans: np.ndarray) -> dict:
    """World points and directions of leg i (0..3) at touchdown (buffer at free-fall stroke)."""
    lg = case.leg
    geo = sysdef.leg_plane_geometry(case)
    s0 = sysdef.free_fall_stroke_m(case.buffer.params())
    e_r, e_z = sysdef.radial_unit(i), np.array([0.0, 0.0, 1.0])
    th = np.radians(lg.strut_angle_deg)
    u_v = np.sin(th) * e_r - np.cos(th) * e_z
    a_v = geo["A"][0] * e_r + geo["A"][1] * e_z
    b_v = geo["B"][0] * e_r + geo["B"][1] * e_z
    outer_len = lg.strut_length_m - 0.5 * lg.piston_rod_length_m
    c_v = a_v + outer_len * u_v
    f_v = a_v + (lg.strut_length_m - s0) * u_v

    def w(p):
        return rot @ p + trans

    return {
        "A": w(a_v), "B": w(b_v), "C": w(c_v), "F": w(f_v),
        "sole": w(f_v - lg.footpad_height_m * e_z),
        "pad_centre": w(f_v - 0.5 * lg.footpad_height_m * e_z),
        "u": rot @ u_v, "e_r": rot @ e_r, "e_t": rot @ np.cross(e_z, e_r), "e_z": rot @ e_z,
        "outer_length_m": outer_len, "s0_m": s0,
        "extended_length_m": float(np.linalg.norm(f_v - c_v)) + s0,
    }


def rigid_strut(mbs, case, lay, velocity, gravity, i: int) -> Part:
    """Main strut (outer cylinder): interfaces 'hinge' (A) and 'buffer' (its lower end C)."""
    lg = case.leg
    u = lay["u"]
    return add_rigid_part(
        mbs, f"strut_{i + 1}", mass_kg=lg.strut_mass_kg,
        inertia_kg_m2=rod_inertia(lg.strut_mass_kg, lay["outer_length_m"],
                                  lg.strut_outer_radius_m, thin_wall=True),
        com_m=lay["A"] + 0.5 * lay["outer_length_m"] * u, rotation=frame_from_axis(u, lay["e_r"]),
        velocity_m_s=velocity, gravity_m_s2=gravity,
        interfaces={"hinge": lay["A"], "buffer": lay["C"]})


def rigid_piston(mbs, case, lay, velocity, gravity, i: int) -> Part:
    """Piston rod: interfaces 'head' (coincident with C at touchdown) and 'pad' (F)."""
    lg = case.leg
    u = lay["u"]
    return add_rigid_part(
        mbs, f"piston_{i + 1}", mass_kg=lg.piston_mass_kg,
        inertia_kg_m2=rod_inertia(lg.piston_mass_kg, lg.piston_rod_length_m,
                                  0.5 * lg.strut_outer_radius_m, thin_wall=False),
        com_m=lay["F"] - 0.5 * lg.piston_rod_length_m * u, rotation=frame_from_axis(u, lay["e_r"]),
        velocity_m_s=velocity, gravity_m_s2=gravity,
        interfaces={"head": lay["C"], "pad": lay["F"]})


def rigid_aux_beam(mbs, case, lay, velocity, gravity, i: int) -> Part:
    """Auxiliary beam: interfaces 'rocket' (B) and 'pad' (F)."""
    lg = case.leg
    axis = lay["F"] - lay["B"]
    return add_rigid_part(
        mbs, f"aux_beam_{i + 1}", mass_kg=lg.aux_beam_mass_kg,
        inertia_kg_m2=rod_inertia(lg.aux_beam_mass_kg, float(np.linalg.norm(axis)),
                                  0.5 * lg.strut_outer_radius_m, thin_wall=True),
        com_m=0.5 * (lay["B"] + lay["F"]), rotation=frame_from_axis(axis, lay["e_z"]),
        velocity_m_s=velocity, gravity_m_s2=gravity,
        interfaces={"rocket": lay["B"], "pad": lay["F"]})


def rigid_footpad(mbs, case, lay, velocity, gravity, i: int) -> Part:
    """Footpad disc: interfaces 'joint' and 'aux' (both at F) and 'sole' (contact point)."""
    lg = case.leg
    comp = sole_compliance(case)  # a compliant pad gives part of its mass to the sole plate
    mass = lg.footpad_mass_kg - (comp["mass_kg"] if comp else 0.0)
    return add_rigid_part(
        mbs, f"footpad_{i + 1}", mass_kg=mass,
        inertia_kg_m2=disc_inertia(mass, lg.footpad_radius_m, lg.footpad_height_m),
        com_m=lay["pad_centre"], rotation=frame_from_axis(lay["e_z"], lay["e_r"]),
        velocity_m_s=velocity, gravity_m_s2=gravity,
        interfaces={"joint": lay["F"], "aux": lay["F"], "sole": lay["sole"]})


def rigid_leg_parts(mbs, case, lay, velocity, gravity, i: int) -> dict[str, Part]:
    return {"strut": rigid_strut(mbs, case, lay, velocity, gravity, i),
            "piston": rigid_piston(mbs, case, lay, velocity, gravity, i),
            "aux_beam": rigid_aux_beam(mbs, case, lay, velocity, gravity, i),
            "footpad": rigid_footpad(mbs, case, lay, velocity, gravity, i)}
