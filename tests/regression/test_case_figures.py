"""Every case in cases/ reproduces its stored headline figures (tests/regression/case_figures)."""
from __future__ import annotations

import json

import pytest

from tests.regression.case_figures import EXPECTED, case_files, compare, compute

CASES = case_files()


def test_every_case_has_stored_figures():
    missing = [p.name for p in CASES if not (EXPECTED / f"{p.stem}.json").is_file()]
    assert not missing, f"run python -m tests.regression.case_figures --update {' '.join(missing)}"


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_case_reproduces_its_stored_figures(path):
    stored = json.loads((EXPECTED / f"{path.stem}.json").read_text())
    fresh = compute(path)
    assert [r["model"] for r in fresh["runs"]] == [r["model"] for r in stored["runs"]]
    problems = compare(stored, fresh)
    assert not problems, "\n".join(problems)


def test_compare_flags_a_moved_figure():
    stored = {"case": "x.toml",
              "runs": [{"model": "rigid", "rel_tolerance": 1e-6, "figures": {"peak_accel_g": 3.0}}]}
    same = {"case": "x.toml", "runs": [{"model": "rigid", "figures": {"peak_accel_g": 3.0 * (1 + 1e-8)}}]}
    moved = {"case": "x.toml", "runs": [{"model": "rigid", "figures": {"peak_accel_g": 3.0001}}]}
    assert compare(stored, same) == [] and len(compare(stored, moved)) == 1


def test_sampled_instants_of_flexible_runs_may_move_one_sample_only():
    """Rise times and peak instants are read off the output samples: a flexible run (not
    bit-reproducible) may move them by one sample, not two; rigid runs get no slack."""
    fig = {"peak_accel_g_rise_time_s": 9.125e-4, "peak_accel_g": 3.0}
    stored = {"case": "x.toml", "runs": [{"model": "flexible", "rel_tolerance": 2e-3, "figures": fig}]}

    def fresh(dt_samples, model="flexible"):
        return {"case": "x.toml", "runs": [{"model": model, "sample_step_s": 2.5e-5, "figures": {
            "peak_accel_g_rise_time_s": 9.125e-4 + dt_samples * 2.5e-5, "peak_accel_g": 3.0}}]}

    assert compare(stored, fresh(1)) == [] and compare(stored, fresh(-1)) == []
    assert len(compare(stored, fresh(2))) == 1
    rigid = {"case": "x.toml", "runs": [{"model": "rigid", "rel_tolerance": 1e-9, "figures": fig}]}
    assert len(compare(rigid, fresh(1, "rigid"))) == 1
