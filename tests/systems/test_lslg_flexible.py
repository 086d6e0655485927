"""Seed 004 flexible lever leg: the gmsh/Craig-Bampton tube as an FFRF body hinged to the
airframe. Root (platen-edge) bending stress from the modal coordinates verified against a
static full-FE solve of the same tube; quasi-rigid limit; flexible vs rigid physics."""
import dataclasses

import numpy as np
import pytest

pytest.importorskip("exudyn")

from flexland.api import load_case, simulate  # noqa: E402
from flexland.engine.exudyn import lslg_flexible, lslg_tube  # noqa: E402
from flexland.fem.cache import build_reduced_body  # noqa: E402
from flexland.systems import lslg_gear as lg  # noqa: E402

CASE = "cases/lslg_multibody.toml"
END = {"simulation.end_time_s": 0.25}


@pytest.fixture(scope="module")
def case(repo):
    return load_case(repo / CASE, END)


@pytest.fixture(scope="module")
def body(case):
    return build_reduced_body(lg.part_path(case), n_modes=case.leg.n_modes)


@pytest.fixture(scope="module")
def runs(case, body):
    return {"rigid": simulate(case, model="rigid"),
            "flexible": simulate(case, model="flexible", options={"body": body})}


def test_modal_root_stress_matches_static_fe_solve(case, body):
    """Static FE solve of the tube (hinge end clamped as the floating frame, tyre load at the
    axle, ESA reaction on the platen) vs the stress recovered from the CB modal coordinates
    of the same loads: the recovery is the flexible model's stress channel."""
    gm = lg.gear_model(case)
    ring = lslg_tube.ring_nodes(body.nodes_m, gm.Y1, 0.5 * gm.platen_length_m)
    aug = lslg_tube.with_residual_vectors(body, ring)
    z_cut = gm.stress_section_m()
    f = 1.0e5
    chk = lslg_tube.static_root_check(aug, ring, gm.Y1, z_cut, f, 2.05e11)
    beam = f * (gm.Y1 + gm.Y2 - z_cut)
    assert chk["full_moment_nm"] == pytest.approx(beam, rel=1e-6)  # FE internal moment = statics
    assert chk["cb_moment_nm"] == pytest.approx(chk["full_moment_nm"], rel=1e-6)  # modal recovery exact
    # without the platen residual vectors the truncated normal modes miss several percent
    plain = lslg_tube.static_root_check(body, ring, gm.Y1, z_cut, f, 2.05e11)
    assert abs(plain["cb_moment_nm"] / beam - 1) > 0.01
    # M R / I against the FE fibre stress of the full solution at that section
    sigma_beam = lg.leg_stress_pa(gm, chk["cb_moment_nm"])
    assert abs(chk["fibre_stress_pa"]) == pytest.approx(sigma_beam, rel=0.05)
    assert chk["cb_tip_m"] == pytest.approx(chk["displacement_tip_m"], rel=0.01)


def test_flexible_energy_balance_and_physics(case, runs):
    flex, rig = runs["flexible"], runs["rigid"]
    e0 = lg.initial_energy_j(case)
    assert np.max(np.abs(flex["energy_error"])) < 1e-3 * e0
    f_f, f_r = flex["ground_force"].max(), rig["ground_force"].max()
    # the leg adds a series compliance: the flexible peak is lower, by little (leg ~ 35x stiffer)
    assert 0.97 * f_r < f_f < f_r
    assert np.all(flex["ground_force"] >= 0)
    # the modal root stress follows the quasi-static rigid-lever estimate at the peak
    s_f, s_r = np.max(np.abs(flex["leg_bending_stress"])), np.max(np.abs(rig["leg_bending_stress"]))
    assert s_f == pytest.approx(s_r, rel=0.05)
    assert flex.meta["n_modes"] == 6 + case.leg.n_modes + 2  # static + normal + platen residuals


def test_quasi_rigid_tube_reproduces_rigid_lever(case, body, runs):
    stiff = dataclasses.replace(body, stiffness_matrix=body.stiffness_matrix * 1000.0)
    quasi = simulate(case, model="flexible", options={"body": stiff})
    rig = runs["rigid"]
    for ch in ("ground_force", "stroke", "lever_rotation"):
        assert quasi[ch].max() == pytest.approx(rig[ch].max(), rel=2e-3), ch
    # and the real tube sits measurably below it
    assert runs["flexible"]["ground_force"].max() < quasi["ground_force"].max() * 0.997


def test_flexible_needs_the_tube_mass_model(repo, body):
    from flexland.errors import UserInputError

    c = load_case(repo / "cases/lslg_simulink.toml", END)
    with pytest.raises(UserInputError, match="lever.mass_model"):
        lslg_flexible.leg_body(c, lg.gear_model(c), body)
