"""Seed-002 channels and energy balance from the vehicle's sampled rigid-body states (numpy:
the same contact laws as the compiled user functions, evaluated on the stored states)."""
from __future__ import annotations

import numpy as np

from flexland.physics import adapter_contact as ac
from flexland.physics import contact
from flexland.systems import sealaunch as sysdef


def cumtrapz(y, t):
    return np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))])


def _arr(e, n):
    return np.broadcast_to(np.asarray(e, float), (n,))


def pose_arrays(motion, t):
    """Launcher pose at the sample times as arrays: R (n,3,3), omega, origin, origin rate (n,3)."""
    n = t.size
    rot, omega, origin, origin_t = motion.pose(t)
    r = np.moveaxis(np.array([[_arr(e, n) for e in row] for row in rot]), (0, 1), (-2, -1))
    return (r, np.column_stack([_arr(c, n) for c in omega]),
            np.column_stack([_arr(c, n) for c in origin]),
            np.column_stack([_arr(c, n) for c in origin_t]))


def twist_angle(rel):
    """Twist about z of rotations ``rel`` (n,3,3): 2 atan2(q_z, q_w) of their quaternions,
    unwrapped over the run."""
    tr = rel[:, 0, 0] + rel[:, 1, 1] + rel[:, 2, 2]
    return np.unwrap(2.0 * np.arctan2(rel[:, 1, 0] - rel[:, 0, 1], 1.0 + tr), period=2 * np.pi)


def cycle_rate(t, y, period_s):
    """(y(t) - y(max(t - T, 0))) / T."""
    back = np.interp(np.maximum(t - period_s, t[0]), t, y)
    return (y - back) / period_s


def contact_histories(case, t, pos, vel, omega, rot_v, pose, body_points=None):
    """Per-contact states and forces over the run (the laws of flexland.physics.adapter_contact
    on the sampled states). ``body_points``: optional {kind: [(p, v), ...]} world positions and
    velocities of the contact points (a flexible vehicle); default rigid: p = x + R_V a,
    v = x' + omega x (R_V a). With ``pad.friction_model = "central"`` the pad points carry
    their normal forces only and one "pad_centre" entry the pad's friction."""
    rl, wl, o, o_t = pose
    # nested-list pose over arrays, the form the laws take
    lpose = ([[rl[:, i, j] for j in range(3)] for i in range(3)], [wl[:, i] for i in range(3)],
             [o[:, i] for i in range(3)], [o_t[:, i] for i in range(3)])
    to_cg = np.array([0.0, 0.0, case.vehicle.cg_height_m()])   # vehicle points from the CG
    points = {"adapter": sysdef.adapter_points_vehicle(case) - to_cg,
              "pad": sysdef.pad_points_vehicle(case) - to_cg,
              "pad_centre": -to_cg[None, :]}
    central = case.pad.friction_model == "central"
    a_cp, a_fp = case.adapters.normal(), case.adapters.friction()
    p_cp, p_fp = case.pad.normal(1.0 / len(points["pad"])), case.pad.friction()
    no_friction = ac.StepFrictionParams(0.0, 0.0, p_fp.static_transition_velocity_m_s,
                                        p_fp.dynamic_transition_velocity_m_s)
    out = []
    pad_normal = 0.0
    for kind in ("adapter", "pad", "pad_centre"):
        if kind == "pad_centre" and not central:
            continue
        for k, local in enumerate(points[kind]):
            if body_points is not None:
                p, v = body_points[kind][k]
            else:
                arm = rot_v @ local
                p, v = pos + arm, vel + np.cross(omega, arm)
            q, w = ac.relative_state([p[:, i] for i in range(3)], [v[:, i] for i in range(3)], lpose)
            cp = a_cp if kind == "adapter" else p_cp
            fp = a_fp if kind == "adapter" else (no_friction if central and kind == "pad" else p_fp)
            if kind == "adapter":
                f, nf, g, g_t, s = ac.adapter_force_local(q, w, case.guide_radius_m(), cp, fp)
            elif kind == "pad":
                f, nf, g, g_t, s = ac.pad_force_local(q, w, case.pad_height_m(), cp, fp)
                pad_normal = pad_normal + nf
            else:
                f, s = ac.pad_centre_friction_local(w, pad_normal, fp)
                nf, g, g_t = 0.0 * s, np.zeros_like(s), np.zeros_like(s)
            f_local = np.column_stack(f)
            f_world = np.einsum("nij,nj->ni", rl, f_local)
            v_launcher = o_t + np.cross(wl, p - o)
            f_t = f_local + nf[:, None] * _normal_dir(kind, q)   # the friction part
            friction_w = ac.dissipated_friction_power_w(s, pad_normal if kind == "pad_centre"
                                                        else nf, fp)
            out.append({"kind": kind, "p": p, "q": np.column_stack(q), "f_local": f_local,
                        "f_world": f_world, "normal": nf, "g": g, "g_t": g_t, "speed": s,
                        "f_t": f_t, "friction": np.linalg.norm(f_t, axis=1),
                        "elastic_j": contact.impact_elastic_energy_j(g, cp),
                        "diss_w": (nf - contact.impact_elastic_force_n(g, cp)) * g_t + friction_w,
                        "base_w": np.einsum("ni,ni->n", f_world, v_launcher)})
    return out


def _normal_dir(kind, q):
    """Unit vector along which the normal force acts on the vehicle (launcher axes), negated:
    adding normal * this to the force leaves the friction part."""
    if kind == "adapter":
        rho = np.hypot(q[0], q[1])
        return np.column_stack([q[0] / rho, q[1] / rho, 0.0 * rho])
    if kind == "pad_centre":
        return np.zeros((np.shape(q[0])[0], 3))
    return np.column_stack([0.0 * q[0], 0.0 * q[0], -1.0 + 0.0 * q[0]])


def channels(case, t, pos, vel, omega, rot_v, energy=None, body_points=None):
    """All channels of a run from the vehicle's CG position/velocity, world angular velocity and
    rotation matrix (n,3,3). Flexible vehicle: ``rot_v``/``omega`` of its floating frame (the
    base section), ``body_points`` the contact points' states and ``energy`` its
    {kinetic, gravity, strain, damping_w} histories (instead of the rigid-body terms)."""
    motion = case.vessel.motion()
    pose = pose_arrays(motion, t)
    rl, wl, o, _ = pose
    contacts = contact_histories(case, t, pos, vel, omega, rot_v, pose, body_points)
    ch = {}
    rel = np.einsum("nji,njk->nik", rl, rot_v)
    ch["roll"] = twist_angle(rel)
    ch["roll_rate"] = np.einsum("nji,nj->ni", rl, omega - wl)[:, 2]
    ch["roll_cycle_rate"] = cycle_rate(t, ch["roll"], case.vessel.period_s)
    a, b, _, _ = motion.angles(t)
    ch["vessel_roll"], ch["vessel_pitch"] = _arr(a, t.size), _arr(b, t.size)
    ax_v, ax_l = rot_v[:, :, 2], rl[:, :, 2]
    ch["vehicle_tilt"] = np.arctan2(np.linalg.norm(np.cross(ax_v, ax_l), axis=1),
                                    np.einsum("ni,ni->n", ax_v, ax_l))
    q_cg = np.einsum("nji,nj->ni", rl, pos - o)
    ch["cg_offset_x"], ch["cg_offset_y"] = q_cg[:, 0], q_cg[:, 1]
    ch["cg_path_x"], ch["cg_path_y"] = pos[:, 0], pos[:, 1]
    adapters = [c for c in contacts if c["kind"] == "adapter"]
    pads = [c for c in contacts if c["kind"] in ("pad", "pad_centre")]
    for i, c in enumerate(adapters):
        ch[f"adapter_force_{i + 1}"] = c["normal"]
        ch[f"adapter_friction_{i + 1}"] = c["friction"]
    ch["adapter_force_max"] = np.max([c["normal"] for c in adapters], axis=0)
    ch["pad_force"] = sum(c["normal"] for c in pads)
    ch["pad_friction"] = np.linalg.norm(sum(c["f_t"] for c in pads), axis=1)
    for name, group in (("pad_friction_torque", pads), ("adapter_friction_torque", adapters)):
        ch[name] = sum(np.cross(c["q"], c["f_t"])[:, 2] for c in group)
    slipping = [c for c in pads if c["kind"] == "pad_centre"] or pads
    ch["pad_slip_speed"] = np.max([c["speed"] for c in slipping], axis=0)
    ch["adapter_slip_speed"] = np.max([c["speed"] for c in adapters], axis=0)
    # energy: kinetic + gravity + contact elastic + dissipated - base work - wind work
    v_ = case.vehicle
    g = case.environment.gravity_m_s2
    inertia = np.diag([v_.inertia_xx_kg_m2, v_.inertia_yy_kg_m2, v_.inertia_zz_kg_m2])
    wb = np.einsum("nji,nj->ni", rot_v, omega)
    elastic = sum(c["elastic_j"] for c in contacts) - (pos - pos[0]) @ wind_vector(case)
    power = sum(c["diss_w"] for c in contacts)
    if energy is None:
        kinetic = 0.5 * v_.mass_kg * np.einsum("ni,ni->n", vel, vel) \
            + 0.5 * np.einsum("ni,ij,nj->n", wb, inertia, wb)
        potential = v_.mass_kg * g * pos[:, 2] + elastic
    else:
        kinetic = energy["kinetic"]
        potential = energy["gravity"] + energy["strain"] + elastic
        power = power + energy["damping_w"]
        ch["energy_strain"] = energy["strain"]
    dissipated = cumtrapz(power, t)
    base = cumtrapz(sum(c["base_w"] for c in contacts), t)
    total = kinetic + potential + dissipated - base
    ch["energy_kinetic"], ch["energy_potential"] = kinetic, potential
    ch["energy_dissipated"], ch["energy_base_work"] = dissipated, base
    ch["energy_error"] = total - total[0]
    return {k: ch[k] for k in sysdef.CHANNEL_UNITS if k in ch}


def wind_vector(case) -> np.ndarray:
    e = case.environment
    az = np.radians(e.wind_direction_deg)
    return e.wind_force_n * np.array([np.cos(az), np.sin(az), 0.0])
