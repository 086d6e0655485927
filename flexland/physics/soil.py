"""Pad-soil contact of the seed-001 lander (basaltic sand, Sec. 2.3) and the leg ratchet.

Soil, eq 11: normal force N = k_eq x^delta + c(x) x' for a penetration x > 0 (the paper writes
it with x <= 0 and a minus sign: same law, penetration positive here), zero out of contact and
never pulling (N >= 0: a damper cannot glue the pad to the sand in rebound). Damping: the
analytic model's linear damper c(x) = c_eq in contact (``damping_ramp_m = 0``), or the ADAMS
"nonlinear damper" c(x) = STEP(x, 0, 0, d_max, c_eq) (``damping_ramp_m = d_max > 0``).

Friction, eq 12 (Coulomb, mu_s when sticking, mu_k when sliding), regularised the ADAMS way:
mu(|v|) rises from 0 to mu_s at the stiction velocity v_s and falls to mu_k at the sliding
velocity v_d (cubic STEPs, :func:`flexland.physics.friction.friction_coefficient`), opposing
the slip velocity; |F_t| <= mu_s N always.

Ratchet (Sec. 3, Fig. 6): teeth on the leg hub pass the pawl when the leg splays (a small drag
torque while the pawl deflects) and the pawl catches the last tooth passed when the leg turns
back: a one-way stop at the lock angle ``pitch * floor(theta_max / pitch)`` with its
stiffness and damping. The cover stop (Table 3, the leg's lower end stop) is the same one-way
stop at lock angle 0.

All force laws are branch-free in an ``xp`` namespace; energies and the lock update are numpy.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexland.physics.friction import FrictionParams, friction_coefficient
from flexland.physics.mathops import step_cubic

# |v_t| regularisation of the slip direction v_t/|v_t| [m/s]: mu(v) ~ v^2 near 0, so mu/|v| is
# finite and this only guards 0/0
SLIP_EPS_M_S = 1e-9


@dataclass(frozen=True)
class SoilParams:
    stiffness_n_m_delta: float  # k_eq [N/m^delta]
    exponent: float  # delta
    damping_n_s_m: float  # c_eq
    damping_ramp_m: float  # d_max of the ramped damper; 0: linear damper in contact
    static_friction: float  # mu_s
    kinetic_friction: float  # mu_k
    stiction_velocity_m_s: float  # v_s
    sliding_velocity_m_s: float  # v_d (> v_s)

    def friction(self) -> FrictionParams:
        return FrictionParams(self.static_friction, self.kinetic_friction,
                              self.stiction_velocity_m_s, self.sliding_velocity_m_s)


def damping_coefficient(x, p: SoilParams, xp=np):
    """c(x): c_eq in contact (linear damper) or ramped in over d_max; 0 out of contact."""
    xc = xp.maximum(x, 0.0)
    if p.damping_ramp_m > 0.0:  # a parameter, not a state: the recorded law has no branch
        return step_cubic(xc, 0.0, 0.0, p.damping_ramp_m, p.damping_n_s_m, xp)
    return p.damping_n_s_m * xp.sign(xc)


def normal_force_n(x, x_dot, p: SoilParams, xp=np):
    """Eq 11 for penetration x [m] (> 0 in contact) and its rate [m/s]; never negative."""
    xc = xp.maximum(x, 0.0)
    return xp.maximum(p.stiffness_n_m_delta * xp.power(xc, p.exponent)
                      + damping_coefficient(x, p, xp) * x_dot, 0.0)


def elastic_force_n(x, p: SoilParams, xp=np):
    return p.stiffness_n_m_delta * xp.power(xp.maximum(x, 0.0), p.exponent)


def elastic_energy_j(x, p: SoilParams):
    xc = np.maximum(np.asarray(x, dtype=float), 0.0)
    return p.stiffness_n_m_delta * xc ** (p.exponent + 1.0) / (p.exponent + 1.0)


def friction_magnitude_coefficient(speed, p: SoilParams, xp=np):
    """mu(|v|) >= 0 (regularised eq 12)."""
    return -friction_coefficient(xp.abs(speed), p.friction(), xp)


def pad_force_torque(centre, velocity, omega, radius_m: float, p: SoilParams, xp=np):
    """Round pad (sphere of ``radius_m`` about ``centre``; 0: a point pad) on the ground plane
    z = 0 of the ground frame (z along the outward normal), all vectors in that frame.

    Returns (force on the pad at its contact point, torque of that force about the centre,
    normal force, slip speed). The contact point is centre - radius z; its slip velocity is the
    material velocity there, v + omega x (-radius z)."""
    pen = radius_m - centre[2]
    normal = normal_force_n(pen, -velocity[2], p, xp)
    vx = velocity[0] - radius_m * omega[1]
    vy = velocity[1] + radius_m * omega[0]
    speed = xp.sqrt(vx * vx + vy * vy + SLIP_EPS_M_S**2)
    scale = -friction_magnitude_coefficient(speed, p, xp) * normal / speed
    fx, fy = scale * vx, scale * vy
    # (-radius z) x (fx, fy, N) = (radius fy, -radius fx, 0)
    return [fx, fy, normal], [radius_m * fy, -radius_m * fx, 0.0 * fx], normal, speed


def friction_power_w(normal, speed, p: SoilParams):
    """Dissipated power mu(|v|) N |v| of the pad friction (numpy)."""
    return friction_magnitude_coefficient(speed, p) * normal * speed


# --- ratchet and cover stop -----------------------------------------------------------------
@dataclass(frozen=True)
class StopParams:
    """One-way stop on the leg rotation: resists theta < lock with stiffness and damping."""

    stiffness_n_m_rad: float
    damping_n_m_s_rad: float


@dataclass(frozen=True)
class RatchetParams:
    pitch_rad: float  # tooth pitch
    stop: StopParams  # pawl on a tooth (engaged ratchet)
    drag_torque_n_m: float  # pawl riding over the teeth while the leg splays
    drag_rate_rad_s: float  # tanh regularisation of the drag onset


def stop_torque_n_m(theta, theta_dot, lock, p: StopParams, xp=np):
    """Resisting torque (same sign convention as the spring: positive resists theta growing) of
    a one-way stop at ``lock``: k (theta - lock) + c theta' while theta < lock, the damper only
    against the approach (theta' < 0), nothing for theta >= lock. Never pulls the leg back."""
    pen = xp.minimum(theta - lock, 0.0)
    engaged = -xp.sign(pen)  # 1 when theta < lock, else 0
    return p.stiffness_n_m_rad * pen + p.damping_n_m_s_rad * engaged * xp.minimum(theta_dot, 0.0)


def stop_energy_j(theta, lock, p: StopParams):
    pen = np.minimum(np.asarray(theta, float) - lock, 0.0)
    return 0.5 * p.stiffness_n_m_rad * pen**2


def stop_power_w(theta, theta_dot, lock, p: StopParams):
    """Power dissipated by the stop damper (>= 0)."""
    engaged = np.asarray(theta, float) < lock
    return p.damping_n_m_s_rad * engaged * np.minimum(theta_dot, 0.0) ** 2


def ratchet_drag_torque_n_m(theta_dot, p: RatchetParams, xp=np):
    """Pawl drag while the leg splays (theta' > 0), zero when it turns back (one-way)."""
    return p.drag_torque_n_m * xp.maximum(xp.tanh(theta_dot / p.drag_rate_rad_s), 0.0)


def ratchet_torque_n_m(theta, theta_dot, lock, p: RatchetParams, xp=np):
    """Total ratchet torque on the leg (resisting positive): engaged stop + drag."""
    return stop_torque_n_m(theta, theta_dot, lock, p.stop, xp) + ratchet_drag_torque_n_m(theta_dot, p, xp)


def ratchet_power_w(theta, theta_dot, lock, p: RatchetParams):
    """Power dissipated by the ratchet (drag + stop damper), >= 0."""
    return stop_power_w(theta, theta_dot, lock, p.stop) \
        + ratchet_drag_torque_n_m(np.asarray(theta_dot, float), p) * theta_dot


def ratchet_lock_rad(theta_max, p: RatchetParams):
    """Lock angle after the leg reached ``theta_max``: the last tooth passed (never above
    theta_max, so moving the lock forward never loads the stop)."""
    tm = np.maximum(np.asarray(theta_max, float), 0.0)
    return np.minimum(p.pitch_rad * np.floor(tm / p.pitch_rad), tm)
