"""Run a study: design → tasks → executor → journal → summary.csv, results.nc, report.md.

``run_study(spec, out_dir)`` is the public entry (the ``sweep`` command is a thin wrapper).
Rerunning it on the same directory resumes: finished samples (ok or failed) come from the
journal and are not recomputed; a different study in that directory is a UserInputError.
"""
from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from tqdm import tqdm

from flexland.results import check_output_dir
from flexland.study.executors import Task, make_executor, run_sample
from flexland.study.report import write_report
from flexland.study.store import StudyStore, check_backend


@dataclass
class StudyOutcome:
    out_dir: Path
    records: dict            # sample -> record
    n_run: int               # samples computed in this call (the rest were resumed)
    wall_time_s: float
    executor: str
    files: dict = field(default_factory=dict)

    @property
    def n_ok(self) -> int:
        return sum(r["status"] == "ok" for r in self.records.values())

    @property
    def n_failed(self) -> int:
        return sum(r["status"] == "failed" for r in self.records.values())


def make_tasks(spec, samples) -> list[Task]:
    src = spec.source_dir or os.path.dirname(spec.case_path)
    return [Task(i, spec.case_raw, src, spec.model, spec.sample_overrides(i),
                 tuple(spec.channel_metrics)) for i in samples]


def run_study(spec, out_dir, executor=None, workers: int | None = None,
              scheduler: str | None = None, progress: bool = True, retry_failed: bool = False,
              report: bool = True, fn=run_sample) -> StudyOutcome:
    """Run (or resume) ``spec`` into ``out_dir``; return its records and written files.

    ``executor``: any object with ``__enter__/__exit__`` and ``map_unordered(fn, tasks)``
    (see :mod:`flexland.study.executors`); default from ``workers`` / ``scheduler``.
    """
    t0 = time.perf_counter()
    check_backend()
    check_output_dir(out_dir)  # an unusable --out fails before any sample runs
    executor = executor if executor is not None else make_executor(workers, scheduler)
    with executor:  # connects / starts first: a bad --scheduler writes nothing
        store = StudyStore(out_dir)
        try:
            done = store.open(spec)
            if retry_failed:
                done = store.forget_failed(done)
            n = spec.design.n_samples
            todo = [i for i in range(n) if i not in done]
            n_run = _run_todo(spec, executor, store, done, todo, fn, progress)
            out = StudyOutcome(Path(out_dir), done, n_run, time.perf_counter() - t0,
                               getattr(executor, "name", type(executor).__name__),
                               {"summary_csv": store.dir / "summary.csv",
                                "results_nc": store.dir / "results.nc"})
            if report:
                out.files.update(write_report(out, spec))
        finally:
            store.release()
    return out


def _run_todo(spec, executor, store, done, todo, fn, progress) -> int:
    n = spec.design.n_samples
    bar = tqdm(total=n, initial=n - len(todo), file=sys.stderr, unit="sample",
               desc=f"sweep {spec.name}", disable=not progress, dynamic_ncols=True)
    n_run, failed = 0, sum(r["status"] == "failed" for r in done.values())
    try:
        if todo:
            with store:
                for rec in executor.map_unordered(fn, make_tasks(spec, todo)):
                    ov = spec.sample_overrides(rec["sample"])
                    rec["inputs"] = {k: ov[k] for k in spec.design.keys}
                    store.append(rec)
                    done[rec["sample"]] = rec
                    n_run += 1
                    bar.update(1)
                    failed += rec["status"] == "failed"
                    if failed:
                        bar.set_postfix(failed=failed, refresh=False)
    finally:
        bar.close()
        store.write_final(spec, done)  # partial (status "pending") if interrupted
    return n_run
