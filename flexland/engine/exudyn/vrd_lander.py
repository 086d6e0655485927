"""Seed-001 VRD lander in exudyn (paper Sec. 3): the structure (Table 2, covers and ratchet
masses lumped) and three legs on revolute joints (Table 3), each with the VRD torque and the
cover stop (one torsional connector), its ratchet (a second one, :mod:`vrd_forces`) and its
round pad on the sand (eq 11 + eq 12). ``model="rigid"``: rigid legs with the Table-2 mass
properties; ``model="flexible"``: CB/FFRF PLA legs from the part file ``leg.part``
(:mod:`vrd_flexible`, same joints, connectors and channels).

Everything is built in the ground frame of :mod:`flexland.systems.vrd_lander` (the slope is a
tilt of gravity and of the initial pose, the sand stays z = 0). Joint frames: z along the
leg's splay axis (rotation theta > 0 lifts the leg), so the torsional connectors measure the
leg rotation directly; the legs start at their rest rotation on the cover stop (theta_0: 0
for eq 1, -a0 / k_cover for the cubic), so the touchdown state is in equilibrium.
"""
from __future__ import annotations

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np

from flexland.engine.exudyn import runner
from flexland.engine.exudyn.lander_parts import Part, add_rigid_part
from flexland.engine.exudyn.vrd_channels import add_sensors, channels_from_sensors
from flexland.engine.exudyn.vrd_flexible import FlexibleLegFactory
from flexland.engine.exudyn.vrd_forces import (RatchetUpdater, add_pad_contact, add_torsional,
                                               leg_spring_law, ratchet_law)
from flexland.errors import UserInputError
from flexland.results import Result
from flexland.systems import vrd_lander as sysdef

DIVERGENCE_HINT = ("likely cause: a soil or stop stiffness too high for simulation.step_s, a leg "
                   "folding past the horizontal, or the structure tumbling (toppled)")


def leg_layouts(case: sysdef.VrdCase, theta0: float) -> tuple[list, np.ndarray, np.ndarray]:
    """World (ground-frame) points and frames of every leg at touchdown, legs at theta_0."""
    rot, trans = sysdef.touchdown_pose(case, theta0)
    out = []
    for i in range(sysdef.N_LEGS):
        lay = sysdef.leg_layout_at(case, i, theta0)

        def w(p):
            return rot @ np.asarray(p) + trans

        u, axis = rot @ lay["u"], rot @ lay["axis"]
        frame = np.column_stack([axis, np.cross(u, axis), u])  # leg body: x splay axis, z along
        joint_frame = np.column_stack([u, np.cross(axis, u), axis])  # z = splay axis
        out.append({"joint": w(lay["joint"]), "pad": w(lay["pad_centre"]), "com": w(lay["com"]),
                    "u": u, "axis": axis, "leg_frame": frame, "joint_frame": joint_frame,
                    "pad_radius_m": lay["pad_radius_m"]})
    return out, rot, trans


def rigid_leg(mbs, case: sysdef.VrdCase, lay: dict, velocity, gravity, i: int) -> Part:
    lg = case.leg
    inertia = np.diag([lg.inertia_normal_kg_m2, lg.inertia_in_plane_kg_m2, lg.inertia_axial_kg_m2])
    return add_rigid_part(mbs, f"leg_{i + 1}", mass_kg=lg.mass_kg, inertia_kg_m2=inertia,
                          com_m=lay["com"], rotation=lay["leg_frame"], velocity_m_s=velocity,
                          gravity_m_s2=gravity, interfaces={"joint": lay["joint"], "pad": lay["pad"]})


def build(case: sysdef.VrdCase, model: str = "rigid"):
    if model not in ("rigid", "flexible"):
        raise UserInputError(f"--model {model!r}: expected 'rigid' or 'flexible'")
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    path = case.simulation.force_path
    keep: list = []
    theta0 = sysdef.rest_rotation_rad(case)
    layouts, rot, trans = leg_layouts(case, theta0)
    gravity = sysdef.gravity_vector(case)
    velocity = sysdef.touchdown_velocity(case)
    st = case.structure
    structure = add_rigid_part(
        mbs, "structure", mass_kg=st.total_mass_kg(),
        inertia_kg_m2=np.diag([st.inertia_horizontal_kg_m2, st.inertia_horizontal_kg_m2,
                               st.inertia_vertical_kg_m2]),
        com_m=trans.copy(), rotation=rot, velocity_m_s=velocity, gravity_m_s2=gravity,
        interfaces={f"joint_{i + 1}": lay["joint"] for i, lay in enumerate(layouts)})
    make_leg = rigid_leg if model == "rigid" else FlexibleLegFactory(case)
    ground = mbs.AddObject(eii.ObjectGround(referencePosition=[0.0, 0.0, 0.0]))
    m_ground = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
    torque, _ = sysdef.leg_torque_laws(case)
    spring = leg_spring_law(torque, theta0, sysdef.cover_stop(case))
    rp = case.ratchet.params()
    sp = case.soil.params()
    legs, ratchets = [], []
    for i, lay in enumerate(layouts):
        part = make_leg(mbs, case, lay, velocity, gravity, i)
        m_s = structure.markers[f"joint_{i + 1}"]
        m_l = part.markers["joint"]
        mbs.CreateRevoluteJoint(itemNumbers=[m_s, m_l], position=[], axis=list(lay["axis"]), show=False)
        r0 = rot.T @ lay["joint_frame"]  # joint frame in the structure's body frame
        r1 = part.extra.get("frame0", lay["leg_frame"]).T @ lay["joint_frame"]
        vrd_obj = add_torsional(mbs, (m_s, m_l), r0, r1, spring, path, keep)
        ratchet_obj = None
        if case.ratchet.enabled:
            ratchet_obj = add_torsional(mbs, (m_s, m_l), r0, r1, ratchet_law(theta0, rp), path, keep)
            ratchets.append(ratchet_obj)
        contact = add_pad_contact(mbs, m_ground, part.markers["pad"], lay["pad_radius_m"], sp, path, keep)
        legs.append({"part": part, "vrd": vrd_obj, "ratchet": ratchet_obj, "contact": contact,
                     "layout": lay})
    updater = None
    if ratchets:
        updater = RatchetUpdater(ratchets, theta0, rp)
        mbs.SetPreStepUserFunction(updater)
        keep.append(updater)
    return sc, mbs, {"structure": structure, "legs": legs, "ratchet": updater, "theta0": theta0,
                     "keep": keep, "rotation0": rot}


def build_model(case: sysdef.VrdCase, model: str = "rigid") -> runner.BuiltModel:
    sc, mbs, handles = build(case, model)
    sens = add_sensors(mbs, handles)

    def configure(settings):
        settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        ti = settings.timeIntegration
        # stick-slip of the (flexible) pads: a failing Newton step halves the step and recovers it
        ti.adaptiveStep = True
        ti.minimumStepSize = 1e-8
        # N-scale residuals: peaks change < 1e-6 relative against 1e-10 / 1e-8 (measured, rigid)
        ti.newton.relativeTolerance = 1e-6
        ti.newton.absoluteTolerance = 1e-4
        # sensors at every (also every reduced) step: the energy balance integrates the
        # dissipated power over the true steps; channels are resampled to output_step_s after
        settings.solution.sensors.writePeriod = 0.0

    def read_channels():
        return channels_from_sensors(mbs, case, handles, sens)

    meta = {"structure_mass_kg": handles["structure"].mass_kg, "rest_rotation_rad": handles["theta0"],
            "pad": sysdef.pad_geometry(case),
            "leg_masses_kg": [leg["part"].mass_kg for leg in handles["legs"]]}
    if model == "flexible":
        meta["n_modes"] = case.leg.n_modes
        meta["leg_first_frequencies_hz"] = handles["legs"][0]["part"].extra.get("frequencies_hz", [])
    return runner.BuiltModel(sc, mbs, read_channels, DIVERGENCE_HINT, configure=configure,
                             meta=meta, keep=handles.pop("keep"))


def simulate(case: sysdef.VrdCase, model: str = "rigid", progress: bool = False,
             options: dict | None = None) -> Result:
    built = build_model(case, model)
    res = runner.run(built, case, model, progress)
    return res
