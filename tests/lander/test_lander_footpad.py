"""Footpad models (issue 14 item 1): the meshed CB/FFRF pad, its static stiffness against the
full FE model, the pad channels of a meshed-pad lander run, and one-line errors for bad pad
keys. A coarse copy of the pad part (40 mm mesh, ~2.5k nodes) keeps the reduction at a few
seconds; the full-resolution figures are in cases/studies/results/rlv_footpad/."""
from __future__ import annotations

import numpy as np
import pytest

from flexland.case import load_case
from flexland.cli import main as cli
from flexland.errors import UserInputError

FAST = ["leg.reduction_modes=8", "leg.n_modes=8"]


@pytest.fixture(scope="module")
def coarse_pad(repo, tmp_path_factory):
    text = (repo / "fem_meshes" / "rlv_footpad.toml").read_text()
    coarse = text.replace("mesh_size_m = 0.02", "mesh_size_m = 0.04")
    assert coarse != text
    path = tmp_path_factory.mktemp("pad") / "rlv_footpad.toml"
    path.write_text(coarse)
    return path


@pytest.fixture(scope="module")
def pad_body(coarse_pad):
    from flexland.fem.footpad import build_footpad_body, load_footpad

    return load_footpad(coarse_pad), build_footpad_body(load_footpad(coarse_pad), 4)


def test_pad_mass_is_the_meshed_volume(pad_body):
    pad, body = pad_body
    assert body.mass_kg == pytest.approx(pad.mass_kg, rel=5e-3)  # disc + frustum, 12.2 kg
    assert [i.name for i in body.interfaces] == ["joint", "sole"]
    assert body.mode_basis.shape[1] == 6 + 4  # patch static modes + fixed-interface modes


def test_cb_static_stiffness_matches_the_full_fe_model(study):
    """flexland.fem.footpad via the study's pad.json: CB static modes vs the full FE model with
    the same rigid patch (solved on the full mesh) and under a uniform patch traction."""
    import json

    pad = json.loads((study[1] / "pad.json").read_text())
    cb, rbe2, traction = (pad[k] for k in ("stiffness_cb", "stiffness_full_rbe2", "stiffness_full_traction"))
    for key in ("normal_n_m", "tangential_n_m"):
        assert cb[key] == pytest.approx(rbe2[key], rel=1e-6)
        assert traction[key] < cb[key]  # a rigid patch can only stiffen
    # the rigid (RBE2) patch costs ~10 % of the normal and ~1 % of the tangential stiffness
    assert traction["normal_n_m"] == pytest.approx(cb["normal_n_m"], rel=0.15)
    assert traction["tangential_n_m"] == pytest.approx(cb["tangential_n_m"], rel=0.03)
    # a solid boss is far stiffer along the axis than in shear/bending
    assert 5.0 < cb["normal_n_m"] / cb["tangential_n_m"] < 20.0


def test_cb_frequencies_match_the_full_fe_model(study):
    import json

    pad = json.loads((study[1] / "pad.json").read_text())
    cb, full = np.array(pad["clamped_frequencies_cb_hz"]), np.array(pad["clamped_frequencies_full_rbe2_hz"])
    assert len(cb) == 4 and np.allclose(cb, full, rtol=1e-3)  # 4 fixed-interface modes: the lowest 4
    assert 300.0 < full[0] < 600.0  # sole rim flapping on the boss


@pytest.fixture(scope="module")
def study(repo, tmp_path_factory, coarse_parts, pad_body):
    """cases/studies/rlv_footpad.py --smoke --core (coarse legs and pad, 4 ms): the pad figures
    and the rigid, compliance and meshed pad runs (one meshed-pad lander run for the tests)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("rlv_footpad", repo / "cases" / "studies" / "rlv_footpad.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = tmp_path_factory.mktemp("footpad_study")
    extra = sum((["--extra", o] for o in coarse_parts + FAST), [])
    return mod, out, mod.main(["--smoke", "--core", "--out", str(out), *extra])


def test_meshed_pad_lander_writes_the_pad_channels(study):
    from flexland.fem.footpad import build_footpad_body, cb_static_stiffness, load_footpad

    _, out, doc = study
    r = doc["results"]["meshed pad (CB/FFRF)"]
    for i in (1, 2, 3, 4):
        dn, dt = r[f"pad_normal_deflection_{i}"], r[f"pad_tangential_deflection_{i}"]
        assert np.all(np.isfinite(dn)) and np.all(np.isfinite(dt))
        assert 1e-7 < dn.max() < 1e-4  # ~ 10 um: the pad compresses under ~1e5 N
    # quasi-static check after the touchdown spike: ground force ~ normal pad stiffness x deflection
    k_n = cb_static_stiffness(build_footpad_body(load_footpad(out / "rlv_footpad.toml"), 4))["normal_n_m"]
    late = r.time_s > 0.002
    ratio = np.median(k_n * r["pad_normal_deflection_1"][late] / r["ground_force_1"][late])
    assert 0.6 < ratio < 1.4
    assert r.meta["part_masses_kg"]["footpad"] == pytest.approx(12.18, rel=0.01)
    assert np.max(np.abs(r["energy_error"])) / (0.5 * 5200 * 4.0) < 0.02
    assert "pad_normal_deflection_1" not in doc["results"]["rigid pad"].channels


def test_footpad_study_smoke(study):
    import json

    mod, out, doc = study
    assert list(doc["runs"]) == list(mod.CORE)
    pad = json.loads((out / "pad.json").read_text())
    assert pad["stiffness_cb"]["normal_n_m"] == pytest.approx(pad["stiffness_full_rbe2"]["normal_n_m"], rel=1e-6)
    assert doc["overrides"]["compliance (CB stiffness, sole under the patch)"][1] == "footpad.sole_mass_kg=1.05935"
    assert "## Reading (computed)" in (out / "footpad.md").read_text()


@pytest.mark.parametrize("overrides, fragment", [
    (["footpad.model=soft"], "key 'footpad.model' = 'soft': expected one of"),
    (["footpad.model=meshed", "footpad.part="], "key 'footpad.part' is empty"),
    (["footpad.model=compliance"], "key 'footpad.tangential_stiffness_n_m' = 0.0: expected > 0"),
    (["footpad.model=compliance", "footpad.tangential_stiffness_n_m=1e8", "footpad.sole_mass_kg=20"],
     "key 'footpad.sole_mass_kg' = 20.0: expected < leg.footpad_mass_kg"),
    (["footpad.model=compliance", "footpad.tangential_stiffness_n_m=1e8",
      "leg.pad_tangential_stiffness_n_m=1e8"], "key 'leg.pad_tangential_stiffness_n_m' = 100000000.0: expected 0"),
    (["footpad.normal_stiffness_n_m=-1"], "key 'footpad.normal_stiffness_n_m' = -1.0: expected >= 0"),
])
def test_bad_pad_keys_give_one_line_errors(repo, overrides, fragment):
    with pytest.raises(UserInputError) as err:
        load_case(repo / "cases" / "rlv_all_legs.toml", overrides)
    assert fragment in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("sets, fragment", [
    (["footpad.model=meshed", "footpad.part=../fem_meshes/rlv_footpad.toml"],
     "key 'footpad.model' = 'meshed': expected --model flexible"),
    (["footpad.model=meshed", "footpad.part=../fem_meshes/no_pad.toml"], "key 'footpad.part' = "),
    (["footpad.model=meshed", "footpad.part=../fem_meshes/rlv_main_strut.toml"],
     "key 'shape' = 'tube': expected 'footpad'"),
])
def test_bad_pad_parts_exit_2_with_one_line(repo, tmp_path, capsys, sets, fragment):
    args = ["run", str(repo / "cases" / "rlv_all_legs.toml"), "--set", "simulation.end_time_s=0.001"]
    for s in sets:
        args += ["--set", s]
    model = [] if "expected --model" in fragment else ["--model", "flexible"]
    rc = cli(args + model + ["--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1
    assert fragment in err


def test_bad_pad_part_dimensions_are_named(tmp_path, repo):
    from flexland.fem.footpad import load_footpad

    text = (repo / "fem_meshes" / "rlv_footpad.toml").read_text()
    path = tmp_path / "pad.toml"
    path.write_text(text.replace("hub_radius_m = 0.05", "hub_radius_m = 0.2"))
    with pytest.raises(UserInputError, match="key 'hub_radius_m' = 0.2: expected hub_radius_m <= web_radius_m"):
        load_footpad(path)
    path.write_text(text.replace("patch_radius_m = 0.10", "patch_radiuss_m = 0.10"))
    with pytest.raises(UserInputError, match="unknown key 'patch_radiuss_m'"):
        load_footpad(path)


def test_compliance_pad_deflects_by_its_springs(repo):
    """footpad.model = 'compliance' (rigid legs): the sole plate's normal spring carries the
    ground force (k_n d_n ~ N once the touchdown transient has passed), its tangential
    spring carries the friction force (k_t d_t ~ mu N)."""
    from flexland.analysis.runs import simulate

    k_n, k_t = 1e9, 2e8
    case = load_case(repo / "cases" / "rlv_all_legs.toml", [
        "simulation.end_time_s=0.02", "footpad.model=compliance", f"footpad.normal_stiffness_n_m={k_n}",
        f"footpad.tangential_stiffness_n_m={k_t}", "footpad.normal_damping_n_s_m=6e4",
        "footpad.tangential_damping_n_s_m=3e4", "footpad.sole_mass_kg=1"])
    r = simulate(case)
    late = r.time_s > 0.01
    n = r["ground_force_1"][late]
    assert np.median(k_n * r["pad_normal_deflection_1"][late] / n) == pytest.approx(1.0, abs=0.05)
    # and the tangential spring carries the friction force (sole plate of 1 kg: no inertia to speak of)
    tangential = k_t * r["pad_tangential_deflection_1"][late] / r["friction_force_1"][late]
    assert np.median(tangential) == pytest.approx(1.0, abs=0.1)
    err = np.max(np.abs(r["energy_error"])) / (0.5 * 5200 * 4.0)
    assert err < 0.01

