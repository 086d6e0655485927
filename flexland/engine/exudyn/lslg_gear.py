"""The seed-004 lever-spring gear in exudyn: three models of one case.

``three_mass``
    The consistent three-mass model of :mod:`flexland.systems.lslg_gear` in exudyn's own
    terms: a 2-coordinate generic node (airframe x1, ESA compression s) carrying the
    airframe and the leg (coupled mass matrix), a 1-D wheel node (gear mass), and the lever
    kinematics x3 = x1 + r s as a coordinate-vector constraint. ESA and tyre are
    CoordinateSpringDampers with the numpy laws compiled to symbolic user functions.
``rigid``
    Multibody: the airframe a rigid body on a vertical prismatic guide, the lever leg a
    rigid body (leg + wheel mass properties) on a revolute hinge, the ESA a spring-damper
    between the airframe platen and the leg at Y1, the tyre a spring-damper between the
    runway and the wheel axle. Large rotations, no small-angle lever.
``flexible``
    As ``rigid`` with the leg a gmsh/Craig-Bampton FFRF tube
    (:mod:`flexland.engine.exudyn.lslg_flexible`).

Global frame of the multibody models: z up, the lever along +x from the hinge at the
origin. The ESA and the tyre act along lines of fixed anchor points (upper platen 1 m above
the lower one; runway anchor 10 m below the axle): over the lever's travel (< 15 mm
sideways) the lines tilt by < 1 % (ESA) / 0.1 % (tyre), so the forces are vertical to that
accuracy while the connector coordinates (compression, deflection) and their energies stay
exact. With an uneven runway the tyre's user function reads the profile at time t (Python
path; the flat runway uses the compiled symbolic path).
"""
from __future__ import annotations

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np
from exudyn.rigidBodyUtilities import RigidBodyInertia

from flexland.engine.exudyn import runner
from flexland.engine.exudyn.symbolic_ops import coordinate_spring_force_function
from flexland.errors import UserInputError
from flexland.physics import elastomer, tyre
from flexland.results import Result
from flexland.systems import lslg_gear as lg

DIVERGENCE_HINT = ("likely cause: a stiffness or step size out of range (ESA stiffening or tyre stiffness "
                   "too high for simulation.step_s) or an ESA compressed beyond its 1 m line")
ESA_LINE_M = 1.0  # distance of the upper-platen anchor above the lower platen (line length)
TYRE_LINE_M = 10.0  # distance of the runway anchor below the wheel axle
# the Maxwell branch's internal node: m / c_m < 1e-6 s << step, so its inertia is negligible
MAXWELL_NODE_MASS_KG = 1e-3
OV = exu.OutputVariableType


# --- force laws as user functions --------------------------------------------------------------
def esa_coordinate_uf(gm: lg.GearModel, path: str, mbs):
    """CoordinateSpringDamper markers [ground, s]: displacement = s -> F_ESA."""
    return coordinate_spring_force_function(lambda s, v, xp: elastomer.esa_force_n(s, v, gm.esa, xp),
                                            path=path, mbs=mbs)


def tyre_coordinate_uf(gm: lg.GearModel, path: str, mbs, rough: bool, item_type="ObjectConnectorCoordinateSpringDamper"):
    """Markers [ground, wheel up-coordinate] (or a line whose length change is the wheel's
    rise): displacement = wheel rise -> connector force -F_tyre (pushes the wheel up)."""
    if rough:
        prof = gm.profile

        def uf(mbs_, t, item, disp, vel, *args):
            return -float(tyre.tyre_force_n(prof.elevation(t) - disp, prof.rate(t) - vel, gm.tyre))

        return uf
    return coordinate_spring_force_function(lambda x, v, xp: -tyre.tyre_force_n(-x, -v, gm.tyre, xp),
                                            item_type=item_type, path=path, mbs=mbs)


def esa_line_uf(gm: lg.GearModel, path: str, mbs):
    """SpringDamper along the ESA line: deltaL = -s, tension-positive force -F_ESA."""
    return coordinate_spring_force_function(
        lambda dl, dl_t, xp: -elastomer.esa_force_n(-dl, -dl_t, gm.esa, xp),
        item_type="ObjectConnectorSpringDamper", path=path, mbs=mbs)


def _sensor_node(mbs, node, ov):
    return mbs.AddSensor(ei.SensorNode(nodeNumber=node, storeInternal=True, writeToFile=False, outputVariableType=ov))


def _data(mbs, sensor):
    return np.asarray(mbs.GetSensorStoredData(sensor))


# --- three-mass model ----------------------------------------------------------------------------
def build_three_mass(case: lg.LslgCase, gm: lg.GearModel) -> runner.BuiltModel:
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    path = case.simulation.force_path
    keep = []
    c = gm.m_leg * gm.r_c
    mass = np.array([[gm.M + gm.m_leg, c], [c, gm.m_leg * gm.r_c**2 + gm.J_leg / gm.Y1**2]])
    if mass[1, 1] <= 0:
        mass[1, 1] = 1e-6 * gm.m_gear  # no leg mass on s: the wheel (constraint) carries it
    n_gen = mbs.AddNode(ei.NodeGenericODE2(referenceCoordinates=[0.0, 0.0], initialCoordinates=[0.0, 0.0],
                                           initialCoordinates_t=[-gm.v0, 0.0], numberOfODE2Coordinates=2))
    mc = exu.MatrixContainer()
    mc.SetWithDenseMatrix(mass, useDenseMatrix=True)
    forces = [-(gm.M + gm.m_leg) * gm.g + gm.lift_n, -gm.m_leg * gm.r_c * gm.g]
    mbs.AddObject(ei.ObjectGenericODE2(nodeNumbers=[n_gen], massMatrix=mc, forceVector=forces,
                                       visualization=ei.VObjectGenericODE2(show=False)))
    n_w = mbs.AddNode(ei.Node1D(referenceCoordinates=[0.0], initialCoordinates=[0.0], initialVelocities=[-gm.v0]))
    mbs.AddObject(ei.ObjectMass1D(nodeNumber=n_w, mass=gm.m_gear, visualization=ei.VMass1D(show=False)))
    m_w = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=n_w, coordinate=0))
    mbs.AddLoad(ei.LoadCoordinate(markerNumber=m_w, load=-gm.m_gear * gm.g))
    # lever kinematics x3 = x1 + r s (exudyn's equation: scaling0 q_m0 - scaling1 q_m1 = offset)
    m_gen_all = mbs.AddMarker(ei.MarkerNodeCoordinates(nodeNumber=n_gen))
    m_w_all = mbs.AddMarker(ei.MarkerNodeCoordinates(nodeNumber=n_w))
    mbs.AddObject(ei.ObjectConnectorCoordinateVector(markerNumbers=[m_gen_all, m_w_all],
                                                     scalingMarker0=[[1.0, gm.r]], scalingMarker1=[[1.0]],
                                                     offset=[0.0]))
    n_gnd = mbs.AddNode(ei.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    m_gnd = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=n_gnd, coordinate=0))
    m_s = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=n_gen, coordinate=1))
    esa_uf = esa_coordinate_uf(gm, path, mbs)
    tyre_uf = tyre_coordinate_uf(gm, path, mbs, case.runway.enabled)
    keep += [esa_uf, tyre_uf]
    mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[m_gnd, m_s], springForceUserFunction=esa_uf,
                                            visualization=ei.VCoordinateSpringDamper(show=False)))
    mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[m_gnd, m_w], springForceUserFunction=tyre_uf,
                                            visualization=ei.VCoordinateSpringDamper(show=False)))
    s_u = None
    if gm.maxwell is not None:  # Maxwell branch: spring s -> u, damper u -> ground
        n_u = mbs.AddNode(ei.Node1D(referenceCoordinates=[0.0], initialCoordinates=[0.0], initialVelocities=[0.0]))
        mbs.AddObject(ei.ObjectMass1D(nodeNumber=n_u, mass=MAXWELL_NODE_MASS_KG, visualization=ei.VMass1D(show=False)))
        m_u = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=n_u, coordinate=0))
        mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[m_u, m_s], stiffness=gm.maxwell.stiffness_n_m,
                                                visualization=ei.VCoordinateSpringDamper(show=False)))
        mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[m_gnd, m_u], damping=gm.maxwell.damping_n_s_m,
                                                visualization=ei.VCoordinateSpringDamper(show=False)))
        s_u = _sensor_node(mbs, n_u, OV.Coordinates)
    s_q = _sensor_node(mbs, n_gen, OV.Coordinates)
    s_qt = _sensor_node(mbs, n_gen, OV.Coordinates_t)

    def read_channels():
        q, qt = _data(mbs, s_q), _data(mbs, s_qt)
        t = q[:, 0]
        runner.check_finite("stroke", t, q[:, 2], ESA_LINE_M, DIVERGENCE_HINT)
        u = _data(mbs, s_u)[:, 1] if s_u is not None else None
        return t, lg.three_mass_channels(gm, t, q[:, 1], qt[:, 1], q[:, 2], qt[:, 2], u=u)

    return runner.BuiltModel(sc, mbs, read_channels, DIVERGENCE_HINT, meta={"lever_ratio": gm.r}, keep=keep)


# --- multibody: airframe, hinge, ESA, tyre (shared by rigid and flexible) ------------------------------
def add_airframe(mbs, gm: lg.GearModel):
    """Airframe rigid body at the hinge on a vertical prismatic guide; gravity minus lift."""
    n = mbs.AddNode(ei.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6, initialVelocities=[0, 0, -gm.v0, 0, 0, 0]))
    J = gm.M * 1.0  # nominal (rotations are locked)
    body = mbs.AddObject(ei.ObjectRigidBody(nodeNumber=n, mass=gm.M, inertia=[J, J, J, 0, 0, 0],
                                            visualization=ei.VObjectRigidBody(show=False)))
    ground = mbs.AddObject(ei.ObjectGround(visualization=ei.VObjectGround(show=False)))
    m_g0 = mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
    m_a = mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=body, localPosition=[0.0, 0.0, 0.0]))
    mbs.AddObject(ei.GenericJoint(markerNumbers=[m_g0, m_a], constrainedAxes=[1, 1, 0, 1, 1, 1],
                                  visualization=ei.VGenericJoint(show=False)))
    mbs.AddLoad(ei.LoadForceVector(markerNumber=m_a, loadVector=[0.0, 0.0, -gm.M * gm.g + gm.lift_n]))
    return {"node": n, "body": body, "ground": ground, "hinge_marker": m_a}


def add_esa_and_tyre(mbs, gm: lg.GearModel, case, af: dict, esa_marker: int, wheel_marker: int,
                     wheel_x_m: float, wheel_z_m: float, keep: list, esa_point=None) -> None:
    """ESA line from the airframe's upper platen (ESA_LINE_M above the lower platen point
    ``esa_point``, global at touchdown) to ``esa_marker``; tyre line from the runway anchor
    TYRE_LINE_M below the axle to ``wheel_marker``."""
    path = case.simulation.force_path
    p = np.array([gm.Y1, 0.0, 0.0]) if esa_point is None else np.asarray(esa_point, float)
    m_up = mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=af["body"], localPosition=[p[0], 0.0, p[2] + ESA_LINE_M]))
    esa_uf = esa_line_uf(gm, path, mbs)
    mbs.AddObject(ei.ObjectConnectorSpringDamper(markerNumbers=[m_up, esa_marker], referenceLength=ESA_LINE_M,
                                                 springForceUserFunction=esa_uf,
                                                 visualization=ei.VObjectConnectorSpringDamper(show=False)))
    m_anchor = mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=af["ground"],
                                                   localPosition=[wheel_x_m, 0.0, wheel_z_m - TYRE_LINE_M]))
    tyre_uf = tyre_coordinate_uf(gm, path, mbs, case.runway.enabled, item_type="ObjectConnectorSpringDamper")
    mbs.AddObject(ei.ObjectConnectorSpringDamper(markerNumbers=[m_anchor, wheel_marker], referenceLength=TYRE_LINE_M,
                                                 springForceUserFunction=tyre_uf,
                                                 visualization=ei.VObjectConnectorSpringDamper(show=False)))
    keep += [esa_uf, tyre_uf]


def line_states(up_pos, up_vel, low_pos, low_vel):
    """(length, rate) of the line between two sampled points (k, 3)."""
    d = up_pos - low_pos
    L = np.linalg.norm(d, axis=1)
    return L, np.einsum("ki,ki->k", d, up_vel - low_vel) / L


def multibody_channels(gm: lg.GearModel, t, af_z, af_vz, af_az, esa_up, esa_low, wheel, anchor,
                       lever_rotation, extra_kinetic, extra_potential, extra_dissipated, moment) -> dict:
    """Channels of a multibody run from sampled kinematics: ``esa_up``/``esa_low``/``wheel``
    are (position, velocity) pairs (k, 3); ``anchor`` the fixed runway anchor (3,).
    ``extra_*``: leg (and wheel) energies; ``moment``: leg bending moment at the platen edge."""
    L_e, Ld_e = line_states(*esa_up, *esa_low)
    s, sd = ESA_LINE_M - L_e, -Ld_e
    L_t, Ld_t = line_states(wheel[0], wheel[1], np.broadcast_to(anchor, wheel[0].shape), 0.0 * wheel[1])
    rise, rise_t = L_t - TYRE_LINE_M, Ld_t
    d = gm.profile.elevation(t) - rise
    dd = gm.profile.rate(t) - rise_t
    fe = elastomer.esa_force_n(s, sd, gm.esa)
    ft = tyre.tyre_force_n(d, dd, gm.tyre)
    x1 = af_z - af_z[0]
    kinetic = 0.5 * gm.M * af_vz**2 + extra_kinetic
    potential = ((gm.M * gm.g - gm.lift_n) * x1 + elastomer.esa_elastic_energy_j(s, gm.esa)
                 + tyre.tyre_elastic_energy_j(d, gm.tyre) + extra_potential)
    dissipated = lg._cumtrapz(t, elastomer.esa_dissipated_power_w(sd, gm.esa)
                              + tyre.tyre_dissipated_power_w(d, dd, gm.tyre)) + extra_dissipated
    work = lg._cumtrapz(t, ft * gm.profile.rate(t))
    total = kinetic + potential + dissipated - work
    # vertical ESA force on the airframe (line direction), for the hinge force
    dirz = (esa_up[0][:, 2] - esa_low[0][:, 2]) / L_e
    return {
        "ground_force": ft, "overload_factor": ft / gm.weight_share_n(), "strut_force": fe, "stroke": s,
        "stroke_rate": sd, "tyre_deflection": d, "accel": af_az,
        "hinge_force": fe * dirz - (gm.M * gm.g - gm.lift_n) - gm.M * af_az,
        "airframe_displacement": x1, "wheel_displacement": wheel[0][:, 2] - wheel[0][0, 2],
        "runway_elevation": gm.profile.elevation(t), "lever_rotation": lever_rotation,
        "leg_bending_moment": moment, "leg_bending_stress": lg.leg_stress_pa(gm, moment),
        "energy_kinetic": kinetic, "energy_potential": potential, "energy_dissipated": dissipated,
        "energy_runway_work": work, "energy_error": total - total[0],
    }


def lever_inertia(gm: lg.GearModel) -> RigidBodyInertia:
    """Leg + wheel about the hinge frame (lever along x): COM and inertia."""
    L = gm.Y1 + gm.Y2
    m = gm.m_leg + gm.m_gear
    x_c = (gm.m_leg * gm.y_c + gm.m_gear * L) / m
    j_t = gm.J_leg + gm.m_leg * (gm.y_c - x_c) ** 2 + gm.m_gear * (L - x_c) ** 2
    sec = gm.section
    j_ax = 0.5 * gm.m_leg * (sec.outer_radius_m**2 + sec.inner_radius_m**2) if sec is not None else 1e-3 * j_t
    j_ax = max(j_ax, 1e-6 * j_t)
    return RigidBodyInertia(mass=m, inertiaTensor=np.diag([j_ax, j_t, j_t]), com=np.array([x_c, 0.0, 0.0]),
                            inertiaTensorAtCOM=True)


def build_rigid(case: lg.LslgCase, gm: lg.GearModel) -> runner.BuiltModel:
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    keep = []
    af = add_airframe(mbs, gm)
    inertia = lever_inertia(gm)
    L = gm.Y1 + gm.Y2
    n_l = mbs.AddNode(ei.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6, initialVelocities=[0, 0, -gm.v0, 0, 0, 0]))
    lever = mbs.AddObject(ei.ObjectRigidBody(nodeNumber=n_l, mass=inertia.mass,
                                             inertia=list(inertia.GetInertia6D()),
                                             centerOfMass=list(inertia.com),
                                             visualization=ei.VObjectRigidBody(show=False)))
    m_lev = mbs.AddMarker(ei.MarkerNodeRigid(nodeNumber=n_l))
    mbs.AddObject(ei.GenericJoint(markerNumbers=[af["hinge_marker"], m_lev], constrainedAxes=[1, 1, 1, 1, 0, 1],
                                  visualization=ei.VGenericJoint(show=False)))
    m_mass = mbs.AddMarker(ei.MarkerBodyMass(bodyNumber=lever))
    mbs.AddLoad(ei.LoadMassProportional(markerNumber=m_mass, loadVector=[0.0, 0.0, -gm.g]))
    m_esa = mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=lever, localPosition=[gm.Y1, 0.0, 0.0]))
    m_wheel = mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=lever, localPosition=[L, 0.0, 0.0]))
    add_esa_and_tyre(mbs, gm, case, af, m_esa, m_wheel, L, 0.0, keep)

    sens = {"af_pos": _sensor_node(mbs, af["node"], OV.Position), "af_vel": _sensor_node(mbs, af["node"], OV.Velocity),
            "af_acc": _sensor_node(mbs, af["node"], OV.Acceleration),
            "rot": _sensor_node(mbs, n_l, OV.Rotation), "omega": _sensor_node(mbs, n_l, OV.AngularVelocity),
            "alpha": _sensor_node(mbs, n_l, OV.AngularAcceleration)}
    for name, loc in (("esa_up", None), ("esa", [gm.Y1, 0, 0]), ("wheel", [L, 0, 0]), ("com", list(inertia.com))):
        body, pos = (af["body"], [gm.Y1, 0, ESA_LINE_M]) if loc is None else (lever, loc)
        for ov in ("Position", "Velocity"):
            sens[f"{name}_{ov}"] = mbs.AddSensor(ei.SensorBody(bodyNumber=body, localPosition=pos, storeInternal=True,
                                                               writeToFile=False, outputVariableType=getattr(OV, ov)))

    def read_channels():
        D = {k: _data(mbs, s) for k, s in sens.items()}
        t = D["af_pos"][:, 0]
        pv = lambda n: (D[f"{n}_Position"][:, 1:], D[f"{n}_Velocity"][:, 1:])  # noqa: E731
        omega = D["omega"][:, 1:]
        com_p, com_v = pv("com")
        J_com = inertia.InertiaCOM()
        kin = 0.5 * inertia.mass * np.sum(com_v**2, axis=1) + 0.5 * np.einsum("ki,ij,kj->k", omega, J_com, omega)
        pot = inertia.mass * gm.g * (com_p[:, 2] - com_p[0, 2])
        # wheel-up rotation is about -y (x towards z)
        phi = -D["rot"][:, 2]
        alpha = -D["alpha"][:, 2]
        af_az = D["af_acc"][:, 3]
        chans = multibody_channels(gm, t, D["af_pos"][:, 3], D["af_vel"][:, 3], af_az, pv("esa_up"), pv("esa"),
                                   pv("wheel"), np.array([L, 0.0, -TYRE_LINE_M]), phi, kin, pot, 0.0 * t, 0.0 * t)
        ft = chans["ground_force"]
        mom = lg.rigid_section_moment_nm(gm, ft, af_az, None, rotation_acc=alpha)
        chans["leg_bending_moment"] = mom
        chans["leg_bending_stress"] = lg.leg_stress_pa(gm, mom)
        runner.check_finite("stroke", t, chans["stroke"], ESA_LINE_M, DIVERGENCE_HINT)
        return t, chans

    meta = {"lever_ratio": gm.r, "lever_mass_kg": float(inertia.mass), "lever_com_m": float(inertia.com[0])}
    return runner.BuiltModel(sc, mbs, read_channels, DIVERGENCE_HINT, meta=meta, keep=keep)


def simulate(case: lg.LslgCase, model: str = "three_mass", progress: bool = False,
             options: dict | None = None) -> Result:
    gm = lg.gear_model(case)
    if gm.maxwell is not None and model != "three_mass":
        raise UserInputError(f"key 'esa.hysteresis_fraction' = {case.esa.hysteresis_fraction!r}: the "
                             f"hysteresis branch is built in the three_mass model only; expected 0 for --model {model}")
    if model == "three_mass":
        built = build_three_mass(case, gm)
    elif model == "rigid":
        built = build_rigid(case, gm)
    elif model == "flexible":
        from flexland.engine.exudyn.lslg_flexible import build_flexible

        built = build_flexible(case, gm, (options or {}).get("body"))
    else:
        raise UserInputError(f"--model {model!r}: expected three_mass, rigid or flexible")
    return runner.run(built, case, model, progress)
