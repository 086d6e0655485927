"""Footpad stick-slip of the flexible lander is resolved in time (step halving)."""
from __future__ import annotations

import numpy as np

from flexland.case import load_case


def _run(repo, coarse_parts, h):
    from flexland.analysis.runs import simulate

    # constant 2 % damping: the pad + piston swing on the aux beam and the pad sticks for
    # ~3 ms around 10-12 ms (issue 14); the Adams-default damping suppresses that swing
    case = load_case(repo / "cases" / "rlv_all_legs.toml", coarse_parts + [
        "leg.reduction_modes=8", "leg.n_modes=8", "leg.damping_scheme=constant",
        "simulation.end_time_s=0.016", f"simulation.step_s={h}", "simulation.output_step_s=1e-4"])
    return case, simulate(case, model="flexible")


def test_stick_slip_history_is_resolved_by_the_step(repo, coarse_parts):
    (case, a), (_, b) = _run(repo, coarse_parts, 1e-4), _run(repo, coarse_parts, 5e-5)
    vs = case.friction.static_transition_velocity_m_s
    sticks = []
    for r in (a, b):
        stuck = (r["pad_slip_speed_1"] < vs) & (r["ground_force_1"] > 0)
        sticks.append(r.time_s[stuck])
    # the pad really sticks after the touchdown transient (not only at t = 0)
    assert np.count_nonzero(sticks[0] > 5e-3) >= 10
    # same stick interval within one output sample at each end, same friction history
    late = [s[s > 5e-3] for s in sticks]
    assert abs(late[0][0] - late[1][0]) <= 1.5e-4 and abs(late[0][-1] - late[1][-1]) <= 1.5e-4
    n = min(len(a.time_s), len(b.time_s))
    fa, fb = a["friction_force_1"][:n], b["friction_force_1"][:n]
    sel = a.time_s[:n] > 1e-3  # after the touchdown spike (ground contact itself)
    # friction impulse (a stick-slip switch one sample apart moves single samples, not this)
    imp = [np.trapezoid(f[sel], a.time_s[:n][sel]) for f in (fa, fb)]
    assert abs(imp[0] / imp[1] - 1) < 0.01, imp
    assert np.median(np.abs(fa[sel] - fb[sel])) < 0.01 * np.max(fb[sel])
    # peaks: accel within 2 %, strut load within 1 %. With the axial stiffening (ffrfconv) this
    # coarse-mesh 8-mode 2 %-damped run moves its sampled accel peak by 1.5 % from 1e-4 to 5e-5 s;
    # the case model (fine meshes, 12 modes) by 0.07 % (Adams damping) / 0.2 % (2 %), and by
    # 0.09 % / 0.2 % at 2.5e-5 s (benchmarks/results/2026-12-15-ffrfconv/short_0.03s_final_step.json)
    for key, tol in (("accel", 0.02), ("strut_force_1", 0.01)):
        pa, pb = np.max(a[key]), np.max(b[key])
        assert abs(pa / pb - 1) < tol, (key, pa, pb)


def test_tangentially_compliant_sole_balances_friction_by_its_spring(repo):
    """leg.pad_tangential_stiffness_n_m > 0: a light sole plate slides in the pad plane on a
    spring; the spring force equals the ground friction on the plate (its inertia aside),
    and the energy balance still closes."""
    from flexland.engine.exudyn import rlv_lander as eng
    from flexland.engine.exudyn import runner

    k_t = 2e7
    case = load_case(repo / "cases" / "rlv_all_legs.toml", [
        f"leg.pad_tangential_stiffness_n_m={k_t}", "leg.pad_tangential_damping_n_s_m=1800",
        "simulation.end_time_s=0.012"])
    built = eng.build_model(case, "rigid")
    res = runner.run(built, case, "rigid")
    d = runner.sensor_values(built.mbs, built.sensors[("leg0", "tdisp")])[1][:, :2]
    v = runner.sensor_values(built.mbs, built.sensors[("leg0", "tvel")])[1][:, :2]
    spring = np.linalg.norm(k_t * d + 1800 * v, axis=1)
    sel = res.time_s > 4e-3
    fric = res["friction_force_1"][sel]
    assert np.max(fric) > 1e4  # the pads carry friction
    # the ~700 Hz plate mode (k_t on 1 kg) rides on it: compare over whole periods (8 ms)
    assert abs(np.mean(spring[sel]) / np.mean(fric) - 1) < 0.02, (np.mean(spring[sel]), np.mean(fric))
    e0 = 0.5 * case.vehicle.total_mass_kg * case.touchdown.vertical_velocity_m_s ** 2
    assert np.max(np.abs(res["energy_error"])) < 0.02 * e0
