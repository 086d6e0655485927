"""Small exudyn models around one flexible (or equivalent rigid) body, shared by the engine tests
and ``benchmarks/bench_ffrf.py``: a cantilever (interface ``end_a`` clamped) and a drop-like
setup (carriage mass fixed on ``end_a``, nonlinear ground contact at ``end_b``)."""
from __future__ import annotations

import time
from dataclasses import dataclass

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
from exudyn.rigidBodyUtilities import GetRigidBodyNode, RigidBodyInertia

from flexland.engine.exudyn.ffrf import (
    FlexibleBodyHandle,
    PreparedFlexibleBody,
    _NODE_TYPES,
    add_flexible_body,
    add_node_position_marker,
    add_state_sensors,
    prepare_flexible_body,
    configure_implicit_solver,
    state_history,
)
from flexland.fem.reduced_body import ReducedBody

# part x axis -> global -z: end_a on top, end_b at the bottom
PART_TO_VERTICAL = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
PART_TO_VERTICAL.setflags(write=False)


@dataclass
class Model:
    system: object  # exu.SystemContainer (keep alive)
    mbs: object
    handle: FlexibleBodyHandle | None
    info: dict


def _ground_marker(mbs, point):
    ground = mbs.AddObject(eii.ObjectGround())
    return mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=list(map(float, point))))


def build_cantilever(body: ReducedBody | PreparedFlexibleBody, reference_point_a_m, *, force_n=(0, 0, 0),
                     basis="restricted", damping_ratio=0.0, gravity_m_s2=(0, 0, 0), output_node_indices=(),
                     force_user_function=None) -> Model:
    """Flexible body with interface end_a clamped to ground by a GenericJoint, a force on end_b.
    ``info["node_markers"]``: FE node -> MarkerSuperElementPosition for ``output_node_indices``."""
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    h = add_flexible_body(mbs, body, basis=basis, damping_ratio=damping_ratio, gravity_m_s2=gravity_m_s2,
                          output_node_indices=output_node_indices)
    mg = _ground_marker(mbs, reference_point_a_m)
    mbs.AddObject(eii.GenericJoint(markerNumbers=[mg, h.marker("end_a")], constrainedAxes=[1] * 6,
                                   visualization=eii.VGenericJoint(show=False)))
    load_kw = {"loadVectorUserFunction": force_user_function} if force_user_function else {}
    load = mbs.AddLoad(eii.LoadForceVector(markerNumber=h.marker("end_b"), loadVector=list(map(float, force_n)), **load_kw))
    node_markers = {int(n): add_node_position_marker(mbs, h, int(n)) for n in output_node_indices}
    mbs.Assemble()
    return Model(sc, mbs, h, {"load": load, "node_markers": node_markers})


def solve_static(model: Model) -> None:
    s = exu.SimulationSettings()
    s.staticSolver.verboseMode = 0
    s.show.statistics = False
    s.show.computationTime = False
    s.solution.file.write = False
    s.solution.sensors.active = False
    model.mbs.SolveStatic(s)


def marker_position(model: Model, marker: int) -> np.ndarray:
    return np.asarray(model.mbs.GetMarkerOutput(marker, exu.OutputVariableType.Position))


@dataclass(frozen=True)
class DropSetup:
    carriage_mass_kg: float = 100.0
    touchdown_velocity_m_s: float = 2.0
    contact_stiffness_n_m1_5: float = 1e9
    contact_damping_n_s_m: float = 2e4
    gravity_m_s2: float = 9.81
    damping_ratio: float = 0.02


def _contact_force_uf(k, c):
    def uf(mbs, t, item, u, v, stiffness, damping, offset):
        pen = -u[2]  # marker1 (footpoint) below the ground marker -> penetration
        if pen <= 0.0:
            return [0.0, 0.0, 0.0]
        f = k * pen ** 1.5 - c * v[2] * min(1.0, pen / 1e-4)
        return [0.0, 0.0, -max(f, 0.0)]  # connector force; exudyn applies its negative to marker1 (upwards)
    return uf


def build_drop(body: ReducedBody | PreparedFlexibleBody, setup: DropSetup = DropSetup(), *, rigid: bool = False,
               basis: str = "restricted", rotation_parameters: str = "euler_parameters",
               carriage: str = "joint") -> Model:
    """Vertical part (end_a up) with a rigid carriage fixed on end_a, falling at the touchdown velocity
    onto a Hertz-like ground contact acting on end_b (touching at t = 0). ``rigid=True`` replaces the
    FFRF body by one rigid body with the same mass, centre of mass and inertia. ``carriage``: "joint"
    (a second rigid body and a fixed GenericJoint) or "merged" (carriage mass merged exactly into the
    body's rigid-body terms; end_a is the frame interface)."""
    if carriage not in ("joint", "merged"):
        raise ValueError("carriage must be 'joint' or 'merged'")
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    g = [0.0, 0.0, -setup.gravity_m_s2]
    v0 = [0.0, 0.0, -setup.touchdown_velocity_m_s]
    A = PART_TO_VERTICAL
    if isinstance(body, PreparedFlexibleBody):
        raise TypeError("build_drop needs the ReducedBody (interface reference points)")
    p_a_local = body.interface("end_a").reference_point_m
    p_b_local = body.interface("end_b").reference_point_m
    origin = -A @ p_b_local  # end_b at global z = 0
    handle = None
    mc = setup.carriage_mass_kg
    j_c = np.diag([mc * 0.1] * 3)
    merged = carriage == "merged"
    if rigid:
        inertia = RigidBodyInertia(mass=body.mass_kg, inertiaTensor=body.inertia_kg_m2,
                                   com=list(body.center_of_mass_m), inertiaTensorAtCOM=True)
        if merged:
            inertia = inertia + RigidBodyInertia(mass=mc, inertiaTensor=j_c, com=list(p_a_local), inertiaTensorAtCOM=True)
        node = mbs.AddNode(GetRigidBodyNode(nodeType=_NODE_TYPES[rotation_parameters], position=list(origin),
                                            velocity=v0, rotationMatrix=A))
        obj = mbs.AddObject(eii.ObjectRigidBody(nodeNumber=node, mass=inertia.mass,
                                                inertia=inertia.GetInertia6D(),
                                                centerOfMass=list(inertia.com),
                                                visualization=eii.VObjectRigidBody(show=False)))
        mbs.AddLoad(eii.LoadMassProportional(markerNumber=mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=obj)), loadVector=g))
        m_a = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=obj, localPosition=list(p_a_local)))
        m_b = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=obj, localPosition=list(p_b_local)))
    else:
        prep = prepare_flexible_body(body, damping_ratio=setup.damping_ratio, basis=basis,
                                     frame_payload_mass_kg=mc if merged else 0.0,
                                     frame_payload_inertia_kg_m2=j_c if merged else None)
        handle = add_flexible_body(mbs, prep, position_m=origin, rotation_matrix=A, velocity_m_s=v0,
                                   gravity_m_s2=g, rotation_parameters=rotation_parameters)
        node = handle.rigid_node
        m_a, m_b = handle.marker("end_a"), handle.marker("end_b")
    if merged:
        if np.linalg.norm(p_a_local) > 1e-12:
            raise ValueError("carriage='merged' reports the frame-origin acceleration: end_a must be at the part origin")
        s_acc = mbs.AddSensor(eii.SensorNode(nodeNumber=node, storeInternal=True, writeToFile=False,
                                             outputVariableType=exu.OutputVariableType.Acceleration))
    else:
        # carriage: a rigid body whose reference point coincides with end_a, fixed to it
        p_a = origin + A @ p_a_local
        n_c = mbs.AddNode(GetRigidBodyNode(nodeType=exu.NodeType.RotationEulerParameters, position=list(p_a),
                                           velocity=v0, rotationMatrix=A))
        o_c = mbs.AddObject(eii.ObjectRigidBody(nodeNumber=n_c, mass=mc, inertia=[mc * 0.1] * 3 + [0, 0, 0],
                                                visualization=eii.VObjectRigidBody(show=False)))
        mbs.AddLoad(eii.LoadMassProportional(markerNumber=mbs.AddMarker(eii.MarkerBodyMass(bodyNumber=o_c)),
                                             loadVector=g))
        m_c = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=o_c, localPosition=[0, 0, 0]))
        mbs.AddObject(eii.GenericJoint(markerNumbers=[m_c, m_a], constrainedAxes=[1] * 6,
                                       visualization=eii.VGenericJoint(show=False)))
        s_acc = mbs.AddSensor(eii.SensorBody(bodyNumber=o_c, storeInternal=True, writeToFile=False,
                                             outputVariableType=exu.OutputVariableType.Acceleration))
    m_ground = _ground_marker(mbs, [0.0, 0.0, 0.0])
    contact = mbs.AddObject(eii.CartesianSpringDamper(
        markerNumbers=[m_ground, m_b], stiffness=[0, 0, 0], damping=[0, 0, 0],
        springForceUserFunction=_contact_force_uf(setup.contact_stiffness_n_m1_5, setup.contact_damping_n_s_m),
        visualization=eii.VCartesianSpringDamper(show=False)))
    s_force = mbs.AddSensor(eii.SensorObject(objectNumber=contact, storeInternal=True, writeToFile=False,
                                             outputVariableType=exu.OutputVariableType.Force))
    mbs.Assemble()
    return Model(sc, mbs, handle, {"sensor_accel": s_acc, "sensor_ground_force": s_force})


def run_dynamic(model: Model, end_time_s: float, step_size_s: float, **solver_kw) -> dict:
    """Run generalized-alpha with ``configure_implicit_solver`` settings; timings and Newton statistics."""
    s = exu.SimulationSettings()
    configure_implicit_solver(s, end_time_s=end_time_s, step_size_s=step_size_s, **solver_kw)
    return solve_with_statistics(model.mbs, s)


def _zero_crossing_frequency_hz(t: np.ndarray, y: np.ndarray) -> float:
    y = y - y.mean()
    i = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return float((len(tc) - 1) / (tc[-1] - tc[0]))


def cantilever_free_vibration(body: ReducedBody, *, tip_force_n=(0.0, 0.0, -50.0), periods: int = 6,
                              steps_per_period: int = 400, basis: str = "restricted") -> dict:
    """Release the cantilever from its static deflection under a tip force; measure the frequency of
    the first frame-fixed mode from zero crossings of its modal amplitude (phi_1^T M_r q) and of the
    tip displacement. Returns {"f_sim_hz", "f_tip_hz", "f_cb_hz"}."""
    import scipy.linalg as sla

    p_a = body.interface("end_a").reference_point_m
    static = build_cantilever(body, p_a, force_n=tip_force_n, basis=basis)
    solve_static(static)
    q0 = np.asarray(static.mbs.GetNodeOutput(static.handle.modal_node, exu.OutputVariableType.Coordinates))
    prep = static.handle.prepared
    f_cb = float(prep.fixed_frame_frequencies_hz[0])
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    h = add_flexible_body(mbs, prep, initial_modal_coordinates=q0)
    mg = _ground_marker(mbs, p_a)
    mbs.AddObject(eii.GenericJoint(markerNumbers=[mg, h.marker("end_a")], constrainedAxes=[1] * 6,
                                   visualization=eii.VGenericJoint(show=False)))
    s_tip = mbs.AddSensor(eii.SensorMarker(markerNumber=h.marker("end_b"), storeInternal=True, writeToFile=False,
                                           outputVariableType=exu.OutputVariableType.Position))
    s_q = mbs.AddSensor(eii.SensorNode(nodeNumber=h.modal_node, storeInternal=True, writeToFile=False,
                                       outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    s = exu.SimulationSettings()
    configure_implicit_solver(s, end_time_s=periods / f_cb, step_size_s=1.0 / (steps_per_period * f_cb),
                              spectral_radius=1.0)
    if not mbs.SolveDynamic(s):
        raise RuntimeError("cantilever free vibration did not finish")
    inv = prep.invariants
    _, phi = sla.eigh(inv.stiffness_reduced, inv.mass_reduced)
    # the excited member of the (possibly degenerate) lowest pair: project on the span of modes with f ~ f1
    lam_hz = prep.fixed_frame_frequencies_hz
    span = phi[:, np.abs(lam_hz / lam_hz[0] - 1.0) < 1e-6]
    q = np.asarray(mbs.GetSensorStoredData(s_q))
    eta = q[:, 1:] @ inv.mass_reduced @ span  # modal amplitudes
    eta_main = eta @ (eta[0] / np.linalg.norm(eta[0]))
    tip = np.asarray(mbs.GetSensorStoredData(s_tip))
    main = int(np.argmax(np.abs(tip_force_n)))
    return {"f_sim_hz": _zero_crossing_frequency_hz(q[:, 0], eta_main),
            "f_tip_hz": _zero_crossing_frequency_hz(tip[:, 0], tip[:, 1 + main]), "f_cb_hz": f_cb}


def build_free_body(body: ReducedBody, *, position_m=(0, 0, 0), rotation_matrix=None, velocity_m_s=(0, 0, 0),
                    gravity_m_s2=(0, 0, 0), damping_ratio=0.0, basis="restricted", force_interface: str | None = None,
                    force_user_function=None) -> Model:
    """A free-floating flexible body with state sensors; optionally a force ``force_user_function(t) -> (3,)``
    (global, N) on an interface marker."""
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    h = add_flexible_body(mbs, body, position_m=position_m, rotation_matrix=rotation_matrix, velocity_m_s=velocity_m_s,
                          gravity_m_s2=gravity_m_s2, damping_ratio=damping_ratio, basis=basis)
    if force_interface is not None:
        def uf(mbs, t, load_vector):
            return [float(x) for x in force_user_function(t)]
        mbs.AddLoad(eii.LoadForceVector(markerNumber=h.marker(force_interface), loadVector=[0.0, 0.0, 0.0],
                                        loadVectorUserFunction=uf))
    sensors = add_state_sensors(mbs, h)
    mbs.Assemble()
    return Model(sc, mbs, h, {"sensors": sensors})


def solve_dynamic_history(model: Model, end_time_s: float, step_size_s: float, **solver_kw) -> dict:
    """Solve and return ``state_history`` of the model's state sensors."""
    s = exu.SimulationSettings()
    configure_implicit_solver(s, end_time_s=end_time_s, step_size_s=step_size_s, **solver_kw)
    if not model.mbs.SolveDynamic(s):
        raise RuntimeError("dynamic solve did not finish")
    return state_history(model.mbs, model.handle, model.info["sensors"])


def exudyn_reference_invariants(body: ReducedBody) -> dict:
    """exudyn's own ObjectFFRFreducedOrderInterface terms for ``body`` (slow, dense; small meshes only)."""
    from exudyn.FEM import FEMinterface, ObjectFFRFreducedOrderInterface
    from exudyn.rigidBodyUtilities import ComputeSkewMatrix

    fem = FEMinterface()
    fem.nodes = {"Position": body.nodes_m}
    fem.massMatrix, fem.stiffnessMatrix = body.mass_matrix, body.stiffness_matrix
    fem.modeBasis = {"matrix": body.mode_basis, "type": "HCBmodes"}
    cms = ObjectFFRFreducedOrderInterface(fem)
    names = ("massMatrixReduced", "stiffnessMatrixReduced", "inertiaLocal", "chiU", "totalMass", "mPsiTildePsi",
             "mPsiTildePsiTilde", "mPhitTPsi", "mPhitTPsiTilde", "mXRefTildePsi", "mXRefTildePsiTilde")
    out = {n: np.asarray(getattr(cms, n)) for n in names}
    out["skew_function"] = ComputeSkewMatrix
    return out


def solve_with_statistics(mbs, settings) -> dict:
    """Run an assembled system with the implicit solver; wall and CPU time, Newton statistics."""
    solver = exu.MainSolverImplicitSecondOrder()
    t0, c0 = time.perf_counter(), time.process_time()
    ok = solver.SolveSystem(mbs, settings)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    steps = max(1, solver.it.currentStepIndex)
    end = settings.timeIntegration.endTime
    return {"ok": bool(ok), "wall_s": wall, "cpu_s": cpu, "steps": steps,
            "newton_per_step": solver.it.newtonStepsCount / steps, "jacobians": solver.it.newtonJacobiCount,
            "wall_per_sim_s": wall / end, "cpu_per_sim_s": cpu / end, "wall_per_step_s": wall / steps,
            "cpu_per_step_s": cpu / steps}


def drop_rig_statistics(case, model: str, body=None) -> dict:
    """Solver statistics of the reference drop rig, ``model`` 'rigid' or 'flexible'."""
    from flexland.engine.exudyn import drop_rig as rig_rigid
    from flexland.engine.exudyn import drop_rig_flexible as rig_flex
    from flexland.engine.exudyn import runner

    if model == "rigid":
        sc, mbs, _, keep = rig_rigid.build(case)
    else:
        sc, mbs, _, keep = rig_flex.build(case, body)
    mbs.Assemble()
    settings = runner.make_settings(case.simulation)
    if model != "rigid":
        rig_flex.tune_newton(settings)
    out = solve_with_statistics(mbs, settings)
    del keep, sc
    return out
