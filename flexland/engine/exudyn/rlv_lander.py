"""Seed-000 rocket lander in exudyn: rigid 5.2 t vehicle on four inverted legs, with rigid
legs (``model="rigid"``) or CB/FFRF main struts and auxiliary beams (``model="flexible"``,
:mod:`lander_flexible`; same joints, forces and channels, plus ``strut_gauge_force_i``, the
mid-strut axial force, and FFRF strain/kinetic energy in the energy balance).

Per leg (paper Sec. 1.3): main strut (outer cylinder) on a revolute joint to the rocket; the
piston rod on a cylindrical joint to the strut, carrying the buffer force (eqs 1-5) along the
joint axis (SpringDamper between strut lower end and rod end, compiled symbolic law); a
revolute joint rod-footpad; the auxiliary beam spherical to the rocket and fixed to the
footpad; footpad-ground contact eq 6 with friction eq 7 (CartesianSpringDamper).

Redundancy: every leg closes one loop rocket-strut-rod-footpad/aux-rocket with joint
freedoms revolute 1 + cylindrical 2 + revolute 1 + spherical 3 = 7 against 6 loop
equations: mobility 1 (the stroke) with all 17 constraint equations independent, so unlike
ADAMS (which drops redundant equations silently) no joint needs relaxing; the constraint
Jacobian rank is checked in tests/lander (10 DOF = 6 vehicle + 4 strokes, 0 redundant).
The joints take rigid markers from :mod:`lander_parts`, so the main strut and the auxiliary
beam can be swapped for flexible bodies with the same interface names (``model="flexible"``).
"""
from __future__ import annotations

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np

from flexland.engine.exudyn import runner, sea_deck
from flexland.engine.exudyn.sea_events import SeaEvents
from flexland.engine.exudyn.lander_channels import channels_from_sensors
from flexland.engine.exudyn.lander_forces import add_buffer, add_ground_contact
from flexland.engine.exudyn.lander_flexible import FlexibleLegFactory
from flexland.engine.exudyn.lander_footpad import (add_sole_spring, compliant_sole,
                                                   meshed_footpad_factory)
from flexland.engine.exudyn.lander_legs import leg_layout, rigid_leg_parts
from flexland.engine.exudyn.lander_parts import add_rigid_part, frame_from_axis
from flexland.errors import UserInputError
from flexland.results import Result
from flexland.systems import rlv_lander as sysdef
from flexland.systems.rlv_footpad import sole_compliance

DIVERGENCE_HINT = ("likely cause: a stiffness too high for simulation.step_s (ground "
                   "contact, end stops), a stroke beyond the gas column, or a leg folding "
                   "through its singular position")

_CYLINDRICAL = [1, 1, 0, 1, 1, 0]  # joint z = strut axis: free slide and spin


def _leg_parts(model: str, case):
    """Leg-part factory ``(mbs, case, layout, velocity, gravity, i) -> {name: Part}``."""
    if model == "rigid":
        meshed_footpad_factory(case, model)  # refuses a meshed pad on rigid legs
        return rigid_leg_parts
    if model == "flexible":
        return FlexibleLegFactory(case, footpad=meshed_footpad_factory(case, model))
    raise UserInputError(f"--model {model!r}: expected 'rigid' or 'flexible'")


def build(case: sysdef.LanderCase, model: str = "rigid"):
    """Return (SystemContainer, mbs, handles) with parts, legs' connectors and layouts."""
    make_leg = _leg_parts(model, case)
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    td = case.touchdown
    gravity = np.array([0.0, 0.0, -td.gravity_m_s2])
    velocity = np.array([td.horizontal_velocity_m_s, 0.0, -td.vertical_velocity_m_s])
    deck = None
    if case.sea.enabled:  # seed 000 §4: moving deck + crosswind (flexland.engine.exudyn.sea_deck)
        deck = sea_deck.DeckMotion(case.sea, case.simulation.end_time_s)
        rot, trans = sysdef.vehicle_pose(case, deck.touchdown["pitch_rad"])
    else:
        rot, trans = sysdef.vehicle_pose(case)
    bp, gp, fp = case.buffer.params(), case.ground.params(), case.friction.params()
    path = case.simulation.force_path
    keep: list = []
    ground = mbs.AddObject(eii.ObjectGround(referencePosition=[0.0, 0.0, 0.0]))
    layouts = [leg_layout(case, i, rot, trans) for i in range(sysdef.N_LEGS)]
    floors = td.leg_offsets_m()  # differential leg height: floor step under each leg
    leg_parts = [make_leg(mbs, case, lay, velocity, gravity, i) for i, lay in enumerate(layouts)]
    if hasattr(make_leg, "finish"):  # flexible legs: objects shared by all legs (stiffening block)
        make_leg.finish(mbs)
    for i, (lay, parts) in enumerate(zip(layouts, leg_parts)):  # compliant pads: sole plates
        sole = compliant_sole(mbs, case, lay, velocity, gravity, i)
        if sole is not None:
            parts["sole"] = sole
    # the body takes the rest of the Table-1 total, whatever the (rigid or FE) leg masses are
    body_mass = case.vehicle.total_mass_kg - sum(p.mass_kg for lp in leg_parts for p in lp.values())
    if body_mass <= 0:
        raise UserInputError(f"key 'vehicle.total_mass_kg' = {case.vehicle.total_mass_kg!r}: "
                             "expected > the mass of the four legs")
    v = case.vehicle
    rocket_if = {}
    for i, lay in enumerate(layouts):
        rocket_if[f"A{i + 1}"], rocket_if[f"B{i + 1}"] = lay["A"], lay["B"]
    rocket = add_rigid_part(
        mbs, "rocket", mass_kg=body_mass,
        inertia_kg_m2=np.diag([v.inertia_xx_kg_m2, v.inertia_yy_kg_m2, v.inertia_zz_kg_m2]),
        com_m=rot @ np.array([0.0, 0.0, v.cg_height_m]) + trans, rotation=rot,
        velocity_m_s=velocity, gravity_m_s2=gravity, interfaces=rocket_if)
    legs = []
    for i, (lay, parts) in enumerate(zip(layouts, leg_parts)):
        mk = {k: p.markers for k, p in parts.items()}
        mbs.CreateRevoluteJoint(itemNumbers=[rocket.markers[f"A{i + 1}"], mk["strut"]["hinge"]],
                                position=[], axis=list(lay["e_t"]), show=False)
        mbs.CreateGenericJoint(itemNumbers=[mk["strut"]["buffer"], mk["piston"]["head"]],
                               position=[], rotationMatrixAxes=frame_from_axis(lay["u"], lay["e_r"]),
                               constrainedAxes=_CYLINDRICAL, show=False)
        mbs.CreateRevoluteJoint(itemNumbers=[mk["piston"]["pad"], mk["footpad"]["joint"]],
                                position=[], axis=list(lay["e_t"]), show=False)
        mbs.CreateGenericJoint(itemNumbers=[mk["footpad"]["aux"], mk["aux_beam"]["pad"]],
                               position=[], constrainedAxes=[1] * 6, show=False)
        # ObjectJointSpherical directly (what CreateSphericalJoint adds for two markers): a
        # position marker at B (FlexibleLegFactory.aux_frame_at_pad) is refused by the helper
        mbs.AddObject(eii.ObjectJointSpherical(
            markerNumbers=[rocket.markers[f"B{i + 1}"], mk["aux_beam"]["rocket"]],
            constrainedAxes=[1, 1, 1], visualization=eii.VObjectJointSpherical(show=False)))
        # the spring-damper reads positions only: a flexible strut offers a position marker
        buf = add_buffer(mbs, mk["strut"].get("buffer_position", mk["strut"]["buffer"]), mk["piston"]["pad"],
                         lay["extended_length_m"], bp, path, keep)
        contact_marker, pad_spring = mk["footpad"]["sole"], None
        sole_point = parts["footpad"].extra.get("sole_point_m", lay["sole"])  # meshed: patch centroid
        if "sole" in mk:  # sole plate on the pad's spring-damper (lander_footpad)
            pad_spring = add_sole_spring(mbs, case, lay, mk["footpad"]["sole"], mk["sole"]["sole"])
            contact_marker = mk["sole"]["sole"]
        if deck is None:
            con = add_ground_contact(mbs, ground, sole_point, contact_marker, gp, fp, path,
                                     keep, floor_z_m=-float(floors[i]))
        else:
            con = sea_deck.add_deck_contact(mbs, ground, lay["sole"], contact_marker, deck,
                                            gp, fp, path, keep)
        legs.append({"parts": parts, "buffer": buf, "contact": con, "layout": lay,
                     "pad_spring": pad_spring})
    handles = {"rocket": rocket, "legs": legs, "keep": keep, "ground": ground}
    if deck is not None:
        handles["deck"] = deck
        handles["wind"] = sea_deck.add_wind(mbs, rocket.body, case)
        handles["events"] = SeaEvents(deck, case.sea, rocket.node,
                                      [leg["contact"] for leg in legs],
                                      [leg["layout"]["sole"] for leg in legs],
                                      [leg["buffer"] for leg in legs], case.simulation.step_s, case.simulation.end_time_s)
        mbs.SetPreStepUserFunction(handles["events"])
    return sc, mbs, handles


def _sensor(mbs, store, key, **kw):
    kind = kw.pop("kind")
    item = (eii.SensorNode if kind == "node" else eii.SensorObject)(storeInternal=True, **kw)
    store[key] = mbs.AddSensor(item)


def add_sensors(mbs, handles) -> dict:
    ov = exu.OutputVariableType
    sens: dict = {}
    parts = [handles["rocket"]] + [p for leg in handles["legs"] for p in leg["parts"].values()]
    for j, part in enumerate(parts):
        if part.node is None:
            continue
        for name, var in (("pos", ov.Position), ("vel", ov.Velocity),
                          ("omega", ov.AngularVelocityLocal)):
            _sensor(mbs, sens, (j, name), kind="node", nodeNumber=part.node, outputVariableType=var)
        if "handle" in part.extra:  # FFRF part: frame orientation and modal coordinates
            modal = part.extra["handle"].modal_node
            _sensor(mbs, sens, (j, "rot"), kind="node", nodeNumber=part.node,
                    outputVariableType=ov.RotationMatrix)
            _sensor(mbs, sens, (j, "q"), kind="node", nodeNumber=modal, outputVariableType=ov.Coordinates)
            _sensor(mbs, sens, (j, "q_t"), kind="node", nodeNumber=modal,
                    outputVariableType=ov.Coordinates_t)
    rn = handles["rocket"].node
    _sensor(mbs, sens, "rocket_acc", kind="node", nodeNumber=rn, outputVariableType=ov.Acceleration)
    _sensor(mbs, sens, "rocket_rot", kind="node", nodeNumber=rn, outputVariableType=ov.RotationMatrix)
    for i, leg in enumerate(handles["legs"]):
        for name, var in (("dist", ov.Distance), ("bdisp", ov.Displacement), ("bvel", ov.Velocity)):
            _sensor(mbs, sens, (f"leg{i}", name), kind="object", objectNumber=leg["buffer"],
                    outputVariableType=var)
        for name, var in (("cdisp", ov.Displacement), ("cvel", ov.Velocity)):
            _sensor(mbs, sens, (f"leg{i}", name), kind="object", objectNumber=leg["contact"],
                    outputVariableType=var)
        if leg.get("pad_spring") is not None:
            for name, var in (("tdisp", ov.Displacement), ("tvel", ov.Velocity)):
                _sensor(mbs, sens, (f"leg{i}", name), kind="object", objectNumber=leg["pad_spring"]["object"],
                        outputVariableType=var)
    sens["_parts"] = parts
    return sens


def configure_flexible_solver(settings, max_iterations: int = 25) -> None:
    """Newton settings of ``--model flexible`` (see lander_flexible: first-step failure).

    With a flexible auxiliary beam and a stiff friction regularisation (v_s <= 10 mm/s) the
    first step's Newton iteration falls into a 2-cycle (residual alternating between two
    values, contraction ~1) for any fixed step down to 1e-5 s, with modified or full Newton,
    spectral radius 0-0.9, and even with a system-wide numerical Jacobian, so neither the
    analytic Jacobian nor the impact size is the cause; the initial state is consistent (joint
    violations < 1e-9, initial residual equal to the rigid model's) and the rigid model
    converges down to v_s = 1e-5 m/s. Friction off, v0 = 0 or v_s >= 50 mm/s converge: the
    nonsmooth stick band of the friction law, reached through the compliant pad, is narrower
    than the Newton correction of the first step. The friction law is kept: the step adapts
    (exudyn halves it after a failed Newton solve and recovers it afterwards; ~ 7 % more
    steps over 0.5 s, all near touchdown), and tolerances suit N-scale residuals (rel. 1e-7).
    Halving simulation.step_s changes the flexible peaks by < 0.1 %.

    ``max_iterations`` is the case key ``leg.flexible_newton_max_iterations`` (the lander cases
    set 12 since issue 16 / perf4: a step failing at a stick-slip event gives up after 4
    full-Newton iterations, each with a numerical FFRF Jacobian, instead of 17; all-legs 0.5 s
    776 -> 446 Jacobians, -10 to -15 % CPU (sea case -25 %), headline peaks within 1.5e-5 and
    the sampled ground-force spike within 4.6e-4; with 8 a failing step never refreshes its Jacobian
    (exudyn's maxModifiedNewtonIterations is 8) and the run is 3x slower). Measured and not
    taken: relative tolerance 1e-6 (-10 %), modified-Newton contractivity 0.2 / 0.3 or
    maxModifiedNewtonIterations 4 (-10 to -20 %): these move where the step halves near
    touchdown, and the sampled touchdown spike of the ground force by 5-8 %
    (benchmarks/results/2026-12-15-perf4/README.md)."""
    ti = settings.timeIntegration
    ti.adaptiveStep = True
    ti.minimumStepSize = 1e-8
    ti.newton.relativeTolerance = 1e-7
    ti.newton.absoluteTolerance = 1e-5
    ti.newton.maxIterations = int(max_iterations)  # leg.flexible_newton_max_iterations


def build_model(case: sysdef.LanderCase, model: str = "rigid") -> runner.BuiltModel:
    sc, mbs, handles = build(case, model)
    sens = add_sensors(mbs, handles)

    def configure(settings):
        settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        if model == "flexible" or sole_compliance(case) is not None:
            # a compliant sole plate reaches the stiff stick band through a spring, as the
            # flexible parts do: the same adaptive-step Newton settings
            configure_flexible_solver(settings, case.leg.flexible_newton_max_iterations)
        elif case.sea.enabled:
            # sea: hard deck impacts (deck rising ~2 sigma, deck pitch beyond the rocket's tilt)
            # made 2 of 80 rigid MC samples fail Newton at h = 1e-4 s; both converge at 5e-5 s.
            # The step halves only where Newton fails (so samples that converge are unchanged)
            settings.timeIntegration.adaptiveStep = True
            settings.timeIntegration.minimumStepSize = 1e-7

    def read_channels():
        out = channels_from_sensors(mbs, case, handles, sens)
        if "events" in handles:  # the outcome is known after the solve
            ev = handles["events"]
            meta["sea"].update(outcome=ev.outcome, event_time_s=ev.event_time_s,
                               coarse_step_time_s=ev.coarse_time_s)
        return out

    meta = {"body_mass_kg": handles["rocket"].mass_kg,
            "free_fall_stroke_m": handles["legs"][0]["layout"]["s0_m"]}
    if "deck" in handles:
        d = handles["deck"]
        meta["sea"] = {"deck_heave_rate_0_m_s": d.touchdown["heave_rate_m_s"],
                       "deck_pitch_0_rad": d.touchdown["pitch_rad"],
                       "deck_pitch_rate_0_rad_s": d.touchdown["pitch_rate_rad_s"],
                       "deck_heave_0_abs_m": d.touchdown["heave_abs_m"],
                       "history_heave_rms_m": d.history_rms["heave_m"],
                       "history_pitch_rms_rad": d.history_rms["pitch_rad"],
                       "wind_force_n": [float(v) for v in handles["wind"]["force_n"]],
                       "wind_torque_n_m": [float(v) for v in handles["wind"]["torque_n_m"]]}
    if model == "flexible":
        meta["n_modes"] = case.leg.n_modes
        meta["strut_n_modes"] = case.leg.strut_n_modes or case.leg.n_modes
        meta["part_masses_kg"] = {k: p.mass_kg for k, p in handles["legs"][0]["parts"].items()}
        parts = handles["legs"][0]["parts"]
        meta["modal_damping"] = {k: {key: v for key, v in parts[k].extra["damping"].items()
                                     if key != "frame_fixed_ratios"}
                                 for k in ("strut", "aux_beam", "footpad") if "damping" in parts[k].extra}
        meta["report_notes"] = [damping_note(case, meta["modal_damping"])]
    built = runner.BuiltModel(sc, mbs, read_channels, DIVERGENCE_HINT, configure=configure,
                              meta=meta, keep=handles.pop("keep"))
    built.handles, built.sensors = handles, sens  # post-processing (pvd) after the run
    return built


def damping_note(case, damping: dict) -> str:
    """One line for the report: which modal damping the flexible parts carry."""
    scheme = case.leg.damping_scheme
    what = {"constant": f"{case.leg.damping_ratio:g} on every mode",
            "per_mode": "per-mode list leg.damping_ratios",
            "adams_default": "Adams default, 1 % < 100 Hz, 10 % to 1 kHz, 100 % above"}[scheme]
    parts = "; ".join(
        f"{name}: " + ", ".join(f"{f:.0f} Hz {z * 100:.3g} %" for f, z in
                                zip(d["free_free_frequencies_hz"], d["ratios"]))
        for name, d in damping.items())
    return (f"modal damping (flexible): leg.damping_scheme = '{scheme}' ({what}), by free-free "
            f"frequency: {parts}")


def simulate(case: sysdef.LanderCase, model: str = "rigid", progress: bool = False,
             options: dict | None = None) -> Result:
    """``options``: ``pvd_dir`` (flexible model: write the deformed parts' .pvd series there,
    :mod:`lander_pvd`) and ``pvd_frames`` (number of frames, default 40)."""
    options = dict(options or {})
    pvd_dir = options.pop("pvd_dir", None)
    frames = options.pop("pvd_frames", 40)
    if pvd_dir and model != "flexible":
        raise UserInputError(f"option pvd_dir = {str(pvd_dir)!r}: expected --model flexible "
                             "(rigid parts do not deform)")
    if not isinstance(frames, int) or isinstance(frames, bool) or frames < 1:
        raise UserInputError(f"option pvd_frames = {frames!r}: expected an integer >= 1")
    built = build_model(case, model)
    result = runner.run(built, case, model, progress)
    if pvd_dir:
        from flexland.engine.exudyn.lander_pvd import write_pvd

        path = write_pvd(case, built.mbs, built.handles, built.sensors, pvd_dir, frames)
        result.meta["pvd"] = str(path)
    return result
