"""Dynamics of the FFRF body: free fall, momentum under an impulse, cantilever free vibration."""
import exudyn as exu
import exudyn.itemInterface as eii
import numpy as np
import pytest

from flexland.engine.exudyn.ffrf import (add_flexible_body, add_state_sensors, configure_implicit_solver,
                                         state_history)
from flexland.engine.exudyn.ffrf_testmodels import build_cantilever, run_dynamic, solve_static

G = np.array([0.0, -3.0, -9.81])
ROT = np.array([[0.0, -0.6, 0.8], [1.0, 0.0, 0.0], [0.0, 0.8, 0.6]])  # a general orientation


def _solve(mbs, end_time_s, step_s, **kw):
    s = exu.SimulationSettings()
    configure_implicit_solver(s, end_time_s=end_time_s, step_size_s=step_s, **kw)
    assert mbs.SolveDynamic(s)


@pytest.mark.parametrize("basis", ["restricted", "full"])
def test_free_fall_accelerates_with_g_without_deformation(beam, basis):
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    h = add_flexible_body(mbs, beam, position_m=[0.3, -0.2, 5.0], rotation_matrix=ROT, velocity_m_s=[1.0, 0.0, 0.5],
                          gravity_m_s2=G, damping_ratio=0.02, basis=basis)
    sensors = add_state_sensors(mbs, h)
    mbs.Assemble()
    _solve(mbs, 0.05, 1e-3)
    hist = state_history(mbs, h, sensors)
    t = hist["time_s"]
    c = hist["center_of_mass_m"]
    c0 = c[0]
    v0 = hist["center_of_mass_velocity_m_s"][0]
    expected = c0 + np.outer(t, v0) + 0.5 * np.outer(t**2, G)
    assert np.abs(c - expected).max() < 1e-9
    assert np.allclose(hist["frame_acceleration_m_s2"][-1], G, atol=1e-9)
    assert np.abs(hist["q"]).max() < 1e-12
    # gravity applied exactly once
    assert np.allclose(hist["center_of_mass_velocity_m_s"][-1], v0 + G * t[-1], atol=1e-9)


def test_momentum_equals_impulse_and_is_conserved(beam):
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    h = add_flexible_body(mbs, beam, rotation_matrix=ROT, damping_ratio=0.0)
    direction = np.array([0.2, 1.0, -0.5])
    amp, t_pulse = 2.0e3, 2.0e-3

    def pulse(mbs, t, load_vector):
        return list(direction * (amp * np.sin(np.pi * t / t_pulse) if t < t_pulse else 0.0))

    mbs.AddLoad(eii.LoadForceVector(markerNumber=h.marker("end_b"), loadVector=[0, 0, 0], loadVectorUserFunction=pulse))
    sensors = add_state_sensors(mbs, h)
    mbs.Assemble()
    _solve(mbs, 0.03, 5e-5)
    hist = state_history(mbs, h, sensors)
    impulse = direction * amp * 2 * t_pulse / np.pi
    after = hist["time_s"] > t_pulse + 1e-4
    p = hist["momentum_kg_m_s"][after]
    assert np.abs(p - impulse).max() < 2e-3 * np.linalg.norm(impulse)  # quadrature of the pulse by the integrator
    assert np.abs(p - p[0]).max() < 1e-4 * np.linalg.norm(impulse)  # conserved after the pulse (~1e-5 measured)
    assert np.abs(hist["q"]).max() > 1e-7  # the off-centre impulse made it vibrate and spin
    assert np.abs(hist["angular_velocity_local_rad_s"][-1]).max() > 0.1


def _zero_crossing_frequency(t, y):
    y = y - y.mean()
    idx = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    tc = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    return (len(tc) - 1) / (tc[-1] - tc[0])


def test_cantilever_free_vibration_frequency(beam):
    force = np.array([0.0, 0.0, -50.0])
    static = build_cantilever(beam, beam.interface("end_a").reference_point_m, force_n=force)
    solve_static(static)
    q0 = np.asarray(static.mbs.GetNodeOutput(static.handle.modal_node, exu.OutputVariableType.Coordinates))
    f_cb = static.handle.prepared.fixed_frame_frequencies_hz[0]

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    h = add_flexible_body(mbs, beam, initial_modal_coordinates=q0)
    ground = mbs.AddObject(eii.ObjectGround())
    mg = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=list(beam.interface("end_a").reference_point_m)))
    mbs.AddObject(eii.GenericJoint(markerNumbers=[mg, h.marker("end_a")], constrainedAxes=[1] * 6))
    s_tip = mbs.AddSensor(eii.SensorMarker(markerNumber=h.marker("end_b"), storeInternal=True, writeToFile=False,
                                           outputVariableType=exu.OutputVariableType.Position))
    mbs.Assemble()
    periods = 6
    _solve(mbs, periods / f_cb, 1.0 / (f_cb * 400), spectral_radius=1.0)
    data = mbs.GetSensorStoredData(s_tip)
    f_sim = _zero_crossing_frequency(data[:, 0], data[:, 3])
    assert f_sim == pytest.approx(f_cb, rel=0.01)
    assert abs(f_sim / f_cb - 1) < 2e-3  # measured ~1e-4 at 400 steps per period


def test_restricted_and_full_dynamics_agree(beam):
    from flexland.engine.exudyn.ffrf_testmodels import DropSetup, build_drop

    peaks = {}
    for basis in ("restricted", "full"):
        m = build_drop(beam, DropSetup(), basis=basis)
        r = run_dynamic(m, 0.01, 1e-4)
        assert r["ok"]
        acc = m.mbs.GetSensorStoredData(m.info["sensor_accel"])[:, 3]
        peaks[basis] = acc
    assert np.abs(peaks["restricted"] - peaks["full"]).max() < 1e-6 * np.abs(peaks["full"]).max()
