"""Mode-count convergence of the flexible lander (issue 4 item 5).

``mode_convergence(case, counts)`` runs ``--model flexible`` once per number of fixed-interface
Craig-Bampton modes per part (main strut and auxiliary beam alike) and returns one row per
count: peak strut load of leg 1 (buffer axial force) and peak vehicle acceleration, plus the
relative change of each to the NEXT count. Every count reuses the same cached reduction
(``leg.reduction_modes`` modes, truncated; counts above it are skipped), so the study costs simulations only.

Automatic choice (case key ``leg.auto_modes = true``): the smallest count whose change to the
next count is below ``tolerance`` (1 %) for both peaks; if none is, the largest count.

Python::

    from flexland.case import load_case
    from flexland.convergence import mode_convergence, choose_mode_count
    rows = mode_convergence(load_case("cases/rlv_all_legs.toml"), counts=(4, 8, 12, 16, 24))
    n = choose_mode_count(rows)
"""
from __future__ import annotations

import dataclasses
import time

import numpy as np

from flexland.metrics import SENSOR_LOWPASS_HZ, lowpass  # noqa: F401  (re-exported)

DEFAULT_COUNTS = (4, 8, 12, 16, 24)
DEFAULT_TOLERANCE = 0.01


def lander_peaks(result, cutoff_hz: float | None = None) -> dict:
    """Table-2 peaks of leg 1 (raw samples, or low-pass filtered at ``cutoff_hz``)."""
    c, t = result.channels, result.time_s

    def pk(name):
        y = c[name] if cutoff_hz is None else lowpass(t, c[name], cutoff_hz)
        return float(np.max(y))

    return {"peak_accel_m_s2": pk("accel"), "peak_strut_force_n": pk("strut_force_1"),
            "max_stroke_m": pk("stroke_1")}


def _as_case(case, overrides=()):
    if isinstance(case, (str, bytes)) or hasattr(case, "__fspath__"):
        from flexland.case import load_case

        return load_case(case, list(overrides))
    if overrides:
        raise ValueError("overrides apply to a case file path only")
    return case


def with_mode_count(case, n_modes: int):
    return dataclasses.replace(case, leg=dataclasses.replace(case.leg, n_modes=int(n_modes),
                                                             auto_modes=False))


def mode_convergence(case, counts=DEFAULT_COUNTS, overrides=()) -> list[dict]:
    """One flexible run per mode count -> rows with peaks and relative change to the next."""
    from flexland.engine.base import simulate

    case = _as_case(case, overrides)
    rows = []
    for n in [c for c in counts if c <= case.leg.reduction_modes]:
        t0 = time.perf_counter()
        r = simulate(with_mode_count(case, n), model="flexible")
        rows.append({"n_modes": int(n),
                     "peak_strut_force_n": float(np.max(r.channels["strut_force_1"])),
                     "peak_accel_m_s2": float(np.max(r.channels["accel"])),
                     "max_stroke_m": float(np.max(r.channels["stroke_1"])),
                     "wall_time_s": time.perf_counter() - t0})
    for row, nxt in zip(rows, rows[1:] + [None]):
        for key, name in (("peak_strut_force_n", "change_strut_force_to_next"),
                          ("peak_accel_m_s2", "change_accel_to_next")):
            row[name] = (None if nxt is None
                         else abs(nxt[key] - row[key]) / max(abs(nxt[key]), 1e-30))
    return rows


def choose_mode_count(rows: list[dict], tolerance: float = DEFAULT_TOLERANCE) -> int:
    """Smallest count whose strut-load and accel changes to the next are both < tolerance."""
    for row in rows[:-1]:
        if (row["change_strut_force_to_next"] < tolerance
                and row["change_accel_to_next"] < tolerance):
            return row["n_modes"]
    return rows[-1]["n_modes"]


def resolve_auto_modes(case, counts=DEFAULT_COUNTS, tolerance: float = DEFAULT_TOLERANCE):
    """The case with ``leg.n_modes`` chosen by convergence when ``leg.auto_modes`` is set."""
    if not getattr(case.leg, "auto_modes", False):
        return case, None
    rows = mode_convergence(case, counts)
    return with_mode_count(case, choose_mode_count(rows, tolerance)), rows


def format_table(rows: list[dict]) -> str:
    """Markdown table of a convergence study."""
    lines = ["| CB modes | peak strut load [N] | change to next | peak accel [g] | change to next "
             "| max stroke [mm] | wall [s] |", "|---|---|---|---|---|---|---|"]

    def pct(x):
        return "-" if x is None else f"{100 * x:.2f} %"

    for r in rows:
        lines.append(f"| {r['n_modes']} | {r['peak_strut_force_n']:.4g} | "
                     f"{pct(r['change_strut_force_to_next'])} | {r['peak_accel_m_s2'] / 9.81:.4g} | "
                     f"{pct(r['change_accel_to_next'])} | {1e3 * r['max_stroke_m']:.2f} | "
                     f"{r['wall_time_s']:.1f} |")
    return "\n".join(lines)
