"""Seed-002 model in exudyn: the compiled kernel against the numpy law, the connector
convention, the force paths against each other, the torque-free limit against the
path-difference theory, the roll behaviour of the three Table-1 modes and its mechanism.

Runs are full cases (21 s simulated, ~1-3 s each with the compiled path), cached per module.
"""
import math

import numpy as np
import pytest

from flexland.analysis.runs import simulate
from flexland.case import load_case
from flexland.engine.exudyn import sealaunch_channels as ch
from flexland.engine.exudyn.sealaunch_kernel import contact_wrench, kernel_data
from flexland.physics import vessel
from flexland.systems import sealaunch as sysdef

DEG = 180.0 / math.pi
# Frictionless contacts with 100x stiffer adapters: the vehicle stays centred (< 0.1 mm), so the
# radial normal forces (through the launcher axis) exert no torque about the vehicle's axis and
# the vehicle is torque-free about it. (With Table 3's stiffness its axis wanders ~10 mm and the
# normal forces' torque, rectified where adapters lift off, drives up to 0.2 deg/s.)
FRICTIONLESS = {"pad.dynamic_coefficient": 0.0, "pad.static_excess": 0.0,
                "adapters.dynamic_coefficient": 0.0, "adapters.static_excess": 0.0,
                "adapters.stiffness_n_m_e": 5.7e8, "adapters.interference_m": 2e-3}


@pytest.fixture(scope="module")
def run():
    cache = {}

    def get(mode, **ov):
        key = (mode, tuple(sorted(ov.items())))
        if key not in cache:
            case = load_case(f"cases/sealaunch_mode{mode}.toml", ov)
            cache[key] = (case, simulate(case))
        return cache[key]
    return get


def drift_deg_s(res):
    return float(res["roll_cycle_rate"][-1] * DEG)


@pytest.mark.parametrize("model", ["central", "distributed"])
def test_kernel_equals_the_numpy_law_on_random_states(model):
    case = load_case("cases/sealaunch_mode3.toml", {"pad.friction_model": model})
    cg0, pts, kinds, cpar, motion = kernel_data(case)
    rng = np.random.default_rng(7)
    from exudyn.rigidBodyUtilities import RotXYZ2RotationMatrix

    for _ in range(6):
        t = rng.uniform(0, 20)
        d = rng.normal(0, 3e-3, 3)
        r = rng.normal(0, 3e-3, 3)
        v = rng.normal(0, 1e-3, 3) * rng.choice([1e-2, 1.0, 10.0])
        w = rng.normal(0, 1e-3, 3)
        f = np.array(contact_wrench(t, *d, *r, *v, *w, cg0, pts, kinds, cpar, motion))
        rot = RotXYZ2RotationMatrix(r)
        tt = np.array([t])
        pose = ch.pose_arrays(case.vessel.motion(), tt)
        cs = ch.contact_histories(case, tt, (cg0 + d)[None], v[None], w[None], rot[None], pose)
        force = sum(c["f_world"][0] for c in cs)
        torque = sum(np.cross(c["p"][0] - (cg0 + d), c["f_world"][0]) for c in cs)
        np.testing.assert_allclose(-f[:3], force, rtol=1e-11, atol=1e-6)
        np.testing.assert_allclose(-f[3:], torque, rtol=1e-11, atol=1e-5)


def test_vehicle_at_rest_stays_in_static_equilibrium():
    case = load_case("cases/sealaunch_mode3.toml", {"vessel.roll_amplitude_deg": 0.0,
                                                    "vessel.pitch_amplitude_deg": 0.0,
                                                    "simulation.end_time_s": 0.5})
    res = simulate(case)
    assert np.max(np.abs(res["roll"])) < 1e-12
    assert np.max(np.hypot(res["cg_offset_x"], res["cg_offset_y"])) < 1e-9
    assert res["pad_force"] == pytest.approx(case.vehicle.mass_kg * 9.8, rel=1e-6)
    assert res["adapter_force_7"] == pytest.approx(2855.0 * 1.0**1.1, rel=1e-3)   # 1 mm interference


def test_compiled_path_equals_the_python_reference_path():
    ov = {"pad.friction_model": "distributed", "simulation.end_time_s": 0.3,
          "vessel.ramp_time_s": 1.0}
    fast = simulate(load_case("cases/sealaunch_mode3.toml", ov))
    ref = simulate(load_case("cases/sealaunch_mode3.toml",
                             {**ov, "simulation.force_path": "python"}))
    for name in ("roll", "cg_offset_x", "cg_offset_y", "adapter_force_3", "pad_friction"):
        scale = np.max(np.abs(ref[name])) + 1e-30
        assert np.max(np.abs(fast[name] - ref[name])) < 1e-6 * scale, name


def test_symbolic_law_evaluates_like_the_numpy_law():
    import exudyn as exu
    from exudyn.advancedUtilities import CreateSymbolicUserFunction

    from flexland.engine.exudyn.sealaunch_forces import SEA, adapter_law

    case = load_case("cases/sealaunch_mode3.toml")
    p0 = sysdef.adapter_points_vehicle(case)[4] + [0, 0, sysdef.initial_base_height_m(case)]
    law = adapter_law(p0, case.vessel.motion(), case.guide_radius_m(), case.adapters.normal(),
                      case.adapters.friction())
    mbs = exu.SystemContainer().AddSystem()

    def uf(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
        return law(displacement, velocity, t, SEA)

    sym = CreateSymbolicUserFunction(mbs, uf, "springForceUserFunction",
                                     itemTypeName="ObjectConnectorCartesianSpringDamper")
    d, v = [2e-4, -1e-4, 3e-5], [1e-4, 2e-4, -1e-5]
    got = sym.Evaluate(mbs, 9.3, 0, d, v, [0.0] * 3, [0.0] * 3, [0.0] * 3)
    np.testing.assert_allclose(got, law(np.array(d), np.array(v), 9.3, np), rtol=1e-12)


# --- the path-difference theory: the torque-free limit --------------------------------------
@pytest.mark.parametrize("mode", [2, 3])
def test_frictionless_vehicle_rolls_by_the_solid_angle_of_the_axis_path(run, mode):
    case, res = run(mode, **FRICTIONLESS)
    theory = vessel.torque_free_drift_rate(case.vessel.motion()) * DEG   # = path area / l^2 / T
    assert drift_deg_s(res) == pytest.approx(theory, rel=0.02)


def test_frictionless_mode1_has_no_path_area_and_no_drift(run):
    _, res3 = run(3, **FRICTIONLESS)
    _, res1 = run(1, **FRICTIONLESS)
    assert abs(drift_deg_s(res1)) < 0.01 * abs(drift_deg_s(res3))


def test_cg_path_follows_the_launcher_axis_point_at_l(run):
    """Sec. 3.3 / Fig. 14: the simulated CG path over the horizontal plane overlaps the theory's
    path of the axis point at l = 18 m, apart from the adapters' compliance (mm)."""
    case, res = run(3)
    t = res.time_s
    x, y = vessel.axis_point_path(case.vessel.motion(), t, case.vessel.rotation_centre_to_cg_m)
    dev = np.hypot(res["cg_path_x"] - x, res["cg_path_y"] - y)
    assert np.max(dev) < 0.015 and np.max(np.hypot(x, y)) > 0.8   # 15 mm on a 0.85 m path


# --- the three Table-1 modes: roll behaviour and mechanism ------------------------------------
def test_mode1_oscillates_and_modes_2_3_drift_faster_with_phase(run):
    d = {m: drift_deg_s(run(m)[1]) for m in (1, 2, 3)}
    assert d[3] > d[2] > 0
    assert abs(d[1]) < 0.05 * d[3]
    # the drift is steady: the last two periods agree
    for m in (2, 3):
        _, res = run(m)
        t, roll = res.time_s, res["roll"]
        per = [np.interp(s + 7.0, t, roll) - np.interp(s, t, roll) for s in (7.0, 14.0)]
        assert per[1] == pytest.approx(per[0], rel=0.02)


@pytest.mark.parametrize("mode", [2, 3])
def test_roll_is_the_adapters_rolling_on_the_guideways(run, mode):
    """Mechanism: the vehicle axis orbits the launcher axis once per period (the CG path
    difference); the loaded adapters roll on their guideways, so the roll per period is about
    -(1/r_a) times the integral of rho dtheta over the orbit (rolling without slip)."""
    case, res = run(mode)
    t, period = res.time_s, case.vessel.period_s
    sel = t >= t[-1] - period
    ex, ey = res["cg_offset_x"][sel], res["cg_offset_y"][sel]
    theta = np.unwrap(np.arctan2(ey, ex))
    assert round((theta[-1] - theta[0]) / (2 * np.pi)) != 0             # the orbit encircles the axis
    rolling = -np.trapezoid(np.hypot(ex, ey), theta) / case.adapters.contact_radius_m
    simulated = res["roll"][sel][-1] - res["roll"][sel][0]
    assert simulated == pytest.approx(rolling, rel=0.35)


def test_base_friction_with_a_lever_holds_the_vehicle(run):
    _, central = run(3)
    _, ring = run(3, **{"pad.friction_model": "distributed"})
    assert abs(drift_deg_s(ring)) < 0.01 * drift_deg_s(central)
    assert np.max(ring["pad_slip_speed"]) < 0.25e-3        # the base never leaves stiction


def test_energy_balance_and_step_convergence(run):
    case, res = run(3)
    scale = sysdef.vessel_kinetic_energy_scale_j(case)
    assert np.max(np.abs(res["energy_error"])) < 1e-4 * scale
    _, fine = run(3, **{"simulation.step_s": 1e-3, "simulation.output_step_s": 1e-3})
    assert drift_deg_s(fine) == pytest.approx(drift_deg_s(res), rel=0.01)


def test_independent_scipy_model_agrees_with_exudyn():
    """Quaternion Newton-Euler equations, implicit BDF with error control, numpy laws (engine
    "scipy") against the exudyn model: same roll, axis orbit and adapter load."""
    case = load_case("cases/sealaunch_mode3.toml", {"simulation.end_time_s": 1.5,
                                                    "vessel.ramp_time_s": 1.5})
    ex = simulate(case)
    ref = simulate(case, engine="scipy")
    for name, rel in (("roll", 0.01), ("cg_offset_x", 0.02), ("cg_offset_y", 0.02),
                      ("adapter_force_max", 0.01)):
        scale = np.max(np.abs(ex[name]))
        assert np.max(np.abs(ref[name] - ex[name])) < rel * scale, name
