"""ffrfconv: short all-legs flexible runs (time histories of accel, strut_force_1, ground_force_1,
stroke_1), aux-beam frame at B or F, with switches; the code before ffrfconv is
{"stiff": false, "ffd": false}.

    FLEXLAND_CACHE_DIR=... python benchmarks/ffrf_layout_short.py OUT.json T_END '{"B": {}, "F": {"F": true}}'

variant keys: F (aux frame at the pad), stiff (axial stiffening, default true), ffd (free-free
damping, default true), set (case overrides), solver (settings paths)."""
import json, sys, time, os
sys.exudynFast = True
import numpy as np
from flexland.case import load_case
from flexland.engine.exudyn import lander_flexible, rlv_lander, runner

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lander_ab import set_path  # noqa: E402
CASE = "cases/rlv_all_legs.toml"
def run(v):
    lander_flexible.FlexibleLegFactory.aux_frame_at_pad = v.get("F", False)
    lander_flexible.FlexibleLegFactory.axial_stiffening = v.get("stiff", True)
    lander_flexible.FREE_FREE_DAMPING = v.get("ffd", True)
    case = load_case(v.get("case", CASE), [f"simulation.end_time_s={v['t']}", *v.get("set", [])])
    c0 = time.process_time()
    built = rlv_lander.build_model(case, "flexible")
    base = built.configure
    def configure(settings):
        base(settings)
        for k, val in v.get("solver", {}).items():
            set_path(settings, k, val)
    built.configure = configure
    r = runner.run(built, case, "flexible")
    ch = {k: np.asarray(r.channels[k]).tolist() for k in ("accel", "strut_force_1", "ground_force_1", "stroke_1") if k in r.channels}
    ch["time"] = np.asarray(r.time_s).tolist()
    ch["cpu_s"] = time.process_time() - c0
    ch["channels"] = sorted(r.channels)
    return ch
if __name__ == "__main__":
    out, t, variants = sys.argv[1], float(sys.argv[2]), json.loads(sys.argv[3])
    res = {}
    for name, v in variants.items():
        v = {"t": t, **v}
        res[name] = run(v)
        a = np.asarray(res[name]["accel"]); s = np.asarray(res[name]["strut_force_1"])
        print(name, f"cpu {res[name]['cpu_s']:.1f}", "max accel", a.max(), "max strut", s.max(), flush=True)
    json.dump(res, open(out, "w"))
