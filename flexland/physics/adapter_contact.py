"""Seed 002 contacts: adapter-guideway and vehicle-launchpad, normal law eq 14 with the
friction law eq 15, and the contact kinematics in the moving launcher frame.

Normal force (eq 14, ADAMS IMPACT): ``F_n = max(0, k g^e + STEP(g, 0, 0, d_max, c) g')``,
:func:`flexland.physics.contact.impact_force_n` (never pulls; the damping ramps in over the
"maximum penetration depth" d_max = 0.1 mm of Table 3).

Friction (eq 15, ADAMS contact friction), signed coefficient of the slip velocity V:

* ``|V| <= V_s``: ``STEP(V, -V_s, mu_s, V_s, -mu_s)``: through 0 at V = 0 with slope
  -1.5 mu_s / V_s (regularised stiction: any tangential load below mu_s N is carried at a
  slip speed below V_s), -mu_s at V = V_s;
* ``V_s < |V| < V_d``: ``-STEP(|V|, V_s, mu_s, V_d, mu_d) sign(V)``;
* ``|V| >= V_d``: ``-mu_d sign(V)``.

This differs from seed 000's eq 7 (:mod:`flexland.physics.friction`), whose coefficient
rises from 0 with zero slope (no stiction band), hence a module of its own. Eq 15 as
printed writes the middle branch as ``step(|V|, V_d, mu_d, V_s, mu_s)`` and Table 3 gives
V_s = 0.3 mm/s > V_d = 0.25 mm/s, both contrary to the paper's own definitions (V_s the
largest speed of static friction, V_d the smallest of dynamic friction, so V_s < V_d); the
law requires V_s < V_d and the cases read Table 3's two speeds as swapped (V_s = 0.25 mm/s,
V_d = 0.3 mm/s), which keeps every branch continuous.

In 2-D (slip vector v_t) the force is ``-m(|v_t|) N v_t / |v_t|`` with
``m(s) = |mu(s)|``; m(s)/s is finite at 0 (1.5 mu_s / V_s), so the direction only needs a
0/0 guard. All functions are branch-free in the ``xp`` namespace (numpy or exudyn symbolic).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexland.physics import contact
from flexland.physics.mathops import step_cubic

SPEED_EPS_M_S = 1e-12  # guards 0/0 in v_t / |v_t| (m(s)/s is finite, so no smoothing)


@dataclass(frozen=True)
class StepFrictionParams:
    static_coefficient: float  # mu_s
    dynamic_coefficient: float  # mu_d
    static_transition_velocity_m_s: float  # V_s
    dynamic_transition_velocity_m_s: float  # V_d (> V_s)

    def __post_init__(self):
        if not self.dynamic_transition_velocity_m_s > self.static_transition_velocity_m_s > 0:
            raise ValueError("eq 15 needs 0 < V_s < V_d")


def friction_magnitude(speed, p: StepFrictionParams, xp=np):
    """m(s) = |mu| at slip speed s >= 0 (eq 15)."""
    vs, vd = p.static_transition_velocity_m_s, p.dynamic_transition_velocity_m_s
    # |STEP(V, -vs, mu_s, vs, -mu_s)| for V = s in [0, vs]: mu_s (2 h(u) - 1), u = (s+vs)/(2 vs)
    band = step_cubic(speed, -vs, -p.static_coefficient, vs, p.static_coefficient, xp)
    return band + step_cubic(speed, vs, 0.0, vd, p.dynamic_coefficient - p.static_coefficient, xp)


def friction_coefficient(v, p: StepFrictionParams, xp=np):
    """Signed coefficient of eq 15 for a 1-D slip velocity v (the force is mu(v) N)."""
    return -xp.sign(v) * friction_magnitude(xp.abs(v), p, xp)


def friction_force_2d(slip, normal_force_n, p: StepFrictionParams, xp=np):
    """Tangential force vector (components as a list) opposing the slip velocity vector."""
    speed = xp.sqrt(sum(s * s for s in slip) + SPEED_EPS_M_S**2)
    scale = -friction_magnitude(speed, p, xp) * normal_force_n / speed
    return [scale * s for s in slip]


def dissipated_friction_power_w(speed, normal_force_n, p: StepFrictionParams):
    """m(|v_t|) N |v_t| >= 0."""
    return friction_magnitude(np.asarray(speed, float), p) * normal_force_n * speed


# --- kinematics in the launcher frame ------------------------------------------------------
def _t_mul(rot, v):
    """R^T v for R as nested lists."""
    return [rot[0][i] * v[0] + rot[1][i] * v[1] + rot[2][i] * v[2] for i in range(3)]


def _mul(rot, v):
    return [rot[i][0] * v[0] + rot[i][1] * v[1] + rot[i][2] * v[2] for i in range(3)]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def relative_state(p, v, pose):
    """Point position q and slip velocity w in launcher axes: q = R^T (p - O),
    w = R^T (v - O' - omega x (p - O)) (the velocity relative to the launcher point there)."""
    rot, omega, origin, origin_t = pose
    r = [p[i] - origin[i] for i in range(3)]
    wxr = _cross(omega, r)
    return _t_mul(rot, r), _t_mul(rot, [v[i] - origin_t[i] - wxr[i] for i in range(3)])


def adapter_force_local(q, w, guide_radius_m: float, cp: contact.ContactParams,
                        fp: StepFrictionParams, xp=np):
    """Force on the vehicle (launcher axes) of an adapter whose contact point is at q with slip
    velocity w, against a cylindrical guideway of radius ``guide_radius_m`` about the
    launcher axis (pressed outward): penetration g = rho - R_g, rho the distance from the
    axis; normal force inward along -n (n the outward radial unit); friction opposes the
    tangential slip (circumferential and axial). Returns (force list, normal, g, g_rate,
    slip speed)."""
    rho = xp.sqrt(q[0] * q[0] + q[1] * q[1])
    n = [q[0] / rho, q[1] / rho]
    g = rho - guide_radius_m
    g_t = n[0] * w[0] + n[1] * w[1]
    slip = [w[0] - g_t * n[0], w[1] - g_t * n[1], w[2]]
    normal = contact.impact_force_n(g, g_t, cp, xp)
    ft = friction_force_2d(slip, normal, fp, xp)
    force = [-normal * n[0] + ft[0], -normal * n[1] + ft[1], ft[2]]
    speed = xp.sqrt(slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2])
    return force, normal, g, g_t, speed


def pad_force_local(q, w, pad_height_m: float, cp: contact.ContactParams,
                    fp: StepFrictionParams, xp=np):
    """Force on the vehicle (launcher axes) of a base point at q on the flat launchpad
    z_L = pad_height_m: penetration g = pad_height - q_z, normal along +z_L, friction in
    the pad plane. Returns (force list, normal, g, g_rate, slip speed)."""
    g = pad_height_m - q[2]
    g_t = -w[2]
    normal = contact.impact_force_n(g, g_t, cp, xp)
    ft = friction_force_2d([w[0], w[1]], normal, fp, xp)
    speed = xp.sqrt(w[0] * w[0] + w[1] * w[1])
    return [ft[0], ft[1], normal], normal, g, g_t, speed


def pad_centre_friction_local(w, total_normal_n, fp: StepFrictionParams, xp=np):
    """Friction of the whole pad acting at the base centre (``friction_model = "central"``):
    from the centre's slip w (launcher axes) and the summed normal force. Returns (force
    list, slip speed)."""
    ft = friction_force_2d([w[0], w[1]], total_normal_n, fp, xp)
    return [ft[0], ft[1], 0.0 * ft[0]], xp.sqrt(w[0] * w[0] + w[1] * w[1])


def world_force(local_force, pose):
    return _mul(pose[0], local_force)
