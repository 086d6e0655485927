"""Seed 002: the roll of the three Table-1 modes and what drives it (the numbers of the report).

    python cases/studies/sealaunch_mechanism.py --out cases/studies/results/sealaunch_mechanism

For each mode: the cases as written (pad friction at the base centre), and three variants that
take one ingredient away or add one: frictionless contacts with 100x stiffer adapters (the
torque-free vehicle of the path-difference theory), the pad's friction distributed over the
base ring (a friction lever about the axis) and the Table-3 adapter stiffness without any
friction. Per run: the roll drift over the last period, the roll at the end, the torque-free
theory (solid angle of the launcher axis path per period), the "rolling-contact" estimate
-(1/r_a) * integral of rho dtheta of the vehicle axis' orbit about the launcher axis, the
fraction of samples with the base or an adapter slipping. Writes ``mechanism.json``,
``roll_modes.png`` (roll vs time, the paper's drift rates as labelled reference slopes) and
``orbits.png`` (the CG's orbit about the launcher axis, the "path difference").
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
from flexland.physics.vessel import torque_free_drift_rate

REPO = Path(__file__).resolve().parents[2]
DEG = 180.0 / math.pi
VARIANTS = {
    "case": {},
    "torque_free": {"pad.dynamic_coefficient": 0.0, "pad.static_excess": 0.0,
                    "adapters.dynamic_coefficient": 0.0, "adapters.static_excess": 0.0,
                    "adapters.stiffness_n_m_e": 5.7e8, "adapters.interference_m": 2e-3},
    "pad_friction_distributed": {"pad.friction_model": "distributed"},
    "no_friction": {"pad.dynamic_coefficient": 0.0, "pad.static_excess": 0.0,
                    "adapters.dynamic_coefficient": 0.0, "adapters.static_excess": 0.0},
}
PAPER_DRIFT = {1: -0.00289, 2: 0.01275, 3: 0.02126}   # Sec. 4.3.1 (reference only)
INTERFERENCES_M = (1e-3, 3e-3, 5e-3, 10e-3)   # the adapters' assembly interference: not in the paper


def summarize(case, res) -> dict:
    t, period = res.time_s, case.vessel.period_s
    sel = t >= t[-1] - period
    ex, ey = res["cg_offset_x"][sel], res["cg_offset_y"][sel]
    theta = np.unwrap(np.arctan2(ey, ex))
    rolling = -np.trapezoid(np.hypot(ex, ey), theta) / case.adapters.contact_radius_m / period
    area = 0.5 * float(np.sum(ex * np.roll(ey, -1) - np.roll(ex, -1) * ey))
    return {"drift_deg_s": float(res["roll_cycle_rate"][-1] * DEG),
            "roll_end_deg": float(res["roll"][-1] * DEG),
            "torque_free_theory_deg_s": torque_free_drift_rate(case.vessel.motion()) * DEG,
            "rolling_contact_estimate_deg_s": float(rolling * DEG),
            "orbit_area_mm2": area * 1e6, "orbit_windings": float((theta[-1] - theta[0]) / (2 * np.pi)),
            "mean_axis_offset_mm": float(np.mean(np.hypot(ex, ey)) * 1e3),
            "pad_slip_fraction": float(np.mean(res["pad_slip_speed"]
                                               > case.pad.static_transition_velocity_m_s)),
            "adapter_slip_fraction": float(np.mean(res["adapter_slip_speed"]
                                                   > case.adapters.static_transition_velocity_m_s)),
            "peak_adapter_force_n": float(res["adapter_force_max"].max()),
            "energy_error_rel": float(np.max(np.abs(res["energy_error"]))
                                      / res.meta["energy_scale_j"]),
            "wall_time_s": res.meta.get("wall_time_s")}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/sealaunch_mechanism")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    doc, runs = {"paper_drift_deg_s_reference": PAPER_DRIFT, "runs": {}}, {}
    t0 = time.perf_counter()
    for mode in (1, 2, 3):
        for name, ov in VARIANTS.items():
            case = load_case(REPO / "cases" / f"sealaunch_mode{mode}.toml", ov)
            res = simulate(case)
            runs[(mode, name)] = (case, res)
            doc["runs"][f"mode{mode}/{name}"] = summarize(case, res)
            print(f"mode {mode} {name}: " + json.dumps(doc["runs"][f"mode{mode}/{name}"]), flush=True)
    # sensitivity to the one unknown that sets the orbit: the adapters' preload (interference);
    # 5 mm matches the paper's mode-3 rate, a labelled calibration shown here, not adopted
    doc["interference_sweep"] = {}
    for i_m in INTERFERENCES_M:
        row = {}
        for mode in (1, 2, 3):
            case = load_case(REPO / "cases" / f"sealaunch_mode{mode}.toml",
                             {"adapters.interference_m": i_m})
            row[f"mode{mode}"] = summarize(case, simulate(case))["drift_deg_s"]
        row["preload_n"] = 2855.0 * (i_m * 1e3) ** 1.1
        doc["interference_sweep"][f"{i_m * 1e3:g} mm"] = row
        print(f"interference {i_m * 1e3:g} mm: " + json.dumps(row), flush=True)
    doc["wall_time_s"] = time.perf_counter() - t0
    (out / "mechanism.json").write_text(json.dumps(doc, indent=1))
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for mode, color in zip((1, 2, 3), ("C0", "C1", "C2")):
        case, res = runs[(mode, "case")]
        axes[0].plot(res.time_s, res["roll"] * DEG, color=color, label=f"mode {mode}")
        t1 = np.array([case.vessel.ramp_time_s, res.time_s[-1]])
        axes[0].plot(t1, PAPER_DRIFT[mode] * (t1 - t1[0]), ":", color=color,
                     label=f"paper's mode-{mode} drift rate (reference slope)")
        for name, ls in (("torque_free", "--"), ("pad_friction_distributed", "-.")):
            _, r2 = runs[(mode, name)]
            axes[1].plot(r2.time_s, r2["roll"] * DEG, ls, color=color,
                         label=f"mode {mode}, {name.replace('_', ' ')}")
    axes[0].set_title("roll relative to the launcher, cases as written")
    axes[1].set_title("variants: torque-free vehicle / friction lever at the base")
    for ax in axes:
        ax.set_xlabel("time [s]")
        ax.set_ylabel("roll [deg]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "roll_modes.png", dpi=110)
    plt.close(fig)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.3))
    for ax, mode in zip(axes, (1, 2, 3)):
        case, res = runs[(mode, "case")]
        sel = res.time_s >= res.time_s[-1] - case.vessel.period_s
        ax.plot(res["cg_offset_x"][sel] * 1e3, res["cg_offset_y"][sel] * 1e3)
        ax.plot(0, 0, "k+")
        ax.set_aspect("equal")
        ax.set_title(f"mode {mode}: CG about the launcher axis, last period")
        ax.set_xlabel("launcher x [mm]")
        ax.set_ylabel("launcher y [mm]")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "orbits.png", dpi=110)
    print(f"wrote {out}/mechanism.json, roll_modes.png, orbits.png ({doc['wall_time_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
