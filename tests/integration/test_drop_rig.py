"""The exudyn drop rig against the independent scipy solution of the same equations."""
import numpy as np
import pytest

from flexland.api import impact_energy_j, load_case, simulate
from flexland.errors import SimulationDiverged
from flexland.analysis.metrics import peak, summarize
from flexland.engine.scipy_ref.drop_rig import solve_reference
from flexland.systems.drop_rig import SYSTEM


def _peaks(res):
    a, ta = peak(res.time_s, res["accel"])
    s, ts = peak(res.time_s, res["stroke"])
    return a, ta, s, ts


@pytest.fixture(scope="module", params=[1.5, 2.0, 2.5])
def pair(request, repo):
    case = load_case(repo / "cases/drop_rig.toml", {"drop.touchdown_velocity_m_s": request.param})
    return case, simulate(case), solve_reference(case)


def test_exudyn_matches_reference(pair):
    case, ex, ref = pair
    a, ta, s, ts = _peaks(ex)
    ar, tar, sr, tsr = _peaks(ref)
    assert a == pytest.approx(ar, rel=5e-3)
    assert s == pytest.approx(sr, rel=5e-3)
    assert abs(ta - tar) < 5e-4
    assert abs(ts - tsr) < 5e-4
    # the whole stroke history, not only its peak
    assert np.max(np.abs(ex["stroke"] - ref["stroke"])) < 5e-3 * sr


def test_energy_balance(pair):
    case, ex, ref = pair
    e0 = impact_energy_j(case)
    assert np.max(np.abs(ex["energy_error"])) < 5e-3 * e0
    assert np.max(np.abs(ref["energy_error"])) < 1e-6 * e0  # the reference tracks D exactly
    # most of the impact energy is dissipated, not stored, by the end (a damped buffer)
    assert ex["energy_dissipated"][-1] > 0.5 * e0


def test_step_halving_converged(repo):
    base = load_case(repo / "cases/drop_rig.toml")
    h = base.simulation.step_s
    half = load_case(repo / "cases/drop_rig.toml", {"simulation.step_s": h / 2,
                                                     "simulation.output_step_s": h / 2})
    p1, p2 = _peaks(simulate(base)), _peaks(simulate(half))
    assert p1[0] == pytest.approx(p2[0], rel=5e-3)
    assert p1[2] == pytest.approx(p2[2], rel=5e-3)


def test_python_and_symbolic_paths_agree(repo):
    sym = simulate(load_case(repo / "cases/drop_rig.toml", {"simulation.end_time_s": 0.05}))
    py = simulate(load_case(repo / "cases/drop_rig.toml", {"simulation.end_time_s": 0.05,
                                                           "simulation.force_path": "python"}))
    np.testing.assert_allclose(sym["strut_force"], py["strut_force"], rtol=1e-9, atol=1e-6)


def test_nominal_response_as_designed(repo):
    case = load_case(repo / "cases/drop_rig.toml")
    s = summarize(simulate(case), SYSTEM, case)
    assert 2.9 < s["metrics"]["peak_accel_g"] < 3.3  # DESIGN.md: about 3.1 g a few ms after touchdown
    assert s["peaks"]["accel"]["time_s"] < 0.01
    assert 0.125 < s["peaks"]["stroke"]["value"] < 0.14  # about 133 mm near 0.19 s
    assert 0.17 < s["peaks"]["stroke"]["time_s"] < 0.21


def test_series_structure_reduces_to_rigid_when_stiff(repo):
    rigid = simulate(load_case(repo / "cases/drop_rig.toml", {"simulation.end_time_s": 0.25}))
    stiff = simulate(load_case(repo / "cases/drop_rig.toml", {
        "simulation.end_time_s": 0.25, "structure.compliance_m_n": 1e-10,
        "structure.modal_mass_kg": 0.5, "structure.damping_ratio": 0.5}))
    assert _peaks(stiff)[2] == pytest.approx(_peaks(rigid)[2], rel=2e-3)


def test_series_structure_matches_reference(repo):
    case = load_case(repo / "cases/drop_rig.toml", {"structure.compliance_m_n": 2e-7,
                                                    "structure.modal_mass_kg": 10.0})
    ex, ref = simulate(case), solve_reference(case)
    a, ta, s, ts = _peaks(ex)
    ar, tar, sr, tsr = _peaks(ref)
    assert a == pytest.approx(ar, rel=1e-2) and s == pytest.approx(sr, rel=5e-3)
    assert np.max(np.abs(ex["energy_error"])) < 5e-3 * impact_energy_j(case)


def test_divergence_reports_time_and_cause(repo):
    case = load_case(repo / "cases/drop_rig.toml", {"ground.stiffness_n_m_r": 1e18})
    with pytest.raises(SimulationDiverged) as exc:
        simulate(case)
    msg = str(exc.value)
    assert "t = " in msg and "likely cause" in msg and "\n" not in msg


def test_energy_error_is_output_sampling_not_the_solver(repo):
    """The balance's dissipation is a trapezoid on the output samples: with the output step
    equal to a fine solver step the balance closes (< 0.01 %); with the same solver step and
    a 50x coarser output it does not, and the warning names the output step as the cause."""
    from flexland.results import energy_warning

    def run(step, out):
        case = load_case(repo / "cases/drop_rig.toml", {"simulation.step_s": step,
                                                         "simulation.output_step_s": out,
                                                         "simulation.end_time_s": 0.2})
        return summarize(simulate(case), SYSTEM, case)["energy"]

    fine, coarse = run(2e-6, 2e-6), run(2e-6, 1e-4)
    assert fine["relative_error"] < 1e-4 < 5e-3 < coarse["relative_error"]
    assert "output_step_s" in energy_warning(coarse, 5e-3)
    assert energy_warning(fine, 5e-3) is None
