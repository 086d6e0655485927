"""Analytic model of the seed-001 lander (paper Sec. 2.2, eqs 7-10), solved with scipy.

One third of the lander in its leg plane (axial symmetry, vertical motion only), models
``analytic_lc`` and ``analytic_lm``: a point pad at l = l_c or l_m (Table 1) on the leg line
that lies phi = phi_r - theta below the horizontal. The paper calls the model single-DOF (theta)
and takes the pad-soil forces as generalised forces (eq 10); with the compliant soil of eq 11 the
pad must be free to sink, so the consistent form has two coordinates, the joint height z above
the undisturbed sand and theta (it is the 1-DOF model in the limit of rigid sand):

    K = 1/2 (m/3) z'^2 + 1/2 m_a (z'^2 + z' theta' l cos(phi) + l^2/4 theta'^2) + 1/2 I_GA theta'^2
                                                                             (eq 7, COM at l/2)
    U = (m/3) g z + m_a g (z - l/2 sin(phi)) + U_VRD(theta)                 (eq 8)
    Q from the pad force (N, F_t) at the pad point (r + l cos(phi), z - l sin(phi)) (eq 10):
    Q_z = N,  Q_theta = N l cos(phi) + F_t l sin(phi)

with N = eq 11 on the pad penetration l sin(phi) - z (linear damper, Sec. 5.1) and F_t the
regularised Coulomb friction (eq 12) against the pad's outward slip l sin(phi) theta'. The
VRD torque is eq 1 (``vrd.analytic_torque_law``); the cover stop holds theta >= 0; there is
no ratchet (Sec. 5.1). Integration: LSODA (stiff: the linear soil damper), the dissipated
energy integrated as a state, so the energy balance is exact up to the tolerances. Channels
of the three legs are the one leg's (symmetry); the model is flat-ground only.
"""
from __future__ import annotations

import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from flexland.errors import UserInputError
from flexland.engine.scipy_ref import vrd_reduced
from flexland.physics import soil as soil_law
from flexland.results import Result
from flexland.systems import vrd_lander as sysdef

LEG_LENGTH = {"analytic_lc": "length_conservative_m", "analytic_lm": "length_mean_m"}


class _Scalar:
    """Scalar math namespace for the xp-laws (fast in a Python right-hand side)."""

    @staticmethod
    def maximum(a, b):
        return a if a > b else b

    @staticmethod
    def minimum(a, b):
        return a if a < b else b

    @staticmethod
    def sign(a):
        return float((a > 0) - (a < 0))

    abs = staticmethod(abs)
    power = staticmethod(math.pow)
    sqrt = staticmethod(math.sqrt)
    tanh = staticmethod(math.tanh)
    arctan = staticmethod(math.atan)
    cos = staticmethod(math.cos)


SC = _Scalar()


def model_parameters(case: sysdef.VrdCase, model: str) -> dict:
    lg = case.leg
    l = getattr(lg, LEG_LENGTH[model])
    return {"l": l, "a": 0.5 * l, "m3": case.structure.total_mass_kg() / sysdef.N_LEGS,
            "ma": lg.mass_kg, "I": lg.inertia_normal_kg_m2, "g": case.drop.gravity_m_s2,
            "phi_r": math.radians(lg.rest_angle_deg), "soil": case.soil.params(analytic=True),
            "stop": sysdef.cover_stop(case)}


def rhs_factory(case: sysdef.VrdCase, model: str):
    """f(t, y) with y = [z, theta, z', theta', D] (D: dissipated energy of one third), and a
    function of the same state returning the forces of one third."""
    p = model_parameters(case, model)
    torque, _ = sysdef.leg_torque_laws(case, analytic=True)
    l, a, m3, ma, inertia, g, phi_r = p["l"], p["a"], p["m3"], p["ma"], p["I"], p["g"], p["phi_r"]
    sp, stop = p["soil"], p["stop"]
    m11, m22 = m3 + ma, ma * a * a + inertia

    def forces(y):
        z, th, zd, thd = float(y[0]), float(y[1]), float(y[2]), float(y[3])
        phi = phi_r - th
        c, s = math.cos(phi), math.sin(phi)
        pen, pen_rate = l * s - z, -(zd + l * c * thd)
        normal = soil_law.normal_force_n(pen, pen_rate, sp, SC)
        slip = l * s * thd  # outward pad velocity
        speed = abs(slip)
        mu = soil_law.friction_magnitude_coefficient(speed, sp, SC)
        ft = -SC.sign(slip) * mu * normal
        m_vrd = float(torque(th, SC))
        m_stop = soil_law.stop_torque_n_m(th, thd, 0.0, stop, SC)
        power = ((normal - soil_law.elastic_force_n(pen, sp, SC)) * pen_rate + mu * normal * speed
                 + stop.damping_n_m_s_rad * (th < 0.0) * min(thd, 0.0) ** 2)
        return {"phi": phi, "c": c, "s": s, "normal": normal, "friction": ft, "vrd": m_vrd,
                "stop": m_stop, "pen": pen, "power": power}

    def f(t, y):
        fr = forces(y)
        c, s, thd = fr["c"], fr["s"], float(y[3])
        m12 = ma * a * c
        qz = -m11 * g + fr["normal"] - ma * a * s * thd * thd
        qt = (-ma * g * a * c - fr["vrd"] - fr["stop"] + fr["normal"] * l * c
              + fr["friction"] * l * s)
        det = m11 * m22 - m12 * m12
        return [y[2], thd, (m22 * qz - m12 * qt) / det, (m11 * qt - m12 * qz) / det, fr["power"]]

    return f, forces, p


def initial_state(case: sysdef.VrdCase, model: str) -> list:
    p = model_parameters(case, model)
    th0 = sysdef.rest_rotation_rad(case, analytic=True)
    return [p["l"] * math.sin(p["phi_r"] - th0), th0, -case.drop.touchdown_velocity_m_s(), 0.0, 0.0]


def simulate(case: sysdef.VrdCase, model: str = "analytic_lc", progress: bool = False,
             options: dict | None = None) -> Result:
    if model == vrd_reduced.MODEL:  # the rigid multibody model's truth twin (diagnosis campaigns)
        return vrd_reduced.simulate(case, model, progress, options)
    if model not in LEG_LENGTH:
        raise UserInputError(f"--model {model!r}: the scipy engine offers "
                             f"{', '.join((*LEG_LENGTH, vrd_reduced.MODEL))}")
    if case.drop.slope_deg != 0.0:
        raise UserInputError(f"key 'drop.slope_deg' = {case.drop.slope_deg!r}: the analytic model "
                             "(one third of the lander, vertical motion) is flat-ground only; expected 0")
    opts = {"rtol": 1e-9, "atol": 1e-11, **dict(options or {})}
    f, forces, p = rhs_factory(case, model)
    sim = case.simulation
    t0 = time.perf_counter()
    sol = solve_ivp(f, (0.0, sim.end_time_s), initial_state(case, model), method="LSODA",
                    rtol=opts["rtol"], atol=opts["atol"], dense_output=True, max_step=sim.step_s)
    wall = time.perf_counter() - t0
    if not sol.success:
        raise RuntimeError(f"analytic VRD model: integration failed: {sol.message}")
    n = int(round(sim.end_time_s / sim.output_step_s)) + 1
    t = np.linspace(0.0, sim.end_time_s, n)
    y = sol.sol(t)
    chans = channels(case, model, t, y, f, forces, p)
    meta = {"engine": "scipy", "model": model, "method": "LSODA", "rtol": opts["rtol"],
            "wall_time_s": wall, "n_rhs_evaluations": int(sol.nfev), "leg_length_m": p["l"]}
    return Result(t, chans, {}, meta)


def channels(case, model, t, y, f, forces, p) -> dict:
    """Channels of the whole lander (3 x one third) from the sampled states."""
    _, potential_vrd = sysdef.leg_torque_laws(case, analytic=True)
    acc = np.array([f(tt, yy)[2] for tt, yy in zip(t, y.T)])
    fr = [forces(yy) for yy in y.T]
    normal = np.array([x["normal"] for x in fr])
    friction = np.abs([x["friction"] for x in fr])
    torque = np.array([x["vrd"] for x in fr])
    pen = np.array([x["pen"] for x in fr])
    z, th, zd, thd, dissipated = y
    phi = p["phi_r"] - th
    m3, ma, a, g = p["m3"], p["ma"], p["a"], p["g"]
    kinetic = 0.5 * m3 * zd**2 + 0.5 * ma * (zd**2 + 2 * zd * thd * a * np.cos(phi) + a * a * thd**2) \
        + 0.5 * p["I"] * thd**2
    potential = (m3 * g * z + ma * g * (z - a * np.sin(phi)) + potential_vrd(th)
                 + soil_law.stop_energy_j(th, 0.0, p["stop"]) + soil_law.elastic_energy_j(pen, p["soil"]))
    height = z - case.structure.joint_height_m
    return vrd_reduced.symmetric_channels(case, t, acc, normal, friction, torque, th, height, zd,
                                          kinetic, potential, dissipated, pen)

