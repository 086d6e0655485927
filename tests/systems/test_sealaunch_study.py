"""The seed-002 response-surface study file on a coarse subset (CI): the same study file with
3 x 4 levels instead of 66 x 36, through the studies module (local pool), surfaces fitted and
the committed full-study results (if present) consistent with the file."""
import json
from pathlib import Path

import numpy as np
import pytest

from flexland.study import build_spec, run_study
from flexland.study.design import grid

REPO = Path(__file__).resolve().parents[2]
STUDY = REPO / "cases" / "studies" / "sealaunch_friction_surface.toml"
RESULTS = REPO / "cases" / "studies" / "results" / "sealaunch_friction_surface"


@pytest.fixture(scope="module")
def coarse(tmp_path_factory):
    import dataclasses

    spec = build_spec(study=str(STUDY))
    keys = spec.design.keys
    sub = grid({keys[0]: np.array([0.05, 0.35, 0.70]), keys[1]: np.array([0.05, 0.15, 0.25, 0.40])})
    spec = dataclasses.replace(spec, design=sub)
    out = tmp_path_factory.mktemp("sealaunch_study")
    return spec, run_study(spec, out, workers=2, progress=False), out


def test_full_design_is_the_papers_grid():
    spec = build_spec(study=str(STUDY))
    v = spec.design.values
    assert spec.design.n_samples == 2376 == 66 * 36
    assert v[:, 0].min() == pytest.approx(0.05) and v[:, 0].max() == pytest.approx(0.70)
    assert v[:, 1].min() == pytest.approx(0.05) and v[:, 1].max() == pytest.approx(0.40)
    assert np.allclose(np.diff(np.unique(np.round(v[:, 0], 6))), 0.01)
    assert spec.fixed["pad.static_excess"] == 0.02 == spec.fixed["adapters.static_excess"]


def test_coarse_subset_runs_and_fits(coarse):
    spec, out, out_dir = coarse
    assert out.n_ok == 12 and out.n_failed == 0
    drift = np.array([r["metrics"]["roll_drift_deg_s"] for r in out.records.values()])
    roll = np.array([r["metrics"]["residual_roll_deg"] for r in out.records.values()])
    assert np.all(np.isfinite(drift)) and np.all(drift > 0)
    assert np.all(roll > 0)
    fits = json.loads((out_dir / "surfaces.json").read_text())
    assert {f["response"] for f in fits} == {"residual_roll_deg", "roll_drift_deg_s"}
    for f in fits:
        assert "error" not in f and 0.5 < f["r2"] <= 1.0
    header = (out_dir / "summary.csv").read_text().splitlines()[0].split(",")
    assert "roll_drift_deg_s" in header and "pad.dynamic_coefficient" in header


def test_committed_full_study_matches_its_file():
    if not (RESULTS / "study.json").exists():
        pytest.skip("full study not committed")
    spec = build_spec(study=str(STUDY))
    doc = json.loads((RESULTS / "study.json").read_text())
    assert doc["fingerprint"] == spec.fingerprint()
    rows = (RESULTS / "summary.csv").read_text().splitlines()
    assert len(rows) == 1 + 2376
    assert sum(",ok," in r for r in rows) >= 2376 - 5


def test_dask_executor_gives_the_local_pool_figures(coarse, tmp_path):
    import dataclasses

    distributed = pytest.importorskip("distributed")
    from flexland.study.executors import DaskExecutor

    spec, out, _ = coarse
    two = dataclasses.replace(spec, design=dataclasses.replace(
        spec.design, values=spec.design.values[[0, 11]]), surfaces=())
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        res = run_study(two, tmp_path, executor=DaskExecutor(client=client), progress=False,
                        report=False)
    assert res.n_ok == 2
    for i, j in ((0, 0), (1, 11)):
        assert res.records[i]["metrics"]["roll_drift_deg_s"] == out.records[j]["metrics"]["roll_drift_deg_s"]
