"""The CLI: outputs of `run`, one-line errors with exit codes, no partial results."""
import json
import subprocess
import sys

import numpy as np


def flexland(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "flexland.cli", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300)


def test_run_writes_result_summary_figure(tmp_path, repo):
    out = tmp_path / "o"
    r = flexland("run", str(repo / "cases/drop_rig.toml"), "--out", str(out))
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert 2.9 < summary["metrics"]["peak_accel_g"] < 3.3
    assert summary["peaks"]["stroke"]["unit"] == "m"
    assert summary["energy"]["relative_error"] < 5e-3
    header = (out / "result.csv").read_text().splitlines()[0].split(",")
    assert header[:5] == ["time", "accel", "strut_force", "stroke", "stroke_rate"]
    data = np.loadtxt(out / "result.csv", delimiter=",", skiprows=1)
    assert np.all(np.diff(data[:, 0]) > 0)
    assert (out / "channels.png").stat().st_size > 10_000


def test_bad_inputs_one_line_nonzero_no_output(tmp_path, repo):
    case = str(repo / "cases/drop_rig.toml")
    for args, fragment in [
        (["--set", "carriage.mass_kg=-5"], "carriage.mass_kg"),
        (["--set", "buffer.orifice_area_compresion_m2=1e-4"], "did you mean"),
        (["--set", "nonsense"], "expected dotted.key=value"),
        (["--model", "floppy"], "expected one of rigid, flexible"),
    ]:
        out = tmp_path / "bad"
        r = flexland("run", case, *args, "--out", str(out))
        assert r.returncode == 2, (args, r.stderr)
        lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and fragment in lines[0] and "Traceback" not in r.stderr
        assert not (out / "result.csv").exists()
    r = flexland("run", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and "file not found" in r.stderr


def test_diverging_run_exit_code_and_message(tmp_path, repo):
    out = tmp_path / "div"
    r = flexland("run", str(repo / "cases/drop_rig.toml"), "--set", "ground.stiffness_n_m_r=1e18",
                 "--out", str(out))
    assert r.returncode == 3
    assert "diverged" in r.stderr and "t = " in r.stderr and "Traceback" not in r.stderr
    assert not (out / "result.csv").exists()


def test_compare_writes_contract(tmp_path, repo):
    """`flexland compare`: comparison.json per DESIGN.md, report and figure, both models run."""
    out = tmp_path / "cmp"
    part = repo / "tests/data/short_strut.toml"
    r = flexland("compare", str(repo / "cases/drop_rig.toml"), "--set",
                 f'structure.part="{part}"', "--set", "structure.n_modes=4", "--set",
                 "simulation.end_time_s=0.1", "--out", str(out))
    assert r.returncode == 0, r.stderr[-2000:]
    doc = json.loads((out / "comparison.json").read_text())
    assert doc["case"] == "drop_rig" and doc["reference"] is None
    for model in ("rigid", "flexible"):
        m = doc["models"][model]
        assert {"peak_accel_g", "peak_strut_force_n", "max_stroke_m"} <= set(m)
        # physics: both models absorb the same drop, so peaks agree to within tens of percent
        assert 2.5 < m["peak_accel_g"] < 6.0
    rigid, flex = doc["models"]["rigid"], doc["models"]["flexible"]
    assert abs(flex["max_stroke_m"] / rigid["max_stroke_m"] - 1) < 0.05
    text = (out / "report.md").read_text()
    assert "| Peak vertical acceleration [g] |" in text and "Verdict" in text
    assert (out / "comparison.png").stat().st_size > 20_000
