"""Variable-radius-drum (VRD) leg spring of the seed-001 robotic lander.

Leg torque laws (resisting torque M >= 0 for a splaying leg, rotation theta >= 0 from rest):

* eq 1: M = (2/pi) M0 arctan(f theta) + k theta, the preloaded torsion spring seen at the leg
  (arctan: a continuous stand-in for the preload step), and its potential, the eq-8 term
  U = (2/pi) M0 (theta arctan(f theta) - log(1 + (f theta)^2) / (2 f)) + k theta^2 / 2;
* the paper's ADAMS torque (Sec. 3): the cubic M [N mm] = a0 + a1 t + a2 t^2 + a3 t^3 of the
  rotation t in degrees, the response of the synthesised drum; held at a0 for theta < 0 (the
  leg rests on its cover stop with the spring preload), with its potential.

VRD synthesis (eqs 2-6): given a target pad-soil force F_k and the lever of that force about
the leg joint, the principle of virtual work (eq 6) gives the leg rotation per drum rotation
d theta / d alpha = |F_s| r2 / |(K - O) x F_k|; the cable wound on the drum is g = r1 theta
(eq 5), and eqs 2-4 turn g, g', g'' into the drum profile. ``g'`` is the drum's effective
radius (moment arm of the leg cable about the drum axis).

Laws take an ``xp`` namespace (numpy, or exudyn.symbolic through the engine) and are
branch-free; the potentials and the synthesis are numpy only.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

DEG = np.pi / 180.0


@dataclass(frozen=True)
class Eq1Params:
    """Eq 1: preload torque M0 [N m], approximation factor f [1/rad], stiffness k [N m/rad]."""

    preload_torque_n_m: float
    approximation_factor: float
    stiffness_n_m_rad: float


def eq1_torque_n_m(theta, p: Eq1Params, xp=np):
    """Eq 1: M = (2/pi) M0 arctan(f theta) + k theta (resisting, odd in theta)."""
    return (2.0 / np.pi) * p.preload_torque_n_m * xp.arctan(p.approximation_factor * theta) \
        + p.stiffness_n_m_rad * theta


def eq1_potential_j(theta, p: Eq1Params):
    """The spring term of eq 8, the integral of eq 1 from 0 (numpy)."""
    th = np.asarray(theta, dtype=float)
    f = p.approximation_factor
    return (2.0 / np.pi) * p.preload_torque_n_m * (th * np.arctan(f * th)
                                                   - np.log1p((f * th) ** 2) / (2.0 * f)) \
        + 0.5 * p.stiffness_n_m_rad * th**2


@dataclass(frozen=True)
class CubicParams:
    """Sec. 3 ADAMS polynomial: M [N mm] = a0 + a1 t + a2 t^2 + a3 t^3, t in degrees."""

    a0: float
    a1: float
    a2: float
    a3: float

    def coefficients_si(self) -> tuple:
        """Coefficients c_i of M [N m] = sum c_i theta^i with theta in radians."""
        d = 1.0 / DEG
        return tuple(1e-3 * a * d**i for i, a in enumerate((self.a0, self.a1, self.a2, self.a3)))


def cubic_torque_n_m(theta, p: CubicParams, xp=np):
    """The drum torque of the paper's ADAMS model; a0 (the preload) for theta < 0."""
    c0, c1, c2, c3 = p.coefficients_si()
    t = xp.maximum(theta, 0.0)
    return c0 + t * (c1 + t * (c2 + t * c3))


def cubic_potential_j(theta, p: CubicParams):
    """Integral of :func:`cubic_torque_n_m` from 0 (numpy)."""
    c0, c1, c2, c3 = p.coefficients_si()
    th = np.asarray(theta, dtype=float)
    t = np.maximum(th, 0.0)
    return c0 * th + t**2 * (c1 / 2.0 + t * (c2 / 3.0 + t * c3 / 4.0))


def constant_force_torque_n_m(theta, force_lever_n_m: float, lever_rest_angle_rad: float, xp=np):
    """The torque a drum synthesised for a constant vertical pad force F_k produces on a point
    pad at distance l whose lever line lies ``lever_rest_angle_rad`` below the horizontal at
    rest: M = F_k l cos(phi_r - theta) (``force_lever_n_m`` = F_k l)."""
    return force_lever_n_m * xp.cos(lever_rest_angle_rad - theta)


# --- synthesis of the drum profile (eqs 2-6) ---------------------------------------------
@dataclass(frozen=True)
class DrumDesign:
    """Inputs of the synthesis. The spring pulls its cable wound on the pulley r2 fixed to the
    drum: F_s = F_s0 + k_s r2 alpha. The target pad force F_k acts vertically on a point pad at
    ``pad_distance_m`` from the joint whose line lies ``rest_angle_rad`` below the horizontal
    at rest (lever |(K - O) x F_k| = F_k l cos(phi_r - theta)). ``centre_distance_m`` is c_d,
    from the idle point O (where the leg cable leaves) to the drum axis O1."""

    target_force_n: float
    pad_distance_m: float
    rest_angle_rad: float
    spring_stiffness_n_m: float
    spring_preload_n: float
    leg_pulley_radius_m: float  # r1
    spring_pulley_radius_m: float  # r2
    centre_distance_m: float  # c_d


def _rot(a) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s], [s, c]])


def synthesize_drum(d: DrumDesign, max_rotation_rad: float, n: int = 200) -> dict:
    """Drum profile for a constant pad force over leg rotations 0..``max_rotation_rad``.

    Returns arrays over the drum rotation alpha: ``theta`` (leg rotation), ``dtheta_dalpha``
    (eq 6), ``g``, ``dg``, ``ddg`` (eq 5; ``dg`` is the effective drum radius), ``gamma``
    (eq 4), ``l_t`` (eq 3), ``profile`` (2 x n drum points in the drum frame, eq 2),
    ``radius`` (|P_m|), ``spring_force`` and the leg torque ``torque`` = F_s r2 / (d theta /
    d alpha), which equals F_k l cos(phi_r - theta) by construction."""
    fk, l, phi_r = d.target_force_n, d.pad_distance_m, d.rest_angle_rad
    r1, r2, ks, fs0, cd = (d.leg_pulley_radius_m, d.spring_pulley_radius_m,
                           d.spring_stiffness_n_m, d.spring_preload_n, d.centre_distance_m)

    def lever(theta):
        return l * np.cos(phi_r - theta)

    def spring(alpha):
        return fs0 + ks * r2 * alpha

    def rate(alpha, y):  # eq 6
        return [spring(alpha) * r2 / (fk * lever(y[0]))]

    def reached(alpha, y):
        return y[0] - max_rotation_rad
    reached.terminal = True
    sol = solve_ivp(rate, (0.0, 1e3), [0.0], events=reached, rtol=1e-11, atol=1e-13,
                    dense_output=True, max_step=0.01)
    alpha_end = float(sol.t_events[0][0]) if sol.t_events[0].size else float(sol.t[-1])
    alpha = np.linspace(0.0, alpha_end, n)
    theta = sol.sol(alpha)[0]
    th_a = spring(alpha) * r2 / (fk * lever(theta))
    # d/dalpha of eq 6: k_s r2^2 / (F_k L) - F_s r2 L'(theta) theta' / (F_k L^2)
    dlever = l * np.sin(phi_r - theta)
    th_aa = ks * r2**2 / (fk * lever(theta)) - spring(alpha) * r2 * dlever * th_a / (fk * lever(theta) ** 2)
    g, dg, ddg = r1 * theta, r1 * th_a, r1 * th_aa
    if np.any(dg >= cd):
        raise ValueError("synthesize_drum: effective radius g' reaches c_d; increase centre_distance_m")
    gamma = np.arccos(dg / cd)  # eq 4
    l_t = cd * np.sin(gamma) / (1.0 + ddg / np.sqrt(cd**2 - dg**2))  # eq 3
    pts = np.empty((2, n))
    for i in range(n):  # eq 2
        ta = _rot(alpha[i])
        pts[:, i] = ta @ np.array([cd, 0.0]) + ta @ _rot(-gamma[i]) @ _rot(-np.pi / 2) @ np.array([l_t[i], 0.0])
    return {"alpha": alpha, "theta": theta, "dtheta_dalpha": th_a, "g": g, "dg": dg, "ddg": ddg,
            "gamma": gamma, "l_t": l_t, "profile": pts, "radius": np.hypot(pts[0], pts[1]),
            "spring_force": spring(alpha), "torque": spring(alpha) * r2 / th_a}
