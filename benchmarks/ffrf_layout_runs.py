"""ffrfconv: the flexible lander's peaks vs mode count and aux-beam frame placement, with and
without the axial-stiffening term (``FlexibleLegFactory.axial_stiffening``), in one process.

    EXP_FAST=1 python benchmarks/ffrf_layout_runs.py OUT.json VARIANTS.json

VARIANTS.json: {"name": {"t_end": 0.5, "set": [case overrides], "factory": {"aux_frame_at_pad":
true, "axial_stiffening": false}}}. Per run: CPU time, steps / Newton / Jacobians, the
headline metrics (``headline_metrics``: leg 1), the raw channel maxima of accel [m/s^2] and
strut_force_1 [N], their times, and the energy error (max |energy_error| / impact energy).
Not a bench_* module (not run by ``python -m benchmarks``)."""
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
ATTRS = ("aux_frame_at_pad", "axial_stiffening")
DEFAULTS = {k: getattr(lander_flexible.FlexibleLegFactory, k) for k in ATTRS}


def run_variant(v: dict) -> dict:
    for k, val in {**DEFAULTS, **v.get("factory", {})}.items():
        setattr(lander_flexible.FlexibleLegFactory, k, val)
    case = load_case(v.get("case", CASE), [f"simulation.end_time_s={v.get('t_end', 0.5)}", *v.get("set", [])])
    c0 = time.process_time()
    r = runner.run(rlv_lander.build_model(case, "flexible"), case, "flexible")
    cpu = time.process_time() - c0
    impact = 0.5 * case.vehicle.total_mass_kg * case.touchdown.vertical_velocity_m_s**2
    t = np.asarray(r.time_s)
    a, s = np.asarray(r.channels["accel"]), np.asarray(r.channels["strut_force_1"])
    hm = headline_metrics(r, SYSTEM)
    return {"cpu_s": cpu, "steps": r.meta.get("steps"), "newton": r.meta.get("newton_iterations"),
            "jac": r.meta.get("jacobian_updates"),
            "headline": {k: hm[k] for k in ("peak_accel_g", "peak_strut_force_n", "max_stroke_m", "peak_ground_force_n")},
            "peak_accel_m_s2": float(a.max()), "t_peak_accel_s": float(t[a.argmax()]),
            "peak_strut_force_1_n": float(s.max()), "t_peak_strut_s": float(t[s.argmax()]),
            "energy_error": float(np.max(np.abs(r.channels["energy_error"]))) / impact}


def main():
    out, variants = sys.argv[1], json.loads(open(sys.argv[2]).read())
    res = json.load(open(out)) if os.path.exists(out) else {}
    for name, v in variants.items():
        if name in res:  # resume
            continue
        try:
            row = run_variant(v)
        except Exception as exc:  # a diverging variant is a result too
            row = {"error": f"{type(exc).__name__}: {exc}"[:300]}
        res[name] = {"variant": v, **row}
        print(name, {k: row[k] for k in row if k not in ("headline",)}, flush=True)
        with open(out, "w") as fh:
            json.dump(res, fh, indent=1, default=float)


if __name__ == "__main__":
    main()
