"""Seed-001 robotic lander: geometry, poses, leg torque laws and the topple criterion derived
from a case (pure numpy; the engines and the tests share it). The schema and the SystemSpec
live in :mod:`flexland.systems.vrd_lander`."""
from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING

import numpy as np

from flexland.physics import soil as soil_law
from flexland.physics import vrd as vrd_law

if TYPE_CHECKING:  # annotations only
    from flexland.systems.vrd_lander import VrdCase

N_LEGS = 3  # three legs at 120 deg (the channel families of vrd_lander count them)


# --- geometry (pure numpy; engines and tests share it) ----------------------------------------
@functools.lru_cache(maxsize=64)
def round_pad_geometry(l_c: float, l_m: float, rest_angle_rad: float, rotation_rad: float) -> tuple:
    """(d, rho, phi_axis) of a round pad: circle of radius rho centred at d on the leg axis,
    whose axis lies phi_axis below the horizontal at rest, such that the joint-to-contact line
    lies ``rest_angle_rad`` below the horizontal at rest, the contact distance is l_c after
    ``rotation_rad`` and its mean over that rotation is l_m (Sec. 5.1's definitions)."""
    from scipy.optimize import fsolve

    th = np.linspace(0.0, rotation_rad, 101)

    def dist(d, rho, phi):
        return np.sqrt(d * d + rho * rho + 2.0 * d * rho * np.sin(phi))

    def eqs(x):
        d, rho, phia = x
        ls = dist(d, rho, phia - th)
        return [math.atan2(d * math.sin(phia) + rho, d * math.cos(phia)) - rest_angle_rad,
                ls[-1] - l_c, float(np.trapezoid(ls, th) / rotation_rad) - l_m]

    sol, info, ier, msg = fsolve(eqs, [l_c, 0.25 * (l_m - l_c) / max(rotation_rad, 1e-3) * 4, rest_angle_rad],
                                 full_output=True, xtol=1e-13)
    d, rho, phia = (float(v) for v in sol)
    if ier != 1 or max(abs(v) for v in eqs(sol)) > 1e-9 or rho < 0 or d <= 0:
        raise ValueError("expected a leg geometry with a round pad that meets l_c and l_m "
                         f"({msg.strip()})")
    return d, rho, phia


def pad_geometry(case: VrdCase) -> dict:
    """Multibody pad: ``centre_distance_m`` d (joint to pad centre on the leg axis),
    ``radius_m`` rho, ``axis_rest_angle_rad`` (leg axis below the horizontal at rest)."""
    lg = case.leg
    if lg.pad_shape == "point":
        return {"centre_distance_m": lg.length_mean_m, "radius_m": 0.0,
                "axis_rest_angle_rad": math.radians(lg.rest_angle_deg)}
    d, rho, phia = round_pad_geometry(lg.length_conservative_m, lg.length_mean_m,
                                      math.radians(lg.rest_angle_deg),
                                      math.radians(lg.pad_design_rotation_deg))
    return {"centre_distance_m": d, "radius_m": rho, "axis_rest_angle_rad": phia}


def slope_rotation(beta_rad: float) -> np.ndarray:
    """Lander (level in the world) -> ground frame: rotation by beta about +y."""
    c, s = math.cos(beta_rad), math.sin(beta_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def world_up(case: VrdCase) -> np.ndarray:
    """The world vertical (up) in the ground frame."""
    return slope_rotation(math.radians(case.drop.slope_deg)) @ np.array([0.0, 0.0, 1.0])


def gravity_vector(case: VrdCase) -> np.ndarray:
    return -case.drop.gravity_m_s2 * world_up(case)


def radial_unit(i: int) -> np.ndarray:
    az = 2.0 * math.pi * i / N_LEGS
    return np.array([math.cos(az), math.sin(az), 0.0])


def leg_layout_lander(case: VrdCase, i: int) -> dict:
    """Leg i (0-based) in the lander frame at rest: joint, unit leg axis u (joint -> pad
    centre), splay axis a (rotation theta > 0 about a lifts the leg), pad centre and radius."""
    pad = pad_geometry(case)
    e_r, e_z = radial_unit(i), np.array([0.0, 0.0, 1.0])
    phia = pad["axis_rest_angle_rad"]
    u = math.cos(phia) * e_r - math.sin(phia) * e_z
    joint = case.structure.joint_radius_m * e_r + case.structure.joint_height_m * e_z
    splay_axis = np.cross(e_r, e_z)  # = -e_t: u' = u + dtheta a x u gains +z
    return {"joint": joint, "u": u, "e_r": e_r, "axis": splay_axis,
            "pad_centre": joint + pad["centre_distance_m"] * u, "pad_radius_m": pad["radius_m"],
            "com": joint + case.leg.com_distance_m * u}


def rotate_about(axis, angle: float) -> np.ndarray:
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def leg_layout_at(case: VrdCase, i: int, theta_rad: float) -> dict:
    """:func:`leg_layout_lander` with the leg turned by ``theta_rad`` about its splay axis."""
    lay = dict(leg_layout_lander(case, i))
    spin = rotate_about(lay["axis"], theta_rad)
    j = lay["joint"]
    for key in ("pad_centre", "com"):
        lay[key] = j + spin @ (lay[key] - j)
    lay["u"] = spin @ lay["u"]
    return lay


def touchdown_pose(case: VrdCase, theta_rad: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(R, t): ground = R @ lander + t at touchdown, the legs at rotation ``theta_rad``, the
    lowest pad contact point on z = 0."""
    rot = slope_rotation(math.radians(case.drop.slope_deg))
    lows = []
    for i in range(N_LEGS):
        lay = leg_layout_at(case, i, theta_rad)
        lows.append((rot @ lay["pad_centre"])[2] - lay["pad_radius_m"])
    return rot, np.array([0.0, 0.0, -min(lows)])


def touchdown_velocity(case: VrdCase) -> np.ndarray:
    """Velocity of every body at touchdown (ground frame): free fall along gravity."""
    return case.drop.touchdown_velocity_m_s() * (-world_up(case))


def leg_torque_laws(case: VrdCase, analytic: bool = False):
    """(torque(theta, xp), potential(theta)) of the VRD law the model uses."""
    law = case.vrd.analytic_torque_law if analytic else case.vrd.torque_law
    if law == "eq1":
        p = case.vrd.eq1_params()
        return (lambda th, xp=np: vrd_law.eq1_torque_n_m(th, p, xp)), (lambda th: vrd_law.eq1_potential_j(th, p))
    p = case.vrd.cubic_params()
    return (lambda th, xp=np: vrd_law.cubic_torque_n_m(th, p, xp)), (lambda th: vrd_law.cubic_potential_j(th, p))


def cover_stop(case: VrdCase) -> soil_law.StopParams:
    return soil_law.StopParams(case.leg.cover_stop_stiffness_n_m_rad, case.leg.cover_stop_damping_n_m_s_rad)


def rest_rotation_rad(case: VrdCase, analytic: bool = False) -> float:
    """Leg rotation at rest on the cover stop (the preload against the stop): 0 for eq 1, slightly
    negative for the cubic (a0 > 0 at theta = 0)."""
    torque, _ = leg_torque_laws(case, analytic)
    th = 0.0
    k = case.leg.cover_stop_stiffness_n_m_rad
    for _ in range(60):
        f = float(torque(th)) + float(soil_law.stop_torque_n_m(th, 0.0, 0.0, cover_stop(case)))
        df = (float(torque(th + 1e-9)) - float(torque(th - 1e-9))) / 2e-9 + (k if th < 0 else 0.0)
        step = f / max(df, k)
        th -= step
        if abs(step) < 1e-15:
            break
    return th


def toppled(result, case: VrdCase) -> bool:
    """The run toppled: the structure axis tilted beyond ``output.topple_tilt_deg`` from the
    ground normal at some time."""
    return bool(np.max(result["slope_tilt"]) > math.radians(case.output.topple_tilt_deg))


def gaussian_lowpass(time_s, values, cutoff_hz: float) -> np.ndarray:
    """Zero-phase Gaussian low-pass (-3 dB at ``cutoff_hz``) on a uniform resampling; the
    ``*_lowpass`` channels (the paper shows 'slightly filtered' accelerations and forces)."""
    from scipy.ndimage import gaussian_filter1d

    t = np.asarray(time_s, float)
    dt = max(float(np.min(np.diff(t))) if t.size > 1 else 1.0, 1e-7)
    tu = np.arange(t[0], t[-1] + 0.5 * dt, dt)
    y = np.interp(tu, t, np.asarray(values, float))
    sigma = math.sqrt(math.log(2.0)) / (2.0 * math.pi * cutoff_hz) / dt
    return np.interp(t, tu, gaussian_filter1d(y, sigma, mode="nearest"))
