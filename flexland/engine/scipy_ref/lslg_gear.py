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
    ys = np.empty((6, n))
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
    x1, s, v1, sd, diss, work = ys
    chans = lg.three_mass_channels(gm, t_out, x1, v1, s, sd, dissipated=diss, runway_work=work)
    meta = {"engine": "scipy", "model": "three_mass", "method": method, "rtol": rtol, "wall_time_s": wall,
            "n_rhs_evaluations": int(nfev)}
    return Result(t_out, chans, {}, meta)


def simulate(case: lg.LslgCase, model: str = "three_mass", progress: bool = False,
             options: dict | None = None) -> Result:
    """``model``: "three_mass" (``options``: rtol, atol, method)."""
    if model != "three_mass":
        raise UserInputError(f"--model {model!r}: the scipy engine offers three_mass for lslg_gear")
    return solve_three_mass(case, **dict(options or {}))
