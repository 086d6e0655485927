"""Independent solution of the seed-002 rigid-vehicle model with scipy's ``solve_ivp``.

Another formulation and integrator than the exudyn model: Newton-Euler equations of the
vehicle in unit-quaternion form (body-frame angular velocity), integrated by an implicit BDF
method with error control, the contact forces summed from the numpy laws of
:mod:`flexland.physics.adapter_contact` (vectorised over the contact points), not from the
compiled kernel. It shares with the exudyn model only the laws, the geometry of
:mod:`flexland.systems.sealaunch` and the numpy channel post-processing; the tests compare the
two on roll, axis orbit and adapter forces.

    m x'' = F + m g + F_wind,   J w' = tau_b - w x J w,   q' = 1/2 q (x) (0, w)
"""
from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from flexland.engine.exudyn.sealaunch_channels import channels  # numpy only, no exudyn
from flexland.errors import UserInputError
from flexland.physics import adapter_contact as ac
from flexland.results import Result
from flexland.systems import sealaunch as sysdef


def _quat_matrix(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def contact_force_torque(case, t, x, v, rot, omega):
    """Sum of all contact forces on the vehicle (world) and their torque about the CG."""
    pose = case.vessel.motion().pose(t)
    cg_h = np.array([0.0, 0.0, case.vehicle.cg_height_m()])
    total_f, total_m = np.zeros(3), np.zeros(3)
    central = case.pad.friction_model == "central"
    pad_pts = sysdef.pad_points_vehicle(case)
    groups = (("adapter", sysdef.adapter_points_vehicle(case)), ("pad", pad_pts))
    pad_normal = 0.0
    for kind, local in groups:
        arm = rot @ (local - cg_h).T                       # (3, k)
        p = x[:, None] + arm
        pv = v[:, None] + np.cross(omega, arm.T).T
        q, w = ac.relative_state(list(p), list(pv), pose)
        if kind == "adapter":
            f, *_ = ac.adapter_force_local(q, w, case.guide_radius_m(), case.adapters.normal(),
                                           case.adapters.friction())
        else:
            fp = case.pad.friction()
            if central:
                fp = ac.StepFrictionParams(0.0, 0.0, fp.static_transition_velocity_m_s,
                                           fp.dynamic_transition_velocity_m_s)
            f, nf, *_ = ac.pad_force_local(q, w, case.pad_height_m(),
                                           case.pad.normal(1.0 / len(local)), fp)
            pad_normal = float(np.sum(nf))
        fw = np.array(ac.world_force(f, pose), float)   # (3, k)
        total_f += fw.sum(axis=1)
        total_m += np.cross(arm.T, fw.T).sum(axis=0)
    if central and pad_normal > 0.0:                     # the pad's friction at the base centre
        arm = rot @ (-cg_h)
        q, w = ac.relative_state(list(x + arm), list(v + np.cross(omega, arm)), pose)
        f, _ = ac.pad_centre_friction_local(w, pad_normal, case.pad.friction())
        fw = np.array(ac.world_force(f, pose), float)
        total_f += fw
        total_m += np.cross(arm, fw)
    return total_f, total_m


def rhs(case):
    v_ = case.vehicle
    m = v_.mass_kg
    inertia = np.diag([v_.inertia_xx_kg_m2, v_.inertia_yy_kg_m2, v_.inertia_zz_kg_m2])
    inv_inertia = np.linalg.inv(inertia)
    gravity = np.array([0.0, 0.0, -case.environment.gravity_m_s2])
    az = np.radians(case.environment.wind_direction_deg)
    wind = case.environment.wind_force_n * np.array([np.cos(az), np.sin(az), 0.0])

    def f(t, y):
        x, v, q, wb = y[0:3], y[3:6], y[6:10], y[10:13]
        rot = _quat_matrix(q)
        force, torque = contact_force_torque(case, t, x, v, rot, rot @ wb)
        acc = force / m + gravity + wind / m
        wb_t = inv_inertia @ (rot.T @ torque - np.cross(wb, inertia @ wb))
        qw, qx, qy, qz = q
        ox, oy, oz = wb
        q_t = 0.5 * np.array([-qx * ox - qy * oy - qz * oz, qw * ox + qy * oz - qz * oy,
                              qw * oy + qz * ox - qx * oz, qw * oz + qx * oy - qy * ox])
        return np.concatenate([v, acc, q_t, wb_t])
    return f


def initial_state(case) -> np.ndarray:
    cg = sysdef.initial_base_height_m(case) + case.vehicle.cg_height_m()
    return np.array([0.0, 0.0, cg, 0, 0, 0, 1.0, 0, 0, 0, 0, 0, 0])


def simulate(case, model: str = "rigid", progress: bool = False, options: dict | None = None) -> Result:
    if model != "rigid":
        raise UserInputError(f"--model {model!r}: the scipy engine offers 'rigid' for sealaunch")
    opts = {"rtol": 1e-8, "atol": 1e-11, "method": "BDF", **(options or {})}
    sim = case.simulation
    t0 = time.perf_counter()
    sol = solve_ivp(rhs(case), (0.0, sim.end_time_s), initial_state(case), method=opts["method"],
                    rtol=opts["rtol"], atol=opts["atol"], dense_output=True,
                    max_step=10 * sim.output_step_s)
    wall = time.perf_counter() - t0
    if not sol.success:
        raise RuntimeError(f"scipy reference integration failed: {sol.message}")
    n = int(round(sim.end_time_s / sim.output_step_s)) + 1
    t = np.linspace(0.0, sim.end_time_s, n)
    y = sol.sol(t)
    rot = np.array([_quat_matrix(q) for q in y[6:10].T])
    omega = np.einsum("nij,nj->ni", rot, y[10:13].T)
    chans = channels(case, t, y[0:3].T, y[3:6].T, omega, rot)
    meta = {"engine": "scipy", "model": "rigid", "method": opts["method"], "rtol": opts["rtol"],
            "wall_time_s": wall, "n_rhs_evaluations": int(sol.nfev),
            "energy_scale_j": sysdef.vessel_kinetic_energy_scale_j(case)}
    return Result(t, chans, {}, meta)
