"""Issue 16 (perf4): A/B CPU comparison of lander solver/model variants in ONE process, in
interleaved order (A B C ... A B C ...), so that the load of the shared machine hits every
variant alike. Per run: process CPU time, steps / Newton iterations / Jacobians, the
benchmark's headline peaks (``headline_metrics``), every leg's peaks and the energy error.

    EXP_FAST=1 python benchmarks/lander_ab.py OUT.json REPEATS VARIANTS.json

VARIANTS.json: {"name": {"model": "flexible", "t_end": 0.5, "set": [case overrides],
"solver": {"timeIntegration.newton.maxIterations": 10}, "factory": {"attribute": value},
"solver_as_flexible": false}}; "factory" sets FlexibleLegFactory class attributes,
"solver_as_flexible" applies ``configure_flexible_solver`` to a rigid run (equal Newton
settings). Not a bench_* module."""
import json
import os
import sys
import time

if os.environ.get("EXP_FAST") == "1":
    sys.exudynFast = True
import numpy as np

from flexland.analysis.metrics import headline_metrics
from flexland.case import load_case
from flexland.engine.exudyn import lander_flexible, rlv_lander, runner
from flexland.systems.rlv_lander import SYSTEM

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "cases", "rlv_all_legs.toml")
FACTORY_DEFAULTS = {k: getattr(lander_flexible.FlexibleLegFactory, k)
                    for k in ("aux_frame_at_pad", "position_markers_for_forces", "rotation_parameters",
                              "axial_stiffening", "stiffening_block", "stiffening_zero_mass")}


def set_path(obj, key, value):
    parts = key.split(".")
    for p in parts[:-1]:
        obj = getattr(obj, p)
    setattr(obj, parts[-1], value)


def build_variant(v: dict, t_end: float | None = None):
    """(built model, case, model name) of variant ``v``: factory attributes set, the case with
    its overrides, the solver settings of ``solver`` / ``solver_as_flexible`` applied."""
    for k, val in {**FACTORY_DEFAULTS, **v.get("factory", {})}.items():
        setattr(lander_flexible.FlexibleLegFactory, k, val)
    t_end = v.get("t_end", 0.5) if t_end is None else t_end
    case = load_case(v.get("case", CASE), [f"simulation.end_time_s={t_end}", *v.get("set", [])])
    model = v.get("model", "flexible")
    built = rlv_lander.build_model(case, model)
    base = built.configure

    def configure(settings):
        base(settings)
        if v.get("solver_as_flexible"):
            rlv_lander.configure_flexible_solver(settings, case.leg.flexible_newton_max_iterations)
        for k, val in v.get("solver", {}).items():
            set_path(settings, k, val)
    built.configure = configure
    return built, case, model


def run_variant(v: dict) -> dict:
    c0 = time.process_time()
    built, case, model = build_variant(v)
    r = runner.run(built, case, model)
    cpu = time.process_time() - c0
    impact = 0.5 * case.vehicle.total_mass_kg * case.touchdown.vertical_velocity_m_s**2
    legs = {k: float(np.max(r.channels[k])) for k in r.channels
            if k == "accel" or (k.startswith(("strut_force_", "stroke_")) and not k.startswith("stroke_rate"))}
    return {"cpu_s": cpu, "steps": r.meta.get("steps"), "newton": r.meta.get("newton_iterations"),
            "jac": r.meta.get("jacobian_updates"),
            "headline": {k: headline_metrics(r, SYSTEM)[k] for k in
                         ("peak_accel_g", "peak_strut_force_n", "max_stroke_m", "peak_ground_force_n")},
            "leg_peaks": legs,
            "energy_error": float(np.max(np.abs(r.channels["energy_error"]))) / impact}


def run_interleaved(variants: dict, repeats: int, run=None, on_row=None) -> dict:
    """Every variant once per repeat, in turn (one process: the machine's load drifts alike);
    ``on_row(res)`` after every run (partial results survive a later failure)."""
    run = run or run_variant
    run({"t_end": 0.001})  # warm the CB caches and imports outside the timing
    res = {k: [] for k in variants}
    for rep in range(repeats):
        for name, v in variants.items():
            row = run(v)
            res[name].append(row)
            if on_row:
                on_row(res)
            print(name, rep, f"{row['cpu_s']:.2f} s", row["steps"], row["newton"], row["jac"],
                  {k: round(x, 6) for k, x in row["headline"].items()}, f"E {row['energy_error']:.4f}", flush=True)
    return res


def summary(variants: dict, res: dict) -> dict:
    return {name: {"variant": variants[name], "cpu_s": [r["cpu_s"] for r in rows],
                   "cpu_s_min": min(r["cpu_s"] for r in rows), "runs": rows} for name, rows in res.items() if rows}


def main():
    out, repeats, variants = sys.argv[1], int(sys.argv[2]), json.loads(open(sys.argv[3]).read())

    def write(res):
        with open(out, "w") as fh:
            json.dump({"exudyn_fast": bool(getattr(sys, "exudynFast", False)), "repeats": repeats,
                       "done": [len(rows) for rows in res.values()],
                       "order": "interleaved", "variants": summary(variants, res)}, fh, indent=1, default=float)
    for v in variants.values():  # bad case overrides fail here, before any run
        load_case(v.get("case", CASE), [f"simulation.end_time_s={v.get('t_end', 0.5)}", *v.get("set", [])])
    write(run_interleaved(variants, repeats, on_row=write))


if __name__ == "__main__":
    main()
