"""Seed 002, rigid vs flexible vehicle: does the vehicle's bending change the roll drift?

    python cases/studies/sealaunch_flexible.py --out cases/studies/results/sealaunch_flexible

For Table-1 modes 3 and 2 (the drifting ones): the rigid model with Table 2's mass properties
(the case), the rigid model with the equivalent tube's mass properties (the flexible model's
rigid twin, ``rigid_equivalent_overrides``), and the flexible tube (CB/FFRF,
fem_meshes/sealaunch_vehicle.toml, 8 modes; mode 3 also with 4 modes: mode-count check).
The flexible effect is flexible vs rigid twin. Writes ``flexible.json`` and ``roll.png``.
"""
from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from flexland.analysis.runs import simulate
from flexland.case import load_case

REPO = Path(__file__).resolve().parents[2]
DEG = 180.0 / math.pi


def figures(case, res) -> dict:
    t, period = res.time_s, case.vessel.period_s
    sel = t >= t[-1] - period
    return {"drift_deg_s": float(res["roll_cycle_rate"][-1] * DEG),
            "roll_end_deg": float(res["roll"][-1] * DEG),
            "peak_adapter_force_n": float(res["adapter_force_max"].max()),
            "mean_axis_offset_mm": float(1e3 * np.mean(np.hypot(res["cg_offset_x"][sel],
                                                                res["cg_offset_y"][sel]))),
            "energy_error_rel": float(np.max(np.abs(res["energy_error"]))
                                      / res.meta["energy_scale_j"]),
            "max_strain_energy_j": float(res["energy_strain"].max()) if "energy_strain" in res.channels
            else 0.0,
            "wall_time_s": res.meta.get("wall_time_s"), "steps": res.meta.get("steps")}


def main(argv=None) -> int:
    from flexland.engine.exudyn.sealaunch_flexible import reduced_vehicle, rigid_equivalent_overrides

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/sealaunch_flexible")
    ap.add_argument("--modes", default="3,2")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    doc, hist = {"runs": {}}, {}
    t0 = time.perf_counter()
    for mode in (int(m) for m in args.modes.split(",")):
        path = REPO / "cases" / f"sealaunch_mode{mode}.toml"
        base = load_case(path)
        body = reduced_vehicle(base)
        twin = rigid_equivalent_overrides(body, base)
        doc["equivalent_tube"] = {**twin, "free_free_frequencies_hz":
                                  [float(f) for f in body.free_free_frequencies_hz[:4]]}
        variants = [("rigid_table2", "rigid", {}), ("rigid_tube", "rigid", twin),
                    ("flexible_tube", "flexible", {})]
        if mode == 3:
            variants.append(("flexible_tube_4_modes", "flexible", {"vehicle.n_modes": 4}))
        for name, model, ov in variants:
            case = load_case(path, ov)
            res = simulate(case, model=model)
            key = f"mode{mode}/{name}"
            doc["runs"][key] = figures(case, res)
            hist[key] = (res.time_s, res["roll"] * DEG)
            print(key, json.dumps(doc["runs"][key]), flush=True)
        r, f = doc["runs"][f"mode{mode}/rigid_tube"], doc["runs"][f"mode{mode}/flexible_tube"]
        doc[f"mode{mode}_flexible_effect"] = {
            "drift_relative_change": f["drift_deg_s"] / r["drift_deg_s"] - 1.0,
            "peak_adapter_force_relative_change": f["peak_adapter_force_n"] / r["peak_adapter_force_n"] - 1.0}
    doc["wall_time_s"] = time.perf_counter() - t0
    (out / "flexible.json").write_text(json.dumps(doc, indent=1))
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for key, (t, roll) in hist.items():
        ax.plot(t, roll, "--" if "flexible" in key else "-", label=key.replace("_", " "))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("roll [deg]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("roll relative to the launcher: rigid vs flexible vehicle")
    fig.tight_layout()
    fig.savefig(out / "roll.png", dpi=110)
    print(f"wrote {out}/flexible.json ({doc['wall_time_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
