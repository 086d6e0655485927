"""Compiled force path of the seed-002 model: all adapter and launchpad contacts in one kernel.

Why not exudyn symbolic functions: exudyn's symbolic user functions evaluate an expression
*tree* without common subexpressions, and the contact law in the moving launcher frame
reuses its intermediates (the vessel pose, the radial distance, the slip speed) many times;
the recorded tree of one adapter has ~10^6 nodes and takes 16 ms per evaluation, against
87 us for the numpy law (measured, ``force_path = "symbolic"`` vs ``"python"``). So the
compiled path (``force_path = "compiled"``) sums all contacts into one force and torque at the
vehicle CG, returned by one ``ObjectConnectorRigidBodySpringDamper`` user function, with the
law written once more in scalar form and compiled by numba (pulled in by the project's
dependencies; without numba the same function runs as plain Python). The kernel mirrors
:mod:`flexland.physics.adapter_contact` term by term; tests/systems/test_sealaunch_model.py
checks it against that numpy law to round-off, on random states.

Connector convention (checked in that test): marker 0 on the ground at the initial CG with
identity axes, marker 1 on the vehicle at its CG; the user function receives the CG
displacement and velocity (world), the Tait-Bryan xyz angles of the vehicle rotation
(R = Rx Ry Rz) and its world angular velocity, and returns f such that the vehicle receives
-f (force at the CG, world) and -f[3:] (torque, world).
"""
from __future__ import annotations

import math

import numpy as np

try:  # numba comes with the dependencies (dtwalign); plain Python if it is missing
    import numba

    _jit = numba.njit(cache=True)
    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - exercised only without numba
    def _jit(f):
        return f
    HAVE_NUMBA = False

KIND_ADAPTER, KIND_PAD, KIND_PAD_NORMAL = 0, 1, 2  # pad point with friction / normal only
SPEED_EPS_M_S = 1e-12  # as flexland.physics.adapter_contact


@_jit
def _step(x, x0, h0, x1, h1):
    u = (x - x0) / (x1 - x0)
    u = min(max(u, 0.0), 1.0)
    return h0 + (h1 - h0) * u * u * (3.0 - 2.0 * u)


@_jit
def _normal(g, g_t, k, e, dmax, c):
    gp = max(g, 0.0)
    return max(k * gp ** e + _step(gp, 0.0, 0.0, dmax, c) * g_t, 0.0)


@_jit
def _mu(s, mus, mud, vs, vd):
    return _step(s, -vs, -mus, vs, mus) + _step(s, vs, 0.0, vd, mud - mus)


@_jit
def _ramp(t, tr):
    if tr <= 0.0:
        return 1.0, 0.0
    u = min(max(t / tr, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u) / tr


@_jit
def contact_wrench(t, dx, dy, dz, r1, r2, r3, vx, vy, vz, wx, wy, wz, cg0, pts, kinds, cpar,
                   motion):
    """Summed contact force and torque on the vehicle at its CG (world), returned negated.

    cg0 (3): CG at t = 0; pts (n + 1, 3): contact points from the CG in vehicle axes, the
    last one the base centre; kinds (n): 0 adapter, 1 pad point with its own friction, 2 pad
    point carrying its normal force only (its friction then acts once, at the base centre,
    from the centre's slip and the summed normal force: ``pad.friction_model = "central"``);
    cpar (2, 9): adapters / pad [k, e, dmax, c, mu_s, mu_d, V_s, V_d, geometry] (geometry:
    guideway radius, pad height); motion (10): roll amp, pitch amp, omega, roll phase, pitch
    phase, ramp time, heave amp, heave phase."""
    # vehicle rotation R = Rx(r1) Ry(r2) Rz(r3)
    c1, s1, c2, s2, c3, s3 = math.cos(r1), math.sin(r1), math.cos(r2), math.sin(r2), \
        math.cos(r3), math.sin(r3)
    v00, v01, v02 = c2 * c3, -c2 * s3, s2
    v10, v11, v12 = c1 * s3 + s1 * s2 * c3, c1 * c3 - s1 * s2 * s3, -s1 * c2
    v20, v21, v22 = s1 * s3 - c1 * s2 * c3, s1 * c3 + c1 * s2 * s3, c1 * c2
    x, y, z = cg0[0] + dx, cg0[1] + dy, cg0[2] + dz
    # vessel pose: R_L = Ry(b) Rx(a), omega_L, origin (heave)
    ramp, ramp_t = _ramp(t, motion[5])
    w = motion[2]
    sa_, ca_ = math.sin(w * t + motion[3]), math.cos(w * t + motion[3])
    sb_, cb_ = math.sin(w * t + motion[4]), math.cos(w * t + motion[4])
    a = motion[0] * ramp * sa_
    a_t = motion[0] * (ramp_t * sa_ + ramp * w * ca_)
    b = motion[1] * ramp * sb_
    b_t = motion[1] * (ramp_t * sb_ + ramp * w * cb_)
    sh, ch = math.sin(w * t + motion[7]), math.cos(w * t + motion[7])
    oz = motion[6] * ramp * sh
    oz_t = motion[6] * (ramp_t * sh + ramp * w * ch)
    sa, ca, sb, cb = math.sin(a), math.cos(a), math.sin(b), math.cos(b)
    l00, l01, l02 = cb, sb * sa, sb * ca
    l10, l11, l12 = 0.0, ca, -sa
    l20, l21, l22 = -sb, cb * sa, cb * ca
    ox_, oy_, oz_ = a_t * cb, b_t, -a_t * sb
    fx = fy = fz = mx = my = mz = 0.0
    n_central = 0.0
    for k in range(kinds.shape[0] + 1):
        kk = kinds[k] if k < kinds.shape[0] else -1
        if kk == -1 and n_central == 0.0:
            break
        # contact point and its velocity (world)
        ax = v00 * pts[k, 0] + v01 * pts[k, 1] + v02 * pts[k, 2]
        ay = v10 * pts[k, 0] + v11 * pts[k, 1] + v12 * pts[k, 2]
        az = v20 * pts[k, 0] + v21 * pts[k, 1] + v22 * pts[k, 2]
        px, py, pz = x + ax, y + ay, z + az
        pvx = vx + wy * az - wz * ay
        pvy = vy + wz * ax - wx * az
        pvz = vz + wx * ay - wy * ax
        # relative to the launcher: q = R_L^T (p - O), w = R_L^T (v - O' - omega_L x (p - O))
        rx, ry, rz = px, py, pz - oz
        sx = pvx - (oy_ * rz - oz_ * ry)
        sy = pvy - (oz_ * rx - ox_ * rz)
        sz = pvz - oz_t - (ox_ * ry - oy_ * rx)
        q0 = l00 * rx + l10 * ry + l20 * rz
        q1 = l01 * rx + l11 * ry + l21 * rz
        q2 = l02 * rx + l12 * ry + l22 * rz
        w0 = l00 * sx + l10 * sy + l20 * sz
        w1 = l01 * sx + l11 * sy + l21 * sz
        w2 = l02 * sx + l12 * sy + l22 * sz
        row = 0 if kk == KIND_ADAPTER else 1
        kc, ec, dm, cc = cpar[row, 0], cpar[row, 1], cpar[row, 2], cpar[row, 3]
        mus, mud, vs, vd, geo = cpar[row, 4], cpar[row, 5], cpar[row, 6], cpar[row, 7], cpar[row, 8]
        if kk == KIND_ADAPTER:
            rho = math.sqrt(q0 * q0 + q1 * q1)
            n0, n1 = q0 / rho, q1 / rho
            g = rho - geo
            g_t = n0 * w0 + n1 * w1
            t0, t1, t2 = w0 - g_t * n0, w1 - g_t * n1, w2
            nf = _normal(g, g_t, kc, ec, dm, cc)
            spd = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2 + SPEED_EPS_M_S * SPEED_EPS_M_S)
            sc = -_mu(spd, mus, mud, vs, vd) * nf / spd
            f0, f1, f2 = -nf * n0 + sc * t0, -nf * n1 + sc * t1, sc * t2
        elif kk == -1:          # the base centre: friction of the whole pad, no normal
            spd = math.sqrt(w0 * w0 + w1 * w1 + SPEED_EPS_M_S * SPEED_EPS_M_S)
            sc = -_mu(spd, mus, mud, vs, vd) * n_central / spd
            f0, f1, f2 = sc * w0, sc * w1, 0.0
        else:
            g = geo - q2
            g_t = -w2
            nf = _normal(g, g_t, kc, ec, dm, cc)
            if kk == KIND_PAD_NORMAL:
                n_central += nf
                f0, f1, f2 = 0.0, 0.0, nf
            else:
                spd = math.sqrt(w0 * w0 + w1 * w1 + SPEED_EPS_M_S * SPEED_EPS_M_S)
                sc = -_mu(spd, mus, mud, vs, vd) * nf / spd
                f0, f1, f2 = sc * w0, sc * w1, nf
        # back to world, summed at the CG
        gx = l00 * f0 + l01 * f1 + l02 * f2
        gy = l10 * f0 + l11 * f1 + l12 * f2
        gz = l20 * f0 + l21 * f1 + l22 * f2
        fx += gx
        fy += gy
        fz += gz
        mx += ay * gz - az * gy
        my += az * gx - ax * gz
        mz += ax * gy - ay * gx
    return -fx, -fy, -fz, -mx, -my, -mz


def kernel_data(case) -> tuple:
    """(cg0, pts, kinds, cpar, motion) arrays of a case for :func:`contact_wrench`."""
    from flexland.systems import sealaunch as sysdef

    cg_h = case.vehicle.cg_height_m()
    a_pts = sysdef.adapter_points_vehicle(case) - [0.0, 0.0, cg_h]
    p_pts = sysdef.pad_points_vehicle(case) - [0.0, 0.0, cg_h]
    centre = np.array([[0.0, 0.0, -cg_h]])
    pts = np.ascontiguousarray(np.vstack([a_pts, p_pts, centre]), dtype=np.float64)
    pad_kind = KIND_PAD if case.pad.friction_model == "distributed" else KIND_PAD_NORMAL
    kinds = np.array([KIND_ADAPTER] * len(a_pts) + [pad_kind] * len(p_pts), dtype=np.int64)
    rows = []
    for cset, share, geo in ((case.adapters, 1.0, case.guide_radius_m()),
                             (case.pad, 1.0 / len(p_pts), case.pad_height_m())):
        cp, fp = cset.normal(share), cset.friction()
        rows.append([cp.stiffness_n_m_r, cp.exponent, cp.full_damping_penetration_m,
                     cp.max_damping_n_s_m, fp.static_coefficient, fp.dynamic_coefficient,
                     fp.static_transition_velocity_m_s, fp.dynamic_transition_velocity_m_s, geo])
    m = case.vessel.motion()
    motion = np.array([m.roll_amplitude_rad, m.pitch_amplitude_rad, m.omega_rad_s,
                       m.roll_phase_rad, m.pitch_phase_rad, m.ramp_time_s,
                       m.heave_amplitude_m, m.heave_phase_rad, 0.0, 0.0])
    cg0 = np.array([0.0, 0.0, sysdef.initial_base_height_m(case) + cg_h])
    return cg0, pts, kinds, np.array(rows, dtype=np.float64), motion
