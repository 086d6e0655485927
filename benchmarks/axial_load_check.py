"""issue axial: do the flexible parts of the VRD, LSLG, sea-launch and drop-rig models need the
axial-force (stress-stiffening) term of the rocket lander's legs, and where does their modal
damping sit (frame-clamped or free-free modes)?

    EXUDYN_MODULE=fast python benchmarks/axial_load_check.py OUT.json [SYSTEM ...] [--set SYS:KEY=VALUE ...]

SYSTEM: vrd, lslg, sealaunch (mode 1), sealaunch3 (mode 3), drop_rig (default: all). Per system, in one process, the variants
``base`` (engine defaults of the linear model: no stiffening, frame-clamped damping), ``stiff``
(``ffrf.add_axial_stiffening`` via ``ffrf_stiffening_setup``), ``ffd`` (damping on the
free-free modes) and ``stiff_ffd``, one run each in one process. Per run: CPU time, the headline
metrics of the system spec, and per FFRF body the axial force history N = r q (+ k_a q^T K_G q / 2
with the term on; ``BeamStiffening.axial_force``) from a modal-coordinate sensor: peak tension,
peak compression and their ratios to the weak-plane 3 EI/L^2 and pi^2 EI/L^2.
The switches are the engines' A/B attributes (``vrd_flexible.FlexibleLegFactory.axial_stiffening``,
``lslg_flexible.AXIAL_STIFFENING``, ...). Resumes: rows already in OUT.json are kept.
Not a bench_* module (not run by ``python -m benchmarks``)."""
import json
import os
import sys
import time

if os.environ.get("EXUDYN_MODULE") == "fast" or os.environ.get("EXP_FAST") == "1":
    sys.exudynFast = True
import exudyn as exu  # noqa: E402
import exudyn.itemInterface as eii  # noqa: E402
import numpy as np  # noqa: E402

from flexland.analysis.metrics import headline_metrics  # noqa: E402
from flexland.analysis.runs import simulate  # noqa: E402
from flexland.case import load_case  # noqa: E402
from flexland.engine.exudyn import (drop_rig_flexible, lslg_flexible, sealaunch_flexible,  # noqa: E402
                                    vrd_flexible)
from flexland.systems.registry import system_of  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# system -> (case, engine module that calls add_flexible_body, switch owner, attribute names)
SYSTEMS = {
    "vrd": ("vrd_flat.toml", vrd_flexible, vrd_flexible.FlexibleLegFactory, ("axial_stiffening", "free_free_damping")),
    "lslg": ("lslg_multibody.toml", lslg_flexible, lslg_flexible, ("AXIAL_STIFFENING", "FREE_FREE_DAMPING")),
    "sealaunch": ("sealaunch_mode1.toml", sealaunch_flexible, sealaunch_flexible,
                  ("AXIAL_STIFFENING", "FREE_FREE_DAMPING")),
    "sealaunch3": ("sealaunch_mode3.toml", sealaunch_flexible, sealaunch_flexible,
                   ("AXIAL_STIFFENING", "FREE_FREE_DAMPING")),
    "drop_rig": ("drop_rig.toml", drop_rig_flexible, drop_rig_flexible, ("AXIAL_STIFFENING", "FREE_FREE_DAMPING")),
}
VARIANTS = {"base": (False, False), "stiff": (True, False), "ffd": (False, True), "stiff_ffd": (True, True)}
# where each part's ends sit (for the Euler scales quoted with the ratios)
END_CONDITIONS = {
    "vrd": "joint: revolute about the splay axis (pinned in the leg plane, clamped out of it); pad: ground contact",
    "lslg": "hinge end_a: revolute (pinned in the lever plane); ESA platen at Y1 and tyre at end_b: lateral loads",
    "sealaunch": "base on the launchpad (contacts), adapter rings lateral; axial load: own weight and base reaction",
    "sealaunch3": "as sealaunch (Table 1 mode 3: roll and pitch)",
    "drop_rig": "end_a clamped to the guided carriage (no rotation); end_b on the buffer (axial spring-damper)",
}


class HandleRecorder:
    """Wraps a module's ``add_flexible_body``: keeps each handle and adds a modal-coordinate sensor."""

    def __init__(self, module):
        self.module, self.original, self.bodies = module, module.add_flexible_body, []

    def __enter__(self):
        def wrapped(mbs, *args, **kwargs):
            h = self.original(mbs, *args, **kwargs)
            s = mbs.AddSensor(eii.SensorNode(nodeNumber=h.modal_node, storeInternal=True, writeToFile=False,
                                             outputVariableType=exu.OutputVariableType.Coordinates))
            self.bodies.append((h, mbs, s))
            return h
        self.module.add_flexible_body = wrapped
        return self

    def __exit__(self, *exc):
        self.module.add_flexible_body = self.original


def body_axial_forces(h, mbs, sensor, stiffened: bool) -> dict:
    st = h.extra["stiffening"]
    q = np.asarray(mbs.GetSensorStoredData(sensor))
    t, q = q[:, 0], q[:, 1:]
    n = st.axial_force(q, stiffened)
    sc = st.euler_scales_n()
    out = {"peak_tension_n": float(n.max()), "t_peak_tension_s": float(t[n.argmax()]),
           "peak_compression_n": float(-n.min()), "t_peak_compression_s": float(t[n.argmin()]),
           "length_m": st.length_m, **sc}
    peak = max(out["peak_tension_n"], out["peak_compression_n"])
    out["n_over_3ei_l2"] = peak / sc["three_ei_l2_n"]
    out["n_over_pi2_ei_l2"] = peak / sc["pi2_ei_l2_n"]
    return out


def run_variant(system: str, stiff: bool, ffd: bool, overrides) -> dict:
    case_file, module, owner, attrs = SYSTEMS[system]
    saved = [getattr(owner, a) for a in attrs]
    for a, v in zip(attrs, (stiff, ffd)):
        setattr(owner, a, v)
    try:
        case = load_case(os.path.join(ROOT, "cases", case_file), list(overrides))
        with HandleRecorder(module) as rec:
            c0 = time.process_time()
            r = simulate(case, "flexible")
            cpu = time.process_time() - c0
        hm = headline_metrics(r, system_of(case))
        bodies = {}
        for k, (h, mbs, s) in enumerate(rec.bodies):
            name = mbs.GetObject(h.object_number).get("name") or f"body_{k}"
            bodies[name] = body_axial_forces(h, mbs, s, stiff)
        err = r.channels.get("energy_error")
        return {"cpu_s": cpu, "headline": {k: v for k, v in hm.items() if not k.startswith("time_of")
                                           and not k.endswith("rise_time_s")},
                "max_abs_energy_error_j": float(np.max(np.abs(err))) if err is not None else None,
                "bodies": bodies}
    finally:
        for a, v in zip(attrs, saved):
            setattr(owner, a, v)


def main():
    args = sys.argv[1:]
    out = args.pop(0)
    sets = [args[i + 1] for i, a in enumerate(args) if a == "--set"]
    names = [a for i, a in enumerate(args) if a != "--set" and (i == 0 or args[i - 1] != "--set")] or list(SYSTEMS)
    res = json.load(open(out)) if os.path.exists(out) else {}
    for system in names:
        overrides = [s.split(":", 1)[1] for s in sets if s.startswith(system + ":")]
        block = res.setdefault(system, {"case": SYSTEMS[system][0], "overrides": overrides,
                                        "end_conditions": END_CONDITIONS[system], "runs": {}})
        for vname, (stiff, ffd) in VARIANTS.items():
            if vname in block["runs"]:
                continue
            try:
                row = run_variant(system, stiff, ffd, overrides)
            except Exception as exc:  # a diverging variant is a result too
                row = {"error": f"{type(exc).__name__}: {exc}"[:300]}
            block["runs"][vname] = row
            print(system, vname, json.dumps(row, default=float)[:600], flush=True)
            with open(out, "w") as fh:
                json.dump(res, fh, indent=1, default=float)


if __name__ == "__main__":
    main()
