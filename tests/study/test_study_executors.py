"""Same seeds -> identical results on the local pool, in-process and on Dask distributed."""
import json
import os
import sys

import pytest

from flexland.cli import main as cli
from flexland.study import build_spec, run_study
from flexland.study.executors import DaskExecutor, LocalExecutor

from study_helpers import CASE, STUDIES, read_rows

MC = str(STUDIES / "drop_rig_mc.toml")


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as c:
        yield c


def test_local_pool_and_dask_give_identical_results(tmp_path, cluster, capsys):
    common = ["sweep", "--study", MC, "--no-progress"]
    assert cli(common + ["--workers", "2", "--out", str(tmp_path / "local")]) == 0
    assert cli(common + ["--scheduler", cluster.scheduler_address,
                         "--out", str(tmp_path / "dask")]) == 0
    out = capsys.readouterr().out
    assert "on local" in out and "on dask" in out
    a, b = read_rows(tmp_path / "local" / "summary.csv"), read_rows(tmp_path / "dask" / "summary.csv")
    assert len(a) == 24 and a == b            # every digit of inputs and metrics
    assert all(r["status"] == "ok" for r in a)
    seen = (tmp_path / "dask" / "journal.jsonl").read_text()
    assert seen.count("\n") == 24
    st = json.loads((tmp_path / "local" / "statistics.json").read_text())
    assert [x["limit"] for x in st["limits"]] == ["peak_accel_g < 4", "peak_strut_force_n < 180000",
                                                 "max_stroke_m <= 0.185"]
    n_high = sum(float(r["peak_accel_g"]) >= 4 for r in a)
    assert st["limits"][0]["n_exceed"] == n_high and st["limits"][0]["n_ok"] == 24
    assert (tmp_path / "local" / "distributions.png").stat().st_size > 10_000


def test_in_process_equals_pool_and_dask_executor_object(tmp_path, cluster):
    spec = build_spec(study=MC, lhs=6, seed=11)
    assert spec.design.method == "lhs"
    serial = run_study(spec, tmp_path / "s", workers=0, progress=False, report=False)
    pool = run_study(spec, tmp_path / "p", executor=LocalExecutor(2), progress=False,
                     report=False)
    from distributed import Client

    with Client(cluster) as client:
        dask = run_study(spec, tmp_path / "d", executor=DaskExecutor(client=client),
                         progress=False, report=False)
    for other in (pool, dask):
        for i in range(6):
            assert serial.records[i]["metrics"] == other.records[i]["metrics"]
    assert read_rows(tmp_path / "s" / "summary.csv") == read_rows(tmp_path / "d" / "summary.csv")
    pids = {r["worker_pid"] for r in pool.records.values()}
    assert len(pids) >= 1 and serial.records[0]["worker_pid"] not in pids


def test_scheduler_without_dask_is_one_clear_line(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)    # import fails as if not installed
    rc = cli(["sweep", "--study", MC, "--scheduler", "tcp://127.0.0.1:8786",
              "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "pip install 'dask[distributed]" in err
    assert not (tmp_path / "o").exists()


def crash_on_sample_3(task):
    """A sample that kills its worker process (as a segfault in a simulator would)."""
    if task.sample == 3:
        os._exit(11)
    from flexland.study.executors import run_sample

    return run_sample(task)


def test_a_sample_that_kills_its_worker_is_recorded_and_the_rest_run(tmp_path):
    spec = build_spec(str(CASE), vary=["carriage.mass_kg=1100:1500:8"],
                      sets=["simulation.end_time_s=0.05"])
    out = run_study(spec, tmp_path, executor=LocalExecutor(2), progress=False, report=False,
                    fn=crash_on_sample_3)
    assert sorted(out.records) == list(range(8))
    assert [i for i, r in out.records.items() if r["status"] == "failed"] == [3]
    assert out.records[3]["reason"].startswith("WorkerDied")
    rows = read_rows(tmp_path / "summary.csv")
    assert [r["status"] for r in rows] == ["ok"] * 3 + ["failed"] + ["ok"] * 4
