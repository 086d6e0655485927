"""Independent truth model of the seed-001 multibody lander on flat ground (engine scipy,
model ``reduced_rigid``): the exudyn rigid model's physics in another formulation and with
another integrator, for synthetic diagnosis campaigns.

On flat ground the rigid multibody lander (:mod:`flexland.engine.exudyn.vrd_lander`) is
symmetric under the 120-degree turn of its three legs: the structure translates along the
vertical, never tilts or yaws (the legs' joint reactions cancel), and the three legs turn
alike. Its 3-D motion reduces exactly to two coordinates, the structure COM height Z and the
leg rotation theta (the same rest rotation theta_0 as the multibody model), derived here by
Lagrange's equations in the leg plane (radial x, vertical z), one third of the lander:

    leg axis psi = phi_axis - theta below the horizontal; joint at (r, Z + h_j);
    leg COM G at d_G on the axis, pad centre P at d on it, contact point C = P - rho z
    T = 1/2 (M/3 + m_a) Z'^2 + m_a d_G cos(psi) Z' theta' + 1/2 (m_a d_G^2 + I_n) theta'^2
    M11 Z'' + M12 theta'' = Q_Z - m_a d_G sin(psi) theta'^2,  M12 Z'' + M22 theta'' = Q_theta
    Q_Z = N - (M/3 + m_a) g,
    Q_theta = N d cos(psi) + F_t (d sin(psi) + rho) - m_a g d_G cos(psi)
              - M_vrd(theta) - M_cover(theta, theta') - M_ratchet(theta, theta', lock)

with N the eq-11 soil force on the penetration rho - z_P (the multibody model's ramped
damper), F_t the regularised eq-12 friction against the contact point's radial slip
theta' (d sin(psi) + rho), the VRD torque law of ``vrd.torque_law``. The ratchet lock (last
tooth passed) is a discrete state advanced by root-finding events (theta crossing the next
tooth), where the multibody model advances it in a pre-step function. Integration: Radau
(implicit, error-controlled; exudyn uses generalized-alpha with adaptive steps), the
dissipated energy integrated as a state. The soil law is the case's, so a truth campaign sets
any soil (exponent delta included) through dotted case keys.
"""
from __future__ import annotations

import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from flexland.errors import UserInputError
from flexland.physics import soil as soil_law
from flexland.results import Result
from flexland.systems import vrd_lander as sysdef

MODEL = "reduced_rigid"


def parameters(case: sysdef.VrdCase) -> dict:
    pad = sysdef.pad_geometry(case)
    return {"M3": case.structure.total_mass_kg() / sysdef.N_LEGS, "ma": case.leg.mass_kg,
            "I": case.leg.inertia_normal_kg_m2, "dG": case.leg.com_distance_m,
            "d": pad["centre_distance_m"], "rho": pad["radius_m"],
            "phia": pad["axis_rest_angle_rad"], "hj": case.structure.joint_height_m,
            "g": case.drop.gravity_m_s2, "soil": case.soil.params(),
            "stop": sysdef.cover_stop(case), "ratchet": case.ratchet.params(),
            "ratchet_on": bool(case.ratchet.enabled), "theta0": sysdef.rest_rotation_rad(case)}


def make_rhs(case: sysdef.VrdCase):
    """(f(t, y, lock), forces(y, lock), p) with y = [Z, theta, Z', theta', D] (D: energy
    dissipated by one third)."""
    p = parameters(case)
    torque, _ = sysdef.leg_torque_laws(case)
    ma, inertia, dg, d, rho, g = p["ma"], p["I"], p["dG"], p["d"], p["rho"], p["g"]
    m11, m22 = p["M3"] + ma, ma * dg * dg + inertia
    sp, stop, rp, ratchet_on = p["soil"], p["stop"], p["ratchet"], p["ratchet_on"]

    def forces(y, lock):
        z, th, zd, thd = float(y[0]), float(y[1]), float(y[2]), float(y[3])
        psi = p["phia"] - th
        c, s = math.cos(psi), math.sin(psi)
        zp = z + p["hj"] - d * s
        pen, pen_rate = rho - zp, -(zd + d * c * thd)
        normal = float(soil_law.normal_force_n(pen, pen_rate, sp))
        slip = thd * (d * s + rho)
        speed = math.sqrt(slip * slip + soil_law.SLIP_EPS_M_S ** 2)
        mu = float(soil_law.friction_magnitude_coefficient(speed, sp))
        ft = -mu * normal * slip / speed
        m_vrd = float(torque(th))
        m_stop = float(soil_law.stop_torque_n_m(th, thd, 0.0, stop))
        power = ((normal - float(soil_law.elastic_force_n(pen, sp))) * pen_rate + mu * normal * speed
                 + float(soil_law.stop_power_w(th, thd, 0.0, stop)))
        m_ratchet = 0.0
        if ratchet_on:
            m_ratchet = float(soil_law.ratchet_torque_n_m(th, thd, lock, rp))
            power += float(soil_law.ratchet_power_w(th, thd, lock, rp))
        return {"c": c, "s": s, "normal": normal, "friction": ft, "vrd": m_vrd, "pen": pen,
                "torque": m_vrd + m_stop + m_ratchet, "power": power}

    def f(t, y, lock):
        fr = forces(y, lock)
        c, s, thd = fr["c"], fr["s"], float(y[3])
        m12 = ma * dg * c
        qz = fr["normal"] - m11 * g - ma * dg * s * thd * thd
        qt = fr["normal"] * d * c + fr["friction"] * (d * s + rho) - ma * g * dg * c - fr["torque"]
        det = m11 * m22 - m12 * m12
        return [y[2], thd, (m22 * qz - m12 * qt) / det, (m11 * qt - m12 * qz) / det, fr["power"]]

    return f, forces, p


def initial_state(case: sysdef.VrdCase, p: dict) -> list:
    th0 = p["theta0"]
    z0 = p["rho"] - p["hj"] + p["d"] * math.sin(p["phia"] - th0)  # lowest pad point on z = 0
    return [z0, th0, -case.drop.touchdown_velocity_m_s(), 0.0, 0.0]


def simulate(case: sysdef.VrdCase, model: str = MODEL, progress: bool = False,
             options: dict | None = None) -> Result:
    if case.drop.slope_deg != 0.0:
        raise UserInputError(f"key 'drop.slope_deg' = {case.drop.slope_deg!r}: model {MODEL} (the "
                             "multibody lander reduced by its flat-ground symmetry) needs 0")
    opts = {"rtol": 1e-8, "atol": 1e-10, **dict(options or {})}
    f, forces, p = make_rhs(case)
    rp = p["ratchet"]
    sim = case.simulation
    t_end = sim.end_time_s
    y = np.asarray(initial_state(case, p), float)
    lock, t_now = 0.0, 0.0
    segments = []  # (t0, t1, dense solution, lock)
    wall0 = time.perf_counter()
    nfev = 0
    while t_now < t_end - 1e-12:
        events = []
        if p["ratchet_on"]:
            def tooth(t, yy, lk, target=lock + rp.pitch_rad):  # the next tooth passes the pawl
                return yy[1] - target
            tooth.terminal, tooth.direction = True, 1.0
            events.append(tooth)
        sol = solve_ivp(f, (t_now, t_end), y, method="Radau", rtol=opts["rtol"], atol=opts["atol"],
                        dense_output=True, max_step=sim.step_s * 10, args=(lock,),
                        events=events or None)
        nfev += int(sol.nfev)
        if not sol.success:
            raise RuntimeError(f"{MODEL}: integration failed: {sol.message}")
        segments.append((t_now, float(sol.t[-1]), sol.sol, lock))
        t_now, y = float(sol.t[-1]), sol.y[:, -1].copy()
        if sol.status == 1:  # a tooth passed: the pawl now locks there
            lock = float(soil_law.ratchet_lock_rad(y[1] + 1e-12, rp))
    wall = time.perf_counter() - wall0
    n = round(t_end / sim.output_step_s) + 1
    t = np.linspace(0.0, t_end, n)
    ys = np.empty((5, n))
    locks = np.empty(n)
    for k, (a, b, dense, lk) in enumerate(segments):
        sel = (t >= a) & ((t <= b) if k == len(segments) - 1 else (t < b))
        if np.any(sel):
            ys[:, sel] = dense(t[sel])
            locks[sel] = lk
    chans = channels(case, t, ys, locks, f, forces, p)
    meta = {"engine": "scipy", "model": MODEL, "method": "Radau", "rtol": opts["rtol"],
            "wall_time_s": wall, "n_rhs_evaluations": nfev, "ratchet_segments": len(segments)}
    return Result(t, chans, {}, meta)


def channels(case, t, y, locks, f, forces, p) -> dict:
    """The lander's channels (3 x one third; the three legs alike)."""
    _, potential_vrd = sysdef.leg_torque_laws(case)
    acc = np.array([f(tt, yy, lk)[2] for tt, yy, lk in zip(t, y.T, locks)])
    fr = [forces(yy, lk) for yy, lk in zip(y.T, locks)]
    normal = np.array([x["normal"] for x in fr])
    friction = np.abs([x["friction"] for x in fr])
    torque = np.array([x["vrd"] for x in fr])
    pen = np.array([x["pen"] for x in fr])
    z, th, zd, thd, dissipated = y
    psi = p["phia"] - th
    m3, ma, dg, g = p["M3"], p["ma"], p["dG"], p["g"]
    kinetic = 0.5 * m3 * zd ** 2 + 0.5 * ma * (zd ** 2 + 2 * zd * thd * dg * np.cos(psi) + dg * dg * thd ** 2) \
        + 0.5 * p["I"] * thd ** 2
    potential = (m3 * g * z + ma * g * (z + p["hj"] - dg * np.sin(psi)) + potential_vrd(th)
                 + soil_law.stop_energy_j(th, 0.0, p["stop"]) + soil_law.elastic_energy_j(pen, p["soil"]))
    if p["ratchet_on"]:
        potential = potential + soil_law.stop_energy_j(th, locks, p["ratchet"].stop)
    return symmetric_channels(case, t, acc, normal, friction, torque, th, z, zd,
                              kinetic, potential, dissipated, pen)


def symmetric_channels(case, t, acc, normal, friction, torque, th, height, zd,
                       kinetic, potential, dissipated, penetration) -> dict:
    """The system's channels of a symmetric (all legs alike) solution: per-leg families
    repeat one leg's values; energies of one leg's share times the leg count."""
    k3 = float(sysdef.N_LEGS)
    total = k3 * (kinetic + potential + dissipated)
    cut = case.output.lowpass_hz
    out = {"accel": acc, "accel_lowpass": sysdef.gaussian_lowpass(t, acc, cut)}
    normal_lp = sysdef.gaussian_lowpass(t, normal, cut)
    for i in range(1, sysdef.N_LEGS + 1):
        out[f"leg_rotation_{i}"] = th
        out[f"vrd_torque_{i}"] = torque
        out[f"contact_force_{i}"] = normal
        out[f"contact_force_lowpass_{i}"] = normal_lp
        out[f"friction_force_{i}"] = friction
        out[f"pad_sinkage_{i}"] = np.maximum(penetration, 0.0)
    out["structure_height"] = height
    out["structure_vertical_velocity"] = zd
    out["energy_kinetic"] = k3 * kinetic
    out["energy_potential"] = k3 * potential
    out["energy_dissipated"] = k3 * dissipated
    out["energy_error"] = total - total[0]
    return out
