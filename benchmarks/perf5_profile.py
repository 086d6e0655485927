"""Issue 16 (perf5) item 1: where the time of the corrected flexible lander goes.

One flexible rlv_all_legs run (and one rigid run at the flexible solver settings), each solved
once with exudyn's solver timers and cProfile (``flexland.engine.exudyn.profiling.profile_run``,
split as in ``benchmarks/bench_profile.py``), plus the Python time per user function (the
cProfile of that solve, grouped by file:function), and the per-evaluation costs of one residual
/ Jacobian (``profiling.term_costs``). cProfile inflates the Python share (~1 us per call).

    python benchmarks/perf5_profile.py OUT.json T_END [set ...]

Default module: the fast module (EXP_FAST=1) has no solver timers (all zero). PERF5_PER_PART=1:
one stiffening object per part (``FlexibleLegFactory.stiffening_block = False``, the code
before perf5).

Not a bench_* module."""
import cProfile
import json
import os
import pstats
import sys
import types

if os.environ.get("EXP_FAST") == "1":
    sys.exudynFast = True

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from benchmarks.bench_profile import split  # noqa: E402
from flexland.case import load_case  # noqa: E402
from flexland.engine.exudyn import lander_flexible, profiling, rlv_lander  # noqa: E402

if os.environ.get("PERF5_PER_PART") == "1":
    lander_flexible.FlexibleLegFactory.stiffening_block = False

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROFILES = []


class _Recording(cProfile.Profile):
    def __init__(self, *a, **k):
        super().__init__(*a, **k)
        PROFILES.append(self)


profiling.cProfile = types.SimpleNamespace(Profile=_Recording)  # keep the solve's profile


def python_by_function(prof, top: int = 15) -> list:
    stats = pstats.Stats(prof).stats
    rows = [(f"{os.path.relpath(fn, ROOT) if fn.startswith(ROOT) else fn}:{line}:{name}", tt, nc)
            for (fn, line, name), (_, nc, tt, _, _) in stats.items()
            if not (fn == "~" and "SolveSystem" in name)]
    rows.sort(key=lambda r: -r[1])
    return [{"function": f, "own_s": tt, "calls": nc, "us_per_call": 1e6 * tt / max(nc, 1)} for f, tt, nc in rows[:top]]


def profile(model: str, t_end: float, overrides: list) -> dict:
    case = load_case(os.path.join(ROOT, "cases", "rlv_all_legs.toml"), [f"simulation.end_time_s={t_end}", *overrides])
    built = rlv_lander.build_model(case, model)
    if model == "rigid":  # the flexible Newton settings (equal-settings ratio)
        base = built.configure

        def configure(settings):
            base(settings)
            rlv_lander.configure_flexible_solver(settings, case.leg.flexible_newton_max_iterations)
        built.configure = configure
    PROFILES.clear()
    prof = profiling.profile_run(built, case)
    costs = profiling.term_costs(built.mbs)
    out = {"model": model, "end_time_s": t_end, "overrides": overrides, **prof, "term_costs_us": costs,
           "split_s": split(prof, costs), "python_by_function": python_by_function(PROFILES[-1])}
    built.keep.clear()
    return out


def main():
    out, t_end, overrides = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
    profile("flexible", 0.001, overrides)  # warm caches
    runs = [profile(m, t_end, overrides) for m in ("flexible", "rigid")]
    for r in runs:
        tot = r["timers_s"]["total"]
        print(r["model"], f"total {tot:.2f} s", r["steps"], r["newton_iterations"], r["jacobian_updates"],
              {k: round(v / tot, 3) for k, v in r["split_s"].items()})
        for row in r["python_by_function"][:8]:
            print("   ", row)
    with open(out, "w") as fh:
        json.dump({"exudyn_fast": bool(getattr(sys, "exudynFast", False)),
                   "stiffening_block": lander_flexible.FlexibleLegFactory.stiffening_block, "runs": runs}, fh, indent=1, default=float)


if __name__ == "__main__":
    main()
