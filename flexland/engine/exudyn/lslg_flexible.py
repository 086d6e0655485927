"""The seed-004 gear with a flexible lever leg (``--model flexible``).

The tube of ``leg.part`` (hinge end_a at z = 0, wheel axle end_b at z = L = Y1 + Y2) is meshed
by gmsh, assembled (tet10) and reduced by Craig-Bampton (``flexland.fem.cache``,
``leg.n_modes`` fixed-interface modes; cached). Then, in :mod:`lslg_tube`:

* two static residual vectors of the ESA platen load (the platen is not a CB interface) are
  appended to the basis, so that the static response to ESA + hinge + tyre loads is exact;
* the wheel and tyre mass (``lever.gear_mass_kg``) is lumped on the end_b nodes (the CB
  basis does not change; the reduced mass and the FFRF invariants do).

The body is an ``ObjectFFRFreducedOrder`` whose floating frame is the hinge interface end_a
(part origin at the hinge; part z -> global x, part x -> global z). It is hinged to the
airframe by a revolute ``GenericJoint`` on the frame node; the ESA acts on the rigid fit of
the platen nodes (a third virtual-node set of the restricted basis), the tyre on end_b.
Modal damping ``leg.damping_ratio`` on all reduced modes. Second-order terms (issue axial,
``ffrf_stiffening_setup``): ``leg.axial_stiffening`` adds the axial-force term of the tube's
centre line, ``leg.free_free_damping`` puts the damping on the free-free modes
(benchmarks/results/2026-12-25-axial).

Channels: those of the rigid multibody model; ``leg_bending_moment`` is the FE internal
moment at the platen's outboard edge recovered from the modal coordinates
(:func:`lslg_tube.section_moment_rows`), ``leg_bending_stress`` = M R_o / I. Energies include
the tube's exact FFRF kinetic energy (:func:`lslg_tube.kinetic_gram`), strain energy, gravity
and modal damping work.
"""
from __future__ import annotations

import dataclasses

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np

from flexland.engine.exudyn import lslg_tube, runner
from flexland.engine.exudyn.ffrf import add_flexible_body, prepare_flexible_body
from flexland.engine.exudyn.ffrf_invariants import restricted_basis
from flexland.engine.exudyn.ffrf_stiffening_setup import attach_beam_stiffening, beam_stiffening, with_free_free_damping
from flexland.engine.exudyn.lslg_gear import (DIVERGENCE_HINT, ESA_LINE_M, OV, TYRE_LINE_M, _data, _sensor_node,
                                              add_airframe, add_esa_and_tyre, multibody_channels)
from flexland.errors import UserInputError
from flexland.fem.part import load_part
from flexland.fem.reduced_body import Interface
from flexland.systems import lslg_gear as lg

# part axes -> global: part x -> global z (up), part y -> -global y, part z (tube axis) -> global x
PART_TO_GLOBAL = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
_BODY_CACHE: dict = {}


@dataclasses.dataclass(frozen=True)
class LegBody:
    body: object  # ReducedBody with the residual vectors and the wheel mass
    ring_nodes: np.ndarray
    moment_row: np.ndarray  # (m,): bending moment at the platen edge per modal coordinate
    gram: lslg_tube.KineticGram
    mass_kg: float
    first_moment: np.ndarray  # (3,)
    first_moment_modes: np.ndarray  # (3, m)


def leg_body(case: lg.LslgCase, gm: lg.GearModel, base=None) -> LegBody:
    """The reduced tube with platen residual vectors and the wheel mass (memoised per process)."""
    from flexland.fem.cache import build_reduced_body

    if case.lever.mass_model != "tube":
        raise UserInputError(f"key 'lever.mass_model' = {case.lever.mass_model!r}: expected 'tube' for "
                             "--model flexible (the FE tube carries its own mass distribution)")
    path = lg.part_path(case)
    key = (str(path.resolve()), path.stat().st_mtime_ns, case.leg.n_modes, gm.Y1, gm.platen_length_m,
           gm.m_gear, gm.stress_section_m(), id(base))
    if key in _BODY_CACHE:
        return _BODY_CACHE[key]
    body = build_reduced_body(path, n_modes=case.leg.n_modes) if base is None else base
    names = [i.name for i in body.interfaces]
    if names[:2] != ["end_a", "end_b"]:
        raise UserInputError(f"key 'leg.part' = {case.leg.part!r}: interfaces must start with end_a, end_b (got {names})")
    ring = lslg_tube.ring_nodes(body.nodes_m, gm.Y1, 0.5 * gm.platen_length_m)
    body = lslg_tube.with_residual_vectors(body, ring)
    body = lslg_tube.with_point_mass(body, "end_b", gm.m_gear)
    psi = body.mode_basis
    row = lslg_tube.section_moment_rows(body.nodes_m, body.stiffness_matrix, psi, gm.stress_section_m())[1]
    m, first, per_mode = lslg_tube.mass_moments(body.nodes_m, body.mass_matrix, psi)
    out = LegBody(body, ring, row, lslg_tube.kinetic_gram(body.nodes_m, body.mass_matrix, psi), m, first, per_mode)
    _BODY_CACHE.clear()
    _BODY_CACHE[key] = out
    return out


def tune_newton(settings) -> None:
    """Relative tolerance 1e-8 (peaks change < 1e-7 vs 1e-10) and a Jacobian update after three
    slow modified-Newton iterations (as the flexible drop rig)."""
    nt = settings.timeIntegration.newton
    nt.relativeTolerance = max(nt.relativeTolerance, 1e-8)
    nt.maxModifiedNewtonIterations = 3


def build_flexible(case: lg.LslgCase, gm: lg.GearModel, base=None) -> runner.BuiltModel:
    leg = leg_body(case, gm, base)
    body = leg.body
    A = PART_TO_GLOBAL
    prep = prepare_flexible_body(body, damping_ratio=case.leg.damping_ratio)
    esa_itf = Interface("esa", leg.ring_nodes, body.nodes_m[leg.ring_nodes].mean(axis=0))
    rb = restricted_basis(body.nodes_m, body.mode_basis, [body.interface("end_a"), body.interface("end_b"), esa_itf])
    prep = dataclasses.replace(prep, basis=rb)
    if case.leg.free_free_damping:
        prep = with_free_free_damping(prep, body, case.leg.damping_ratio)
    stiffening = beam_stiffening(body, load_part(lg.part_path(case)))

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    keep = []
    af = add_airframe(mbs, gm)
    h = add_flexible_body(mbs, prep, position_m=[0.0, 0.0, 0.0], rotation_matrix=A, velocity_m_s=[0.0, 0.0, -gm.v0],
                          gravity_m_s2=[0.0, 0.0, -gm.g], rotation_parameters="euler_parameters", name="leg")
    attach_beam_stiffening(mbs, h, stiffening, case.leg.axial_stiffening)
    m_frame = mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=h.rigid_node))
    # the joint frame: the part frame at touchdown, carried by the airframe marker (free about
    # part y = global -y, i.e. the lever's pitch)
    m_hinge = mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=af["body"], localHT=exu.HT(rotation=A, translation=[0.0] * 3)))
    mbs.AddObject(ei.GenericJoint(markerNumbers=[m_hinge, m_frame], constrainedAxes=[1, 1, 1, 1, 0, 1],
                                  visualization=ei.VGenericJoint(show=False)))
    p_esa = A @ rb_point(rb, "esa")
    p_wheel = A @ rb_point(rb, "end_b")
    add_esa_and_tyre(mbs, gm, case, af, h.position_marker("esa"), h.position_marker("end_b"), p_wheel[0],
                     p_wheel[2], keep, esa_point=p_esa)

    sens = {"af_pos": _sensor_node(mbs, af["node"], OV.Position), "af_vel": _sensor_node(mbs, af["node"], OV.Velocity),
            "af_acc": _sensor_node(mbs, af["node"], OV.Acceleration),
            "f_pos": _sensor_node(mbs, h.rigid_node, OV.Position), "f_vel": _sensor_node(mbs, h.rigid_node, OV.Velocity),
            "f_rot": _sensor_node(mbs, h.rigid_node, OV.RotationMatrix),
            "f_omega": _sensor_node(mbs, h.rigid_node, OV.AngularVelocityLocal),
            "q": _sensor_node(mbs, h.modal_node, OV.Coordinates), "q_t": _sensor_node(mbs, h.modal_node, OV.Coordinates_t)}
    for name, marker in (("esa", h.position_marker("esa")), ("wheel", h.position_marker("end_b"))):
        for ov in ("Position", "Velocity"):
            sens[f"{name}_{ov}"] = mbs.AddSensor(ei.SensorMarker(markerNumber=marker, storeInternal=True, writeToFile=False,
                                                                 outputVariableType=getattr(OV, ov)))
    inv = prep.invariants
    damping = prep.damping_reduced

    def read_channels():
        D = {k: _data(mbs, s) for k, s in sens.items()}
        t = D["af_pos"][:, 0]
        q, q_t = D["q"][:, 1:], D["q_t"][:, 1:]
        R = D["f_rot"][:, 1:].reshape(-1, 3, 3)
        v_f = D["f_vel"][:, 1:]
        w = np.einsum("kji,kj->ki", R, v_f)  # A^T v
        kin = leg.gram.energy_j(w, D["f_omega"][:, 1:], q, q_t)
        com_local = (leg.first_moment[None, :] + q @ leg.first_moment_modes.T) / leg.mass_kg
        z_com = D["f_pos"][:, 3] + np.einsum("kj,kj->k", R[:, 2, :], com_local)
        pot = leg.mass_kg * gm.g * (z_com - z_com[0]) + 0.5 * np.einsum("ki,ij,kj->k", q, inv.stiffness_reduced, q)
        if case.leg.axial_stiffening:
            pot = pot + stiffening.energy(q)
        if damping is not None:
            diss = lg._cumtrapz(t, np.einsum("ki,ij,kj->k", q_t, damping, q_t))
        else:
            diss = 0.0 * t
        axis = R[:, :, 2]  # tube axis in global
        phi = np.arctan2(axis[:, 2], axis[:, 0])
        moment = q @ leg.moment_row
        pv = lambda n: (D[f"{n}_Position"][:, 1:], D[f"{n}_Velocity"][:, 1:])  # noqa: E731
        up = (D["af_pos"][:, 1:] + np.array([p_esa[0], 0.0, p_esa[2] + ESA_LINE_M]), D["af_vel"][:, 1:])
        chans = multibody_channels(gm, t, D["af_pos"][:, 3], D["af_vel"][:, 3], D["af_acc"][:, 3], up, pv("esa"),
                                   pv("wheel"), np.array([p_wheel[0], 0.0, p_wheel[2] - TYRE_LINE_M]), phi, kin, pot,
                                   diss, moment)
        runner.check_finite("stroke", t, chans["stroke"], ESA_LINE_M, DIVERGENCE_HINT)
        return t, chans

    meta = {"part": case.leg.part, "n_modes": h.n_modes, "leg_mass_kg": float(leg.mass_kg - gm.m_gear),
            "fixed_interface_frequencies_hz": [float(f) for f in body.fixed_interface_frequencies_hz[:6]],
            "n_fe_nodes": int(body.nodes_m.shape[0])}
    return runner.BuiltModel(sc, mbs, read_channels, DIVERGENCE_HINT, configure=tune_newton, meta=meta, keep=keep)


def rb_point(rb, name: str) -> np.ndarray:
    """Reference point (part frame) of a virtual-node set of the restricted basis."""
    return rb.reference_positions_m[rb.interface_nodes[name]].mean(axis=0)
