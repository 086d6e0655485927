"""Critical slope beta_cr of the seed-001 VRD lander (paper Sec. 4.2: ~51.6 deg), by bisection.

For every configuration (rigid / flexible legs, with / without ratchets) the lander is dropped
from H = 0.45 m (``cases/vrd_incline.toml``, the ground rotated, the drop height kept) onto
slopes beta; a run counts as toppled when the structure axis passes ``output.topple_tilt_deg``
(90 deg: on its side) from the ground normal within ``--end-time``. A coarse scan brackets the
first stable -> toppled transition (and reports any non-monotonic outcome), then bisection
narrows it to ``--tol`` degrees. The flexible configurations start from the rigid bracket.

    python cases/studies/vrd_topple.py [--configs rigid,rigid_no_ratchet,flexible,flexible_no_ratchet]
        [--out cases/studies/vrd_topple_results] [--end-time 1.2] [--tol 0.25]

Writes ``topple.json`` (every run: slope, toppled, largest tilt, time of topple, slide distance,
leg rotations, wall time) and ``report.md``; the paper's 51.6 deg is the reference column.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from flexland.api import load_case, simulate
from flexland.errors import SimulationDiverged

HERE = Path(__file__).resolve().parent
CASE = HERE.parent / "vrd_incline.toml"
CONFIGS = {"rigid": ("rigid", True), "rigid_no_ratchet": ("rigid", False),
           "flexible": ("flexible", True), "flexible_no_ratchet": ("flexible", False)}
PAPER_BETA_CR_DEG = 51.6


def run_slope(model: str, ratchets: bool, beta: float, end_time: float, extra=None) -> dict:
    ov = {"drop.slope_deg": float(beta), "simulation.end_time_s": end_time,
          "ratchet.enabled": ratchets, **(extra or {})}
    case = load_case(CASE, ov)
    t0 = time.perf_counter()
    try:
        res = simulate(case, model=model)
    except SimulationDiverged as exc:  # a tumbling lander can leave the solver's range
        return {"slope_deg": beta, "toppled": None, "error": str(exc), "wall_time_s": time.perf_counter() - t0}
    tilt = np.degrees(res["slope_tilt"])
    lim = case.output.topple_tilt_deg
    over = np.flatnonzero(tilt > lim)
    return {"slope_deg": float(beta), "toppled": bool(over.size), "max_slope_tilt_deg": float(tilt.max()),
            "topple_time_s": float(res.time_s[over[0]]) if over.size else None,
            "final_slope_tilt_deg": float(tilt[-1]),
            "downhill_displacement_m": float(res["downhill_displacement"][-1]),
            "max_leg_rotation_deg": [float(np.degrees(res[f"leg_rotation_{i}"].max())) for i in (1, 2, 3)],
            "wall_time_s": time.perf_counter() - t0}


def critical_slope(model: str, ratchets: bool, scan, tol: float, end_time: float, log,
                   extra=None) -> dict:
    runs = []

    def at(beta):
        r = run_slope(model, ratchets, beta, end_time, extra)
        runs.append(r)
        log(f"  {model:8s} ratchets={ratchets!s:5s} beta={beta:7.3f} deg: "
            f"{'TOPPLED' if r['toppled'] else 'stable' if r['toppled'] is False else 'FAILED'}"
            f" (max tilt {r.get('max_slope_tilt_deg', float('nan')):.1f} deg, {r['wall_time_s']:.1f} s)")
        return r["toppled"]

    outcomes = [(b, at(b)) for b in scan]
    bracket = None
    for (b0, s0), (b1, s1) in zip(outcomes, outcomes[1:]):
        if s0 is False and s1 is True:
            bracket = [b0, b1]
            break
    flips = sum(1 for (_, a), (_, b) in zip(outcomes, outcomes[1:]) if a is not None and b is not None and a != b)
    if bracket is None:
        return {"beta_cr_deg": None, "bracket_deg": None, "runs": runs, "monotonic_scan": flips <= 1,
                "note": "no stable -> toppled transition within the scan"}
    lo, hi = bracket
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        s = at(mid)
        if s is None:
            break
        lo, hi = (lo, mid) if s else (mid, hi)
    return {"beta_cr_deg": 0.5 * (lo + hi), "bracket_deg": [lo, hi], "runs": runs,
            "monotonic_scan": flips <= 1}


def write_report(out: Path, doc: dict) -> None:
    lines = ["# VRD lander: critical slope (topple) study", "",
             f"Case `{doc['case']}`, drop height 0.45 m, topple = structure axis beyond "
             f"{doc['topple_tilt_deg']:g} deg from the ground normal within {doc['end_time_s']:g} s "
             "after touchdown; bisection to the stated bracket.", "",
             "| configuration | overrides | beta_cr [deg] | bracket [deg] | runs | scan monotonic | paper (reference) |",
             "|---|---|---|---|---|---|---|"]
    for name, r in doc["configurations"].items():
        b = f"{r['beta_cr_deg']:.2f}" if r["beta_cr_deg"] is not None else "not reached"
        br = f"{r['bracket_deg'][0]:.2f} – {r['bracket_deg'][1]:.2f}" if r["bracket_deg"] else "–"
        ov = ", ".join(f"{k} = {v}" for k, v in r.get("overrides", {}).items()) or "–"
        lines.append(f"| {name} | {ov} | {b} | {br} | {len(r['runs'])} | {'yes' if r['monotonic_scan'] else 'NO'} "
                     f"| {PAPER_BETA_CR_DEG:g} (ADAMS, with ratchets) |")
    lines += ["", "Reference column: seed 001 Sec. 4.2 (the paper's value, never a result).", "",
              "## Runs", "", "| configuration | slope [deg] | outcome | max tilt [deg] | topple at [s] | "
              "slid [m] | max leg rotation 1/2/3 [deg] |", "|---|---|---|---|---|---|---|"]
    for name, r in doc["configurations"].items():
        for run in sorted(r["runs"], key=lambda x: x["slope_deg"]):
            if run["toppled"] is None:
                lines.append(f"| {name} | {run['slope_deg']:.3f} | solver stopped | | | | |")
                continue
            rot = "/".join(f"{v:.1f}" for v in run["max_leg_rotation_deg"])
            tt = f"{run['topple_time_s']:.3f}" if run["topple_time_s"] is not None else "–"
            lines.append(f"| {name} | {run['slope_deg']:.3f} | {'toppled' if run['toppled'] else 'stable'} | "
                         f"{run['max_slope_tilt_deg']:.1f} | {tt} | {run['downhill_displacement_m']:.2f} | {rot} |")
    (out / "report.md").write_text("\n".join(lines) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--configs", default="rigid,rigid_no_ratchet,flexible,flexible_no_ratchet")
    ap.add_argument("--out", default=str(HERE / "vrd_topple_results"))
    ap.add_argument("--end-time", type=float, default=1.2)
    ap.add_argument("--tol", type=float, default=0.25, help="bisection tolerance [deg] (rigid)")
    ap.add_argument("--flex-tol", type=float, default=1.0, help="bisection tolerance [deg] (flexible)")
    ap.add_argument("--scan", default="20,30,40,45,50,55,60,65,70,75,79")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                    help="extra case override for a sensitivity run (needs --tag)")
    ap.add_argument("--tag", default="", help="suffix of the configuration names of this run")
    args = ap.parse_args(argv)
    from flexland.schema import parse_override

    extra = dict(parse_override(t) for t in args.sets)
    if extra and not args.tag:
        ap.error("--set needs --tag (the configurations are stored under new names)")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "topple.json"
    doc = json.loads(path.read_text()) if path.is_file() else {}
    doc.update({"case": CASE.name, "end_time_s": args.end_time,
                "topple_tilt_deg": load_case(CASE).output.topple_tilt_deg,
                "paper_beta_cr_deg": PAPER_BETA_CR_DEG})
    doc.setdefault("configurations", {})
    command = "python cases/studies/vrd_topple.py " + " ".join(argv if argv is not None else sys.argv[1:])

    def log(msg):
        print(msg, file=sys.stderr, flush=True)

    scan = [float(s) for s in args.scan.split(",")]
    for base in args.configs.split(","):
        model, ratchets = CONFIGS[base]
        name = base + args.tag
        log(f"[topple] {name}")
        if model == "flexible":  # start from the rigid bracket of the same ratchet setting
            rigid = doc["configurations"].get(("rigid" if ratchets else "rigid_no_ratchet") + args.tag, {})
            b = rigid.get("beta_cr_deg")
            local = [math.floor(b) + k for k in (-6.0, -3.0, 0.0, 3.0, 6.0)] if b else scan
            res = critical_slope(model, ratchets, local, args.flex_tol, args.end_time, log, extra)
        else:
            res = critical_slope(model, ratchets, scan, args.tol, args.end_time, log, extra)
        res["overrides"] = extra
        res["command"] = command
        doc["configurations"][name] = res
        path.write_text(json.dumps(doc, indent=2) + "\n")
        write_report(out, doc)
        log(f"[topple] {name}: beta_cr = {res['beta_cr_deg']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
