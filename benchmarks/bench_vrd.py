"""Seed-001 VRD lander: cost of the analytic, rigid and flexible models per simulated second,
the flexible/rigid wall ratio, step convergence of the stroke figures (h vs h/2) and the
energy balance of the rigid multibody model."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from benchmarks.figures import fig
from flexland.api import impact_energy_j, load_case, simulate

CASE = Path(__file__).resolve().parents[1] / "cases" / "vrd_flat.toml"


def _run(overrides: dict, model: str, engine: str = "exudyn"):
    case = load_case(CASE, overrides)
    t0 = time.perf_counter()
    res = simulate(case, model=model, engine=engine)
    return time.perf_counter() - t0, res, case


def run(smoke: bool) -> list[dict]:
    t_end = 0.03 if smoke else 0.14  # 0.14 s: the whole first stroke (max rotation at ~0.1 s)
    ov = {"simulation.end_time_s": t_end}
    out = []
    w_an, _, _ = _run(ov, "analytic_lc", "scipy")
    w_rg, rg, case = _run(ov, "rigid")
    out.append(fig("vrd_analytic_wall_per_sim_s", w_an / t_end, "s/s",
                   "analytic_lc (scipy LSODA) wall time per simulated second, flat drop"))
    out.append(fig("vrd_rigid_wall_per_sim_s", w_rg / t_end, "s/s",
                   "rigid multibody (exudyn, h = 5e-5 s) wall time per simulated second"))
    err = float(np.max(np.abs(rg["energy_error"])) / impact_energy_j(case))
    out.append(fig("vrd_rigid_energy_error", err, "-", "max |energy error| / impact energy, rigid, "
                   "flat (the pad-impact transient)", kind="accuracy", limit={"max": 0.02}))
    if not smoke:  # step convergence of the stroke figures
        _, half, _ = _run({**ov, "simulation.step_s": 2.5e-5, "simulation.output_step_s": 2.5e-5}, "rigid")
        for key, ch, scale in (("max_rotation", "leg_rotation_1", 1.0), ("accel_lowpass", "accel_lowpass", 1.0)):
            a, b = float(np.max(rg[ch])) * scale, float(np.max(half[ch])) * scale
            out.append(fig(f"vrd_rigid_{key}_step_change", abs(a - b) / abs(b), "-",
                           f"relative change of max {ch} from h = 5e-5 to 2.5e-5 s", kind="accuracy",
                           limit={"max": 0.02}))
        w_fx, _, _ = _run({"simulation.end_time_s": 0.03}, "flexible")  # reduction cached by a first run
        w_fx, _, _ = _run({"simulation.end_time_s": 0.03}, "flexible")
        w_r3, _, _ = _run({"simulation.end_time_s": 0.03}, "rigid")
        out.append(fig("vrd_flexible_over_rigid_wall_ratio", w_fx / w_r3, "-",
                       "flexible PLA legs (CB/FFRF, 6 modes) over rigid legs, wall time, first 30 ms"))
    return out
