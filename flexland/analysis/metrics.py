"""Peaks, times of peaks, energy balance, design-limit checks."""
from __future__ import annotations

import numpy as np

from flexland.results import ENERGY_ERROR, Result

G0 = 9.80665
SENSOR_LOWPASS_HZ = 200.0  # accelerometer / strain-gauge conditioning band of a drop test


def lowpass(time_s, values, cutoff_hz: float = SENSOR_LOWPASS_HZ):
    """Zero-phase Gaussian low-pass (-3 dB at ``cutoff_hz``, a positive kernel: no overshoot
    on the steep touchdown rise, unlike a Butterworth) on a uniform resampling of (t, y);
    returns the filtered samples at the original times. Used to compare peaks in the band a
    drop test measures: at h = 1e-4 s the FFRF parts' modes above ~ 1/(20 h) are not
    resolved and their spikes in the raw accel/strut-force samples are discretisation content."""
    from scipy.ndimage import gaussian_filter1d

    t = np.asarray(time_s, float)
    dt = max(float(np.min(np.diff(t))) if t.size > 1 else 1.0, 1e-6)
    tu = np.arange(t[0], t[-1] + 0.5 * dt, dt)
    y = np.interp(tu, t, np.asarray(values, float))
    sigma_s = np.sqrt(np.log(2.0)) / (2.0 * np.pi * cutoff_hz)
    return np.interp(t, tu, gaussian_filter1d(y, sigma_s / dt, mode="nearest"))


def peak(t, y, mode: str = "max") -> tuple[float, float]:
    """Peak value and its time, refined by a parabola through the three samples around it."""
    y = np.asarray(y, dtype=float)
    sgn = 1.0 if mode == "max" else -1.0
    i = int(np.argmax(sgn * y))
    if 0 < i < len(y) - 1:
        y0, y1, y2 = y[i - 1], y[i], y[i + 1]
        denom = y0 - 2 * y1 + y2
        if denom != 0:
            d = 0.5 * (y0 - y2) / denom
            if abs(d) <= 1:
                dt = 0.5 * (t[i + 1] - t[i - 1])
                return float(y1 - 0.25 * (y0 - y2) * d), float(t[i] + d * dt)
    return float(y[i]), float(t[i])


def metric_value(result: Result, metric, lowpass_hz: float | None = None) -> tuple[float, float]:
    """(value, time) of a spec :class:`~flexland.systems.spec.Metric` on a result; with
    ``lowpass_hz`` a filterable metric's channel is first passed through the sensor
    low-pass. ``over_family``: the extreme over all members of the family."""
    t = result.time_s
    names = result.family(metric.channel) if metric.over_family else [metric.channel]
    if not names or any(n not in result.channels for n in names):
        return float("nan"), float("nan")
    best = None
    for n in names:
        y = np.asarray(result.channels[n], float)
        if lowpass_hz and metric.filterable:
            y = lowpass(t, y, lowpass_hz)
        v, tp = _reduce(t, y, metric.reduce)
        if best is None or (v < best[0] if metric.reduce == "min" else v > best[0]):
            best = (v, tp)
    return best[0] * metric.scale, best[1]


def _reduce(t, y, how: str) -> tuple[float, float]:
    if how == "max":
        return peak(t, y, "max")
    if how == "min":
        return peak(t, y, "min")
    if how == "max_abs":
        i = int(np.argmax(np.abs(y)))
        return float(abs(y[i])), float(t[i])
    if how == "final":
        return float(y[-1]), float(t[-1])
    # mean_rate: least-squares slope over the run (drift per second)
    return float(np.polyfit(t, y, 1)[0]) if len(t) > 1 else 0.0, float(t[-1])


def rise_time_s(t, y) -> float:
    """Time from touchdown until the signal first reaches half of its peak (onset)."""
    y = np.asarray(y)
    i = int(np.argmax(y >= 0.5 * np.max(y)))
    return float(t[i])


def headline_metrics(result: Result, spec, lowpass_hz: float | None = None) -> dict:
    """The spec's headline metrics, the time of each, and the onset (rise) time of the
    metrics marked ``onset``: the model block of comparison.json."""
    out, times = {}, {}
    for m in spec.headline:
        out[m.key], times[m.key] = metric_value(result, m, lowpass_hz)
    for m in spec.headline:
        out[f"time_of_{m.key}_s"] = times[m.key]
        if m.onset and m.channel in result.channels:
            out[f"{m.key}_rise_time_s"] = rise_time_s(result.time_s, result.channels[m.channel])
    return out


def study_metrics(result: Result, spec) -> dict:
    """The spec's study metrics (a sweep's summary columns)."""
    return {m.key: metric_value(result, m)[0] for m in spec.study}


def summarize(result: Result, spec, case) -> dict:
    """summary.json: peaks (value, unit, time) of the channels the spec marks ``peak``,
    the headline metrics, and the energy-balance error against the impact energy."""
    t = result.time_s
    out: dict = {"peaks": {}}
    for c in spec.channels:
        if not c.peak:
            continue
        for key in sorted(n for n in c.members() if n in result.channels):
            v, tp = peak(t, result.channels[key], "max")
            out["peaks"][key] = {"value": v, "unit": result.units.get(key, ""), "time_s": tp}
    out["metrics"] = {m.key: metric_value(result, m)[0] for m in spec.headline}
    out["units"] = {m.key: m.unit for m in spec.headline}
    out["study_metrics"] = study_metrics(result, spec)
    out["study_units"] = {m.key: m.unit for m in spec.study}
    if ENERGY_ERROR in result.channels:
        scale = float(spec.impact_energy_j(case))
        err = float(np.max(np.abs(result.channels[ENERGY_ERROR])))
        out["energy"] = {"impact_energy_j": scale, "max_abs_error_j": err,
                         "relative_error": err / scale if scale > 0 else None}
        sim = getattr(case, "simulation", None)
        if sim is not None and getattr(sim, "step_s", 0) > 0:
            # dissipation is integrated on the output samples: an output step coarser than
            # the solver step adds its trapezoid error to the balance
            out["energy"]["output_step_over_step"] = float(sim.output_step_s / sim.step_s)
    return out
