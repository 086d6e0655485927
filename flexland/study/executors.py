"""Where samples run: a local process pool (default), Dask distributed, or in-process.

An executor maps :func:`run_sample` over tasks and yields records as they finish (any
order). A task is plain data — (sample index, case TOML as a dict, its directory, model,
overrides) — so it pickles to any worker, local or remote; the record it returns is plain
data too. A failing sample (diverged, out-of-range value, any exception) becomes a record
with ``status = "failed"`` and a one-line reason; it never raises.

Dask is optional: it is imported only when a Dask executor is made. The Dask executor sends
samples in batches sized from the measured sample time (a round trip costs ~3 ms; a batch
aims at ~0.3 s of work and at most a quarter of the work left per worker, so the tail stays
short).

Processes die with the command that started them: every local worker (study pool,
diagnosis pool) gets a parent-death watchdog (:func:`process_pool`): the read end of a pipe
whose only write end the parent holds; when the parent exits or is killed (SIGKILL, an
out-of-memory kill) the read returns end-of-file and the worker exits. The pools use the
``forkserver`` start method where it exists, else ``spawn``: never ``fork`` (a forked
process inherits the parent's threads' locks). The forkserver and the resource tracker exit
by themselves once the parent and the workers are gone.
"""
from __future__ import annotations

import collections
import concurrent.futures as cf
import dataclasses
import importlib
import math
import multiprocessing
import os
import shutil
import tempfile
import threading
import time
from dataclasses import dataclass
from typing import Iterable, Iterator

import numpy as np

from flexland.analysis.runs import run_case
from flexland.case import load_case
from flexland.engine.base import ENGINES
from flexland.errors import UserInputError
from flexland.results import ENERGY_ERROR

DASK_HINT = "pip install 'dask[distributed]>=2024.1'"
EXTREMA = ("min", "max", "absmax", "tmin", "tmax", "tabsmax")  # t*: time of that extreme [s]
ENERGY_METRIC = ENERGY_ERROR  # study column: max |energy error| / impact energy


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
    """The study metrics of one run: the system's declared study metrics (summary.json's
    ``study_metrics``, e.g. envelopes over legs) and the relative energy-balance error."""
    out = {k: _num(v) for k, v in summary.get("study_metrics", {}).items()}
    out[ENERGY_METRIC] = _num(summary.get("energy", {}).get("relative_error"))
    return out


def _absmax(a):
    return np.max(np.abs(a))


def channel_extrema(result, wanted) -> tuple[dict, dict]:
    """``(mode, channel)`` -> metric ``<mode>_<channel>``: the extreme sample of the channel,
    or of all members of the family ``channel`` (:meth:`Result.family`); NaN when absent.
    Modes ``tmin``/``tmax``/``tabsmax`` give the time [s] of that extreme sample (the first
    one, over all members): where a peak lies in the simulated window."""
    values, units = {}, {}
    fns = {"min": np.min, "max": np.max, "absmax": _absmax}
    args = {"min": np.argmin, "max": np.argmax, "absmax": lambda a: np.argmax(np.abs(a))}
    for mode, name in wanted:
        keys = result.family(name)
        metric = f"{mode}_{name}"
        if not keys:
            values[metric] = float("nan")
            continue
        if mode.startswith("t"):
            base = mode[1:]
            data = np.stack([np.asarray(result.channels[k], float) for k in keys])
            flat = np.abs(data) if base == "absmax" else data
            j = int(args["max" if base == "absmax" else base](flat.min(axis=0) if base == "min"
                                                              else flat.max(axis=0)))
            values[metric] = float(np.asarray(result.time_s, float)[j])
            units[metric] = "s"
            continue
        fn = fns[mode]
        values[metric] = float(fn([fn(np.asarray(result.channels[k], float)) for k in keys]))
        units[metric] = result.units.get(keys[0], "")
    return values, units


def load_sample_case(case_raw: dict, source_dir: str, overrides):
    """The case of one sample: raw case data + overrides, paths relative to ``source_dir``."""
    case = load_case(case_raw, overrides)
    if hasattr(case, "source_dir"):
        case = dataclasses.replace(case, source_dir=source_dir)
    return case


def run_sample(task: Task) -> dict:
    """Run one sample; never raises. Returns {sample, status, reason, metrics, wall_time_s}."""
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        case = load_sample_case(task.case_raw, task.source_dir, task.overrides)
        result, summary = run_case(case, model=task.model)
        metrics = metrics_from_summary(summary)
        extra, units = channel_extrema(result, task.channel_metrics)
        metrics.update(extra)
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


def process_context():
    """``forkserver`` where the platform has it (Linux, macOS), else ``spawn``; never ``fork``."""
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")


def _exit_with_parent(conn) -> None:
    """Worker initializer: exit as soon as the parent's end of ``conn`` is closed."""
    def watch():
        try:
            conn.recv()  # the parent never sends: returns only by EOF (parent gone)
        except (EOFError, OSError):
            pass
        os._exit(70)

    threading.Thread(target=watch, name="flexland-parent-watchdog", daemon=True).start()


def process_pool(max_workers: int) -> cf.ProcessPoolExecutor:
    """A process pool whose workers exit when this process exits or is killed (see module
    docstring). The watchdog pipe's write end lives as long as the returned pool."""
    ctx = process_context()
    reader, writer = ctx.Pipe(duplex=False)
    pool = cf.ProcessPoolExecutor(max_workers=max_workers, mp_context=ctx,
                                  initializer=_exit_with_parent, initargs=(reader,))
    pool._flexland_watchdog = (reader, writer)  # keep the write end open (and the reader for new workers)
    return pool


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
        self._pool = process_pool(self.workers)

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
                        started = {t.sample for t in left
                                   if os.path.exists(os.path.join(marks, str(t.sample)))}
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
    for module in ENGINES.values():  # the simulator backends' own packages
        importlib.import_module(module)
    return os.getpid()


class DaskExecutor:
    """Dask distributed: an existing scheduler (``address``) or a given ``Client``/cluster."""
    name = "dask"

    def __init__(self, address: str | None = None, client=None, cluster=None):
        try:
            import distributed  # optional at run time: imported only when a Dask executor is made
        except ImportError:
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
        """Batches of samples per Dask task: the first batch per worker holds one sample (it
        measures the sample time), later ones ~``BATCH_TARGET_S`` of work, at most a quarter
        of the remaining samples per worker. A failing batch is rerun one sample per task;
        a single sample that fails (e.g. KilledWorker) becomes a failed record."""
        queue = collections.deque((t, False) for t in tasks)
        if not queue:
            return
        slots = max(1, int(self.workers or 1))
        ac = self._distributed.as_completed()
        pending: dict = {}
        times: list = []

        def batch_size() -> int:
            if not times:
                return 1
            per = float(np.median(times[-2 * slots:]))
            want = int(BATCH_TARGET_S / per) if per > 0 else len(queue)
            return max(1, min(want, -(-len(queue) // (4 * slots))))

        def submit(n_in_flight: int) -> None:
            while queue and n_in_flight < 2 * slots:
                k = 1 if queue[0][1] else batch_size()
                batch = []
                while queue and len(batch) < k and (not batch or not queue[0][1]):
                    batch.append(queue.popleft()[0])
                fut = self._client.submit(_run_batch, fn, batch, pure=False)
                pending[fut.key] = (fut, batch)
                ac.add(fut)
                n_in_flight += 1

        submit(0)
        try:
            for fut in ac:
                _, batch = pending.pop(fut.key)
                try:
                    recs = fut.result()
                except Exception as exc:  # e.g. KilledWorker: rerun alone, then record
                    if len(batch) > 1:
                        queue.extendleft((t, True) for t in reversed(batch))
                        recs = []
                    else:
                        rec = _died(batch[0])
                        rec["reason"] = _one_line(exc)
                        recs = [rec]
                times.extend(w for w in (float(r.get("wall_time_s") or 0.0) for r in recs) if math.isfinite(w))
                submit(len(pending))
                yield from recs
        finally:
            self._client.cancel([f for f, _ in pending.values()])


BATCH_TARGET_S = 0.3  # work per Dask task once the sample time is known (round trip ~3 ms)


def _run_batch(fn, batch: list) -> list:
    return [fn(t) for t in batch]


def make_executor(workers: int | None = None, scheduler: str | None = None):
    """The CLI's choice: ``--scheduler`` → Dask, ``--workers 0`` → serial, else local pool."""
    if scheduler:
        return DaskExecutor(address=scheduler)
    if workers == 0:
        return SerialExecutor()
    return LocalExecutor(workers)
