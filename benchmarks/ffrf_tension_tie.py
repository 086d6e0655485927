"""ffrfconv. Usage: FLEXLAND_CACHE_DIR=... python benchmarks/ffrf_tension_tie.py N_MODES [stiff]
(writes benchmarks/results/2026-12-15-ffrfconv/tension_tie_*.json).
Tension tie (the lander's aux beam, case geometry), pinned at B, end moment M at the fixed end F: rotation of F relative to the chord,
exudyn static (layout B: frame at B; layout F: frame at F) vs the exact beam-column
(Euler-Bernoulli with tension): phi_rel = (M/P)(k coth kL - 1/L), k^2 = P/EI; P->0: M L/(3 EI)."""
import numpy as np, exudyn as exu, exudyn.itemInterface as eii, json, sys
from flexland.case import load_case
from flexland.engine.exudyn import lander_flexible as lf
from flexland.engine.exudyn.lander_legs import leg_layout
from flexland.engine.exudyn.ffrf import add_flexible_body, prepare_flexible_body, recentred_body, add_axial_stiffening
from flexland.engine.exudyn.ffrf_invariants import axial_geometric_stiffness, mean_axial_force_row
from flexland.fem.part import load_part
from flexland.systems import rlv_lander as sysdef
case = load_case("cases/rlv_all_legs.toml")
rot, trans = sysdef.vehicle_pose(case)
lay = leg_layout(case, 0, rot, trans)
L = float(np.linalg.norm(lay["F"] - lay["B"]))
raw = lf.reduced_leg_body(case, "aux_beam_part", L)
NM = int(sys.argv[1]) if len(sys.argv) > 1 else 8
body = recentred_body(lf.truncated_body(raw, NM))
prep = prepare_flexible_body(body, interface_names=["end_a", "end_b"], damping_ratio=0.7)
T_RAMP, T_END = 0.5, 2.5
STIFF = len(sys.argv) > 2 and sys.argv[2] == "stiff"
KG = axial_geometric_stiffness(body.nodes_m, body.mode_basis, body.interface("end_a").reference_point_m, body.interface("end_b").reference_point_m)
part = lf.leg_part(case, "aux_beam_part", L)
RROW = mean_axial_force_row(body.nodes_m, body.mode_basis, body.interface('end_a').node_indices, body.interface('end_b').node_indices, lf.section_ea(part) / L)
print("K_G diag", np.round(np.diag(KG), 4)[:8], "r", np.round(RROW[:8], 1))
# dynamic relaxation (loads ramped over T_RAMP, modal damping 0.7, a rotational damper on the
# frame): exudyn's static solver is singular with the frame at the loaded end
Mmom = 200.0
def rotvec(R):
    return np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2

def solve(layout, P, axis_m):
    sc = exu.SystemContainer(); mbs = sc.AddSystem()
    h = add_flexible_body(mbs, prep)
    g = mbs.AddObject(eii.ObjectGround())
    pin, load, sgn = ("end_a", "end_b", 1.0) if layout == "B" else ("end_b", "end_a", -1.0)
    ref_pin = body.interface(pin).reference_point_m
    mg = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=g, localPosition=list(ref_pin)))
    # spherical + the rotation about the beam axis held (else a zero-stiffness rigid mode)
    mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[mg, h.marker(pin)], constrainedAxes=[1, 1, 1, 0, 0, 1],
                                         visualization=eii.VObjectJointGeneric(show=False)))
    mk = h.marker(load)
    if STIFF:
        add_axial_stiffening(mbs, h, KG, RROW, lf.section_ea(part) / L)
    ramp = lambda t: min(1.0, t / T_RAMP) ** 2 * (3 - 2 * min(1.0, t / T_RAMP))
    mvec = np.zeros(3); mvec[axis_m] = Mmom
    mbs.AddLoad(eii.LoadForceVector(markerNumber=mk, loadVector=[0, 0, sgn * P],
                                    loadVectorUserFunction=lambda mbs_, t, v: [x * ramp(t) for x in v]))
    mbs.AddLoad(eii.LoadTorqueVector(markerNumber=mk, loadVector=list(mvec),
                                     loadVectorUserFunction=lambda mbs_, t, v: [x * ramp(t) for x in v]))
    # dynamic relaxation: a rotational damper on the frame (rigid swing about B) + modal damping
    mf = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=h.rigid_node))
    mg2 = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=g, localPosition=list(body.interface(load).reference_point_m if layout == "F" else ref_pin)))
    D = np.zeros((6, 6)); D[3, 3] = D[4, 4] = 3e3
    mbs.AddObject(eii.ObjectConnectorRigidBodySpringDamper(markerNumbers=[mg2, mf], stiffness=np.zeros((6, 6)), damping=D,
                                                           visualization=eii.VObjectConnectorRigidBodySpringDamper(show=False)))
    mbs.Assemble()
    ss = exu.SimulationSettings()
    from flexland.engine.exudyn.ffrf import configure_implicit_solver
    configure_implicit_solver(ss, end_time_s=T_END, step_size_s=1e-3, spectral_radius=0.0)
    try:
        mbs.SolveDynamic(ss)
    except Exception as e:
        return {"error": str(e)[:80]}
    pF = np.array(mbs.GetMarkerOutput(mk, exu.OutputVariableType.Position))
    pB = np.array(mbs.GetMarkerOutput(h.position_marker(pin), exu.OutputVariableType.Position))
    RF = np.array(mbs.GetMarkerOutput(mk, exu.OutputVariableType.RotationMatrix)).reshape(3, 3)
    chord = (pF - pB) * sgn; chord /= np.linalg.norm(chord)
    tangent = RF[:, 2]  # part z axis at F
    phi = np.cross(chord, tangent)  # rotation of the tangent relative to the chord
    return {"phi_rel": float(phi[axis_m]), "offset": (pF - pB).tolist()}

res = {}
for axis_m in (0, 1):
    # EI from the exact P->0 limit: layout B at tiny P, phi_rel -> M L / (3 EI)
    EI = L / [1.97950e-05, 1.38134e-05][axis_m]  # cantilever tip rotation compliance L/EI (check2 static, CB = FE)
    print("axis", axis_m, "EI from P=1 N:", EI, "P_cr pinned pi^2 EI/L^2 =", np.pi**2 * EI / L**2)
    for P in (1e4, 3e4, 4.5e4, 9e4):
        k = np.sqrt(P / EI)
        exact = Mmom / P * (k / np.tanh(k * L) - 1 / L)
        b, f = solve("B", P, axis_m), solve("F", P, axis_m)
        lin = Mmom * L / (3 * EI)
        res[f"{axis_m}_{P:g}"] = {"EI": EI, "exact": exact, "linear_no_stiffening": lin, "B": b, "F": f}
        print(f" P {P:8.0f}  exact {exact:.4e}  no-stiffening {lin:.4e}  B {b.get('phi_rel', b)}  F {f.get('phi_rel', f)}")
json.dump(res, open(f"benchmarks/results/2026-12-15-ffrfconv/tension_tie_{NM}modes{'_stiffening' if STIFF else '_linear_modes'}.json", "w"), indent=1)
