"""Every case in cases/ loads and runs (short smoke run); every case script runs in smoke mode."""
import json
import subprocess
import sys

import numpy as np
import pytest

from flexland.api import impact_energy_j, load_case, simulate, system_of
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

TOML_CASES = sorted(p.name for p in (REPO / "cases").glob("*.toml"))


@pytest.mark.parametrize("name", TOML_CASES)
def test_case_smoke_runs(name):
    case = load_case(REPO / "cases" / name, {"simulation.end_time_s": 0.02})
    spec = system_of(case)
    res = simulate(case, model="rigid")
    assert res.time_s[-1] == pytest.approx(0.02, abs=2e-4)
    for ch in spec.expected_channels("rigid", case):
        assert np.all(np.isfinite(res[ch])), ch
    # the system's touchdown channels rise right after touchdown (buffer stroke, contact force)
    for ch in spec.onset_channels:
        assert res[ch].max() > 0, ch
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
