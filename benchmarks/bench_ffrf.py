"""FFRF body (Craig-Bampton beam as exudyn ObjectFFRFreducedOrder): cost vs a rigid body in a
drop-like setup, mesh-size independence of the per-step cost, Newton iterations, and the
accuracy of the reduced body (static deflection vs the full FE model, cantilever frequency).

Setup (``tests.support.ffrf_testmodels.build_drop``): a vertical steel bar 1 m x 40 x 40
mm (12.6 kg, 6 static + 8 fixed-interface modes) with a 100 kg carriage fixed on its top
interface falls at 2 m/s onto a Hertz contact (1e9 N/m^1.5) at its bottom interface;
generalized-alpha (rho_inf 0.8), modified Newton keeping the Jacobian, h = 1e-4 s. The rigid
variant replaces the bar by one rigid body with the same mass, centre of mass and inertia.
Timings are the best of a few interleaved repeats (the machine is shared)."""
from __future__ import annotations

from benchmarks.figures import fig  # noqa: E402

import numpy as np

from flexland.engine.exudyn.ffrf import prepare_flexible_body
from tests.support.fem_testing import BeamSpec, full_static_rbe2, make_beam_body
from tests.support.ffrf_testmodels import (DropSetup, build_cantilever, build_drop,
                                           cantilever_free_vibration, marker_position, run_dynamic,
                                           solve_static)

STEP_S = 1e-4




def _keep_best(best: dict, label: str, r: dict) -> None:
    if not r["ok"]:
        raise RuntimeError(f"benchmark variant {label!r} did not finish")
    if label not in best:
        best[label] = dict(r)
    else:  # fastest wall and fastest CPU time independently
        for k in ("wall_s", "wall_per_sim_s", "wall_per_step_s", "cpu_s", "cpu_per_sim_s", "cpu_per_step_s"):
            best[label][k] = min(best[label][k], r[k])


def _best_runs(body, variants: dict, end_time_s: float, repeats: int) -> dict:
    """variants: label -> build_drop kwargs. Interleaved repeats; keep the fastest run of each."""
    best = {}
    for _ in range(repeats):
        for label, kw in variants.items():
            _keep_best(best, label, run_dynamic(build_drop(body, DropSetup(), **kw), end_time_s, STEP_S))
    return best


def _rig_figures(smoke: bool, beam_body, repeats: int) -> list[dict]:
    """The reference drop rig (cases/drop_rig.toml), rigid vs --model flexible."""
    import dataclasses
    from pathlib import Path

    from flexland.api import load_case
    from flexland.engine.exudyn.drop_rig_flexible import load_structure
    from tests.support.ffrf_testmodels import drop_rig_statistics

    case = load_case(Path(__file__).resolve().parents[1] / "cases" / "drop_rig.toml")
    case = dataclasses.replace(case, simulation=dataclasses.replace(case.simulation,
                                                                    end_time_s=0.05 if smoke else 0.25))
    if smoke:
        body, label = beam_body, "1 m steel bar test body"
    else:
        body = load_structure(case)
        label = f"{case.structure.part} ({body.n_nodes} nodes)"
    best = {}
    for _ in range(repeats):
        for model in ("rigid", "flexible"):
            _keep_best(best, model, drop_rig_statistics(case, model, body))
    r, f = best["rigid"], best["flexible"]
    return [
        fig("rig_flexible_vs_rigid_wall_ratio", f["wall_per_sim_s"] / r["wall_per_sim_s"], "x",
            f"drop rig: --model flexible ({label}, {f['steps']} steps) / 2-DOF rigid rig, wall time per simulated "
            "second (the rigid rig is two scalar coordinates: not the same setup)"),
        fig("rig_flexible_wall_per_sim_s", f["wall_per_sim_s"], "s/s", "drop rig --model flexible, wall s per simulated s"),
        fig("rig_flexible_cpu_per_step_us", 1e6 * f["cpu_per_step_s"], "us", "drop rig --model flexible, CPU time per step"),
        fig("rig_flexible_newton_iterations_per_step", f["newton_per_step"], "1",
            "drop rig --model flexible: Newton iterations per step (modified Newton, rel. tol. 1e-8, Jacobian "
            "update after 3 slow iterations: drop_rig_flexible.tune_newton)", target="<= 4"),
        fig("rig_rigid_newton_iterations_per_step", r["newton_per_step"], "1",
            "the same for the rigid rig (case settings: rel. tol. 1e-10)"),
    ]


def _static_error(body, force):
    ref = full_static_rbe2(body, "end_a", "end_b", force)[:3]
    out = {}
    for basis in ("restricted", "full"):
        m = build_cantilever(body, body.interface("end_a").reference_point_m, force_n=force, basis=basis)
        solve_static(m)
        out[basis] = marker_position(m, m.handle.marker("end_b")) - body.interface("end_b").reference_point_m
    err = np.linalg.norm(out["restricted"] - ref) / np.linalg.norm(ref)
    dev = np.linalg.norm(out["restricted"] - out["full"]) / np.linalg.norm(out["full"])
    return err, dev


def _frequency_error(body):
    r = cantilever_free_vibration(body, periods=6, steps_per_period=400)
    return abs(r["f_sim_hz"] / r["f_cb_hz"] - 1.0), r["f_cb_hz"]


def run(smoke: bool) -> list[dict]:
    end_time_s = 0.04 if smoke else 0.2
    repeats = 2 if smoke else 3
    coarse = make_beam_body(BeamSpec(n_elements=(8, 2, 2), n_eigen_modes=8))
    fine = make_beam_body(BeamSpec(n_elements=(16, 3, 3) if smoke else (24, 4, 4), n_eigen_modes=8))
    figs = []

    runs = _best_runs(coarse, {"rigid": {"rigid": True}, "flexible": {}, "flexible_full": {"basis": "full"}},
                      end_time_s, repeats)
    rigid, flex, full = runs["rigid"], runs["flexible"], runs["flexible_full"]
    figs += [
        fig("ffrf_vs_rigid_wall_time_ratio", flex["wall_per_sim_s"] / rigid["wall_per_sim_s"], "x",
            "wall time per simulated second, flexible FFRF bar (restricted basis) / rigid bar, same drop setup and "
            "solver settings, one run", target="<= 10"),
        fig("ffrf_vs_rigid_cpu_time_ratio", flex["cpu_per_sim_s"] / rigid["cpu_per_sim_s"], "x",
            "the same ratio on process CPU time (less sensitive to other load on the machine)", target="<= 10"),
        fig("ffrf_wall_per_sim_s", flex["wall_per_sim_s"], "s/s", "flexible bar: wall seconds per simulated second"),
        fig("rigid_wall_per_sim_s", rigid["wall_per_sim_s"], "s/s", "rigid bar: wall seconds per simulated second"),
        fig("ffrf_full_basis_vs_restricted_ratio", full["wall_per_sim_s"] / flex["wall_per_sim_s"], "x",
            f"all-node mode basis and interface markers ({coarse.n_nodes} nodes) / restricted basis (4 virtual "
            "nodes per interface), wall time"),
        fig("ffrf_newton_iterations_per_step", flex["newton_per_step"], "1",
            "Newton iterations per time step, flexible bar (modified Newton, Jacobian kept across steps)",
            target="<= 2"),
        fig("rigid_newton_iterations_per_step", rigid["newton_per_step"], "1", "the same for the rigid bar"),
        fig("ffrf_jacobian_updates", flex["jacobians"], "1", f"Jacobian evaluations over {flex['steps']} steps"),
    ]

    runs_fine = _best_runs(fine, {"flexible": {}, "flexible_full": {"basis": "full"}}, end_time_s, repeats)
    figs += [
        fig("ffrf_step_cost_mesh_ratio", runs_fine["flexible"]["cpu_per_step_s"] / flex["cpu_per_step_s"], "x",
            f"CPU time per step, fine mesh ({fine.n_nodes} nodes) / coarse mesh ({coarse.n_nodes} nodes), "
            "restricted basis", target="~1"),
        fig("ffrf_step_cost_mesh_ratio_full_basis",
            runs_fine["flexible_full"]["cpu_per_step_s"] / full["cpu_per_step_s"], "x",
            "the same with the all-node basis (for contrast)"),
        fig("ffrf_wall_per_step_us_coarse", 1e6 * flex["wall_per_step_s"], "us", "wall time per step, coarse mesh"),
        fig("ffrf_wall_per_step_us_fine", 1e6 * runs_fine["flexible"]["wall_per_step_s"], "us",
            "wall time per step, fine mesh"),
    ]

    err_t, dev_t = _static_error(coarse, np.array([0.0, 0.0, -200.0]))
    err_a, dev_a = _static_error(coarse, np.array([5.0e3, 0.0, 0.0]))
    f_err, f_cb = _frequency_error(coarse)
    prep = prepare_flexible_body(coarse)
    figs += [
        fig("ffrf_static_tip_error_transverse", err_t, "1",
            "|u_tip(FFRF in exudyn, static) - u_tip(full FE, spsolve, RBE2 load)| / |u_tip(full)|, cantilever",
            target="<= 0.01", kind="accuracy", limit={"max": 0.01}),
        fig("ffrf_static_tip_error_axial", err_a, "1", "the same for an axial tip load", target="<= 0.01",
            kind="accuracy", limit={"max": 0.01}),
        fig("ffrf_restricted_vs_full_basis_deviation", max(dev_t, dev_a), "1",
            "static tip deflection, restricted basis vs all-node basis", target="<= 0.001", kind="accuracy",
            limit={"max": 0.001}),
        fig("ffrf_cantilever_frequency_error", f_err, "1",
            f"cantilever free vibration: frequency of the first mode amplitude (zero crossings, 400 steps/period, "
            f"trapezoidal) vs reduced fixed-base f1 = {f_cb:.2f} Hz",
            target="<= 0.01", kind="accuracy", limit={"max": 0.01}),
        fig("ffrf_reduced_modes", prep.invariants.mass_reduced.shape[0], "1", "reduced (modal) coordinates of the bar"),
    ]
    figs += _rig_figures(smoke, coarse, repeats)
    return figs


if __name__ == "__main__":
    import json
    import sys

    print(json.dumps(run(smoke="--smoke" in sys.argv), indent=1, default=float))
