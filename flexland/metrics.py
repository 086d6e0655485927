"""Peaks, times of peaks, energy balance, design-limit checks."""
from __future__ import annotations

import numpy as np

from flexland.results import Result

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


def summarize(result: Result, impact_energy_j: float) -> dict:
    """Peaks (with units and times) of the standard channels plus the energy balance error."""
    t = result.time_s
    out: dict = {"peaks": {}}
    for name, mode in (("accel", "max"), ("strut_force", "max"), ("stroke", "max"),
                       ("ground_force", "max")):
        for key in sorted(k for k in result.channels if k == name or k.startswith(name + "_")):
            if key.startswith("stroke_rate"):
                continue
            v, tp = peak(t, result.channels[key], mode)
            out["peaks"][key] = {"value": v, "unit": result.units.get(key, ""), "time_s": tp}
    if "accel" in result.channels:
        out["peak_accel_g"] = out["peaks"]["accel"]["value"] / G0
    if "energy_error" in result.channels:
        err = float(np.max(np.abs(result.channels["energy_error"])))
        out["energy"] = {"impact_energy_j": impact_energy_j, "max_abs_error_j": err,
                         "relative_error": err / impact_energy_j if impact_energy_j > 0 else None}
    return out
