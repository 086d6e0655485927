"""ffrfconv. Usage: FLEXLAND_CACHE_DIR=... python benchmarks/ffrf_layout_linear.py [aux_beam_part|strut_part]
(writes benchmarks/results/2026-12-15-ffrfconv/linear_<part>.json).
Linearised frequencies (exudyn ComputeODE2Eigenvalues) of one leg part, 8 and 16 modes, frame at
end_a with the constraint at end_a or at end_b (= the two frame placements of the lander), vs the
full FE (RBE2 interfaces, shift-invert): free-free, clamped, pinned + 12 kg pad; and the static
compliance at one end with the other clamped."""
import numpy as np, exudyn as exu, exudyn.itemInterface as eii, sys, json
import scipy.sparse as sp, scipy.sparse.linalg as spla
from exudyn.rigidBodyUtilities import RigidBodyInertia, AddRigidBody
from flexland.case import load_case
from flexland.engine.exudyn import lander_flexible as lf
from flexland.engine.exudyn.lander_legs import leg_layout
from flexland.engine.exudyn.lander_parts import disc_inertia
from flexland.engine.exudyn.ffrf import add_flexible_body, prepare_flexible_body, recentred_body
from flexland.fem.craig_bampton import free_free_eigen, reduced_free_free_eigenvalues, to_hz
from flexland.systems import rlv_lander as sysdef

PART = sys.argv[1] if len(sys.argv) > 1 else "aux_beam_part"
NEIG = 14
case = load_case("cases/rlv_all_legs.toml")
rot, trans = sysdef.vehicle_pose(case)
lay = leg_layout(case, 0, rot, trans)
L = float(np.linalg.norm(lay["F"] - lay["B"])) if PART == "aux_beam_part" else float(lay["outer_length_m"])
raw_full = lf.reduced_leg_body(case, PART, L)
body0 = recentred_body(raw_full)
X = body0.nodes_m; M = sp.csr_matrix(body0.mass_matrix); K = sp.csr_matrix(body0.stiffness_matrix)
ia, ib = body0.interface("end_a"), body0.interface("end_b")
print(PART, "L", L, "nodes", len(X), "end_a at", ia.reference_point_m, "end_b at", ib.reference_point_m)
mp = case.leg.footpad_mass_kg
Jp = disc_inertia(mp, case.leg.footpad_radius_m, case.leg.footpad_height_m)  # about its centre, axis z local
axis = ib.reference_point_m - ia.reference_point_m; axis = axis / np.linalg.norm(axis)

def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])

def pad_mass6(point_c, ref):
    """6x6 rigid mass of the pad (centre point_c) in master DOFs (t at ref, theta)."""
    d = point_c - ref
    G = np.hstack([np.eye(3), -skew(d)])  # u_c = t + theta x d
    Mm = np.zeros((6, 6)); Mm += mp * G.T @ G; Mm[3:, 3:] += Jp
    return Mm

def fe_reference(conds, pad_at=None, n=NEIG):
    """conds: {'end_a': 'fixed'|'rbe2'|'pin', 'end_b': ...}; pad rigidly attached at interface pad_at."""
    n3 = 3 * len(X)
    itf = {"end_a": ia, "end_b": ib}
    bnd = np.concatenate([3 * itf[k].node_indices[:, None] + np.arange(3) for k in itf]).ravel()
    interior = np.setdiff1d(np.arange(n3), bnd)
    cols = [sp.csr_matrix((np.ones(interior.size), (interior, np.arange(interior.size))), shape=(n3, interior.size))]
    extra_mass = []
    ncol = interior.size
    for k, c in conds.items():
        if c == "fixed":
            continue
        nodes = itf[k].node_indices; ref = itf[k].reference_point_m
        rows, cc, vals = [], [], []
        for nd in nodes:
            d = X[nd] - ref
            G = np.hstack([np.eye(3), -skew(d)])
            for r in range(3):
                for s in range(6):
                    if G[r, s] != 0:
                        rows.append(3 * nd + r); cc.append(s); vals.append(G[r, s])
        T = sp.csr_matrix((vals, (rows, cc)), shape=(n3, 6))
        keep = [0, 1, 2, 3, 4, 5] if c == "rbe2" else [3, 4, 5]  # pin: translations held
        T = T[:, keep]
        cols.append(T)
        if pad_at == k:
            c6 = ref + 0.5 * case.leg.footpad_height_m * (axis if k == 'end_b' else -axis)
            Mm = pad_mass6(c6, ref)[np.ix_(keep, keep)]
            extra_mass.append((ncol, Mm))
        ncol += len(keep)
    T = sp.hstack(cols).tocsr()
    Kr = (T.T @ K @ T).tocsc(); Mr = (T.T @ M @ T).tolil()
    for off, Mm in extra_mass:
        Mr[off:off + Mm.shape[0], off:off + Mm.shape[0]] += Mm
    Mr = Mr.tocsc()
    shift = (2 * np.pi * 5.0) ** 2
    vals = spla.eigsh(Kr, k=n + 6, M=Mr, sigma=-shift, which="LM", tol=1e-10)[0]
    vals = np.sort(vals)
    return to_hz(vals)

def exudyn_freqs(prep, conds, pad_at=None, n=NEIG):
    """conds on interfaces, via joints to ground: 'fixed' / 'pin' / 'free'."""
    sc = exu.SystemContainer(); mbs = sc.AddSystem()
    h = add_flexible_body(mbs, prep)
    g = mbs.AddObject(eii.ObjectGround())
    ninfo = {}
    for k, c in conds.items():
        if c == "rbe2":
            continue
        ref = prep.basis.reference_positions_m[prep.basis.interface_nodes[k]].mean(axis=0)
        mg = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=g, localPosition=list(ref)))
        mk = h.marker(k) if c == "fixed" else h.position_marker(k)
        if c == "fixed":
            mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[mg, mk], constrainedAxes=[1] * 6,
                                                 visualization=eii.VObjectJointGeneric(show=False)))
        else:
            mgp = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=g, localPosition=list(ref)))
            mbs.AddObject(eii.ObjectJointSpherical(markerNumbers=[mgp, mk], constrainedAxes=[1, 1, 1],
                                                   visualization=eii.VObjectJointSpherical(show=False)))
    if pad_at:
        ref = prep.basis.reference_positions_m[prep.basis.interface_nodes[pad_at]].mean(axis=0)
        c6 = ref + 0.5 * case.leg.footpad_height_m * (axis if pad_at == 'end_b' else -axis)
        inert = RigidBodyInertia(mass=mp, inertiaTensor=Jp, com=[0, 0, 0])
        b = AddRigidBody(mainSys=mbs, inertia=inert, nodeType=exu.NodeType.RotationEulerParameters, position=list(c6))
        mb = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=b[1], localPosition=list(ref - c6)))
        mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[mb, h.marker(pad_at)], constrainedAxes=[1] * 6,
                                             visualization=eii.VObjectJointGeneric(show=False)))
    mbs.Assemble()
    ss = exu.SimulationSettings()
    vals, _ = mbs.ComputeODE2Eigenvalues(ss, useSparseSolver=False, ignoreAlgebraicEquations=False)
    f = np.sqrt(np.abs(np.sort(vals))) / 2 / np.pi
    return f

out = {}
for nm in (8, 16):
    body = recentred_body(lf.truncated_body(raw_full, nm))
    prep = prepare_flexible_body(body, interface_names=["end_a", "end_b"])
    red_ff = to_hz(reduced_free_free_eigenvalues(body.mass_matrix, body.stiffness_matrix, body.nodes_m, body.mode_basis))[:NEIG]
    ex_ff = exudyn_freqs(prep, {})
    ex_ff = ex_ff[ex_ff > 1.0][:NEIG]
    out[f"{nm}"] = {"cb_reduced_free_free": red_ff.tolist(), "exudyn_free_free": ex_ff.tolist()}
    print(nm, "free-free CB reduced", np.round(red_ff, 2)); print(nm, "free-free exudyn    ", np.round(ex_ff, 2))
    cases = {"clamp_a": {"end_a": "fixed"}, "clamp_b": {"end_b": "fixed"},
             "pinA_padB (layout B)": ({"end_a": "pin"}, "end_b"), "padA_pinB (layout F)": ({"end_b": "pin"}, "end_a"),
             "clampA_padB": ({"end_a": "fixed"}, "end_b"), "padA_clampB": ({"end_b": "fixed"}, "end_a")}
    for name, spec in cases.items():
        conds, pad = (spec, None) if isinstance(spec, dict) else spec
        f = exudyn_freqs(prep, conds, pad)
        f = f[f > 1.0][:NEIG]
        out[f"{nm}"][name] = f.tolist()
        print(nm, f"{name:22s} exudyn", np.round(f, 2))
fe = {}
for name, (conds, pad) in {"clamp_a": ({"end_a": "fixed", "end_b": "rbe2"}, None),
                           "clamp_b": ({"end_b": "fixed", "end_a": "rbe2"}, None),
                           "pinA_padB (layout B)": ({"end_a": "pin", "end_b": "rbe2"}, "end_b"),
                           "padA_pinB (layout F)": ({"end_b": "pin", "end_a": "rbe2"}, "end_a"),
                           "clampA_padB": ({"end_a": "fixed", "end_b": "rbe2"}, "end_b"),
                           "padA_clampB": ({"end_b": "fixed", "end_a": "rbe2"}, "end_a")}.items():
    f = fe_reference(conds, pad)
    f = f[f > 1.0][:NEIG]
    fe[name] = f.tolist()
    print("FE", f"{name:22s}", np.round(f, 2))
ffe = to_hz(free_free_eigen(M, K, NEIG, (2 * np.pi * 5) ** 2)[0])
fe["free_free"] = ffe.tolist()
print("FE free-free", np.round(ffe, 2))
out["fe_full"] = fe
json.dump(out, open(f"benchmarks/results/2026-12-15-ffrfconv/linear_{PART}.json", "w"), indent=1)

# static compliance: clamp one end, unit force (x, y, z) and unit moment at the other end's reference point
def exudyn_static(prep, clamp, load_at, vec, moment=False):
    sc = exu.SystemContainer(); mbs = sc.AddSystem()
    h = add_flexible_body(mbs, prep)
    g = mbs.AddObject(eii.ObjectGround())
    ref = prep.basis.reference_positions_m[prep.basis.interface_nodes[clamp]].mean(axis=0)
    mg = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=g, localPosition=list(ref)))
    mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[mg, h.marker(clamp)], constrainedAxes=[1] * 6,
                                         visualization=eii.VObjectJointGeneric(show=False)))
    mk = h.marker(load_at)
    if moment:
        mbs.AddLoad(eii.LoadTorqueVector(markerNumber=mk, loadVector=list(vec)))
    else:
        mbs.AddLoad(eii.LoadForceVector(markerNumber=mk, loadVector=list(vec)))
    mbs.Assemble()
    ss = exu.SimulationSettings(); ss.staticSolver.newton.relativeTolerance = 1e-12
    ss.displayComputationTime = False; ss.staticSolver.verboseMode = 0
    mbs.SolveStatic(ss)
    p = np.array(mbs.GetMarkerOutput(mk, exu.OutputVariableType.Position))
    R = np.array(mbs.GetMarkerOutput(mk, exu.OutputVariableType.RotationMatrix)).reshape(3, 3)
    th = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2
    ref_l = prep.basis.reference_positions_m[prep.basis.interface_nodes[load_at]].mean(axis=0)
    return np.concatenate([p - ref_l, th])

def fe_static(clamp, load_at, f6):
    n3 = 3 * len(X)
    itf = {"end_a": ia, "end_b": ib}
    bnd = np.concatenate([3 * itf[k].node_indices[:, None] + np.arange(3) for k in itf]).ravel()
    interior = np.setdiff1d(np.arange(n3), bnd)
    nodes = itf[load_at].node_indices; ref = itf[load_at].reference_point_m
    rows, cc, vals = [], [], []
    for nd in nodes:
        G = np.hstack([np.eye(3), -skew(X[nd] - ref)])
        for r in range(3):
            for s_ in range(6):
                if G[r, s_] != 0:
                    rows.append(3 * nd + r); cc.append(s_); vals.append(G[r, s_])
    T = sp.hstack([sp.csr_matrix((np.ones(interior.size), (interior, np.arange(interior.size))), shape=(n3, interior.size)),
                   sp.csr_matrix((vals, (rows, cc)), shape=(n3, 6))]).tocsc()
    Kr = (T.T @ K @ T).tocsc()
    rhs = np.zeros(Kr.shape[0]); rhs[-6:] = f6
    u = spla.spsolve(Kr, rhs)
    return u[-6:]

stat = {}
for nm in (8, 16):
    body = recentred_body(lf.truncated_body(raw_full, nm))
    prep = prepare_flexible_body(body, interface_names=["end_a", "end_b"])
    for clamp, load_at in (("end_a", "end_b"), ("end_b", "end_a")):
        rows = []
        for j in range(6):
            e = np.zeros(3); e[j % 3] = 1.0 if j < 3 else 1.0
            rows.append(exudyn_static(prep, clamp, load_at, e * (1e3 if j < 3 else 1e2), moment=j >= 3) / (1e3 if j < 3 else 1e2))
        C = np.array(rows).T
        stat[f"{nm}_clamp_{clamp}"] = np.diag(C).tolist()
        print(nm, "clamp", clamp, "compliance diag (exudyn)", np.array2string(np.diag(C), precision=5))
for clamp, load_at in (("end_a", "end_b"), ("end_b", "end_a")):
    C = np.array([fe_static(clamp, load_at, np.eye(6)[j]) for j in range(6)]).T
    stat[f"fe_clamp_{clamp}"] = np.diag(C).tolist()
    print("FE clamp", clamp, "compliance diag", np.array2string(np.diag(C), precision=5))
out["static_compliance_diag"] = stat
json.dump(out, open(f"benchmarks/results/2026-12-15-ffrfconv/linear_{PART}.json", "w"), indent=1)
