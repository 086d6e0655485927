"""Where samples run: a local process pool (default), Dask distributed, or in-process.

An executor maps :func:`run_sample` over tasks and yields records as they finish (any
order). A task is plain data — (sample index, case TOML as a dict, its directory, model,
overrides) — so it pickles to any worker, local or remote; the record it returns is plain
data too. A failing sample (diverged, out-of-range value, any exception) becomes a record
with ``status = "failed"`` and a one-line reason; it never raises.

Dask is optional: it is imported only when a Dask executor is made.
"""
from __future__ import annotations

import concurrent.futures as cf
import math
import multiprocessing
import os
import time
from dataclasses import dataclass
from typing import Iterable, Iterator

DASK_HINT = "pip install 'dask[distributed]>=2024.1'"


EXTREMA = ("min", "max", "absmax")
AUTO_CHANNEL_METRICS = (("min", "stability_margin"),)   # added when the channel exists


@dataclass(frozen=True)
class Task:
    sample: int
    case_raw: dict
    source_dir: str
    model: str
    overrides: dict
    channel_metrics: tuple = ()     # ((mode, channel), ...): extra metrics "<mode>_<channel>"


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}".strip()


def _num(v) -> float:
    return float("nan") if v is None else float(v)


def metrics_from_summary(summary: dict) -> dict:
    """The study metrics of one run: envelope over legs for multi-leg systems, plus any
    scalar top-level summary figure (e.g. a stability margin) other systems add."""
    peaks = summary.get("peaks", {})

    def env(name):
        vals = [p["value"] for k, p in peaks.items()
                if (k == name or k.startswith(name + "_")) and not k.startswith(name + "_rate")]
        return max(vals) if vals else float("nan")

    out = {"peak_accel_g": _num(summary.get("peak_accel_g")),
           "peak_strut_force_n": env("strut_force"),
           "max_stroke_m": env("stroke"),
           "peak_ground_force_n": env("ground_force"),
           "energy_error": _num(summary.get("energy", {}).get("relative_error"))}
    for k, v in {**summary.get("metrics", {}), **summary.get("study_metrics", {})}.items():
        if isinstance(v, (int, float)) and not isinstance(v, bool) \
                and not (k in out and math.isfinite(out[k])):   # the system's own metrics
            out[k] = float(v)
    skip = {"wall_time_s", "peak_accel_g"}
    for k, v in summary.items():
        if k not in skip and isinstance(v, (int, float)) and not isinstance(v, bool):
            out.setdefault(k, float(v))
    return out


def channel_extrema(result, wanted) -> tuple[dict, dict]:
    """``(mode, channel)`` → value over the channel, or over all its legs (``channel_N``)."""
    values, units = {}, {}
    for mode, name in tuple(wanted) + AUTO_CHANNEL_METRICS:
        keys = [k for k in result.channels
                if k == name or (k.startswith(name + "_") and k[len(name) + 1:].isdigit())]
        metric = f"{mode}_{name}"
        if not keys:
            if (mode, name) in wanted:
                values[metric] = float("nan")
            continue
        import numpy as np

        arrs = [np.asarray(result.channels[k], float) for k in keys]
        fn = {"min": np.min, "max": np.max, "absmax": lambda a: np.max(np.abs(a))}[mode]
        values[metric] = float(fn([fn(a) for a in arrs]))
        units[metric] = result.units.get(keys[0], "")
    return values, units


def load_sample_case(case_raw: dict, source_dir: str, overrides):
    """The case of one sample: raw case data + overrides, paths relative to ``source_dir``."""
    import dataclasses

    from flexland.case import load_case

    case = load_case(case_raw, overrides)
    if hasattr(case, "source_dir"):
        case = dataclasses.replace(case, source_dir=source_dir)
    return case


def run_sample(task: Task) -> dict:
    """Run one sample; never raises. Returns {sample, status, reason, metrics, wall_time_s}."""
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        from flexland.api import run_case

        case = load_sample_case(task.case_raw, task.source_dir, task.overrides)
        result, summary = run_case(case, model=task.model)
        metrics = metrics_from_summary(summary)
        extra, units = channel_extrema(result, task.channel_metrics)
        metrics.update(extra)
        units = {**summary.get("units", {}), **summary.get("study_units", {}), **units}
        rec = {"status": "ok", "reason": "", "metrics": metrics, "units": units}
    except Exception as exc:  # a failed sample is data, not a crash
        rec = {"status": "failed", "reason": _one_line(exc), "metrics": {}}
    rec["sample"] = task.sample
    rec["wall_time_s"] = time.perf_counter() - t0
    rec["cpu_time_s"] = time.process_time() - c0
    rec["worker_pid"] = os.getpid()
    return rec


class SerialExecutor:
    """In-process, one at a time (``--workers 0``): for debugging and profiling."""
    name = "serial"

    def __init__(self):
        self.workers = 1

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def map_unordered(self, fn, tasks: Iterable) -> Iterator[dict]:
        for t in tasks:
            yield fn(t)


class LocalExecutor:
    """A pool of ``workers`` local processes (forkserver: no inherited threads or locks).

    A worker that dies inside a sample (segfault, abort, out of memory) breaks the pool; the
    pool is restarted, the samples that had started are rerun one at a time, and the one
    that kills its worker again is recorded as failed. The others are not affected.
    """
    name = "local"

    def __init__(self, workers: int | None = None):
        self.workers = int(workers or os.cpu_count() or 1)
        self._pool = None

    def _start(self):
        methods = multiprocessing.get_all_start_methods()
        ctx = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
        self._pool = cf.ProcessPoolExecutor(max_workers=self.workers, mp_context=ctx)

    def __enter__(self):
        self._start()
        return self

    def __exit__(self, *exc):
        self._pool.shutdown(wait=exc[0] is None, cancel_futures=True)
        return False

    def warm_up(self) -> None:
        """Start every worker and import the simulator there (not counted in throughput)."""
        list(self._pool.map(_warm, range(self.workers)))

    def map_unordered(self, fn, tasks: Iterable) -> Iterator[dict]:
        import collections
        import shutil
        import tempfile

        marks = tempfile.mkdtemp(prefix="flexland-pool-")
        queue, isolate = collections.deque(tasks), collections.deque()
        try:
            while queue or isolate:
                alone = bool(isolate)
                batch = [isolate.popleft()] if alone else list(queue)
                if not alone:
                    queue.clear()
                finished: set = set()
                futures = [self._pool.submit(_marked, fn, t, marks) for t in batch]
                try:
                    for fut in cf.as_completed(futures):
                        rec = fut.result()
                        finished.add(rec["sample"])
                        yield rec
                except cf.process.BrokenProcessPool:
                    self._pool.shutdown(wait=True, cancel_futures=True)
                    self._start()
                    left = [t for t in batch if t.sample not in finished]
                    if alone:
                        yield _died(left[0])
                    else:
                        started = {int(n) for n in os.listdir(marks) if n.isdigit()}
                        isolate.extend(t for t in left if t.sample in started)
                        queue.extend(t for t in left if t.sample not in started)
                    for n in os.listdir(marks):
                        os.remove(os.path.join(marks, n))
                finally:
                    for fut in futures:
                        fut.cancel()
        finally:
            shutil.rmtree(marks, ignore_errors=True)


def _marked(fn, task, marks: str) -> dict:
    """Run ``fn(task)`` with a marker file present while it runs (finds a crashing sample)."""
    path = os.path.join(marks, str(task.sample))
    open(path, "w").close()
    rec = fn(task)
    os.remove(path)
    return rec


def _died(task) -> dict:
    return {"sample": task.sample, "status": "failed", "metrics": {}, "wall_time_s": float("nan"),
            "reason": "WorkerDied: the worker process died while running this sample "
                      "(crash, abort or out of memory)"}


def _warm(_):
    import importlib

    from flexland.engine.base import ENGINES

    for module in ENGINES.values():  # the simulator backends' own packages
        importlib.import_module(module)
    return os.getpid()


class DaskExecutor:
    """Dask distributed: an existing scheduler (``address``) or a given ``Client``/cluster."""
    name = "dask"

    def __init__(self, address: str | None = None, client=None, cluster=None):
        try:
            import distributed
        except ImportError:
            from flexland.errors import UserInputError

            raise UserInputError(f"--scheduler needs Dask: {DASK_HINT}") from None
        self._distributed = distributed
        self._address, self._client, self._cluster = address, client, cluster
        self._own = client is None
        self.workers = None

    def __enter__(self):
        if self._client is None:
            target = self._cluster if self._cluster is not None else self._address
            try:
                self._client = self._distributed.Client(target, timeout="10s")
            except (OSError, TimeoutError) as exc:
                from flexland.errors import UserInputError

                raise UserInputError(f"--scheduler {self._address!r}: cannot connect "
                                     f"({_one_line(exc)})") from None
        self.workers = sum(w.get("nthreads", 1) for w in
                           self._client.scheduler_info().get("workers", {}).values()) or None
        return self

    def __exit__(self, *exc):
        if self._own and self._client is not None:
            self._client.close()
        return False

    def warm_up(self) -> None:
        self._client.run(_warm, 0)

    def map_unordered(self, fn, tasks: Iterable) -> Iterator[dict]:
        tasks = list(tasks)
        if not tasks:
            return
        futures = self._client.map(fn, tasks, pure=False)
        by_key = {f.key: t for f, t in zip(futures, tasks)}
        try:
            for fut in self._distributed.as_completed(futures):
                try:
                    yield fut.result()
                except Exception as exc:  # e.g. KilledWorker: the sample kept killing workers
                    rec = _died(by_key[fut.key])
                    rec["reason"] = _one_line(exc)
                    yield rec
        finally:
            self._client.cancel(futures)


def make_executor(workers: int | None = None, scheduler: str | None = None):
    """The CLI's choice: ``--scheduler`` → Dask, ``--workers 0`` → serial, else local pool."""
    if scheduler:
        return DaskExecutor(address=scheduler)
    if workers == 0:
        return SerialExecutor()
    return LocalExecutor(workers)
