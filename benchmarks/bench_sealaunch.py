"""Seed-002 sea launch: cost of one response-surface sample, the projected and measured wall
time of the 2376-sample study on 2 cores, the study window's convergence and the torque-free
drift against the path-difference theory."""
from __future__ import annotations

import math
import re
import time
from pathlib import Path

import numpy as np

from flexland.analysis.runs import simulate
from flexland.case import load_case
from flexland.physics.vessel import torque_free_drift_rate
from flexland.study import build_spec

REPO = Path(__file__).resolve().parents[1]
STUDY = REPO / "cases" / "studies" / "sealaunch_friction_surface.toml"
RESULTS = REPO / "cases" / "studies" / "results" / "sealaunch_friction_surface"
N_SAMPLES = 2376
DEG = 180.0 / math.pi


def fig(name, value, unit, definition, target=None, kind="speed", limit=None):
    out = {"name": name, "value": value, "unit": unit, "definition": definition,
           "target": target, "kind": kind}
    if limit:
        out["limit"] = limit
    return out


def _study_case(extra=None):
    spec = build_spec(study=str(STUDY))
    return load_case(spec.case_path, {**spec.fixed, **(extra or {})})


def _drift(res) -> float:
    return float(res["roll_cycle_rate"][-1] * DEG)


def run(smoke: bool) -> list[dict]:
    figures = []
    simulate(_study_case({"simulation.end_time_s": 0.5}))   # numba compile / cache load, untimed
    reps = 1 if smoke else 3
    cpu = []
    for _ in range(reps):
        c0 = time.process_time()
        res = simulate(_study_case())
        cpu.append(time.process_time() - c0)
    per = min(cpu)
    t_sim = float(res.time_s[-1])
    figures += [
        fig("sealaunch_sample_cpu_s", per, "s", "CPU time of one response-surface sample (mode 3 "
            "+ wind, 14 s simulated, h = 2 ms, compiled contact kernel), best of the repeats"),
        fig("sealaunch_cpu_per_simulated_s", per / t_sim, "s/s", "CPU seconds per simulated second"),
        fig("sealaunch_projected_study_wall_min", N_SAMPLES * per / 2 / 60, "min",
            "2376 samples x CPU per sample / 2 cores (no contention)", target="<= 30"),
    ]
    # accuracy: the torque-free vehicle (frictionless, stiff centring) vs eqs 6-7's path area
    free = load_case(REPO / "cases" / "sealaunch_mode3.toml",
                     {"pad.dynamic_coefficient": 0.0, "pad.static_excess": 0.0,
                      "adapters.dynamic_coefficient": 0.0, "adapters.static_excess": 0.0,
                      "adapters.stiffness_n_m_e": 5.7e8, "adapters.interference_m": 2e-3})
    theory = torque_free_drift_rate(free.vessel.motion()) * DEG
    err = abs(_drift(simulate(free)) / theory - 1.0)
    figures.append(fig("sealaunch_torque_free_drift_rel_error", err, "1",
                       "|simulated / theoretical - 1| of the mode-3 roll drift of a torque-free "
                       "vehicle; theory: solid angle of the launcher-axis path (eqs 6-7) per period",
                       kind="accuracy", limit={"max": 0.02}))
    if not smoke:   # the study window: one steady period vs two, at the corners and inside
        worst = 0.0
        for mu1, mu2 in ((0.05, 0.05), (0.05, 0.4), (0.2, 0.14), (0.7, 0.05), (0.7, 0.4), (0.3, 0.25)):
            ov = {"pad.dynamic_coefficient": mu1, "adapters.dynamic_coefficient": mu2}
            short = _drift(simulate(_study_case(ov)))
            long = _drift(simulate(_study_case({**ov, "simulation.end_time_s": 21.0})))
            worst = max(worst, abs(short / long - 1.0))
        figures.append(fig("sealaunch_window_convergence", worst, "1",
                           "largest |drift(14 s) / drift(21 s) - 1| over six (mu_1, mu_2) points: "
                           "the study's one-period window vs two periods", kind="accuracy",
                           limit={"max": 0.05}))
    report = RESULTS / "report.md"
    if report.exists():   # the committed full study (made by the command in the study file)
        m = re.search(r"computed in the last call \((\w+) executor, ([0-9.]+) s\)", report.read_text())
        if m:
            figures.append(fig("sealaunch_study_wall_min", float(m.group(2)) / 60, "min",
                               "measured wall time of the committed 2376-sample study, 2 local "
                               "workers on a shared 2-core machine", target="<= 30"))
    return figures
