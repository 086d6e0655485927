"""issue axial: do the flexible parts of the VRD, LSLG, sea-launch and drop-rig models need the
axial-force (stress-stiffening) term of the rocket lander's legs, and where does their modal
damping sit (frame-clamped or free-free modes)?

    EXUDYN_MODULE=fast python benchmarks/axial_load_check.py OUT.json [SYSTEM ...] [--set SYS:KEY=VALUE ...]
    python benchmarks/axial_load_check.py --summary OUT.json     # the README tables (markdown)

SYSTEM: vrd, lslg, sealaunch (mode 1), sealaunch3 (mode 3), drop_rig (default: all). Per system, in one process, the variants
``base`` (the linear model: both keys false, whatever the case default), ``stiff``
(``ffrf.add_axial_stiffening`` via ``ffrf_stiffening_setup``), ``ffd`` (damping on the
free-free modes) and ``stiff_ffd``, one run each in one process after two discarded warm-up
smoke runs (base, stiff_ffd: CB reduction, caches and compiles out of the timings). Per run: CPU time, the headline
metrics of the system spec, and per FFRF body the axial force history N = r q (+ k_a q^T K_G q / 2
with the term on; ``BeamStiffening.axial_force``) from a modal-coordinate sensor: peak tension,
peak compression and their ratios to the weak-plane 3 EI/L^2 and pi^2 EI/L^2.
The switches are the case keys ``<section>.axial_stiffening`` and ``<section>.free_free_damping``
(leg, leg, vehicle, structure). Resumes: rows already in OUT.json are kept. exudyn itself is only
touched by the engine (``ffrf_stiffening_setup.RecordedFlexibleBodies``: the modal sensors).
Not a bench_* module (not run by ``python -m benchmarks``)."""
import json
import os
import sys
import time

if os.environ.get("EXUDYN_MODULE") == "fast" or os.environ.get("EXP_FAST") == "1":
    sys.exudynFast = True  # read by exudyn at its first import (in flexland.engine.exudyn)
import numpy as np  # noqa: E402

from flexland.analysis.metrics import headline_metrics  # noqa: E402
from flexland.analysis.runs import simulate  # noqa: E402
from flexland.case import load_case  # noqa: E402
from flexland.engine.exudyn import (drop_rig_flexible, lslg_flexible, sealaunch_flexible,  # noqa: E402
                                    vrd_flexible)
from flexland.engine.exudyn.ffrf_stiffening_setup import RecordedFlexibleBodies  # noqa: E402
from flexland.systems.registry import system_of  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# system -> (case, engine module that calls add_flexible_body, case section of the two keys)
SYSTEMS = {
    "vrd": ("vrd_flat.toml", vrd_flexible, "leg"),
    "lslg": ("lslg_multibody.toml", lslg_flexible, "leg"),
    "sealaunch": ("sealaunch_mode1.toml", sealaunch_flexible, "vehicle"),
    "sealaunch3": ("sealaunch_mode3.toml", sealaunch_flexible, "vehicle"),
    "drop_rig": ("drop_rig.toml", drop_rig_flexible, "structure"),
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


def body_axial_forces(t, n, st) -> dict:
    sc = st.euler_scales_n()
    out = {"peak_tension_n": float(n.max()), "t_peak_tension_s": float(t[n.argmax()]),
           "peak_compression_n": float(-n.min()), "t_peak_compression_s": float(t[n.argmin()]),
           "length_m": st.length_m, **sc}
    peak = max(out["peak_tension_n"], out["peak_compression_n"])
    out["n_over_3ei_l2"] = peak / sc["three_ei_l2_n"]
    out["n_over_pi2_ei_l2"] = peak / sc["pi2_ei_l2_n"]
    return out


def run_variant(system: str, stiff: bool, ffd: bool, overrides) -> dict:
    case_file, module, section = SYSTEMS[system]
    keys = [f"{section}.axial_stiffening={str(stiff).lower()}", f"{section}.free_free_damping={str(ffd).lower()}"]
    case = load_case(os.path.join(ROOT, "cases", case_file), list(overrides) + keys)
    with RecordedFlexibleBodies(module) as rec:
        c0 = time.process_time()
        r = simulate(case, "flexible")
        cpu = time.process_time() - c0
    hm = headline_metrics(r, system_of(case))
    bodies = {name: body_axial_forces(t, n, st) for name, (t, n, st) in rec.axial_forces().items()}
    err = r.channels.get("energy_error")
    return {"cpu_s": cpu, "keys": keys,
            "headline": {k: v for k, v in hm.items() if not k.startswith("time_of") and not k.endswith("rise_time_s")},
            "max_abs_energy_error_j": float(np.max(np.abs(err))) if err is not None else None,
            "bodies": bodies}


def _pct(a, b):
    return 100.0 * (a / b - 1.0) if b else float("nan")


def summary(res: dict) -> str:
    """Markdown tables of OUT.json: axial loads vs the Euler scales (base run), and the change of
    every headline peak by the term (``stiff`` vs ``base``), by free-free damping (``ffd`` vs
    ``base``) and by both, with the CPU ratios."""
    lines = ["| system | body | L m | pi^2 EI/L^2 N | peak tension N | peak compression N | max abs N / (3 EI/L^2)"
             " | max abs N / (pi^2 EI/L^2) |", "|" + "---|" * 8]
    for system, block in res.items():
        base = block["runs"].get("base", {})
        for body, b in base.get("bodies", {}).items():
            lines.append(f"| {system} | {body} | {b['length_m']:.4g} | {b['pi2_ei_l2_n']:.4g} | {b['peak_tension_n']:.4g}"
                         f" | {b['peak_compression_n']:.4g} | {b['n_over_3ei_l2']:.3g} | {b['n_over_pi2_ei_l2']:.3g} |")
    lines += ["", "| system | headline peak | base | stiff % | ffd % | stiff_ffd % |", "|" + "---|" * 6]
    cpu = ["", "| system | CPU base s | stiff / base | ffd / base | stiff_ffd / base | max abs energy error J"
           " (base, stiff) |", "|" + "---|" * 6]
    for system, block in res.items():
        runs = block["runs"]
        base = runs.get("base", {})
        if "headline" not in base:
            continue
        for k, v in base["headline"].items():
            cells = [f"{_pct(runs[n]['headline'][k], v):+.3f}" if "headline" in runs.get(n, {}) else
                     runs.get(n, {}).get("error", "-")[:40] for n in ("stiff", "ffd", "stiff_ffd")]
            lines.append(f"| {system} | {k} | {v:.5g} | " + " | ".join(cells) + " |")
        ratios = [f"{runs[n]['cpu_s'] / base['cpu_s']:.2f}" if "cpu_s" in runs.get(n, {}) else "-"
                  for n in ("stiff", "ffd", "stiff_ffd")]
        errs = [runs.get(n, {}).get("max_abs_energy_error_j") for n in ("base", "stiff")]
        cpu.append(f"| {system} | {base['cpu_s']:.3g} | " + " | ".join(ratios) + " | "
                   + ", ".join("-" if e is None else f"{e:.3g}" for e in errs) + " |")
    return "\n".join(lines + cpu) + "\n"


def main():
    args = sys.argv[1:]
    if args[:1] == ["--summary"]:
        print(summary(json.load(open(args[1]))), end="")
        return
    out = args.pop(0)
    sets = [args[i + 1] for i, a in enumerate(args) if a == "--set"]
    names = [a for i, a in enumerate(args) if a != "--set" and (i == 0 or args[i - 1] != "--set")] or list(SYSTEMS)
    res = json.load(open(out)) if os.path.exists(out) else {}
    for system in names:
        overrides = [s.split(":", 1)[1] for s in sets if s.startswith(system + ":")]
        block = res.setdefault(system, {"case": SYSTEMS[system][0], "overrides": overrides,
                                        "end_conditions": END_CONDITIONS[system], "runs": {}})
        if any(v not in block["runs"] for v in VARIANTS):  # warm-up: CB reduction, caches, compiles
            smoke = [f"{k}={v}" for k, v in system_of(load_case(os.path.join(ROOT, "cases", SYSTEMS[system][0])))
                     .smoke_overrides.items()]
            for stiff, ffd in ((False, False), (True, True)):  # both in-process prepared-body entries
                run_variant(system, stiff, ffd, overrides + smoke)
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
