"""ffrfconv: MarkerSuperElementRigid (restricted basis) of the aux beam at end_b vs the least-squares
rigid fit of the full FE basis, per mode (position, rotation, velocity; prints one row per mode).

    FLEXLAND_CACHE_DIR=... python benchmarks/ffrf_marker_kinematics.py
"""
import numpy as np, exudyn as exu, exudyn.itemInterface as eii, sys
from flexland.case import load_case
from flexland.engine.exudyn import lander_flexible as lf
from flexland.engine.exudyn.lander_legs import leg_layout
from flexland.engine.exudyn.ffrf import add_flexible_body, prepare_flexible_body, recentred_body
from flexland.engine.exudyn.ffrf_invariants import fit_interface_rigid_motion
from flexland.systems import rlv_lander as sysdef

case = load_case("cases/rlv_all_legs.toml")
rot, trans = sysdef.vehicle_pose(case)
lay = leg_layout(case, 0, rot, trans)
L = float(np.linalg.norm(lay["F"] - lay["B"]))
raw_full = lf.reduced_leg_body(case, "aux_beam_part", L)
print("L", L, "modes", raw_full.mode_basis.shape, "nstatic", raw_full.n_static_modes)
for nm in (8,):
    body = recentred_body(lf.truncated_body(raw_full, nm))
    prep = prepare_flexible_body(body, interface_names=["end_a", "end_b"])
    fb = fit_interface_rigid_motion(body.nodes_m, body.mode_basis, body.interface("end_b").node_indices)
    m = body.mode_basis.shape[1]
    for j in range(m):
        q = np.zeros(m); q[j] = 1e-6
        sc = exu.SystemContainer(); mbs = sc.AddSystem()
        h = add_flexible_body(mbs, prep, initial_modal_coordinates=q, initial_modal_velocities=q*1e3)
        mk = h.marker("end_b")
        mbs.Assemble()
        p = np.array(mbs.GetMarkerOutput(mk, exu.OutputVariableType.Position, exu.ConfigurationType.Initial))
        R = np.array(mbs.GetMarkerOutput(mk, exu.OutputVariableType.RotationMatrix, exu.ConfigurationType.Initial)).reshape(3,3)
        w = np.array(mbs.GetMarkerOutput(mk, exu.OutputVariableType.AngularVelocity, exu.ConfigurationType.Initial))
        v = np.array(mbs.GetMarkerOutput(mk, exu.OutputVariableType.Velocity, exu.ConfigurationType.Initial))
        th = np.array([R[2,1]-R[1,2], R[0,2]-R[2,0], R[1,0]-R[0,1]])/2
        ref = fb.reference_point_m
        print(j, "dpos", np.round((p-ref)/1e-6 - fb.translation[:, j], 9), "rot/eps", np.round(th/1e-6, 5), "fit", np.round(fb.rotation[:, j], 5),
              "omega/1e-3", np.round(w/1e-3, 5), "v", np.round(v/1e-3 - fb.translation[:, j], 6))
