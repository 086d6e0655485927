"""Dynamics of the FFRF body: free fall, momentum under an impulse, cantilever free vibration."""
import numpy as np
import pytest

from tests.support.ffrf_testmodels import (DropSetup, build_drop, build_free_body,
                                           cantilever_free_vibration, run_dynamic, solve_dynamic_history)

G = np.array([0.0, -3.0, -9.81])
ROT = np.array([[0.0, -0.6, 0.8], [1.0, 0.0, 0.0], [0.0, 0.8, 0.6]])  # a general orientation


@pytest.mark.parametrize("basis", ["restricted", "full"])
def test_free_fall_accelerates_with_g_without_deformation(beam, basis):
    model = build_free_body(beam, position_m=[0.3, -0.2, 5.0], rotation_matrix=ROT, velocity_m_s=[1.0, 0.0, 0.5],
                            gravity_m_s2=G, damping_ratio=0.02, basis=basis)
    hist = solve_dynamic_history(model, 0.05, 1e-3)
    t = hist["time_s"]
    c = hist["center_of_mass_m"]
    v0 = hist["center_of_mass_velocity_m_s"][0]
    expected = c[0] + np.outer(t, v0) + 0.5 * np.outer(t**2, G)
    assert np.abs(c - expected).max() < 1e-9
    assert np.allclose(hist["frame_acceleration_m_s2"][-1], G, atol=1e-9)
    assert np.abs(hist["q"]).max() < 1e-12
    # gravity applied exactly once
    assert np.allclose(hist["center_of_mass_velocity_m_s"][-1], v0 + G * t[-1], atol=1e-9)


def test_momentum_equals_impulse_and_is_conserved(beam):
    direction = np.array([0.2, 1.0, -0.5])
    amp, t_pulse = 2.0e3, 2.0e-3

    def pulse(t):
        return direction * (amp * np.sin(np.pi * t / t_pulse) if t < t_pulse else 0.0)

    model = build_free_body(beam, rotation_matrix=ROT, force_interface="end_b", force_user_function=pulse)
    hist = solve_dynamic_history(model, 0.03, 5e-5)
    impulse = direction * amp * 2 * t_pulse / np.pi
    after = hist["time_s"] > t_pulse + 1e-4
    p = hist["momentum_kg_m_s"][after]
    assert np.abs(p - impulse).max() < 2e-3 * np.linalg.norm(impulse)  # quadrature of the pulse by the integrator
    assert np.abs(p - p[0]).max() < 1e-4 * np.linalg.norm(impulse)  # conserved after the pulse (~1e-5 measured)
    assert np.abs(hist["q"]).max() > 1e-7  # the off-centre impulse made it vibrate and spin
    assert np.abs(hist["angular_velocity_local_rad_s"][-1]).max() > 0.1


@pytest.mark.parametrize("basis", ["restricted", "full"])
def test_cantilever_free_vibration_frequency(beam, basis):
    r = cantilever_free_vibration(beam, periods=6, steps_per_period=400, basis=basis)
    assert r["f_sim_hz"] == pytest.approx(r["f_cb_hz"], rel=0.01)
    assert r["f_tip_hz"] == pytest.approx(r["f_cb_hz"], rel=0.01)
    # trapezoidal period error at 400 steps per period is (2 pi / 400)^2 / 12 = 2e-5
    assert abs(r["f_sim_hz"] / r["f_cb_hz"] - 1) < 1e-4


def test_restricted_and_full_dynamics_agree(beam):
    peaks = {}
    for basis in ("restricted", "full"):
        m = build_drop(beam, DropSetup(), basis=basis)
        r = run_dynamic(m, 0.01, 1e-4)
        assert r["ok"]
        acc = m.mbs.GetSensorStoredData(m.info["sensor_accel"])[:, 3]
        peaks[basis] = acc
    assert np.abs(peaks["restricted"] - peaks["full"]).max() < 1e-6 * np.abs(peaks["full"]).max()
