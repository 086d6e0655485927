"""Smoke run of the flexible sea Monte Carlo script (cases/studies/rlv_sea_mc_flexible.py):
2 samples of the flexible study, 0.01 s windows, coarse leg meshes with 2 modes, in-process."""
from __future__ import annotations

import csv
import importlib.util

import numpy as np

from flexland.case import load_case
from flexland.systems.registry import system_of


def _script(repo):
    spec = importlib.util.spec_from_file_location("rlv_sea_mc_flexible",
                                                  repo / "cases" / "studies" / "rlv_sea_mc_flexible.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_window_rule_and_smoke_run(repo, tmp_path):
    from tests.conftest import coarse_part_overrides

    mod = _script(repo)
    # window rule: latest rigid peak time + max(0.1 s, 10 %), capped at the 2.0 s rigid runs;
    # a sample whose 2.0 s rigid peaks differ from its full-run peaks is flagged
    win_rows = {0: {"status": "ok", "tmax_accel": "0.14", "tmax_strut_force": "0.01",
                    "tmax_stroke": "0.30", "peak_accel_g": "1.8", "peak_strut_force_n": "1e5",
                    "max_stroke_m": "0.15"},
                1: {"status": "ok", "tmax_accel": "0.14", "tmax_strut_force": "0.01",
                    "tmax_stroke": "1.95", "peak_accel_g": "1.8", "peak_strut_force_n": "1e5",
                    "max_stroke_m": "0.15"}}
    full = {0: dict(win_rows[0]), 1: {**win_rows[1], "max_stroke_m": "0.16"}}
    w, inside = mod.windows_from_rigid(win_rows, full, 2)
    assert np.allclose(w, [0.40, 2.0]) and inside == [True, False]

    case = load_case(repo / "cases" / "rlv_sea_1_2_1.toml")
    parts = coarse_part_overrides(system_of(case), case, tmp_path, factor=3.0)
    parts.update({"leg.n_modes": 2, "leg.reduction_modes": 4})
    out = tmp_path / "mc"
    assert mod.main(["--smoke", "--workers", "0", "--out", str(out)]
                    + [a for k, v in parts.items() for a in ("--set", f"{k}={v}")]) == 0
    rows = list(csv.DictReader((out / "flexible" / "summary.csv").open()))
    assert [r["status"] for r in rows] == ["ok", "ok"], [r["reason"] for r in rows]
    for r in rows:
        assert float(r["simulation.end_time_s"]) == 0.01
        assert 0.0 <= float(r["tmax_strut_force"]) <= 0.01
        assert float(r["peak_strut_force_n"]) > 1e3       # leg 1 is loaded within 10 ms
    assert "flexible" in (out / "flexible_tables.md").read_text()
