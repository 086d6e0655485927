"""Seed 004 lever-spring gear: the consistent three-mass model (scipy and exudyn), the rigid
multibody lever, and the paper's own checks (Table 1 reading, Simulink figure, damping
readings, runway roughness). Physics is asserted, not that code ran."""

import numpy as np
import pytest

from flexland.api import load_case, simulate
from flexland.engine.scipy_ref.lslg_gear import solve_three_mass
from flexland.errors import UserInputError
from flexland.systems import lslg_gear as lg

CASE = "cases/lslg_simulink.toml"


@pytest.fixture(scope="module")
def repo_case(repo):
    return lambda overrides=(): load_case(repo / CASE, dict(overrides))


def peak(res, ch="ground_force"):
    i = int(np.argmax(res[ch]))
    return float(res[ch][i]), float(res.time_s[i])


def test_printed_equations_5_to_8_are_degenerate():
    """Eq 8 = eq 7 - eqs 5, 6: the wheel's acceleration does not depend on the tyre force
    (without lift it is exactly zero), so the printed model cannot decelerate the gear."""
    M, ml, mg, g, Y1, Y2, CL = 3575.0, 43.0, 66.0, 9.81, 0.724, 0.401, 2.0 / 3.0
    rng = np.random.default_rng(0)
    for cl in (0.0, CL):
        acc = []
        for _ in range(5):
            f_esa, f_tyre = rng.uniform(0, 2e5, 2)
            a1 = (f_esa - (1 - cl) * M * g - (f_tyre - mg * g) * Y2 / Y1) / M  # eq 5
            a2 = (-f_esa - ml * g + (f_tyre - mg * g) * (Y2 / Y1 + 1)) / ml  # eq 6
            acc.append((f_tyre - (M + ml + mg) * g - M * a1 - ml * a2) / mg)  # eq 8 (eq 7 rearranged)
        assert np.ptp(acc) < 1e-6 * g  # independent of the forces
        assert acc[0] == pytest.approx(-cl * M * g / mg, abs=1e-6)  # 0 without lift


def test_table1_reading_matches_paper_simulink_figure(repo_case):
    """§2.4.2: peak ground force ~120 kN at ~0.2 s (7.35 t, 3.0 m/s). Of the three readings of
    Table 1's two 'Y1' rows, the adopted one (Y1 = 0.724 hinge-ESA, Y2 = 0.401 ESA-wheel) is
    the only one within 10 % of the peak."""
    out = {}
    for label, y1, y2 in (("adopted", 0.724, 0.401), ("swapped", 0.401, 0.724), ("total", 0.401, 0.323)):
        case = repo_case({"lever.hinge_to_esa_m": y1, "lever.esa_to_wheel_m": y2, "simulation.end_time_s": 0.35,
                          "simulation.output_step_s": 5e-4})
        out[label] = peak(solve_three_mass(case))
    f, t = out["adopted"]
    assert abs(f - 120e3) / 120e3 < 0.05 and 0.14 < t < 0.22
    assert abs(out["swapped"][0] - 120e3) / 120e3 > 0.25  # 85 kN at 0.26 s
    assert abs(out["total"][0] - 120e3) > abs(f - 120e3)
    assert max(out, key=lambda k: -abs(out[k][0] - 120e3)) == "adopted"


def test_esa_damping_readings_both_available_and_text_value_contradicts_timing(repo_case):
    table = solve_three_mass(repo_case({"simulation.end_time_s": 0.3}))
    text = solve_three_mass(repo_case({"simulation.end_time_s": 0.3, "esa.damping_reading": "text"}))
    assert lg.gear_model(repo_case()).esa.damping_n_s_m == 1648.0
    assert lg.gear_model(repo_case({"esa.damping_reading": "text"})).esa.damping_n_s_m == 618_000.0
    (f1, t1), (f2, t2) = peak(table), peak(text)
    # 618,000 N s/m locks the ESA: the tyre alone springs, the peak comes at ~0.10 s, far
    # from the paper's ~0.2 s; Table 1's 1648 N s/m keeps it near 0.16 s
    assert t2 < 0.12 < 0.15 < t1
    assert f2 > 1.1 * f1 and text["stroke"].max() < 0.5 * table["stroke"].max()


@pytest.mark.parametrize("overrides", [{}, {"esa.damping_reading": "text"},
                                       {"runway.enabled": True, "esa.stiffening_n_m2": 8e6}])
def test_energy_balance_three_mass(repo_case, overrides):
    case = repo_case({"simulation.end_time_s": 0.6, **overrides})
    e0 = lg.initial_energy_j(case)
    ref = solve_three_mass(case)
    assert np.max(np.abs(ref["energy_error"])) < 1e-6 * e0
    exu = simulate(case, model="three_mass")
    # exudyn: generalized-alpha at h = 1e-4 and trapezoid-integrated dissipation; the rough
    # runway's rate jumps every 4.5 ms (piecewise-linear profile)
    assert np.max(np.abs(exu["energy_error"])) < (1e-3 if overrides.get("runway.enabled") else 2e-4) * e0
    # the budget is not trivially zero: a part of the impact energy is dissipated
    assert ref["energy_dissipated"][-1] > 0.1 * e0


def test_exudyn_three_mass_matches_scipy_and_multibody_lever(repo_case):
    case = repo_case({"simulation.end_time_s": 0.35})
    ref = solve_three_mass(case)
    exu = simulate(case, model="three_mass")
    for ch in ("ground_force", "stroke", "accel", "hinge_force"):
        scale = np.max(np.abs(ref[ch]))
        assert np.max(np.abs(exu[ch] - ref[ch])) < 2e-3 * scale, ch
    # multibody lever with the same mass properties (tube model): only large-rotation
    # kinematics differ (lever rotation up to 0.15 rad)
    tube = repo_case({"simulation.end_time_s": 0.35, "lever.mass_model": "tube"})
    ref_t, mb = solve_three_mass(tube), simulate(tube, model="rigid")
    assert peak(mb)[0] == pytest.approx(peak(ref_t)[0], rel=5e-3)
    assert mb["stroke"].max() == pytest.approx(ref_t["stroke"].max(), rel=5e-3)
    assert mb["lever_rotation"].max() == pytest.approx(ref_t["stroke"].max() / 0.724, rel=0.01)
    assert np.max(np.abs(mb["energy_error"])) < 1e-4 * lg.initial_energy_j(tube)


def test_static_equilibrium_under_gravity_and_lift(repo_case):
    case = repo_case({"landing.sink_velocity_m_s": 0.0})
    gm = lg.gear_model(case)
    st = lg.static_equilibrium(gm)
    # lift 2/3 of the airframe weight: the tyre carries a third of it plus the gear masses
    assert st["tyre_force_n"] == pytest.approx((3575 / 3 + 43 + 66) * 9.81)
    y = [st["airframe_displacement_m"], st["stroke_m"], 0.0, 0.0, 0.0, 0.0, 0.0]
    assert np.allclose(lg.three_mass_rhs(gm)(0.0, y)[:4], 0.0, atol=1e-9)
    # released at zero deflection with the damping pair of fastest decay (slowest pole -6.7/s),
    # every model settles there
    slow = repo_case({"landing.sink_velocity_m_s": 0.0, "esa.damping_reading": "explicit",
                      "esa.damping_n_s_m": 2.7e5, "tyre.damping_n_s_m": 9.0e4, "simulation.end_time_s": 1.5,
                      "simulation.output_step_s": 1e-3})
    for res in (solve_three_mass(slow), simulate(slow, model="three_mass"), simulate(slow, model="rigid")):
        assert res["ground_force"][-1] == pytest.approx(st["tyre_force_n"], rel=2e-3)
        assert res["stroke"][-1] == pytest.approx(st["stroke_m"], rel=5e-3)
        assert abs(res["accel"][-1]) < 1e-3 * 9.81


def test_undamped_linear_lever_matches_closed_form_two_dof(repo_case):
    """Rigid lever, linear springs, no damping: until lift-off the response is the closed-form
    modal solution of M x'' + K x = f (generalized coordinates x1, s)."""
    case = repo_case({"esa.damping_reading": "explicit", "esa.damping_n_s_m": 0.0, "tyre.damping_n_s_m": 0.0,
                      "simulation.end_time_s": 0.25, "simulation.output_step_s": 1e-3})
    gm = lg.gear_model(case)
    k1, k2, r = gm.esa.stiffness_n_m, gm.tyre.stiffness_n_m, gm.r
    Mm = gm.mass_matrix()
    K = np.array([[k2, k2 * r], [k2 * r, k1 + k2 * r * r]])
    x_st = np.linalg.solve(K, gm.gravity_forces())
    from scipy.linalg import eigh

    w2, modes = eigh(K, Mm)  # M-orthonormal mode shapes
    w = np.sqrt(w2)
    a = modes.T @ Mm @ (np.zeros(2) - x_st)
    b = modes.T @ Mm @ np.array([-gm.v0, 0.0]) / w
    t = np.linspace(0.0, 0.25, 251)
    x = x_st[:, None] + modes @ (a[:, None] * np.cos(np.outer(w, t)) + b[:, None] * np.sin(np.outer(w, t)))
    f_closed = -k2 * (x[0] + r * x[1])
    contact = np.cumprod(f_closed > -1e-6).astype(bool)  # until the first lift-off
    assert contact[:150].all()
    for res in (solve_three_mass(case), simulate(case, model="three_mass")):
        err = np.max(np.abs(res["ground_force"][contact] - f_closed[contact]))
        assert err < 2e-3 * np.max(f_closed), err


def test_tyre_never_pulls_through_a_bounce(repo_case):
    res = solve_three_mass(repo_case({"simulation.end_time_s": 1.0, "simulation.output_step_s": 5e-4}))
    f, d = res["ground_force"], res["tyre_deflection"]
    assert np.all(f >= 0.0)
    airborne = d < 0
    assert airborne.any(), "3.0 m/s should bounce (the paper: bounce above 1.5 m/s)"
    assert np.all(f[airborne] == 0.0)


def test_runway_roughness_changes_the_peak_a_little_and_is_seeded(repo_case):
    base = peak(solve_three_mass(repo_case({"simulation.end_time_s": 0.3})))[0]
    rough = [peak(solve_three_mass(repo_case({"simulation.end_time_s": 0.3, "runway.enabled": True,
                                              "runway.seed": s})))[0] for s in (1, 2, 1)]
    assert rough[0] == rough[2] and rough[0] != rough[1]
    assert all(abs(r - base) / base < 0.1 for r in rough)


def test_symbolic_and_python_force_paths_agree(repo_case):
    a = simulate(repo_case({"simulation.end_time_s": 0.2}), model="rigid")
    b = simulate(repo_case({"simulation.end_time_s": 0.2, "simulation.force_path": "python"}), model="rigid")
    np.testing.assert_allclose(a["ground_force"], b["ground_force"], rtol=1e-9, atol=1e-6)


def test_rough_runway_runs_in_exudyn_and_matches_scipy(repo_case):
    case = repo_case({"simulation.end_time_s": 0.25, "runway.enabled": True, "runway.seed": 5})
    ref, exu = solve_three_mass(case), simulate(case, model="three_mass")
    assert peak(exu)[0] == pytest.approx(peak(ref)[0], rel=2e-3)
    assert np.max(np.abs(exu["energy_error"])) < 5e-4 * lg.initial_energy_j(case)


@pytest.mark.parametrize("key, value, words", [
    ("esa.damping_reading", "tabel_1", "esa.damping_reading"),
    ("esa.damping_n_s_m", 5000.0, "esa.damping_n_s_m"),
    ("landing.landing_weight_kg", 150.0, "landing.landing_weight_kg"),
    ("lever.leg_mass_kg", 60.0, None),
    ("runway.roughness_class", "Z", "runway.roughness_class"),
])
def test_bad_input_is_one_line_naming_the_key(repo_case, key, value, words):
    ov = {key: value}
    if key == "lever.leg_mass_kg":
        ov["lever.mass_model"] = "tube"
    with pytest.raises(UserInputError) as err:
        lg.gear_model(repo_case(ov))
    msg = str(err.value)
    assert "\n" not in msg and (words or key) in msg and "expected" in msg


def test_drop_test_case_reproduces_lgdt_setup(repo):
    """§4.2: drop body = W/2 including the gear (Table 4), no lift, velocities from the
    free-fall release heights (Table 5)."""
    heights = np.array([13, 51, 115, 204, 319, 459]) * 1e-3
    np.testing.assert_allclose(lg.free_fall_velocity_m_s(heights), [0.5, 1.0, 1.5, 2.0, 2.5, 3.0], rtol=0.015)
    rig = load_case(repo / "cases/lslg_drop_test.toml", {"simulation.end_time_s": 0.35})
    gm = lg.gear_model(rig)
    assert gm.total_mass_kg == pytest.approx(7350.0 / 2) and gm.lift_n == 0.0
    for w_t, drop_t in zip((5.00, 5.50, 6.00, 6.50, 7.35), (2.50, 2.75, 3.00, 3.25, 3.68)):  # Table 4
        c = load_case(repo / "cases/lslg_drop_test.toml", {"landing.landing_weight_kg": w_t * 1e3})
        assert lg.gear_model(c).total_mass_kg / 1e3 == pytest.approx(drop_t, abs=0.0051)  # Table 4 rounds 3.675
    # without lift the full drop weight rests on the gear: higher peak than the landing model
    landing = solve_three_mass(load_case(repo / CASE, {"simulation.end_time_s": 0.35}))
    drop = solve_three_mass(rig)
    assert peak(drop)[0] > peak(landing)[0]
    assert drop["ground_force"][-1] > 0 or drop["tyre_deflection"][-1] < 0


@pytest.mark.parametrize("name, model, value", [("lslg_simulink", "three_mass", 116.12e3),
                                                ("lslg_drop_test", "three_mass", 143.02e3),
                                                ("lslg_multibody", "rigid", 115.97e3)])
def test_case_headline_regression(repo, name, model, value):
    """Each lslg case's headline peak ground force (stored from the run that made the
    committed results), rerun: examples as tests."""
    res = simulate(load_case(repo / f"cases/{name}.toml", {"simulation.end_time_s": 0.35}), model=model)
    assert peak(res)[0] == pytest.approx(value, rel=2e-3)
