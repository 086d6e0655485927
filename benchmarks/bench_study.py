"""Studies: throughput of the drop rig on 1 and 2 local workers (same run), parallel
efficiency, and the per-sample overhead of the Dask executor vs the local process pool."""
from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from flexland.study import build_spec
from flexland.study.executors import DaskExecutor, LocalExecutor, run_sample
from flexland.study.run import make_tasks

CASE = Path(__file__).resolve().parents[1] / "cases" / "drop_rig.toml"


def _noop(task):
    return {"sample": task.sample, "status": "ok"}


def fig(name, value, unit, definition, target=None):
    return {"name": name, "value": value, "unit": unit, "definition": definition,
            "target": target, "kind": "speed"}


def _timed_map(executor, fn, tasks) -> tuple[float, list]:
    t0 = time.perf_counter()
    recs = list(executor.map_unordered(fn, tasks))
    return time.perf_counter() - t0, recs


def run(smoke: bool) -> list[dict]:
    n, t_end = (16, 0.3) if smoke else (40, 0.5)
    spec = build_spec(str(CASE), vary=["drop.touchdown_velocity_m_s=1.5:3.0",
                                       "carriage.mass_kg=1000:1600"], lhs=n, seed=1,
                      sets=[f"simulation.end_time_s={t_end}"])
    tasks = make_tasks(spec, range(n))
    load = os.getloadavg()[0]
    walls, busy, cpu = {1: float("inf"), 2: float("inf")}, {}, {}
    pools = {w: LocalExecutor(w).__enter__() for w in (1, 2)}
    try:
        for ex in pools.values():
            ex.warm_up()                       # worker start + imports are not throughput
            _timed_map(ex, run_sample, tasks[:ex.workers])
        for _ in range(1 if smoke else 6):     # alternate 1 and 2 workers; keep the best
            for w, ex in pools.items():
                wall, recs = _timed_map(ex, run_sample, tasks)
                if wall < walls[w]:
                    walls[w] = wall
                    busy[w] = sum(r["wall_time_s"] for r in recs)
                    cpu[w] = sum(r["cpu_time_s"] for r in recs)
        t_noop_local, _ = _timed_map(pools[2], _noop, tasks)
    finally:
        for ex in pools.values():
            ex.__exit__(None, None, None)
    thr = {w: 60.0 * n / walls[w] for w in walls}
    eff = thr[2] / (2 * thr[1])
    load_after = os.getloadavg()[0]
    cpu_ms = 1e3 * cpu[1] / n
    figures = [
        fig("study_throughput_1_worker", thr[1], "samples/min",
            f"drop rig, {t_end} s simulated per sample, {n}-sample LHS, local pool of 1 "
            f"process (warm), wall {walls[1]:.2f} s"),
        fig("study_throughput_2_workers", thr[2], "samples/min",
            f"same samples, local pool of 2 processes (warm), wall {walls[2]:.2f} s; "
            f"machine load average before the run {load:.2f} on {os.cpu_count()} cores"),
        fig("study_parallel_efficiency_2_workers", eff, "-",
            "throughput(2 workers) / (2 x throughput(1 worker)), same run, same samples "
            f"(best of {1 if smoke else 6} alternating passes; load average {load:.1f} before, "
            f"{load_after:.1f} after, on {os.cpu_count()} cores: other processes cut it)",
            ">= 0.90"),
        fig("study_executor_efficiency_2_workers",
            (busy[2] / (2 * walls[2])) / (busy[1] / walls[1]) * (cpu[1] / cpu[2]), "-",
            "contention-free part of the efficiency: pool utilization on 2 workers / on 1 "
            "worker x CPU per sample on 1 / on 2 (1 = the executor loses nothing)", ">= 0.90"),
        fig("study_cpu_per_sample_ms", cpu_ms, "ms",
            f"CPU time of one drop-rig sample ({t_end} s simulated) in a worker; the ideal "
            f"throughput per free core is {60e3 / cpu_ms:.0f} samples/min"),
        fig("study_pool_utilization_2_workers", busy[2] / (2 * walls[2]), "-",
            "sum of per-sample wall times / (2 x study wall time) on 2 workers (time the "
            "workers spent in samples, not waiting on the pool)"),
        fig("study_cores_obtained_2_workers", cpu[2] / walls[2], "cores",
            "CPU seconds the 2 workers got / study wall time: below 2 when other processes "
            "share the cores (then efficiency < 1 is contention, not the executor)"),
        fig("study_cpu_per_sample_ratio_2_over_1", (cpu[2] / cpu[1]), "x",
            "CPU time per sample on 2 workers / on 1 worker (1 = no parallel slowdown)"),
        fig("study_local_overhead_per_sample_ms", 1e3 * t_noop_local / n, "ms",
            "round trip of a no-op task through the local pool of 2 (pickle task + result)"),
    ]
    try:
        import distributed
    except ImportError:
        return figures + [fig("study_dask_overhead_per_sample_ms", None, "ms",
                              "skipped: dask[distributed] not installed")]
    passes = 2 if smoke else 16
    pairs, parent_cpu = [], {"dask": [], "local": []}
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        ex = DaskExecutor(client=client)
        local = LocalExecutor(2).__enter__()
        try:
            with ex:
                ex.warm_up()
                local.warm_up()
                _timed_map(ex, run_sample, tasks[:2])
                _timed_map(local, run_sample, tasks[:2])

                def timed(name, executor):
                    c0 = time.process_time()       # this process: Dask's scheduler + client
                    wall = _timed_map(executor, run_sample, tasks)[0]
                    parent_cpu[name].append(time.process_time() - c0)
                    return wall

                for i in range(passes):  # ABBA pairs: each pair adjacent in time, order alternating
                    if i % 2 == 0:
                        t_l, t_d = timed("local", local), timed("dask", ex)
                    else:
                        t_d, t_l = timed("dask", ex), timed("local", local)
                    pairs.append((t_d, t_l))
                t_noop_dask, _ = _timed_map(ex, _noop, tasks)
        finally:
            local.__exit__(None, None, None)
    ratios = np.array([d / l for d, l in pairs])
    t_dask, t_local = min(d for d, _ in pairs), min(l for _, l in pairs)
    load_end = os.getloadavg()[0]
    figures += [
        fig("study_dask_overhead_per_sample_ms", 1e3 * (t_noop_dask - t_noop_local) / n, "ms",
            "no-op task round trip, Dask LocalCluster (2 workers x 1 thread) minus local pool "
            f"of 2 (dask {1e3 * t_noop_dask / n:.2f} ms, local {1e3 * t_noop_local / n:.2f} ms; "
            "no-ops are batched like samples once their time is known)"),
        fig("study_dask_over_local_wall_ratio", float(np.median(ratios)), "x",
            f"drop-rig samples ({n} per pass): Dask LocalCluster of 2 / local pool of 2, wall, "
            f"median of {passes} adjacent pairs (ABBA order) run in one process: pair ratios "
            f"min {ratios.min():.3f}, p25 {np.percentile(ratios, 25):.3f}, p75 "
            f"{np.percentile(ratios, 75):.3f}, max {ratios.max():.3f}; best passes {t_dask:.2f} s vs "
            f"{t_local:.2f} s (ratio of bests {t_dask / t_local:.3f}); load average {load:.1f} "
            f"before, {load_end:.1f} after on {os.cpu_count()} cores. Dask tasks carry adaptive "
            "batches of samples", "<= 1.10"),
        fig("study_dask_over_local_ratio_spread", float(np.percentile(ratios, 75) - np.percentile(ratios, 25)), "x",
            "interquartile range of the pair ratios above (the noise the median sits in)"),
        fig("study_dask_parent_cpu_per_pass_s", float(np.median(parent_cpu["dask"])), "s",
            "CPU of the submitting process per pass with Dask (its scheduler and client threads; "
            f"they compete with the 2 workers for the 2 cores) vs {np.median(parent_cpu['local']):.3f} s "
            "with the local pool, medians over the passes"),
        fig("study_throughput_dask_2_workers", 60.0 * n / t_dask, "samples/min",
            "same samples on a Dask LocalCluster of 2 single-thread workers (warm, best pass)"),
    ]
    return figures


if __name__ == "__main__":
    import json
    import sys

    print(json.dumps(run("--smoke" in sys.argv), indent=1))
