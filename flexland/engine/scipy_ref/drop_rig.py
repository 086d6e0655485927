"""Independent solution of the drop-rig equations with scipy's ``solve_ivp`` (tight
tolerances, dense output). Used by the tests and the benchmark as the reference for the
exudyn model; it shares only the force laws and the equations of motion, not the engine."""
from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from flexland.engine.scipy_ref.drop_rig_variants import VARIANTS, simulate_variant
from flexland.errors import UserInputError
from flexland.results import Result
from flexland.systems import drop_rig


def solve_reference(case: drop_rig.DropRigCase, rtol: float = 1e-10, atol: float = 1e-12,
                    method: str = "DOP853") -> Result:
    t_end = case.simulation.end_time_s
    t0 = time.perf_counter()
    sol = solve_ivp(drop_rig.rhs(case), (0.0, t_end), drop_rig.initial_state(case),
                    method=method, rtol=rtol, atol=atol, dense_output=True,
                    max_step=case.simulation.step_s * 10)
    wall = time.perf_counter() - t0
    if not sol.success:
        raise RuntimeError(f"reference integration failed: {sol.message}")
    n = int(round(t_end / case.simulation.output_step_s)) + 1
    t = np.linspace(0.0, t_end, n)
    y = sol.sol(t)
    if y.shape[0] == 5:
        x1, v1, x2, v2, d = y
        x3, v3 = x1, v1
    else:
        x1, v1, x3, v3, x2, v2, d = y
    chans = drop_rig.channels_from_states(case, t, x1, v1, x3, v3, x2, v2, dissipated_j=d)
    meta = {"engine": "scipy", "method": method, "rtol": rtol, "wall_time_s": wall,
            "n_rhs_evaluations": int(sol.nfev)}
    res = Result(t, chans, {}, {"model": "rigid", **meta})
    res.meta["dense"] = sol.sol
    return res


def simulate(case: drop_rig.DropRigCase, model: str = "rigid", progress: bool = False,
             options: dict | None = None) -> Result:
    """``model``: "rigid" (the DESIGN.md equations; ``options`` rtol, atol, method) or a
    model variant of :mod:`drop_rig_variants` (``options``: its parameters)."""
    options = dict(options or {})
    if model == "rigid":
        return solve_reference(case, **options)
    if model in VARIANTS:
        return simulate_variant(case, model, options)
    raise UserInputError(f"--model {model!r}: the scipy engine offers rigid, {', '.join(VARIANTS)}")
