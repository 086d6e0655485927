"""The seed-004 three-mass model (consistent lever kinematics, see
:mod:`flexland.systems.lslg_gear`) integrated by scipy's ``solve_ivp`` (DOP853, tight
tolerances). With an uneven runway the integration restarts at every profile sample, where
the runway rate jumps, so that no step straddles a kink of the input."""
from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from flexland.errors import UserInputError
from flexland.results import Result
from flexland.systems import lslg_gear as lg


def solve_three_mass(case: lg.LslgCase, rtol: float = 1e-9, atol: float = 1e-11, method: str = "DOP853",
                     gm: lg.GearModel | None = None) -> Result:
    gm = lg.gear_model(case) if gm is None else gm
    t_end = case.simulation.end_time_s
    n = int(round(t_end / case.simulation.output_step_s)) + 1
    t_out = np.linspace(0.0, t_end, n)
    breaks = gm.profile.segment_times(t_end) if case.runway.enabled else np.array([0.0, t_end])
    f = lg.three_mass_rhs(gm)
    y = lg.initial_state(gm)
    ys = np.empty((7, n))
    t0 = time.perf_counter()
    nfev = 0
    max_step = case.simulation.step_s * 10
    for a, b in zip(breaks[:-1], breaks[1:]):
        sel = (t_out >= a) & ((t_out < b) | (b == t_end))
        te = np.append(t_out[sel], b) if not (sel.any() and t_out[sel][-1] == b) else t_out[sel]
        sol = solve_ivp(f, (a, b), y, method=method, rtol=rtol, atol=atol, t_eval=te, max_step=max_step)
        if not sol.success:
            raise RuntimeError(f"three-mass integration failed at t = {a:g} s: {sol.message}")
        ys[:, sel] = sol.y[:, :int(sel.sum())]
        y = sol.y[:, -1]
        nfev += sol.nfev
    wall = time.perf_counter() - t0
    x1, s, v1, sd, diss, work, u = ys
    chans = lg.three_mass_channels(gm, t_out, x1, v1, s, sd, dissipated=diss, runway_work=work, u=u)
    meta = {"engine": "scipy", "model": "three_mass", "method": method, "rtol": rtol, "wall_time_s": wall,
            "n_rhs_evaluations": int(nfev)}
    return Result(t_out, chans, {}, meta)


def solve_bouc_wen(case: lg.LslgCase, alpha: float = 0.6, yield_displacement_m: float = 0.02, beta: float = 0.5,
                   gamma: float = 0.5, n: float = 1.5, rtol: float = 1e-9, atol: float = 1e-11) -> Result:
    """Truth model of elastomer hysteresis: the three-mass gear with a Bouc-Wen ESA
    (:class:`flexland.physics.elastomer.BoucWenParams`, rate-independent hysteresis) in place
    of the case's spring-damper ESA. Written apart from the catalog's Maxwell branch (another
    formulation of the absorber), for synthetic drop-test campaigns."""
    from flexland.physics import elastomer, tyre

    if case.esa.stiffening_n_m2 or case.esa.hysteresis_fraction or case.runway.enabled:
        raise UserInputError("model 'bouc_wen_esa': expected a linear ESA (esa.stiffening_n_m2 = 0, "
                             "esa.hysteresis_fraction = 0) on a flat runway")
    gm = lg.gear_model(case)
    bw = elastomer.BoucWenParams(gm.esa.stiffness_n_m, gm.esa.damping_n_s_m, alpha, yield_displacement_m,
                                 beta, gamma, n)
    Minv = np.linalg.inv(gm.mass_matrix())
    qg, r = gm.gravity_forces(), gm.r

    def f(t, y):
        x1, s, v1, sd, _, _, z = y
        x3, v3 = x1 + r * s, v1 + r * sd
        ft = tyre.tyre_force_n(-x3, -v3, gm.tyre)
        fe = elastomer.bouc_wen_force_n(s, sd, z, bw)
        zd = elastomer.bouc_wen_rate(sd, z, bw)
        a1, ss = Minv @ (qg + np.array([ft, -fe + r * ft]))
        p = elastomer.bouc_wen_dissipated_power_w(sd, z, zd, bw) + tyre.tyre_dissipated_power_w(-x3, -v3, gm.tyre)
        return [v1, sd, a1, ss, float(p), 0.0, float(zd)]

    t_end = case.simulation.end_time_s
    t_out = np.linspace(0.0, t_end, int(round(t_end / case.simulation.output_step_s)) + 1)
    t0 = time.perf_counter()
    sol = solve_ivp(f, (0.0, t_end), lg.initial_state(gm), method="LSODA", rtol=rtol, atol=atol, t_eval=t_out,
                    max_step=case.simulation.step_s * 10)
    if not sol.success:
        raise RuntimeError(f"Bouc-Wen integration failed: {sol.message}")
    x1, s, v1, sd, diss, work, z = sol.y
    k = (1.0 - alpha) * gm.esa.stiffness_n_m
    chans = lg.three_mass_channels(gm, t_out, x1, v1, s, sd, dissipated=diss, runway_work=work,
                                   esa_extra_force=k * (z - s), esa_extra_energy=0.5 * k * (z * z - s * s),
                                   esa_extra_power=0.0 * s)
    meta = {"engine": "scipy", "model": "bouc_wen_esa", "wall_time_s": time.perf_counter() - t0,
            "bouc_wen": {"alpha": alpha, "yield_displacement_m": yield_displacement_m, "beta": beta, "gamma": gamma,
                         "n": n}}
    return Result(t_out, chans, {}, meta)


def simulate(case: lg.LslgCase, model: str = "three_mass", progress: bool = False,
             options: dict | None = None) -> Result:
    """``model``: "three_mass" (``options``: rtol, atol, method) or "bouc_wen_esa" (the
    hysteresis truth model; ``options``: alpha, yield_displacement_m, beta, gamma, n)."""
    if model == "three_mass":
        return solve_three_mass(case, **dict(options or {}))
    if model == "bouc_wen_esa":
        return solve_bouc_wen(case, **dict(options or {}))
    raise UserInputError(f"--model {model!r}: the scipy engine offers three_mass, bouc_wen_esa for lslg_gear")
