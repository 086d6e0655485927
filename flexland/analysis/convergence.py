"""Craig-Bampton mode-count convergence of a system's flexible model.

``mode_convergence(case, counts)`` runs the flexible model once per number of
fixed-interface modes per part (the spec's ``mode_count_key``) and returns one row per
count: the spec's headline table metrics and the relative change of each convergence
metric (``SystemSpec.convergence_metrics``) to the NEXT count. Counts above the spec's
``mode_count_max_key`` (the cached reduction size) are skipped, so the study costs
simulations only.

Automatic choice (the spec's ``auto_modes_key`` set true in the case): the smallest count
whose changes to the next count are all below ``tolerance`` (1 %); if none is, the largest.

Python::

    from flexland.case import load_case
    from flexland.analysis.convergence import mode_convergence, choose_mode_count
    rows = mode_convergence(load_case("cases/rlv_all_legs.toml"), counts=(4, 8, 12, 16, 24))
    n = choose_mode_count(rows)
"""
from __future__ import annotations

import time

from flexland.analysis.metrics import headline_metrics
from flexland.engine.base import simulate
from flexland.systems.registry import system_of
from flexland.systems.spec import get_dotted, replace_dotted

DEFAULT_COUNTS = (4, 8, 12, 16, 24)
DEFAULT_TOLERANCE = 0.01


def with_mode_count(case, n_modes: int, spec=None):
    spec = spec or system_of(case)
    case = replace_dotted(case, spec.mode_count_key, int(n_modes))
    return replace_dotted(case, spec.auto_modes_key, False) if spec.auto_modes_key else case


def mode_convergence(case, counts=DEFAULT_COUNTS, spec=None) -> list[dict]:
    """One flexible run per mode count -> rows with metrics and relative change to the next."""
    spec = spec or system_of(case)
    if not spec.mode_count_key:
        raise ValueError(f"system {spec.name}: no flexible mode count to converge")
    top = get_dotted(case, spec.mode_count_max_key) if spec.mode_count_max_key else max(counts)
    rows = []
    for n in [c for c in counts if c <= top]:
        t0 = time.perf_counter()
        r = simulate(with_mode_count(case, n, spec), model="flexible")
        m = headline_metrics(r, spec)
        rows.append({"n_modes": int(n), **{k: m[k] for k in spec.convergence_keys()},
                     "wall_time_s": time.perf_counter() - t0})
    for row, nxt in zip(rows, rows[1:] + [None]):
        for key in spec.convergence_keys():
            row[f"change_{key}_to_next"] = (None if nxt is None
                                            else abs(nxt[key] - row[key]) / max(abs(nxt[key]), 1e-30))
    return rows


def choose_mode_count(rows: list[dict], tolerance: float = DEFAULT_TOLERANCE) -> int:
    """Smallest count whose convergence-metric changes to the next are all < tolerance."""
    for row in rows[:-1]:
        changes = [v for k, v in row.items() if k.startswith("change_")]
        if changes and all(c < tolerance for c in changes):
            return row["n_modes"]
    return rows[-1]["n_modes"]


def resolve_auto_modes(case, spec=None, counts=DEFAULT_COUNTS, tolerance: float = DEFAULT_TOLERANCE):
    """The case with its mode count chosen by convergence when the auto-modes key is set."""
    spec = spec or system_of(case)
    if not spec.auto_modes_key or not get_dotted(case, spec.auto_modes_key):
        return case, None
    rows = mode_convergence(case, counts, spec)
    return with_mode_count(case, choose_mode_count(rows, tolerance), spec), rows


def format_table(rows: list[dict], spec) -> str:
    """Markdown table of a convergence study."""
    metrics = [spec.headline_metric(k) for k in spec.convergence_keys()]
    head = "| CB modes | " + " | ".join(f"{m.label} [{m.shown_unit}] | change to next"
                                         for m in metrics) + " | wall [s] |"
    lines = [head, "|---|" + "---|---|" * len(metrics) + "---|"]

    def pct(x):
        return "-" if x is None else f"{100 * x:.2f} %"

    for r in rows:
        cells = [f"{r[m.key] * m.display_scale:.4g} | {pct(r[f'change_{m.key}_to_next'])}"
                 for m in metrics]
        lines.append(f"| {r['n_modes']} | " + " | ".join(cells) + f" | {r['wall_time_s']:.1f} |")
    return "\n".join(lines)
