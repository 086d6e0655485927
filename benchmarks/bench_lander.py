"""Rocket lander (seed 000): wall time of --model flexible vs rigid (issue 4 item 7) and, in
full mode, the mode-count convergence table (issue 4 item 5).

Both models run the all-legs case in the same process one after the other (the CB bodies come
from the cache: a first run reduces the two part files once, ~ 30-40 s each, not timed).
Smoke: 0.05 s simulated; full: 0.5 s simulated + the convergence study (5 flexible runs of
the whole case; ``BENCH_LANDER_CONVERGENCE=0`` in the environment skips it).
"""
from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from benchmarks.figures import fig
from flexland.case import load_case

CASE = Path(__file__).resolve().parents[1] / "cases" / "rlv_all_legs.toml"




REFERENCE = Path(__file__).resolve().parent / "reference_paths.json"
REF_KEY = "rlv_all_legs_flexible_0.5s"
PEAKS = ("peak_accel_g", "peak_strut_force_n", "max_stroke_m", "peak_ground_force_n")


def _timed_run(case, model, cpu: bool = False):
    from flexland.analysis.runs import simulate

    t0, c0 = time.perf_counter(), time.process_time()
    r = simulate(case, model=model)
    out = (time.perf_counter() - t0, r)
    return (*out, time.process_time() - c0) if cpu else out


def _timed_rigid_equal_settings(case):
    """--model rigid with the flexible model's solver settings on top of its own (adaptive step,
    Newton tolerances and iteration limit of ``configure_flexible_solver``): the equal-settings
    partner of the flexible run (same step, output step and Newton settings). CPU s and result."""
    from flexland.engine.exudyn import rlv_lander, runner

    c0 = time.process_time()
    built = rlv_lander.build_model(case, "rigid")
    base = built.configure

    def configure(settings):
        base(settings)
        rlv_lander.configure_flexible_solver(settings, case.leg.flexible_newton_max_iterations)
    built.configure = configure
    r = runner.run(built, case, "rigid")
    return time.process_time() - c0, r


# solver settings, not model data: a reference path stays valid when only these change (the
# acceptance check is exactly that a solver change keeps the peaks)
SOLVER_KEYS = {"simulation": ("step_s", "output_step_s"), "leg": ("flexible_newton_max_iterations",)}


def model_switches() -> dict:
    """Physics switches of the flexible lander model that live in code, not in the case (ffrfconv:
    axial stiffening of the legs' FFRF bodies, modal damping on free-free modes). Solver-side
    options (e.g. ffrf.AXIAL_STIFFENING_JACOBIAN) are not model data and stay out."""
    from flexland.engine.exudyn import lander_flexible

    return {"axial_stiffening": bool(lander_flexible.FlexibleLegFactory.axial_stiffening),
            "free_free_damping": bool(lander_flexible.FREE_FREE_DAMPING)}


def model_fingerprint(case_text: str | None = None) -> str:
    """Hash of the case's model data (its TOML content without comments, [provenance] and
    SOLVER_KEYS), of the two leg part files and of the flexible model's physics switches in code
    (:func:`model_switches`, added to the hash only when on, so that the fingerprints of entries stored
    before the switches existed are unchanged): the stored reference path applies only to the
    model it was computed with. ``case_text``: another version of the case file (tests)."""
    import hashlib
    import json
    import tomllib

    root = CASE.parents[1]
    data = tomllib.loads(CASE.read_text() if case_text is None else case_text)
    data.pop("provenance", None)  # labels of the keys, not model data
    for section, keys in SOLVER_KEYS.items():
        for k in keys:
            data.get(section, {}).pop(k, None)
    parts = [root / "fem_meshes" / "rlv_main_strut.toml", root / "fem_meshes" / "rlv_aux_beam.toml"]
    blob = json.dumps(data, sort_keys=True).encode() + b"".join(f.read_bytes() for f in parts)
    blob += "".join(f";{name}" for name, on in model_switches().items() if on).encode()
    return hashlib.sha256(blob).hexdigest()[:16]


def reference_figures(flex_metrics: dict, t_end: float) -> list[dict]:
    """Peaks of this run vs the stored reference path of the same model (fingerprint)."""
    import json

    # the stored entry whose fingerprint matches the current case and part files (entries are
    # added, never overwritten, when the model changes)
    refs = [v for k, v in json.loads(REFERENCE.read_text()).items() if k.startswith(REF_KEY)]
    ref = next((v for v in refs if v.get("model_fingerprint") == model_fingerprint()), {})
    if t_end != 0.5 or not ref:
        why = "smoke run" if t_end != 0.5 else "the case or part files changed since the reference path was stored"
        return [fig("lander_flexible_peak_change_vs_reference_path", None, "-", f"skipped: {why}",
                    "<= 0.01", "accuracy")]
    changes = {k: abs(flex_metrics[k] / ref["peaks"][k] - 1) for k in PEAKS}
    return [fig("lander_flexible_peak_change_vs_reference_path", max(changes.values()), "-",
                "max relative change of the flexible headline peaks vs the reference path "
                f"({ref['source']}): " + ", ".join(f"{k} {v:.1e}" for k, v in changes.items()),
                "<= 0.01", "accuracy", {"max": 0.01})]


def run(smoke: bool, out_dir=None) -> list[dict]:
    from flexland.analysis.convergence import format_table, mode_convergence
    from flexland.analysis.metrics import headline_metrics
    from flexland.systems.rlv_lander import SYSTEM

    t_end = 0.05 if smoke else 0.5
    case = load_case(CASE, [f"simulation.end_time_s={t_end}"])
    # warm the CB cache outside the timing (first use reduces the part files)
    _timed_run(load_case(CASE, ["simulation.end_time_s=0.001"]), "flexible")
    t_rigid, rigid, c_rigid = _timed_run(case, "rigid", cpu=True)
    t_flex, flex, c_flex = _timed_run(case, "flexible", cpu=True)
    c_rigid_eq, rigid_eq = _timed_rigid_equal_settings(case)
    ratio = t_flex / t_rigid
    pr, pf = headline_metrics(rigid, SYSTEM), headline_metrics(flex, SYSTEM)
    impact = 0.5 * case.vehicle.total_mass_kg * case.touchdown.vertical_velocity_m_s**2
    e_err = float(np.max(np.abs(flex.channels["energy_error"]))) / impact
    figures = [
        fig("lander_flexible_over_rigid_wall_ratio", ratio, "x",
            f"wall time of --model flexible / --model rigid, rlv_all_legs, {t_end} s simulated, "
            f"same process, cached CB bodies, {flex.meta.get('n_modes')} modes per part "
            f"(rigid {t_rigid:.2f} s, flexible {t_flex:.2f} s; flexible "
            f"{flex.meta.get('steps')} steps, {flex.meta.get('newton_iterations')} Newton "
            f"iterations, {flex.meta.get('jacobian_updates')} Jacobians)",
            "<= 5 (issue 16)", "speed"),
        fig("lander_flexible_over_rigid_cpu_ratio", c_flex / c_rigid, "x",
            f"the same on process CPU time (rigid {c_rigid:.2f} s, flexible {c_flex:.2f} s; less sensitive to "
            "other load on the shared machine)", "<= 5 (issue 16)"),
        fig("lander_flexible_over_rigid_equal_settings_cpu_ratio", c_flex / c_rigid_eq, "x",
            f"headline (issue 16 at equal settings): CPU of the same flexible run / CPU of --model "
            f"rigid with the flexible model's solver settings (same step {case.simulation.step_s:g} s, "
            f"output step, adaptive step, Newton tolerances and limit "
            f"{case.leg.flexible_newton_max_iterations}): rigid {c_rigid_eq:.2f} s CPU "
            f"({rigid_eq.meta.get('steps')} steps, {rigid_eq.meta.get('newton_iterations')} Newton "
            f"iterations, {rigid_eq.meta.get('jacobian_updates')} Jacobians), flexible {c_flex:.2f} s; "
            f"exudyn module {_module_name()}", "<= 5 (issue 16)", "speed"),
        fig("lander_flexible_wall_per_simulated_s", t_flex / t_end, "s/s",
            "flexible lander wall time per simulated second (informative; shared machine)"),
        fig("lander_flexible_energy_error", e_err, "-",
            "max |energy balance error| / impact energy, flexible all-legs run (FFRF kinetic, "
            "strain and modal damping terms included)", "< 0.02", "accuracy", {"max": 0.02}),
        fig("lander_flexible_vs_rigid_peak_strut_force", pf["peak_strut_force_n"]
            / pr["peak_strut_force_n"] - 1, "-",
            "flexible / rigid - 1, peak buffer axial force of leg 1 (raw samples)", None, "accuracy"),
        fig("lander_flexible_vs_rigid_peak_accel", pf["peak_accel_g"] / pr["peak_accel_g"] - 1,
            "-", "flexible / rigid - 1, peak vehicle acceleration (raw samples)", None, "accuracy"),
    ]
    figures += reference_figures(pf, t_end)
    figures += speed_settings_figures(CASE, t_end, flex, c_flex, c_rigid)
    if not smoke and os.environ.get("BENCH_LANDER_CONVERGENCE", "1") != "0":
        rows = mode_convergence(load_case(CASE, []))
        last = rows[-2]
        figures.append(fig(
            "lander_mode_convergence_last_change", max(last["change_peak_strut_force_n_to_next"],
                                                       last["change_peak_accel_g_to_next"]), "-",
            "relative change of peak strut load / accel from 16 to 24 CB modes per part; "
            "table:\n" + format_table(rows, SYSTEM), "< 0.01", "accuracy", {"max": 0.01}))
        for row in rows:
            figures.append(fig(f"lander_flexible_wall_s.modes_{row['n_modes']}",
                               row["wall_time_s"], "s",
                               f"wall time of the full flexible all-legs case with "
                               f"{row['n_modes']} CB modes per part (same run)"))
        if out_dir is not None:
            plot_cost_vs_modes([r["n_modes"] for r in rows], [r["wall_time_s"] for r in rows],
                               Path(out_dir) / "lander_cost_vs_modes.png")
    return figures


# issue 16 levers that are case keys (not the case defaults): the flexible sea Monte Carlo's
# settings (cases/studies/rlv_sea_mc_flexible.toml)
SPEED_SETTINGS = ("simulation.step_s=2e-4", "simulation.output_step_s=2e-4",
                  "leg.flexible_newton_max_iterations=12")


def leg_peaks(result) -> dict:
    """Largest sample of accel and of every leg's strut load and stroke."""
    keys = [k for k in result.channels if k == "accel" or k.startswith(("strut_force_", "stroke_"))
            and not k.startswith("stroke_rate")]
    return {k: float(np.max(result.channels[k])) for k in keys}


def speed_settings_figures(case_path, t_end, flex, c_flex, c_rigid) -> list[dict]:
    """The flexible run with SPEED_SETTINGS against the case-settings run of the same process:
    CPU ratios (vs the rigid run at the case step, and vs a rigid run at the same step) and the
    largest change of any leg's peak accel / strut load / stroke."""
    over = [f"simulation.end_time_s={t_end}", *SPEED_SETTINGS]
    _, flex_s, c_flex_s = _timed_run(load_case(case_path, over), "flexible", cpu=True)
    _, _, c_rigid_s = _timed_run(load_case(case_path, over[:3]), "rigid", cpu=True)
    ref, new = leg_peaks(flex), leg_peaks(flex_s)
    change = {k: abs(new[k] / ref[k] - 1.0) for k in ref}
    worst = max(change, key=change.get)
    module = _module_name()
    note = (f"{', '.join(SPEED_SETTINGS)}; flexible {c_flex_s:.2f} s CPU ({flex_s.meta.get('steps')} "
            f"steps, {flex_s.meta.get('newton_iterations')} Newton iterations, "
            f"{flex_s.meta.get('jacobian_updates')} Jacobians) vs {c_flex:.2f} s with the case "
            f"settings; exudyn module {module}")
    return [
        fig("lander_flexible_speed_settings_over_rigid_cpu_ratio", c_flex_s / c_rigid, "x",
            f"CPU of --model flexible with the sea-MC speed settings / CPU of --model rigid with "
            f"the case settings (rigid {c_rigid:.2f} s), rlv_all_legs {t_end} s: " + note,
            "<= 5 (issue 16)", "speed"),
        fig("lander_flexible_speed_settings_over_rigid_same_step_cpu_ratio", c_flex_s / c_rigid_s, "x",
            f"the same flexible run / --model rigid at the same step 2e-4 s (rigid {c_rigid_s:.2f} s CPU)",
            "<= 5 (issue 16)", "speed"),
        fig("lander_flexible_speed_settings_peak_change", change[worst], "-",
            "largest relative change of a peak (accel, strut_force_1..4, stroke_1..4) of the "
            "speed-settings flexible run vs the case-settings flexible run of the same benchmark "
            f"(largest: {worst}; " + ", ".join(f"{k} {v:.1e}" for k, v in change.items()) + ")",
            "<= 0.01", "accuracy", {"max": 0.01}),
    ]


def _module_name() -> str:
    return ("exudynCPPfast (EXUDYN_MODULE=fast)" if "fast" in os.environ.get("EXUDYN_MODULE", "")
            else "exudynCPP (default module)")


def plot_cost_vs_modes(n_modes, wall_s, path):
    """Scaling curve: flexible lander wall time vs CB modes per part, with a power-law fit."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n, w = np.asarray(n_modes, float), np.asarray(wall_s, float)
    slope, icpt = np.polyfit(np.log(n), np.log(w), 1)
    fig_, ax = plt.subplots(figsize=(5.5, 3.6))
    ax.loglog(n, w, "o-", label="measured")
    ax.loglog(n, np.exp(icpt) * n**slope, "--", label=f"fit ~ modes^{slope:.2f}")
    ax.set_xlabel("CB modes per part (strut and aux beam)")
    ax.set_ylabel("wall time, rlv_all_legs flexible [s]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig_.tight_layout()
    fig_.savefig(path, dpi=120)
    plt.close(fig_)
    return slope
