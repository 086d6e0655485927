"""Issue 16 (perf5): per-evaluation costs of exact levers, robust to the machine's load.

Each variant's flexible rlv_all_legs model is built and solved for T_END s (so the state is a
loaded one), then the solver's mass matrix, ODE2 RHS (residual), algebraic equations and ODE2
Jacobian are timed per call, ROUNDS times in interleaved order over the variants; the figure is
the minimum over rounds of the per-call time (process CPU time; the load inflates a round, never
shrinks it). A lever that changes no count and no peak (exact) saves per 0.5 s run about
(its per-iteration saving) x Newton iterations + (its per-Jacobian saving) x Jacobians.

    EXP_FAST=1 python benchmarks/perf5_micro.py OUT.json ROUNDS T_END VARIANTS.json

VARIANTS.json as for benchmarks/lander_ab.py ("factory" and "solver", "model", "solver_as_flexible" keys; "solver" keys of
the linear solver do not act on these calls). Not a bench_* module."""
import json
import os
import sys
import time

if os.environ.get("EXP_FAST") == "1":
    sys.exudynFast = True

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from benchmarks.lander_ab import build_variant  # noqa: E402
from flexland.engine.exudyn import runner  # noqa: E402


def build(v: dict, t_end: float):
    built, case, model = build_variant(v, t_end)
    runner.run(built, case, model)
    return built


def per_call_cpu_us(fn, min_time_s: float = 0.05, max_calls: int = 5000) -> float:
    n, t0 = 0, time.process_time()
    while True:
        fn()
        n += 1
        dt = time.process_time() - t0
        if dt >= min_time_s or n >= max_calls:
            return 1e6 * dt / n


def calls(mbs) -> dict:
    sol = mbs.sys["dynamicSolver"]
    return {"mass_matrix": lambda: sol.ComputeMassMatrix(mbs),
            "ode2_rhs": lambda: sol.ComputeODE2RHS(mbs),
            "algebraic_equations": lambda: sol.ComputeAlgebraicEquations(mbs),
            "jacobian_ode2": lambda: sol.ComputeJacobianODE2RHS(mbs, 1.0, 0.0, 0.0)}


def main():
    if len(sys.argv) != 5:
        print("usage: perf5_micro.py OUT.json ROUNDS T_END VARIANTS.json", file=sys.stderr)
        sys.exit(2)
    out, rounds, t_end = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    variants = json.loads(open(sys.argv[4]).read())
    built = {name: build(v, t_end) for name, v in variants.items()}
    times = {name: {k: [] for k in calls(b.mbs)} for name, b in built.items()}
    for _ in range(rounds):
        for name, b in built.items():
            for k, fn in calls(b.mbs).items():
                times[name][k].append(per_call_cpu_us(fn, min_time_s=0.2 if k == "jacobian_ode2" else 0.05))
    res = {name: {"variant": variants[name], "min_us": {k: min(x) for k, x in t.items()}, "rounds_us": t}
           for name, t in times.items()}
    for name, r in res.items():
        print(name, {k: round(x, 1) for k, x in r["min_us"].items()})
    with open(out, "w") as fh:
        json.dump({"exudyn_fast": bool(getattr(sys, "exudynFast", False)), "t_end_s": t_end, "rounds": rounds,
                   "variants": res}, fh, indent=1)


if __name__ == "__main__":
    main()
