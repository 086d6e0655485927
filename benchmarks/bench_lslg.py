"""Seed-004 lever-spring gear: flexible/rigid wall ratio, the 30-condition sweep's wall time
on 2 workers, model agreement (exudyn three-mass vs scipy, multibody lever vs three-mass),
energy balance, step and Craig-Bampton mode-count convergence of the peak ground force."""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.figures import fig
from flexland.api import impact_energy_j, load_case, simulate
from flexland.engine.scipy_ref.lslg_gear import solve_three_mass

ROOT = Path(__file__).resolve().parents[1]
SIMULINK = ROOT / "cases" / "lslg_simulink.toml"
MULTIBODY = ROOT / "cases" / "lslg_multibody.toml"
STUDY = ROOT / "cases" / "studies" / "lslg_sweep.toml"


def _best(fn, reps):
    best, out = float("inf"), None
    for _ in range(reps):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def _sweep_wall(model: str, case: Path, workers: int = 2) -> tuple[float, int]:
    from flexland.study import build_spec, run_study

    spec = build_spec(str(case), study=str(STUDY), model=model)
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        out = run_study(spec, Path(d) / model, workers=workers, progress=False, report=False)
        return time.perf_counter() - t0, out.n_ok


def run(smoke: bool) -> list[dict]:
    t_end = 0.1 if smoke else 0.6
    reps = 1 if smoke else 3
    ov = {"simulation.end_time_s": t_end}
    mb = load_case(MULTIBODY, ov)
    simulate(mb, model="flexible")  # build / load the CB body outside the timing
    t_r, rig = _best(lambda: simulate(mb, model="rigid"), reps)
    t_f, flex = _best(lambda: simulate(mb, model="flexible"), reps)
    sim = load_case(SIMULINK, ov)
    t_3, three = _best(lambda: simulate(sim, model="three_mass"), reps)
    t_s, ref = _best(lambda: solve_three_mass(sim), reps)
    ref_tube = solve_three_mass(mb)
    pk = lambda r: float(np.max(r["ground_force"]))  # noqa: E731
    e0 = impact_energy_j(mb)
    figures = [
        fig("lslg_flexible_over_rigid_wall_ratio", t_f / t_r, "x",
            f"wall time of the flexible (CB/FFRF tube) over the rigid multibody lever, {t_end} s simulated "
            f"(flexible {t_f:.3f} s, rigid {t_r:.3f} s; CB body cached)"),
        fig("lslg_rigid_over_three_mass_wall_ratio", t_r / t_3, "x",
            f"multibody rigid lever over the exudyn three-mass model ({t_r:.3f} s / {t_3:.3f} s)"),
        fig("lslg_flexible_wall_per_simulated_s", t_f / t_end, "s/s", "flexible model wall time per simulated second"),
        fig("lslg_three_mass_exudyn_vs_scipy_peak_rel_error", abs(pk(three) / pk(ref) - 1), "-",
            "peak ground force, exudyn three-mass vs scipy DOP853 three-mass", "<= 1e-3", "accuracy", {"max": 1e-3}),
        fig("lslg_rigid_lever_vs_three_mass_peak_rel_error", abs(pk(rig) / pk(ref_tube) - 1), "-",
            "peak ground force, multibody rigid lever (large rotation) vs three-mass (small angle), tube mass model",
            "<= 5e-3", "accuracy", {"max": 5e-3}),
        fig("lslg_flexible_peak_change", pk(flex) / pk(rig) - 1, "-",
            "peak ground force, flexible over rigid lever minus 1 (informative)"),
        fig("lslg_rigid_energy_rel_error", float(np.max(np.abs(rig["energy_error"]))) / e0, "-",
            "max |energy error| / touchdown kinetic energy, rigid lever", "<= 0.01", "accuracy", {"max": 0.01}),
        fig("lslg_flexible_energy_rel_error", float(np.max(np.abs(flex["energy_error"]))) / e0, "-",
            "max |energy error| / touchdown kinetic energy, flexible lever", "<= 0.02", "accuracy", {"max": 0.02}),
    ]
    # step convergence of the rigid lever (peak ground force), h -> h/2
    h = mb.simulation.step_s
    p = [pk(simulate(load_case(MULTIBODY, {"simulation.end_time_s": 0.2, "simulation.step_s": h / k,
                                           "simulation.output_step_s": h / k}), model="rigid")) for k in (1, 2)]
    figures.append(fig("lslg_rigid_peak_change_h_to_h_over_2", abs(p[0] / p[1] - 1), "-",
                       f"relative change of the peak ground force when h = {h:g} s is halved", "<= 2e-3",
                       "accuracy", {"max": 2e-3}))
    # the 30-condition sweep on 2 workers
    t_sw3, n3 = _sweep_wall("three_mass", SIMULINK)
    figures.append(fig("lslg_sweep30_three_mass_wall_2_workers_s", t_sw3, "s",
                       f"30-condition sweep (studies module, 2 workers), three-mass model ({n3} ok)"))
    if not smoke:
        t_swf, nf = _sweep_wall("flexible", MULTIBODY)
        figures.append(fig("lslg_sweep30_flexible_wall_2_workers_s", t_swf, "s",
                           f"30-condition sweep (studies module, 2 workers), flexible lever ({nf} ok; "
                           "includes each worker's CB-body preparation)"))
        base, prev = None, None
        for n in (4, 8, 12):
            r = simulate(load_case(MULTIBODY, {"simulation.end_time_s": 0.3, "leg.n_modes": n}), model="flexible")
            if base is not None:
                figures.append(fig(f"lslg_flexible_peak_change_modes_{prev}_to_{n}", abs(pk(r) / base - 1), "-",
                                   f"relative change of the flexible peak ground force, {prev} -> {n} CB modes",
                                   "<= 1e-3", "accuracy", {"max": 1e-3}))
            base, prev = pk(r), n
    return figures
