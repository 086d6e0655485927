"""Seed-002 sea launch in exudyn: the launch vehicle (rigid body, Table 2) standing on the
launchpad and held by 12 adapters, all contacts moving with the prescribed vessel pose.

The launcher and launchpad are not bodies: their pose is the analytic vessel motion
(:mod:`flexland.physics.vessel`), evaluated inside each contact's compiled user function
(:mod:`sealaunch_forces`), so the prescribed base motion costs no constraint equations and
its work on the vehicle is the contact forces times the launcher-point velocities (energy
balance in :mod:`sealaunch_channels`). The vehicle starts at rest in static equilibrium
(base pressed to the weight-carrying penetration, adapters at their assembly interference).
"""
from __future__ import annotations

import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np

from flexland.engine.exudyn import runner
from flexland.engine.exudyn.lander_parts import add_rigid_part
from flexland.engine.exudyn.sealaunch_channels import channels, wind_vector
from flexland.engine.exudyn.sealaunch_forces import adapter_law, add_point_contact, pad_law
from flexland.engine.exudyn.sealaunch_flexible import (add_flexible_sensors, build_flexible,
                                                        flexible_histories)
from flexland.engine.exudyn.sealaunch_kernel import contact_wrench, kernel_data
from flexland.errors import UserInputError
from flexland.results import Result
from flexland.systems import sealaunch as sysdef

DIVERGENCE_HINT = ("likely cause: simulation.step_s too large for the contact stiffness or the "
                   "stiction band (V_s), or an adapter separating from its guideway")


def build(case: sysdef.SeaLaunchCase, model: str = "rigid"):
    if model not in ("rigid", "flexible"):
        raise UserInputError(f"--model {model!r}: expected 'rigid' or 'flexible'")
    if model == "flexible":
        return build_flexible_model(case)
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    v = case.vehicle
    g = case.environment.gravity_m_s2
    base_z = sysdef.initial_base_height_m(case)
    origin = np.array([0.0, 0.0, base_z])            # vehicle frame origin: axis at the base
    cg = origin + np.array([0.0, 0.0, v.cg_height_m()])
    a_pts = sysdef.adapter_points_vehicle(case) + origin
    p_pts = sysdef.pad_points_vehicle(case) + origin
    interfaces = {f"adapter_{i + 1}": p for i, p in enumerate(a_pts)}
    interfaces.update({f"pad_{k + 1}": p for k, p in enumerate(p_pts)})
    interfaces["cg"] = cg
    compiled = case.simulation.force_path == "compiled"
    if compiled:                 # one connector at the CG carries every contact
        interfaces = {"cg": cg}
    body = add_rigid_part(mbs, "vehicle", mass_kg=v.mass_kg,
                          inertia_kg_m2=np.diag([v.inertia_xx_kg_m2, v.inertia_yy_kg_m2,
                                                 v.inertia_zz_kg_m2]),
                          com_m=cg, rotation=np.eye(3), velocity_m_s=np.zeros(3),
                          gravity_m_s2=np.array([0.0, 0.0, -g]), interfaces=interfaces)
    ground = mbs.AddObject(eii.ObjectGround(referencePosition=[0.0, 0.0, 0.0]))
    keep: list = []
    if compiled:
        add_compiled_contacts(mbs, ground, body.markers["cg"], case, keep)
    else:
        add_point_contacts(mbs, ground, body, case, a_pts, p_pts, keep)
    wind = wind_vector(case)
    if np.any(wind != 0):
        mbs.AddLoad(eii.LoadForceVector(markerNumber=body.markers["cg"], loadVector=list(wind),
                                        bodyFixed=False))
    return sc, mbs, {"body": body, "keep": keep}


def build_flexible_model(case):
    """The vehicle as an FFRF body (sealaunch_flexible), compiled contact kernels per section."""
    if case.simulation.force_path != "compiled":
        raise UserInputError(f"key 'simulation.force_path' = {case.simulation.force_path!r}: "
                             "--model flexible uses 'compiled'")
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddObject(eii.ObjectGround(referencePosition=[0.0, 0.0, 0.0]))
    keep: list = []
    base = np.array([0.0, 0.0, sysdef.initial_base_height_m(case)])
    fv = build_flexible(mbs, ground, case, base, [0.0, 0.0, -case.environment.gravity_m_s2], keep)
    return sc, mbs, {"flexible": fv, "keep": keep}


def add_compiled_contacts(mbs, ground, marker_cg, case, keep: list):
    """All contacts as one RigidBodySpringDamper (ground at the initial CG -> vehicle CG)
    whose user function is the compiled kernel (sealaunch_kernel)."""
    cg0, pts, kinds, cpar, motion = kernel_data(case)
    m0 = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=list(cg0)))

    def uf(mbs, t, itemNumber, displacement, rotation, velocity, angularVelocity, stiffness,
           damping, rotJ0, rotJ1, offset):
        d, r, v, w = displacement, rotation, velocity, angularVelocity
        return list(contact_wrench(t, d[0], d[1], d[2], r[0], r[1], r[2], v[0], v[1], v[2],
                                   w[0], w[1], w[2], cg0, pts, kinds, cpar, motion))

    keep.append(uf)
    return mbs.AddObject(eii.ObjectConnectorRigidBodySpringDamper(
        markerNumbers=[m0, marker_cg], springForceTorqueUserFunction=uf,
        visualization=eii.VObjectConnectorRigidBodySpringDamper(show=False)))


def add_point_contacts(mbs, ground, body, case, a_pts, p_pts, keep: list):
    """One Cartesian connector per contact with the numpy (python) or symbolic law (the pad's
    friction at each of its points: ``pad.friction_model = "distributed"`` only)."""
    path = case.simulation.force_path
    if case.pad.friction_model != "distributed":
        raise UserInputError(f"key 'simulation.force_path' = {path!r}: the per-contact paths "
                             "model pad.friction_model = 'distributed' only; use 'compiled'")
    a_cp, a_fp = case.adapters.normal(), case.adapters.friction()
    p_cp, p_fp = case.pad.normal(1.0 / len(p_pts)), case.pad.friction()
    motion = case.vessel.motion()
    for i, p in enumerate(a_pts):
        add_point_contact(mbs, ground, p, body.markers[f"adapter_{i + 1}"],
                          adapter_law(p, motion, case.guide_radius_m(), a_cp, a_fp), path, keep)
    for k, p in enumerate(p_pts):
        add_point_contact(mbs, ground, p, body.markers[f"pad_{k + 1}"],
                          pad_law(p, motion, case.pad_height_m(), p_cp, p_fp), path, keep)


def add_sensors(mbs, node) -> dict:
    ov = exu.OutputVariableType
    sens = {}
    for name, var in (("pos", ov.Position), ("vel", ov.Velocity), ("omega", ov.AngularVelocity),
                      ("rot", ov.RotationMatrix)):
        sens[name] = mbs.AddSensor(eii.SensorNode(nodeNumber=node, storeInternal=True,
                                                  outputVariableType=var))
    return sens


def configure_solver(settings, case) -> None:
    """Newton tolerances for MN-scale contact forces (the runner's defaults suit N-scale drop
    rigs); the step adapts only where Newton fails (stick-slip transitions)."""
    ti = settings.timeIntegration
    ti.newton.relativeTolerance = 1e-6
    ti.newton.absoluteTolerance = 1e-3
    ti.adaptiveStep = True
    ti.minimumStepSize = 1e-7


def configure_flexible_solver(settings, case) -> None:
    """As the rigid model, with EigenSparse for the FFRF body's larger system; the FFRF body's
    numerical Jacobian (~ms) is the cost, so modified Newton keeps an old one while the
    iteration still contracts by 0.9 (measured: -35 % wall, roll within 2e-5 relative)."""
    configure_solver(settings, case)
    settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    settings.timeIntegration.newton.modifiedNewtonContractivity = 0.9


def build_model(case: sysdef.SeaLaunchCase, model: str = "rigid") -> runner.BuiltModel:
    sc, mbs, handles = build(case, model)
    meta = {"pad_static_penetration_m": sysdef.static_pad_penetration_m(case),
            "energy_scale_j": sysdef.vessel_kinetic_energy_scale_j(case)}
    if model == "flexible":
        fv = handles["flexible"]
        fsens = add_flexible_sensors(mbs, fv)

        def read_flexible():
            h = flexible_histories(mbs, fv, fsens, case.environment.gravity_m_s2)
            runner.check_finite("vehicle CG position", h["t"], h["cg"], 1e3,
                                "likely cause: the vehicle left the launcher (contact lost)")
            return h["t"], channels(case, h["t"], h["cg"], h["vel"], h["omega"], h["rot"],
                                    energy=h["energy"], body_points=h["points"])

        meta.update({"n_modes": fv.handle.n_modes, "vehicle_mass_kg": fv.mass_kg,
                     "fixed_frame_frequencies_hz": [float(f) for f in
                                                    fv.handle.prepared.fixed_frame_frequencies_hz[:6]]})
        return runner.BuiltModel(sc, mbs, read_flexible, DIVERGENCE_HINT,
                                 configure=lambda s: configure_flexible_solver(s, case), meta=meta,
                                 keep=handles["keep"])
    sens = add_sensors(mbs, handles["body"].node)

    def read_channels():
        t, pos = runner.sensor_values(mbs, sens["pos"])
        vel = runner.sensor_values(mbs, sens["vel"])[1]
        om = runner.sensor_values(mbs, sens["omega"])[1]
        rot = runner.sensor_values(mbs, sens["rot"])[1].reshape(-1, 3, 3)
        runner.check_finite("vehicle CG position", t, pos, 1e3,
                            "likely cause: the vehicle left the launcher (contact lost)")
        return t, channels(case, t, pos, vel, om, rot)

    return runner.BuiltModel(sc, mbs, read_channels, DIVERGENCE_HINT,
                             configure=lambda s: configure_solver(s, case), meta=meta,
                             keep=handles["keep"])


def simulate(case: sysdef.SeaLaunchCase, model: str = "rigid", progress: bool = False,
             options: dict | None = None) -> Result:
    return runner.run(build_model(case, model), case, model, progress)
