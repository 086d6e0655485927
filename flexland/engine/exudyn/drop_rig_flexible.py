"""The reference drop rig with a flexible structure (``--model flexible``).

The part named by ``structure.part`` (a part file, relative to the case file) is reduced by
Craig-Bampton (``flexland.fem.cache.build_reduced_body``, ``structure.n_modes`` normal modes)
and added as an FFRF body standing upright: its axis (end_a -> end_b) pointing down, ``end_a``
(carriage side) on top, ``end_b`` (buffer side) below. Global z points up; the rig's downward coordinates are
x = -(z - z0).

* Carriage: a rigid mass clamped to ``end_a``. ``end_a`` is the floating-frame interface (its
  modal displacements are zero), so the carriage is merged exactly into the FFRF rigid-body
  invariants instead of a second body plus a fixed joint; the frame is held vertical-only by
  coordinate constraints (x, y and the three rotations), i.e. a prismatic guide.
* Buffer: distance spring-damper between ``end_b`` and the footpad (stroke s = -(L - L0)) with
  the same oleo-pneumatic law as the rigid rig (compiled symbolic by default).
* Footpad: point mass, vertical only, ground contact law as in the rigid rig.
* Structural damping: modal, ``structure.damping_ratio`` on every frame-fixed reduced mode.
* Second-order terms (issue axial, ``ffrf_stiffening_setup``): ``structure.axial_stiffening``
  adds the axial-force term of the strut's centre line, ``structure.free_free_damping`` puts the
  damping on the free-free modes (benchmarks/results/2026-12-25-axial).

Channels are those of the rigid rig; ``accel`` is the carriage (frame) acceleration and the
energy channels include the structure's kinetic, strain and gravity energy and its modal
damping work.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np

from flexland.engine.exudyn import runner
from flexland.engine.exudyn.ffrf import add_flexible_body, load_subspace_body, prepare_flexible_body
from flexland.engine.exudyn.ffrf_invariants import with_frame_payload
from flexland.engine.exudyn.ffrf_stiffening_setup import attach_beam_stiffening, beam_stiffening, with_free_free_damping
from flexland.engine.exudyn.symbolic_ops import coordinate_spring_force_function
from flexland.errors import UserInputError
from flexland.fem.cache import build_reduced_body
from flexland.fem.part import load_part
from flexland.physics import contact, oleo
from flexland.systems import drop_rig

DIVERGENCE_HINT = ("likely cause: a stiffness or step size out of range (end stop / ground stiffness "
                   "or a high structural mode too stiff for simulation.step_s) or a stroke beyond the gas column")


def part_to_global_rotation(axis) -> np.ndarray:
    """Rotation matrix turning the part axis (end_a -> end_b) to global -z (pointing down)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    down = np.array([0.0, 0.0, -1.0])
    k = np.cross(a, down)
    s, c = np.linalg.norm(k), float(a @ down)
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    k = k / s
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + s * K + (1 - c) * K @ K


def tune_newton(settings) -> None:
    """Newton settings for the FFRF rig. A residual costs ~25 us here (vs ~1 us for the 2-DOF rig), so
    fewer iterations pay: relative tolerance 1e-8 (peaks change by < 1e-8 relative vs 1e-10) and a
    Jacobian update after 3 slow modified-Newton iterations: 5.7 -> 3.4 iterations per step, -27 % CPU."""
    settings.timeIntegration.newton.relativeTolerance = max(settings.timeIntegration.newton.relativeTolerance, 1e-8)
    settings.timeIntegration.newton.maxModifiedNewtonIterations = 3


def part_path(case: drop_rig.DropRigCase) -> Path:
    if not case.structure.part:
        raise UserInputError("key 'structure.part' is empty: --model flexible needs a part file")
    p = Path(case.structure.part)
    if not p.is_absolute():
        p = Path(case.source_dir or ".") / p
    if not p.exists():
        raise UserInputError(f"key 'structure.part' = {case.structure.part!r}: file {p} not found")
    return p


def load_structure(case: drop_rig.DropRigCase):
    body = build_reduced_body(part_path(case), n_modes=case.structure.n_modes)
    names = [i.name for i in body.interfaces]
    if names[:2] != ["end_a", "end_b"]:
        raise UserInputError(f"part {case.structure.part!r}: interfaces must start with end_a, end_b (got {names})")
    return body


def vertical_subspace(body, A):
    """The body on the subspace of its CB basis that vertical loads excite (exact here: the
    guide holds the frame's rotation, and every load is vertical: gravity and the carriage's
    inertia on the frame, the buffer force at end_b; see ffrf.load_subspace_body)."""
    d = A.T @ np.array([0.0, 0.0, 1.0])  # global vertical in the part frame
    return load_subspace_body(body, {"end_b": [d]}, [d])[0]


_PREPARED: dict = {}  # in-process cache of prepared structures (a sweep's samples share one part)
_PREPARED_MAX = 4


def _part_key(case) -> tuple | None:
    try:
        p = part_path(case).resolve()
        st = p.stat()
    except (UserInputError, OSError):
        return None
    return str(p), st.st_mtime_ns, st.st_size, int(case.structure.n_modes)


def prepared_structure(case: drop_rig.DropRigCase, body=None, full_basis: bool = False) -> dict:
    """The structure as the run needs it (pose, FFRF invariants on the vertically excited
    subspace or on the full basis, modal damping), cached per process: the invariants are
    O(mesh size), the solve is not. Keyed by the part file (path, mtime, size, n_modes) or the
    given body's content hash, and the damping ratio."""
    src = (("body", body.content_hash) if body.content_hash else None) if body is not None else _part_key(case)
    key = None if src is None else (src, float(case.structure.damping_ratio), bool(full_basis),
                                 bool(case.structure.free_free_damping))
    if key is not None and key in _PREPARED:
        return _PREPARED[key]
    body = load_structure(case) if body is None else body
    p_a, p_b = body.interface("end_a").reference_point_m, body.interface("end_b").reference_point_m
    A = part_to_global_rotation(p_b - p_a)
    n_cb = body.n_modes
    if not full_basis:
        body = vertical_subspace(body, A)
    prep = prepare_flexible_body(body, damping_ratio=case.structure.damping_ratio)
    if case.structure.free_free_damping:
        prep = with_free_free_damping(prep, body, case.structure.damping_ratio)
    stiffening = beam_stiffening(body, load_part(part_path(case))) if case.structure.part else None
    out = {"structure_only": prep, "stiffening": stiffening,
           "rotation": A, "p_a": p_a, "p_b": p_b, "n_cb_coordinates": n_cb, "body": body}
    if key is not None:
        while len(_PREPARED) >= _PREPARED_MAX:
            _PREPARED.pop(next(iter(_PREPARED)))
        _PREPARED[key] = out
    return out


def build(case: drop_rig.DropRigCase, body=None, full_basis: bool = False):
    """Return (SystemContainer, mbs, parts dict, keep-alive list). ``full_basis``: keep all CB
    modes (the reference path) instead of the vertically excited subspace."""
    st = prepared_structure(case, body, full_basis)
    g, v0 = case.drop.gravity_m_s2, case.drop.touchdown_velocity_m_s
    bp, gp = case.buffer.params(), case.ground.params()
    path = case.simulation.force_path
    p_a, p_b, A, n_cb, body = st["p_a"], st["p_b"], st["rotation"], st["n_cb_coordinates"], st["body"]
    structure_only = st["structure_only"]
    buffer_length_m = case.buffer.air_height_m  # reference length of the distance spring (visual only)
    z_b0 = buffer_length_m
    origin = np.array([0.0, 0.0, z_b0]) - A @ p_b  # end_b at z_b0, footpad at z = 0 on the ground
    # the carriage, clamped on end_a (the frame interface), merged into the rigid-body invariants
    prep = dataclasses.replace(structure_only, invariants=with_frame_payload(
        structure_only.invariants, case.carriage.mass_kg, p_a))

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    keep = []
    h = add_flexible_body(mbs, prep, position_m=origin, rotation_matrix=A, velocity_m_s=[0.0, 0.0, -v0],
                          gravity_m_s2=[0.0, 0.0, -g], rotation_parameters="euler_parameters", name="structure")
    if case.structure.axial_stiffening and st["stiffening"] is None:
        raise UserInputError("key 'structure.axial_stiffening' = true: needs the beam section of "
                             "structure.part (none given)")
    attach_beam_stiffening(mbs, h, st["stiffening"], case.structure.axial_stiffening)
    n_gnd = mbs.AddNode(ei.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    m_gnd = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=n_gnd, coordinate=0))
    # prismatic guide: frame x, y fixed; rotation fixed by holding three Euler parameters (the one of
    # largest magnitude stays free and follows from the unit-norm constraint, which stays regular)
    ep_ref = np.asarray(mbs.GetNodeParameter(h.rigid_node, "referenceCoordinates"))[3:7]
    held = [3 + i for i in range(4) if i != int(np.argmax(np.abs(ep_ref)))]
    for c in [0, 1] + held:
        m_c = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=h.rigid_node, coordinate=c))
        mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[m_gnd, m_c], offset=0.0,
                                              visualization=ei.VCoordinateConstraint(show=False)))

    mu = case.footpad.mass_kg
    n_pad = mbs.AddNode(ei.NodePoint(referenceCoordinates=[0.0, 0.0, 0.0], initialVelocities=[0.0, 0.0, -v0]))
    mbs.AddObject(ei.MassPoint(nodeNumber=n_pad, mass=mu, visualization=ei.VMassPoint(show=False)))
    m_pad_pos = mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=n_pad))
    m_pad_z = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=n_pad, coordinate=2))
    mbs.AddLoad(ei.LoadCoordinate(markerNumber=m_pad_z, load=-mu * g))
    for c in (0, 1):
        m_c = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=n_pad, coordinate=c))
        mbs.AddObject(ei.CoordinateConstraint(markerNumbers=[m_gnd, m_c], visualization=ei.VCoordinateConstraint(show=False)))

    # buffer: deltaL = L - L0 = -s; the connector force is tension-positive -> -F_b
    buffer_uf = coordinate_spring_force_function(
        lambda dl, dl_t, xp: -oleo.buffer_force_n(-dl, -dl_t, bp, xp),
        item_type="ObjectConnectorSpringDamper", path=path, mbs=mbs)
    keep.append(buffer_uf)
    mbs.AddObject(ei.ObjectConnectorSpringDamper(markerNumbers=[h.position_marker("end_b"), m_pad_pos],
                                                 referenceLength=buffer_length_m, stiffness=0.0, damping=0.0,
                                                 springForceUserFunction=buffer_uf,
                                                 visualization=ei.VObjectConnectorSpringDamper(show=False)))
    # ground: displacement d = z_pad = -x2; force on the footpad (marker 1) is -f = +F_g upwards
    m_gnd_z = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=n_gnd, coordinate=2))
    ground_uf = coordinate_spring_force_function(
        lambda d, v, xp: -contact.impact_force_n(-d, -v, gp, xp), path=path, mbs=mbs)
    keep.append(ground_uf)
    mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[m_gnd_z, m_pad_z], springForceUserFunction=ground_uf,
                                            visualization=ei.VCoordinateSpringDamper(show=False)))
    parts = {"handle": h, "rotation": A, "footpad_node": n_pad, "origin": origin, "z_b0": z_b0, "structure_only": structure_only,
             "body": body, "n_cb_coordinates": n_cb}
    return sc, mbs, parts, keep


def _sensor(mbs, node, ov):
    return mbs.AddSensor(ei.SensorNode(nodeNumber=node, storeInternal=True, writeToFile=False, outputVariableType=ov))


def build_model(case: drop_rig.DropRigCase, body=None, full_basis: bool = False) -> runner.BuiltModel:
    sc, mbs, parts, keep = build(case, body, full_basis)
    h = parts["handle"]
    OV = exu.OutputVariableType
    sens = {"frame_pos": _sensor(mbs, h.rigid_node, OV.Position), "frame_vel": _sensor(mbs, h.rigid_node, OV.Velocity),
            "frame_acc": _sensor(mbs, h.rigid_node, OV.Acceleration),
            "q": _sensor(mbs, h.modal_node, OV.Coordinates), "q_t": _sensor(mbs, h.modal_node, OV.Coordinates_t),
            "pad_pos": _sensor(mbs, parts["footpad_node"], OV.Position),
            "pad_vel": _sensor(mbs, parts["footpad_node"], OV.Velocity)}

    def read_channels():
        data = {k: np.asarray(mbs.GetSensorStoredData(s)) for k, s in sens.items()}
        t = data["frame_pos"][:, 0]
        q, q_t = data["q"][:, 1:], data["q_t"][:, 1:]
        # vertical (global z) displacement per modal coordinate of end_b: e_z . A . t_b
        rb = h.prepared.basis
        nodes_b = rb.interface_nodes["end_b"]
        w_b = rb.interface_weights["end_b"]
        t_b = sum(wi * rb.mode_basis[3 * n:3 * n + 3] for wi, n in zip(w_b, nodes_b))  # (3, m)
        A = parts["rotation"]
        cz_b = (A @ t_b)[2]
        z_frame, vz_frame = data["frame_pos"][:, 3], data["frame_vel"][:, 3]
        x1, v1 = -(z_frame - z_frame[0]), -vz_frame
        x3, v3 = x1 - q @ cz_b, v1 - q_t @ cz_b
        x2, v2 = -data["pad_pos"][:, 3], -data["pad_vel"][:, 3]
        runner.check_finite("stroke", t, x3 - x2, case.buffer.air_height_m, DIVERGENCE_HINT)
        chans = drop_rig.channels_from_states(case, t, x1, v1, x3, v3, x2, v2)
        chans["accel"] = data["frame_acc"][:, 3]
        _add_structure_energy(case, chans, parts["structure_only"], h.extra["stiffening"], A, t, x1, v1, q, q_t)
        chans["end_b_displacement"] = x3
        chans["structure_compression"] = x1 - x3
        return t, chans

    meta = {"part": case.structure.part, "n_modes": h.n_modes, "n_cb_coordinates": parts["n_cb_coordinates"],
            "structure_mass_kg": float(parts["structure_only"].invariants.mass_kg),
            "fixed_base_frequencies_hz": [float(f) for f in h.prepared.fixed_frame_frequencies_hz[:6]]}
    return runner.BuiltModel(sc, mbs, read_channels, DIVERGENCE_HINT, configure=tune_newton,
                             meta=meta, keep=keep)


def _add_structure_energy(case, chans, prep, stiffening, A, t, x1, v1, q, q_t):
    """Kinetic, strain and gravity energy of the structure and its modal damping work (vertical frame motion)."""
    inv = prep.invariants
    g = case.drop.gravity_m_s2
    ez_ptpsi = (A @ inv.mPhitTPsi)[2]  # (m,): e_z . A . Phit^T M Psi
    vz = -v1
    kinetic = (0.5 * inv.mass_kg * vz**2 + vz * (q_t @ ez_ptpsi)
               + 0.5 * np.einsum("ki,ij,kj->k", q_t, inv.mass_reduced, q_t))
    strain = 0.5 * np.einsum("ki,ij,kj->k", q, inv.stiffness_reduced, q)
    if case.structure.axial_stiffening:
        strain = strain + stiffening.energy(q)
    com_up = -x1 + (q @ ez_ptpsi) / inv.mass_kg  # COM height change
    gravity = inv.mass_kg * g * com_up
    if prep.damping_reduced is not None:
        power = np.einsum("ki,ij,kj->k", q_t, prep.damping_reduced, q_t)
        work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    else:
        work = 0.0 * t
    chans["energy_kinetic"] = chans["energy_kinetic"] + kinetic
    chans["energy_potential"] = chans["energy_potential"] + strain + gravity
    chans["energy_dissipated"] = chans["energy_dissipated"] + work
    total = chans["energy_kinetic"] + chans["energy_potential"] + chans["energy_dissipated"]
    chans["energy_error"] = total - total[0]
