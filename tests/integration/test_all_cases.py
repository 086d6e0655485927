"""Every case in cases/ loads and runs (short smoke run); every case script runs in smoke mode."""
import json
import subprocess
import sys

import numpy as np
import pytest

from pathlib import Path

from flexland.api import impact_energy_j, load_case, simulate, system_of
from tests.regression.case_figures import EXPECTED, compare, script_figures

REPO = Path(__file__).resolve().parents[2]

TOML_CASES = sorted(p.name for p in (REPO / "cases").glob("*.toml"))


@pytest.mark.parametrize("name", TOML_CASES)
def test_case_smoke_runs(name):
    """Every case file loads and its rigid model runs briefly: every channel the system
    declares for it is written and finite, the impact energy is positive."""
    case = load_case(REPO / "cases" / name, {"simulation.end_time_s": 0.02})
    spec = system_of(case)
    model = spec.models[0]
    res = simulate(case, model=model)
    assert res.time_s[-1] == pytest.approx(0.02, abs=2e-4)
    for ch in spec.expected_channels(model, case):
        assert np.all(np.isfinite(res[ch])), ch
    assert impact_energy_j(case) > 0


def test_table2_script_smoke(tmp_path):
    r = subprocess.run([sys.executable, str(REPO / "cases/rlv_table2.py"), "--smoke", "--out",
                        str(tmp_path)], capture_output=True, text=True, timeout=600, cwd=REPO)
    assert r.returncode == 0, r.stderr[-2000:]
    doc = json.loads((tmp_path / "calibration.json").read_text())
    cal = doc["calibration"]
    rms = lambda d: np.sqrt(np.mean(np.square(list(d.values()))))  # noqa: E731
    # a calibration never ends worse than where it started (the nominal values are a start)
    assert rms(cal["fitted_relative_error"]) <= rms(cal["nominal_relative_error"]) + 1e-9
    assert set(doc["predictions"]) == {str(REPO / "cases/rlv_1_2_1.toml"),
                                       str(REPO / "cases/rlv_2_2.toml")}
    assert "Fitted parameters" in (tmp_path / "report.md").read_text()
    # examples as regression tests: the script's figures equal the stored ones
    stored = json.loads((EXPECTED / "rlv_table2.json").read_text())
    assert compare(stored, script_figures("rlv_table2.py", tmp_path)) == []
