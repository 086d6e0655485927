"""Flexible rocket lander (``--model flexible``): CB/FFRF main struts and auxiliary beams.

Coarse copies of the part files and 8 cached CB modes keep the session short (see
conftest.coarse_parts); the full-resolution figures are in benchmarks/bench_lander.py."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from flexland.api import run_case
from flexland.case import load_case
from flexland.errors import UserInputError

FAST = ["leg.reduction_modes=8", "leg.n_modes=8"]


def run_flexible(repo, name, overrides=()):
    from flexland.analysis.runs import simulate

    case = load_case(repo / "cases" / f"{name}.toml", list(overrides))
    return case, simulate(case, model="flexible")


def _peaks(r, cutoff_hz=None):
    from flexland.analysis.metrics import G0, headline_metrics
    from flexland.systems.rlv_lander import SYSTEM

    p = headline_metrics(r, SYSTEM, cutoff_hz)
    return {"accel": p["peak_accel_g"] * G0, "strut": p["peak_strut_force_n"],
            "stroke": p["max_stroke_m"]}


@pytest.fixture(scope="module")
def flex_all_legs(repo, coarse_parts):
    return run_flexible(repo, "rlv_all_legs", coarse_parts + FAST + ["simulation.end_time_s=0.12"])


def test_part_length_comes_from_the_case_geometry(repo):
    from flexland.engine.exudyn.lander_flexible import leg_part
    from flexland.fem.part import load_part

    case = load_case(repo / "cases" / "rlv_all_legs.toml", ["leg.strut_length_m=3.5"])
    part = leg_part(case, "strut_part", 3.2)
    base = load_part(repo / "fem_meshes" / "rlv_main_strut.toml")
    assert part.length_m == 3.2
    assert (part.outer_radius_m, part.wall_thickness_m, part.material) == (
        base.outer_radius_m, base.wall_thickness_m, base.material)


def test_flexible_all_legs_is_symmetric_and_conserves_energy(flex_all_legs):
    case, r = flex_all_legs
    peaks = [float(np.max(r.channels[f"strut_force_{i}"])) for i in (1, 2, 3, 4)]
    assert max(peaks) - min(peaks) < 0.01 * max(peaks)
    strokes = [float(np.max(r.channels[f"stroke_{i}"])) for i in (1, 2, 3, 4)]
    assert max(strokes) - min(strokes) < 0.01 * max(strokes)
    for key in ("accel", "strut_force", "stroke", "ground_force", "stability_margin",
                "energy_strain", "energy_flexible_kinetic"):
        assert key in r.channels
    assert np.max(r.channels["energy_strain"]) > 1.0  # the parts really deform
    # mid-strut strain-gauge axial force ~ the buffer force it transmits (strut inertia aside)
    gauge, buffer = np.max(r.channels["strut_gauge_force_1"]), np.max(r.channels["strut_force_1"])
    assert abs(gauge / buffer - 1) < 0.05, (gauge, buffer)
    impact = 0.5 * case.vehicle.total_mass_kg * case.touchdown.vertical_velocity_m_s**2
    assert np.max(np.abs(r.channels["energy_error"])) < 0.02 * impact


def test_very_stiff_flexible_legs_reproduce_the_rigid_peaks(repo, coarse_parts, flex_all_legs):
    from flexland.analysis.runs import simulate

    _, soft = flex_all_legs
    case, stiff = run_flexible(repo, "rlv_all_legs", coarse_parts + FAST + [
        "simulation.end_time_s=0.12", "leg.flexible_stiffness_scale=1000"])
    # rigid legs with the FE parts' masses (the body takes the rest of the 5.2 t either way)
    masses = {k: stiff.meta["part_masses_kg"][k] for k in ("strut", "aux_beam")}
    rigid_case = dataclasses.replace(case, leg=dataclasses.replace(
        case.leg, strut_mass_kg=masses["strut"], aux_beam_mass_kg=masses["aux_beam"]))
    rigid = simulate(rigid_case)
    # in the band a drop test measures (200 Hz, Gaussian): at h = 1e-4 s the x1000 parts' modes
    # (tens of kHz) are unresolved, their raw-sample spikes are discretisation content
    p_stiff, p_rigid, p_soft = (_peaks(r, 200.0) for r in (stiff, rigid, soft))
    for key in p_rigid:
        assert abs(p_stiff[key] / p_rigid[key] - 1) < 0.02, (key, p_stiff, p_rigid)
    # ... while the real (aluminium) legs do change the touchdown acceleration (~ -8 % with
    # the Adams default modal damping of the cases)
    assert abs(p_soft["accel"] / p_rigid["accel"] - 1) > 0.02, (p_soft, p_rigid)


@pytest.mark.parametrize("name", ["rlv_all_legs", "rlv_1_2_1", "rlv_2_2"])
def test_cases_smoke_run_flexible(repo, tmp_path, coarse_parts, name):
    result, summary = run_case(repo / "cases" / f"{name}.toml", model="flexible",
                               overrides=coarse_parts + FAST + ["simulation.end_time_s=0.02"],
                               out_dir=tmp_path)
    assert (tmp_path / "result.csv").is_file()
    for key in ("accel", "strut_force_1", "stroke_1", "ground_force_1", "energy_strain"):
        assert key in result.channels and np.all(np.isfinite(result.channels[key]))
    assert summary["metrics"]["peak_accel_g"] > 0.3


def test_bad_part_file_is_a_one_line_error(repo):
    case = load_case(repo / "cases" / "rlv_all_legs.toml",
                     ["leg.strut_part=no_such_part.toml", "simulation.end_time_s=0.01"])
    with pytest.raises(UserInputError) as err:
        run_case(case, model="flexible")
    assert "not found" in str(err.value) and "\n" not in str(err.value)


def test_choose_mode_count_takes_the_first_converged_count():
    from flexland.analysis.convergence import choose_mode_count

    rows = [{"n_modes": n, "change_peak_strut_force_n_to_next": c, "change_peak_accel_g_to_next": a}
            for n, c, a in ((4, 0.05, 0.001), (8, 0.004, 0.02), (12, 0.003, 0.005),
                            (16, 0.001, 0.001), (24, None, None))]
    assert choose_mode_count(rows) == 12
    assert choose_mode_count(rows, tolerance=1e-4) == 24


def test_auto_modes_picks_a_count_from_the_convergence_study(repo, coarse_parts):
    case, r = run_flexible(repo, "rlv_all_legs", coarse_parts + [
        "leg.reduction_modes=8", "leg.n_modes=8", "leg.auto_modes=true", "simulation.end_time_s=0.01"])
    rows = r.meta["mode_convergence"]
    assert [row["n_modes"] for row in rows] == [4, 8]  # counts above reduction_modes skipped
    from flexland.analysis.convergence import choose_mode_count

    assert r.meta["n_modes"] == choose_mode_count(rows)
