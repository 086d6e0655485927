"""The sweep command end to end: files, study files, failed samples, bad input."""
import json
import subprocess
import sys

import numpy as np
import pytest

from flexland.cli import main as cli
from flexland.study import build_spec, read_results, run_study

from study_helpers import CASE, FLEXLAND, REPO, STUDIES, read_rows


def test_weight_velocity_study_file_outputs_and_surfaces(tmp_path):
    spec = build_spec(study=str(STUDIES / "drop_rig_weight_velocity.toml"))
    assert spec.design.n_samples == 30 and spec.fixed == {"simulation.end_time_s": 0.3}
    out = run_study(spec, tmp_path, workers=2, progress=False)
    assert out.n_ok == 30 and out.n_run == 30
    rows = read_rows(tmp_path / "summary.csv", drop=())
    assert len(rows) == 30
    assert list(rows[0])[:4] == ["sample", "status", "carriage.mass_kg",
                                 "drop.touchdown_velocity_m_s"]
    for col in ("peak_accel_g", "peak_strut_force_n", "max_stroke_m", "peak_ground_force_n",
                "energy_error", "wall_time_s", "reason"):
        assert col in rows[0]
    nominal = next(r for r in rows if float(r["carriage.mass_kg"]) == 1300.0
                   and float(r["drop.touchdown_velocity_m_s"]) == 2.0)
    assert float(nominal["peak_accel_g"]) == pytest.approx(3.1, abs=0.1)      # DESIGN.md
    ds = read_results(tmp_path)
    assert ds.sizes["sample"] == 30 and list(ds["key"].values) == list(spec.design.keys)
    assert np.allclose(ds["inputs"].values, spec.design.values)
    assert ds["peak_ground_force_n"].attrs["units"] == "N"
    assert set(ds["status"].values) == {"ok"}
    # heavier and faster -> larger peak ground force (seed 004's trend)
    f = ds["peak_ground_force_n"].values.reshape(6, 5)
    assert np.all(np.diff(f, axis=1) > 0)
    fits = json.loads((tmp_path / "surfaces.json").read_text())
    nsf = next(x for x in fits if x["form"] == "nsf")
    assert nsf["r2"] > 0.999 and np.isfinite(nsf["cv_rmse"])
    assert nsf["cv_rmse"] < 0.01 * float(ds["peak_ground_force_n"].mean())
    quad = next(x for x in fits if x["form"] == "quadratic")
    assert quad["r2"] > 0.98
    report = (tmp_path / "report.md").read_text()
    assert "R² = " in report and f"]({nsf['figure']})" in report
    assert (tmp_path / nsf["figure"]).stat().st_size > 10_000


def test_failing_sample_is_recorded_not_fatal(tmp_path, capsys):
    rc = cli(["sweep", str(CASE), "--vary", "ground.stiffness_n_m_r=1e9,1e18", "--set",
              "simulation.end_time_s=0.2", "--workers", "2", "--no-progress",
              "--out", str(tmp_path)])
    assert rc == 0
    rows = read_rows(tmp_path / "summary.csv")
    assert [r["status"] for r in rows] == ["ok", "failed"]
    assert rows[0]["reason"] == "" and float(rows[0]["peak_accel_g"]) > 1
    assert rows[1]["reason"].startswith("SimulationDiverged: stopped at t")
    assert "\n" not in rows[1]["reason"] and rows[1]["peak_accel_g"] == ""
    ds = read_results(tmp_path)
    assert list(ds["status"].values) == ["ok", "failed"] and np.isnan(ds["peak_accel_g"][1])
    assert "Failed samples (1)" in (tmp_path / "report.md").read_text()
    assert "1 failed" in capsys.readouterr().out
    again = ["sweep", str(CASE), "--vary", "ground.stiffness_n_m_r=1e9,1e18", "--set",
             "simulation.end_time_s=0.2", "--workers", "0", "--no-progress", "--out", str(tmp_path)]
    assert cli(again) == 0                          # failed samples count as finished
    assert "0 computed, 2 resumed" in capsys.readouterr().out
    assert cli(again + ["--retry-failed"]) == 0     # ... unless asked to retry them
    assert "1 computed, 1 resumed" in capsys.readouterr().out
    assert [r["status"] for r in read_rows(tmp_path / "summary.csv")] == ["ok", "failed"]


@pytest.mark.parametrize("argv, needle", [
    (["--vary", "drop.touchdown_velocty_m_s=1:2:3"], "did you mean 'drop.touchdown_velocity_m_s'"),
    (["--vary", "drop.touchdown_velocity_m_s=1:x:3"], "STOP 'x'"),
    (["--vary", "drop.touchdown_velocity_m_s=3:1:3"], "STOP 1 must be greater"),
    (["--vary", "drop.touchdown_velocity_m_s=1:2"], "a grid needs NUM"),
    (["--vary", "carriage.mass_kg=-10:100:3"], "carriage.mass_kg = -10 is out of range"),
    (["--vary", "drop=1:2:3"], "'drop' is a table"),
    (["--vary", "v=1:2:3", "--vary", "v=1:2:3"], "unknown case key 'v'"),
    (["--mc", "4", "--dist", "buffer.seal_friction_n=normal:300"], "expected 2 numbers"),
    (["--dist", "buffer.seal_friction_n=normal:300:30"], "need --lhs N or --mc N"),
    (["--lhs", "0", "--vary", "carriage.mass_kg=1000:1500"], "--lhs 0"),
    (["--vary", "carriage.mass_kg=1000:1500:2", "--set", "carriage.mas_kg=1"], "carriage.mas_kg"),
    (["--vary", "carriage.mass_kg=1000:1500:8", "--surface", "peak_acel_g"],
     "did you mean 'peak_accel_g'"),
    (["--vary", "carriage.mass_kg=1000:1500:8", "--surface", "peak_accel_g:quartic"],
     "form 'quartic'"),
    (["--vary", "carriage.mass_kg=1000:1500:8", "--limit", "peak_accel_g=4"], "--limit"),
    (["--vary", "carriage.mass_kg=1000:1500:8", "--metric", "mean:accel"], "MODE:CHANNEL"),
    (["--vary", "carriage.mass_kg=1000:1500:8", "--workers", "-1"], "--workers -1"),
])
def test_bad_arguments_one_line_exit_2_nothing_written(tmp_path, capsys, argv, needle):
    out = tmp_path / "out"
    assert cli(["sweep", str(CASE), *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err, err
    assert not out.exists()


def test_bad_vary_subprocess_exit_code(tmp_path):
    out = tmp_path / "o"
    r = subprocess.run([*FLEXLAND, "sweep", str(CASE), "--vary", "carriage.mass=1:2:3",
                        "--out", str(out)], cwd=REPO, capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().count("\n") == 0 and "carriage.mass" in r.stderr
    assert "did you mean 'carriage.mass_kg'" in r.stderr and not out.exists()


def test_different_design_in_same_dir_is_an_error(tmp_path, capsys):
    base = ["sweep", str(CASE), "--set", "simulation.end_time_s=0.05", "--workers", "0",
            "--no-progress", "--out", str(tmp_path)]
    assert cli(base + ["--vary", "carriage.mass_kg=1200:1400:2"]) == 0
    before = (tmp_path / "summary.csv").read_text()
    capsys.readouterr()
    assert cli(base + ["--vary", "carriage.mass_kg=1200:1400:3"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "holds a different study (it has 2 samples, this study 3)" in err, err
    assert (tmp_path / "summary.csv").read_text() == before
    # the same command again resumes: nothing recomputed
    assert cli(base + ["--vary", "carriage.mass_kg=1200:1400:2"]) == 0
    assert "0 computed, 2 resumed" in capsys.readouterr().out


def test_integer_key_and_per_sample_seed_key(tmp_path):
    spec = build_spec(str(CASE), vary=["structure.n_modes=4:8:3"],
                      sets=["simulation.end_time_s=0.05"])
    assert spec.int_keys == {"structure.n_modes"}
    assert [spec.sample_overrides(i)["structure.n_modes"] for i in range(3)] == [4, 6, 8]
    assert all(isinstance(spec.sample_overrides(i)["structure.n_modes"], int) for i in range(3))
    s2 = build_spec(str(CASE), vary=["carriage.mass_kg=1200:1400"], mc=3, seed=4,
                    sample_seed_key="structure.n_modes")
    seeds = [s2.sample_overrides(i)["structure.n_modes"] for i in range(3)]
    assert len(set(seeds)) == 3 and s2.design.keys[-1] == "structure.n_modes"


def test_python_study_script_with_a_case_built_in_code(tmp_path):
    script = STUDIES / "drop_rig_friction_surface.py"
    r = subprocess.run([sys.executable, str(script), "--num", "4", "--workers", "2",
                        "--out", str(tmp_path)], cwd=tmp_path, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "16/16 ok" in r.stdout
    study = json.loads((tmp_path / "study.json").read_text())
    assert study["case"] == "<drop_rig_friction_surface>"
    fits = {f["form"]: f for f in json.loads((tmp_path / "surfaces.json").read_text())}
    assert fits["cubic"]["n_terms"] == 10 and fits["nsf"]["n_terms"] == 7
    assert fits["cubic"]["r2"] > 0.99 and fits["cubic"]["r2"] >= fits["nsf"]["r2"] - 1e-12
    ds = read_results(tmp_path)
    assert list(ds["key"].values) == ["buffer.seal_friction_n", "buffer.polytropic_exponent"]
    # more seal friction and a stiffer gas column both raise the peak acceleration
    a = ds["peak_accel_g"].values.reshape(4, 4)
    assert np.all(np.diff(a, axis=0) > 0) and np.all(np.diff(a, axis=1) > 0)
    # examples as regression tests: the script's figures equal the stored ones
    from tests.regression.case_figures import EXPECTED, compare, script_figures

    stored = json.loads((EXPECTED / "drop_rig_friction_surface.json").read_text())
    assert compare(stored, script_figures("studies/drop_rig_friction_surface.py", tmp_path)) == []


def test_optional_integer_field_is_typed_from_its_declaration():
    import dataclasses
    from typing import Optional

    from flexland.study.spec import field_type

    @dataclasses.dataclass
    class Deck:
        seed: Optional[int] = None
        phase_s: float | None = None

    @dataclasses.dataclass
    class Case:
        deck: Deck = dataclasses.field(default_factory=Deck)

    assert field_type(Case(), "deck.seed", "--vary") is int
    assert field_type(Case(), "deck.phase_s", "--vary") is float


def test_dry_run_prints_the_design_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "o"
    assert cli(["sweep", str(CASE), "--lhs", "12", "--seed", "3", "--vary",
                "carriage.mass_kg=1000:1500", "--dry-run", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "lhs, 12 samples over carriage.mass_kg" in text and "... 2 more" in text
    assert not out.exists()
