"""Issue 16 item 1 (perf4): where the Newton iterations and Jacobians of a lander run go.

One run of a lander case (--model flexible or rigid) with a pre-step hook that records
exudyn's solver counters at every step *attempt* (a step that fails Newton is retried with a
smaller step, and the hook sees the retry), exudyn's solver timers (``profiling.profile_run``)
and, at the final state, the cost of one residual (mass matrix + ODE2 RHS) and one ODE2
Jacobian (``profiling.term_costs``). Writes one JSON object (appended to ``EXP_LOG``):
totals, the split of iterations / Jacobians between accepted and failed attempts, and the
failure events (clusters of failed attempts within 1 ms: time, failed attempts, smallest step,
iterations and Jacobians spent, modified-Newton rejections).

    EXP_FAST=1 python benchmarks/lander_newton_events.py cases/rlv_all_legs.toml flexible 0.5 case \
        ['{"timeIntegration.newton.maxIterations": 8}']

Not a bench_* module: ``python -m benchmarks`` does not run it."""
import json
import os
import sys
import time

if os.environ.get("EXP_FAST") == "1":
    sys.exudynFast = True
import numpy as np

from flexland.case import load_case
from flexland.engine.exudyn import rlv_lander
from flexland.engine.exudyn.profiling import profile_run, term_costs


def set_path(obj, key, value):
    parts = key.split(".")
    for p in parts[:-1]:
        obj = getattr(obj, p)
    setattr(obj, parts[-1], value)


def analyse(rec, t_end):
    """Attempts from consecutive pre-step records (t_target, h, newton, jac, rejected)."""
    att = []
    for a, b in zip(rec, rec[1:] + [None]):
        if b is None:
            break
        ok = b[0] > a[0] + 1e-15  # next target later: accepted; earlier/equal: retried
        att.append({"t": a[0], "h": a[1], "newton": b[2] - a[2], "jac": b[3] - a[3],
                    "rejected_modified": b[4] - a[4], "ok": ok})
    acc = [x for x in att if x["ok"]]
    bad = [x for x in att if not x["ok"]]
    events, cur = [], None
    for x in bad:
        if cur is None or x["t"] - cur["t_last"] > 1e-3:
            cur = {"t_first": x["t"], "t_last": x["t"], "failed_attempts": 0, "newton": 0, "jac": 0,
                   "min_step": x["h"], "rejected_modified": 0}
            events.append(cur)
        cur["t_last"] = x["t"]
        cur["failed_attempts"] += 1
        cur["newton"] += x["newton"]
        cur["jac"] += x["jac"]
        cur["rejected_modified"] += x["rejected_modified"]
        cur["min_step"] = min(cur["min_step"], x["h"])
    # accepted steps right after a failure (the recovery at the reduced step)
    it_hist = np.bincount([x["newton"] for x in acc]).tolist() if acc else []
    return {"attempts": len(att), "accepted": len(acc), "failed": len(bad),
            "newton_accepted": sum(x["newton"] for x in acc), "jac_accepted": sum(x["jac"] for x in acc),
            "newton_failed": sum(x["newton"] for x in bad), "jac_failed": sum(x["jac"] for x in bad),
            "accepted_iterations_histogram": it_hist,
            "steps_below_case_step": sum(1 for x in acc if x["h"] < 0.99 * acc[0]["h"]) if acc else 0,
            "events": events}


def main():
    case_path, model, t_end, variant = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
    extra = json.loads(sys.argv[5]) if len(sys.argv) > 5 else {}
    overrides = [f"simulation.end_time_s={t_end}"] + list(extra.pop("_set", []))
    from flexland.engine.exudyn import lander_flexible

    if "_aux_frame_at_pad" in extra:  # default: the class's (False)
        lander_flexible.FlexibleLegFactory.aux_frame_at_pad = bool(extra.pop("_aux_frame_at_pad"))
    aux_at_pad = lander_flexible.FlexibleLegFactory.aux_frame_at_pad
    if "_rotation_parameters" in extra:
        lander_flexible.FlexibleLegFactory.rotation_parameters = extra.pop("_rotation_parameters")
    if "_position_markers_for_forces" in extra:
        lander_flexible.FlexibleLegFactory.position_markers_for_forces = bool(extra.pop("_position_markers_for_forces"))
    case = load_case(case_path, overrides)
    built = rlv_lander.build_model(case, model)
    mbs = built.mbs
    rec = []

    def pre_step(mbs_, t):
        s = mbs_.sys["dynamicSolver"].it
        rec.append((float(t), float(s.currentStepSize), int(s.newtonStepsCount), int(s.newtonJacobiCount),
                    int(s.rejectedModifiedNewtonSteps)))
        return True

    mbs.SetPreStepUserFunction(pre_step)
    orig = built.configure

    def configure(settings):
        if orig is not None:
            orig(settings)
        for k, v in extra.items():
            set_path(settings, k, v)
    built.configure = configure
    c0 = time.process_time()
    prof = profile_run(built, case)
    cpu = time.process_time() - c0
    s = mbs.sys["dynamicSolver"].it
    rec.append((float(s.currentTime) + 1.0, 0.0, int(s.newtonStepsCount), int(s.newtonJacobiCount),
                int(s.rejectedModifiedNewtonSteps)))
    costs = term_costs(mbs)
    t, ch = built.read_channels()
    peaks = {k: float(np.max(np.abs(np.asarray(v)))) for k, v in ch.items()
             if k.startswith(("accel", "strut_force", "stroke_", "ground_force")) and not k.startswith("stroke_rate")}
    out = {"variant": variant, "model": model, "case": os.path.basename(case_path), "t_end": t_end,
           "settings": {**extra, "_set": overrides, "_aux_frame_at_pad": aux_at_pad,
                        "_position_markers_for_forces": lander_flexible.FlexibleLegFactory.position_markers_for_forces}, "exudyn_fast": bool(getattr(sys, "exudynFast", False)),
           "cpu_s": cpu, "solver_timers_s": prof["timers_s"], "steps": prof.get("steps"),
           "newton_iterations": prof.get("newton_iterations"), "jacobian_updates": prof.get("jacobian_updates"),
           "residual_us": costs["mass_matrix_us"] + costs["ode2_rhs_us"], "jacobian_ode2_us": costs["jacobian_ode2_us"],
           "term_costs_us": costs, **analyse(rec, t_end), "peaks": peaks}
    print(json.dumps({k: v for k, v in out.items() if k not in ("events", "peaks", "term_costs_us")}))
    with open(os.environ.get("EXP_LOG", "lander_newton_events.jsonl"), "a") as fh:
        fh.write(json.dumps(out, default=float) + "\n")


if __name__ == "__main__":
    main()
