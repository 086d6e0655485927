"""Issue 16 speed levers, one run per call: a lander case with --model flexible or rigid,
case overrides and exudyn solver settings on top of the flexible solver configuration;
appends CPU/wall time, solver counts and every channel's peak (value, time) to a JSON-lines
log. The table in benchmarks/results/2026-12-15-perf3/README.md comes from
lander_speed_levers.jsonl there, made by calls such as

    EXP_FAST=1 python benchmarks/lander_speed_levers.py cases/rlv_all_legs.toml flexible 0.5 step2e-4 \
        '{"_set": ["simulation.step_s=2e-4", "simulation.output_step_s=2e-4"]}'
    EXP_FAST=1 python benchmarks/lander_speed_levers.py cases/rlv_all_legs.toml flexible 0.5 contr0.2 \
        '{"timeIntegration.newton.modifiedNewtonContractivity": 0.2}'

(EXP_FAST=1 or EXUDYN_MODULE=fast: exudyn's module without range checks; EXP_LOG: the log.)
Not a bench_* module: ``python -m benchmarks`` does not run it."""
import json, os, sys, time
if os.environ.get("EXP_FAST") == "1":
    sys.exudynFast = True
import numpy as np
from flexland.case import load_case
from flexland.engine.exudyn import rlv_lander
from flexland.analysis.runs import simulate

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lander_ab import set_path  # noqa: E402

case_path, model, t_end, variant = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
extra = json.loads(sys.argv[5]) if len(sys.argv) > 5 else {}
overrides = [f"simulation.end_time_s={t_end}"] + list(extra.pop("_set", []))
orig = rlv_lander.configure_flexible_solver

def patched(settings, *a):
    orig(settings, *a)
    for k, v in extra.items():
        set_path(settings, k, v)
rlv_lander.configure_flexible_solver = patched
case = load_case(case_path, overrides)
c0, t0 = time.process_time(), time.perf_counter()
r = simulate(case, model=model)
cpu, wall = time.process_time() - c0, time.perf_counter() - t0
ch = r.channels
out = {"variant": variant, "model": model, "t_end": t_end, "cpu_s": cpu, "wall_s": wall,
       "solve_s": r.meta.get("wall_time_s"),
       "steps": r.meta.get("steps"), "newton": r.meta.get("newton_iterations"), "jac": r.meta.get("jacobian_updates"),
       "peaks": {}}
for k, v in ch.items():
    if k.startswith(("accel", "strut_force", "stroke", "ground_force")):
        v = np.asarray(v)
        i = int(np.argmax(np.abs(v)))
        out["peaks"][k] = [float(v[i]), float(r.time_s[i])]
print(json.dumps(out))
with open(os.environ.get("EXP_LOG", "lander_speed_levers.jsonl"), "a") as fh:
    fh.write(json.dumps(out) + "\n")
