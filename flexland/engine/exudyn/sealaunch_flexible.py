"""Seed-002 flexible vehicle (``--model flexible``): the vehicle as a Craig-Bampton / FFRF body
(``vehicle.part``, base and top interfaces; the floating frame follows the base section).

Contacts use the same compiled kernel as the rigid model (:mod:`sealaunch_kernel`), one
``RigidBodySpringDamper`` per rigid section: the base interface carries the launchpad points
(and the central pad friction), and each adapter group acts on a ring marker
(``MarkerSuperElementRigid``, equal weights) over the outer-surface nodes within half a mesh
size of the group's height, whose four adapter points sit at their vehicle-frame offsets from
the ring's centroid. The rings are output nodes of the restricted basis (their deformation is
the mode basis', the base and top sections are rigid by the RBE2-like interfaces).

The mass properties are the part's (a uniform tube: CG at mid-length, see the part file), so
the rigid reference of this model is the rigid model with ``vehicle.cg_from_tip_m``,
``vehicle.inertia_*`` of the same tube (:func:`rigid_equivalent_overrides`).

Second-order terms (issue axial, ``ffrf_stiffening_setup``): ``vehicle.axial_stiffening`` adds
the axial-force term of the tube's centre line, ``vehicle.free_free_damping`` puts the modal
damping on the free-free modes (benchmarks/results/2026-12-25-axial).
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np

from flexland.engine.exudyn.ffrf import add_flexible_body, prepare_flexible_body
from flexland.engine.exudyn.ffrf_stiffening_setup import attach_beam_stiffening, beam_stiffening, with_free_free_damping
from flexland.engine.exudyn.lander_flexible import flexible_energy_operator, truncated_body
from flexland.engine.exudyn.sealaunch_kernel import KIND_ADAPTER, contact_wrench, kernel_data
from flexland.errors import UserInputError
from flexland.fem.cache import build_reduced_body
from flexland.fem.part import load_part


def vehicle_part(case):
    value = case.vehicle.part
    if not value:
        raise UserInputError("key 'vehicle.part' is empty: --model flexible needs a part file")
    p = Path(value)
    if not p.is_absolute():
        p = Path(case.source_dir or ".") / p
    if not p.exists():
        raise UserInputError(f"key 'vehicle.part' = {value!r}: file {p} not found")
    part = load_part(p)
    if abs(part.length_m / case.vehicle.length_m - 1.0) > 1e-6 or part.interfaces[:1] != ("end_a",):
        raise UserInputError(f"key 'vehicle.part': {p.name} must be {case.vehicle.length_m} m long "
                             "with the base interface 'end_a' first")
    return part


def reduced_vehicle(case):
    v = case.vehicle
    n_red = max(int(v.reduction_modes), int(v.n_modes))
    body = build_reduced_body(vehicle_part(case), n_modes=n_red, n_free_free=0)
    return truncated_body(body, v.n_modes)


def rigid_equivalent_overrides(body, case) -> dict:
    """Rigid-model overrides with the part's mass, CG and inertia (the flexible model's
    rigid reference; the launchpad stays where ``case`` has it, so l follows the CG)."""
    inertia = body.inertia_kg_m2
    cg_h = float(body.center_of_mass_m[2] - body.nodes_m[:, 2].min())
    return {"vessel.rotation_centre_to_cg_m": case.pad_height_m() + cg_h,
            "vehicle.mass_kg": float(body.mass_kg),
            "vehicle.cg_from_tip_m": float(body.nodes_m[:, 2].max() - body.center_of_mass_m[2]),
            "vehicle.inertia_xx_kg_m2": float(inertia[0, 0]),
            "vehicle.inertia_yy_kg_m2": float(inertia[1, 1]),
            "vehicle.inertia_zz_kg_m2": float(inertia[2, 2])}


RING_NODES = 16   # marker nodes per adapter ring (a marker's cost grows with its node count)


def ring_nodes(body, part, level_m: float) -> np.ndarray:
    """Up to RING_NODES outer-surface FE nodes near ``level_m``: of the nodes within half a
    mesh size of that height, the one closest to it in each of RING_NODES azimuth sectors."""
    nodes = body.nodes_m
    r = np.hypot(nodes[:, 0], nodes[:, 1])
    sel = np.flatnonzero((np.abs(nodes[:, 2] - level_m) <= 0.5 * part.mesh_size_m + 1e-9)
                         & (r > part.outer_radius_m - 1e-6))
    az = np.mod(np.arctan2(nodes[sel, 1], nodes[sel, 0]), 2 * np.pi)
    sector = np.floor(az / (2 * np.pi) * RING_NODES).astype(int)
    picked = [sel[sector == k][np.argmin(np.abs(nodes[sel[sector == k], 2] - level_m))]
              for k in range(RING_NODES) if np.any(sector == k)]
    if len(picked) < 6:
        raise UserInputError(f"key 'adapters.levels_m': only {len(picked)} surface nodes near "
                             f"z = {level_m} m on {part.name}")
    return np.array(sorted(picked))


@dataclasses.dataclass
class FlexibleVehicle:
    handle: object
    energy_operator: np.ndarray
    sections: list  # [(kind, marker, origin0 (3,), local points (k, 3))]
    mass_kg: float


def build_flexible(mbs, ground, case, base_origin, gravity, keep: list) -> FlexibleVehicle:
    if case.environment.wind_force_n != 0.0:
        raise UserInputError("key 'environment.wind_force_n': the flexible model takes no wind "
                             "(the 2-DOF drive of the mode cases has none)")
    part = vehicle_part(case)
    body = reduced_vehicle(case)
    levels = case.adapters.levels_m
    rings = [ring_nodes(body, part, z) for z in levels]
    prep = prepare_flexible_body(body, damping_ratio=case.vehicle.damping_ratio,
                                 output_node_indices=np.unique(np.concatenate(rings)),
                                 interface_names=["end_a", "end_b"])
    if case.vehicle.free_free_damping:
        prep = with_free_free_damping(prep, body, case.vehicle.damping_ratio)
    h = add_flexible_body(mbs, prep, position_m=base_origin, gravity_m_s2=gravity, name="vehicle",
                          initial_modal_coordinates=gravity_sag(body, prep, gravity))
    attach_beam_stiffening(mbs, h, beam_stiffening(body, part), case.vehicle.axial_stiffening)
    cg0, pts, kinds, cpar, motion = kernel_data(case)
    # kernel_data's points are from the Table-2 CG; here from each section's reference point
    cg_h = case.vehicle.cg_height_m()
    a_local = pts[:len(kinds)][kinds == KIND_ADAPTER] + [0.0, 0.0, cg_h]
    p_local = pts[:len(kinds)][kinds != KIND_ADAPTER] + [0.0, 0.0, cg_h]
    pad_kind = kinds[kinds != KIND_ADAPTER]
    sections = []
    # the base section is the floating frame's interface (its basis rows are zero): it moves
    # rigidly with the frame node (at the part origin, the base centre), so a marker on that
    # node carries the pad points at their part-frame positions and costs nothing per FE node
    frame_marker = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=h.rigid_node))
    sections.append(("pad", frame_marker, np.asarray(base_origin, float),
                     np.vstack([p_local, [[0.0, 0.0, 0.0]]]), pad_kind))
    local_of = prep.basis.output_nodes
    for j, (z, nodes) in enumerate(zip(levels, rings)):
        centre = body.nodes_m[nodes].mean(axis=0)
        marker = mbs.AddMarker(eii.MarkerSuperElementRigid(
            bodyNumber=h.object_number, meshNodeNumbers=[int(local_of[int(i)]) for i in nodes],
            weightingFactors=[1.0 / nodes.size] * nodes.size, useAlternativeApproach=True,
            rotationsExponentialMap=2, visualization=eii.VMarkerSuperElementRigid(show=False)))
        group = a_local[4 * j:4 * j + 4] - centre
        sections.append(("adapter", marker, base_origin + centre,
                         np.vstack([group, [0.0, 0.0, 0.0]]),
                         np.full(4, KIND_ADAPTER, dtype=np.int64)))
    for kind, marker, origin0, local, knd in sections:
        add_section_contacts(mbs, ground, marker, origin0, np.ascontiguousarray(local), knd,
                             cpar, motion, keep)
    return FlexibleVehicle(h, flexible_energy_operator(body), sections, float(body.mass_kg))


def gravity_sag(body, prep, gravity) -> np.ndarray:
    """Modal coordinates of the static deformation under gravity with the base held (the
    frame interface): K q = Psi^T M g. Starting there, the vehicle is at rest in equilibrium
    on the pad as the rigid model is (else the tube would drop ~2 mm axially at t = 0)."""
    g = np.tile(np.asarray(gravity, float), body.nodes_m.shape[0])
    f = body.mode_basis.T @ (body.mass_matrix @ g)
    return np.linalg.solve(prep.invariants.stiffness_reduced, f)


def add_section_contacts(mbs, ground, marker, origin0, pts, kinds, cpar, motion, keep):
    m0 = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=list(origin0)))
    origin0 = np.asarray(origin0, float)

    def uf(mbs, t, itemNumber, displacement, rotation, velocity, angularVelocity, stiffness,
           damping, rotJ0, rotJ1, offset):
        d, r, v, w = displacement, rotation, velocity, angularVelocity
        return list(contact_wrench(t, d[0], d[1], d[2], r[0], r[1], r[2], v[0], v[1], v[2],
                                   w[0], w[1], w[2], origin0, pts, kinds, cpar, motion))

    keep.append(uf)
    mbs.AddObject(eii.ObjectConnectorRigidBodySpringDamper(
        markerNumbers=[m0, marker], springForceTorqueUserFunction=uf,
        visualization=eii.VObjectConnectorRigidBodySpringDamper(show=False)))


def add_flexible_sensors(mbs, fv: FlexibleVehicle) -> dict:
    ov = exu.OutputVariableType
    h = fv.handle
    sens = {}
    for name, var in (("pos", ov.Position), ("vel", ov.Velocity), ("omega", ov.AngularVelocity),
                      ("omega_local", ov.AngularVelocityLocal), ("rot", ov.RotationMatrix)):
        sens[name] = mbs.AddSensor(eii.SensorNode(nodeNumber=h.rigid_node, storeInternal=True,
                                                  outputVariableType=var))
    for name, var in (("q", ov.Coordinates), ("q_t", ov.Coordinates_t)):
        sens[name] = mbs.AddSensor(eii.SensorNode(nodeNumber=h.modal_node, storeInternal=True,
                                                  outputVariableType=var))
    for k, (_, marker, *_rest) in enumerate(fv.sections):
        for name, var in (("pos", ov.Position), ("vel", ov.Velocity),
                          ("omega", ov.AngularVelocity), ("rot", ov.RotationMatrix)):
            sens[(k, name)] = mbs.AddSensor(eii.SensorMarker(markerNumber=marker, storeInternal=True,
                                                             outputVariableType=var))
    return sens


def flexible_histories(mbs, fv: FlexibleVehicle, sens, g_m_s2: float) -> dict:
    """Frame kinematics, CG, contact-point states and energies from the stored sensors."""
    from flexland.engine.exudyn.runner import sensor_values

    t, pos = sensor_values(mbs, sens["pos"])
    get = {k: sensor_values(mbs, sens[k])[1] for k in ("vel", "omega", "omega_local", "rot", "q", "q_t")}
    rot = get["rot"].reshape(-1, 3, 3)
    inv = fv.handle.prepared.invariants
    v_local = np.einsum("kji,kj->ki", rot, get["vel"])
    q, q_t, om = get["q"], get["q_t"], get["omega_local"]
    c = np.hstack([v_local, om, q_t, (q[:, :, None] * om[:, None, :]).reshape(len(q), -1)])
    kinetic = 0.5 * np.einsum("ki,ij,kj->k", c, fv.energy_operator, c)
    com_local = inv.center_of_mass_m[None, :] + q @ inv.mPhitTPsi.T / inv.mass_kg
    cg = pos + np.einsum("kij,kj->ki", rot, com_local)
    strain = 0.5 * np.einsum("ki,ij,kj->k", q, inv.stiffness_reduced, q)
    if fv.handle.extra["axial_stiffening"]:
        strain = strain + fv.handle.extra["stiffening"].energy(q)
    d = fv.handle.prepared.damping_reduced
    damping_w = np.einsum("ki,ij,kj->k", q_t, d, q_t) if d is not None else np.zeros(len(q))
    points = {"adapter": [], "pad": [], "pad_centre": []}
    for k, (kind, _marker, _o, local, knd) in enumerate(fv.sections):
        p0 = sensor_values(mbs, sens[(k, "pos")])[1]
        v0 = sensor_values(mbs, sens[(k, "vel")])[1]
        w0 = sensor_values(mbs, sens[(k, "omega")])[1]
        r0 = sensor_values(mbs, sens[(k, "rot")])[1].reshape(-1, 3, 3)
        for j, a in enumerate(local):
            arm = r0 @ a
            state = (p0 + arm, v0 + np.cross(w0, arm))
            if kind == "adapter" and j < len(knd):
                points["adapter"].append(state)
            elif kind == "pad":
                points["pad" if j < len(knd) else "pad_centre"].append(state)
    return {"t": t, "pos": pos, "vel": get["vel"], "omega": get["omega"], "rot": rot, "cg": cg,
            "points": points,
            "energy": {"kinetic": kinetic, "gravity": inv.mass_kg * g_m_s2 * cg[:, 2],
                       "strain": strain, "damping_w": damping_w}}
