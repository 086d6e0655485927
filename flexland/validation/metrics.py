"""Error metrics between a measured and a simulated channel on the same time samples.

* peak value error (relative) and peak-time error [s] (parabolic peak refinement),
* NRMSE: rms(model - data) / range(data),
* Sprague & Geers (2004) magnitude M, phase P and comprehensive C = sqrt(M^2 + P^2),
* ISO/TS 18571 overall rating (0..1, 1 = identical) from the maintained
  ``objective-rating-metrics`` package (TU Graz), resampled to the 10 kHz it requires;
  ``None`` when the package is not installed.
"""
from __future__ import annotations

import numpy as np

from flexland.analysis.metrics import peak

ISO_SAMPLE_HZ = 10_000.0


def nrmse(model, data) -> float:
    data = np.asarray(data, float)
    rng = float(np.ptp(data))
    return float(np.sqrt(np.mean((np.asarray(model, float) - data) ** 2)) / max(rng, 1e-300))


def sprague_geers(model, data) -> dict:
    """Sprague-Geers magnitude, phase and comprehensive errors (model = computed c,
    data = measured m): M = sqrt(Icc/Imm) - 1, P = arccos(Imc/sqrt(Imm Icc))/pi."""
    c = np.asarray(model, float)
    m = np.asarray(data, float)
    imm, icc, imc = float(m @ m), float(c @ c), float(m @ c)
    if imm <= 0 or icc <= 0:
        return {"magnitude": float("nan"), "phase": float("nan"), "comprehensive": float("nan")}
    mag = np.sqrt(icc / imm) - 1.0
    cosv = np.clip(imc / np.sqrt(imm * icc), -1.0, 1.0)
    ph = float(np.arccos(cosv) / np.pi)
    return {"magnitude": float(mag), "phase": ph, "comprehensive": float(np.hypot(mag, ph))}


def peak_errors(t, model, data) -> dict:
    vm, tm = peak(t, model)
    vd, td = peak(t, data)
    return {"peak_model": vm, "peak_data": vd,
            "peak_rel_error": (vm - vd) / abs(vd) if vd != 0 else float("nan"),
            "peak_time_error_s": tm - td}


def iso18571(t, model, data) -> float | None:
    """ISO/TS 18571 overall rating of ``model`` against the reference ``data``."""
    try:
        from objective_rating_metrics.rating import ISO18571
    except ImportError:
        return None
    t = np.asarray(t, float)
    tt = np.arange(t[0], t[-1], 1.0 / ISO_SAMPLE_HZ)
    ref = np.column_stack([tt - tt[0], np.interp(tt, t, data)])
    cmp_ = np.column_stack([tt - tt[0], np.interp(tt, t, model)])
    try:
        return float(ISO18571(ref, cmp_).overall_rating())
    except Exception:  # the package raises on degenerate (flat) curves
        return None


def channel_metrics(t, model, data, iso: bool = False) -> dict:
    out = {"nrmse": nrmse(model, data)}
    out.update(peak_errors(t, model, data))
    out["sprague_geers"] = sprague_geers(model, data)
    if iso:
        out["iso18571"] = iso18571(t, model, data)
    return out
