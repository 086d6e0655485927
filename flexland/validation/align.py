"""Filtering, touchdown detection and alignment of measured runs to model traces.

The model starts at touchdown (t = 0). Measured time zero is arbitrary: the touchdown
instant in data time, ``offset_s``, is a nuisance parameter. It is seeded by onset detection
(same threshold crossing on the filtered model and data) and refined by least squares
(equivalent to a normalised cross-correlation peak) in :func:`profile_nuisance`.

Model and data get the same zero-phase Butterworth low-pass (``sosfiltfilt``) before any
comparison; a sensor low-pass stated in the campaign is applied causally to the model too.
Per-channel gauge gains are a second nuisance, shared by all runs of a campaign, profiled in
closed form with a weak prior around 1 (so a gain error is absorbed, not blamed on physics).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy import signal

PRE_TOUCHDOWN_S = 0.05  # free-fall extension of the model before t = 0
DEFAULT_LOWPASS_HZ = 150.0
DEFAULT_MAX_OFFSET_S = 0.005  # search +-5 ms around the onset estimate
GAIN_PRIOR_SIGMA = 0.05  # prior gauge-gain uncertainty (1 sigma)
NOISE_REF = 0.01  # assumed per-sample noise in range units, scales the prior to the data
GAIN_BOUNDS = (0.75, 1.33)


def lowpass(y, fs_hz: float, cutoff_hz: float, order: int = 2, zero_phase: bool = True):
    """Butterworth low-pass; zero phase (filtfilt, effective order 2*order) by default."""
    y = np.asarray(y, dtype=float)
    if cutoff_hz is None or cutoff_hz >= 0.45 * fs_hz or len(y) < 3 * (order + 1) * 2:
        return y.copy()
    sos, zi = _butter(int(order), float(cutoff_hz), float(fs_hz))
    if zero_phase:
        return signal.sosfiltfilt(sos, y)
    return signal.sosfilt(sos, y, zi=zi * y[0])[0]


@lru_cache(maxsize=256)
def _butter(order: int, cutoff_hz: float, fs_hz: float):
    """(sos, sosfilt_zi) of a Butterworth low-pass (designed once per order/cut-off/rate;
    a fit filters every simulation)."""
    sos = signal.butter(order, cutoff_hz, fs=fs_hz, output="sos")
    zi = signal.sosfilt_zi(sos)
    return sos, zi


def onset_time(t, y, frac: float = 0.2) -> float:
    """First time the (filtered) signal departs from its initial level by ``frac`` of its
    excursion to the extreme; linear interpolation between samples."""
    y = np.asarray(y, dtype=float)
    n0 = max(3, len(y) // 200)
    base = float(np.median(y[:n0]))
    dev = y - base
    i_ext = int(np.argmax(np.abs(dev)))
    thr = frac * dev[i_ext]
    sgn = 1.0 if thr >= 0 else -1.0
    above = np.flatnonzero(sgn * dev[: i_ext + 1] >= sgn * thr)
    i = int(above[0]) if above.size else i_ext
    if i == 0:
        return float(t[0])
    y0, y1 = dev[i - 1], dev[i]
    w = (thr - y0) / (y1 - y0) if y1 != y0 else 0.0
    return float(t[i - 1] + w * (t[i] - t[i - 1]))


@dataclass
class Trace:
    """A filtered model channel on a fine uniform grid starting before touchdown."""
    t: np.ndarray
    y: np.ndarray
    dy: np.ndarray | None = None  # dy/dt, for the Gauss-Newton offset refinement

    def at(self, tq):
        return np.interp(tq, self.t, self.y)

    def slope_at(self, tq):
        if self.dy is None:
            self.dy = np.gradient(self.y, self.t)
        return np.interp(tq, self.t, self.dy)


def model_traces(result, channels, lowpass_hz: float, sensors: dict, gravity_m_s2: float) -> dict:
    """Filtered traces of ``channels`` from a Result; the free-fall value of each channel's
    declaration (``ChannelSpec.free_fall_g`` times gravity: an accelerometer reads -g,
    forces and strokes 0) is prepended for t < 0 so that the filters see the touchdown step."""
    t = np.asarray(result.time_s, float)
    dt = float(np.median(np.diff(t)))
    n_pre = int(round(PRE_TOUCHDOWN_S / dt))
    tt = np.concatenate([t[0] - dt * np.arange(n_pre, 0, -1), t])
    fs = 1.0 / dt
    out = {}
    for ch in channels:
        y = np.asarray(result.channels[ch], float)
        yy = np.concatenate([np.full(n_pre, free_fall_value(result.specs[ch], gravity_m_s2)), y])
        spec = sensors.get(ch, {})
        if spec.get("lowpass_hz"):
            yy = lowpass(yy, fs, spec["lowpass_hz"], spec.get("order", 2), zero_phase=False)
        out[ch] = Trace(tt, lowpass(yy, fs, lowpass_hz))
    return out


def free_fall_value(channel_spec, gravity_m_s2: float) -> float:
    """The channel's reading before touchdown (SI), from its declaration."""
    return channel_spec.free_fall_g * gravity_m_s2


@dataclass
class RunData:
    """A measured run prepared for comparison: filtered channels on its own time grid,
    a fixed comparison window and the onset-based offset seed."""
    name: str
    t: np.ndarray  # data time [s] of the window samples
    y: dict  # channel -> filtered samples in the window
    scale: dict  # channel -> range used to normalise residuals (NRMSE denominator)
    offset0_s: float
    max_offset_s: float


def onset_groups(spec) -> tuple:
    """The system's onset channels in preference order, each as the set of its member
    names (a single channel and a family of the same name form one group)."""
    return tuple(frozenset(n for c in spec.channels if c.name == name for n in c.members())
                 for name in spec.onset_channels)


def onset_channel(channels, groups) -> str:
    """The first channel of ``channels`` in the first onset group that has one."""
    for group in groups:
        for c in channels:
            if c in group:
                return c
    return next(iter(channels))


def prepare_run(run, nominal_traces: dict, lowpass_hz: float, window_s: float, onset: tuple,
                max_offset_s: float = DEFAULT_MAX_OFFSET_S, align: str = "onset",
                start_s: float = 0.0) -> RunData:
    """Filter the run, seed its touchdown offset from the onset of the first available
    channel of the ``onset`` groups (:func:`onset_groups`) relative to the nominal model, and
    fix the comparison window [-10 ms, window_s] around touchdown. ``align="record_start"``
    (a record without touchdown): offset seed 0 (data time = model time), window
    [start_s, start_s + window_s]."""
    t = np.asarray(run.time_s, float)
    fs = 1.0 / float(np.median(np.diff(t)))
    chans = [c for c in run.channels if c in nominal_traces]
    filt = {c: lowpass(run.channels[c], fs, lowpass_hz) for c in chans}
    if align == "record_start":
        off0 = 0.0
        lo, hi = start_s, start_s + window_s
    else:
        ch = onset_channel(chans, onset)
        tr = nominal_traces[ch]
        t_on_model = onset_time(tr.t, tr.y)
        t_on_data = onset_time(t, filt[ch])
        off0 = t_on_data - t_on_model
        lo, hi = off0 - 0.01, off0 + window_s
    sel = (t >= lo) & (t <= hi)
    y = {c: filt[c][sel] for c in chans}
    scale = {c: max(float(np.ptp(v)), 1e-12) for c, v in y.items()}
    return RunData(run.name, t[sel], y, scale, off0, max_offset_s)


def run_residuals(rd: RunData, traces: dict, offset_s: float, gains: dict) -> np.ndarray:
    """Normalised residuals (model*gain - data)/range, all channels concatenated."""
    tq = rd.t - offset_s
    parts = [(traces[c].at(tq) * gains.get(c, 1.0) - rd.y[c]) / rd.scale[c] for c in rd.y]
    return np.concatenate(parts)


def best_offset(rd: RunData, traces: dict, gains: dict) -> float:
    """Offset minimising the run's residual: a vectorised grid over +-max_offset (a
    cross-correlation search) then Gauss-Newton steps, which keep the optimum smooth in the
    model parameters (finite differences of the outer fit need that)."""
    lo, hi = rd.offset0_s - rd.max_offset_s, rd.offset0_s + rd.max_offset_s
    grid = np.linspace(lo, hi, 21)
    tq = rd.t[None, :] - grid[:, None]
    cost = np.zeros(len(grid))
    for c in rd.y:
        r = (traces[c].at(tq) * gains.get(c, 1.0) - rd.y[c][None, :]) / rd.scale[c]
        cost += np.sum(r * r, axis=1)
    o = float(grid[int(np.argmin(cost))])
    step = grid[1] - grid[0]
    for _ in range(4):
        num = den = 0.0
        tq = rd.t - o
        for c in rd.y:
            g = gains.get(c, 1.0) / rd.scale[c]
            r = traces[c].at(tq) * g - rd.y[c] / rd.scale[c]
            j = -traces[c].slope_at(tq) * g
            num += float(r @ j)
            den += float(j @ j)
        if den <= 0:
            break
        d = float(np.clip(-num / den, -step, step))
        o = float(np.clip(o + d, lo, hi))
        if abs(d) < 1e-9:
            break
    return o


def filtered_noise_factor(fs_hz: float, cutoff_hz: float) -> float:
    """Std of unit white noise after :func:`lowpass` (zero phase) at ``cutoff_hz``: the
    share of the per-sample noise that survives the analysis filter."""
    w = np.random.default_rng(12345).normal(size=20000)
    return float(np.std(lowpass(w, fs_hz, cutoff_hz)[500:-500]))


def estimate_noise(run, t_touchdown_s: float, guard_s: float = 0.005) -> dict:
    """Per-channel noise sigma of a measured run from its samples before touchdown (free
    fall: a constant reading plus noise), robustly (MAD of first differences / sqrt 2, which
    ignores a slow trend). {} when fewer than 16 samples precede touchdown."""
    t = np.asarray(run.time_s, float)
    sel = t < t_touchdown_s - guard_s
    out = {}
    if int(np.sum(sel)) < 16:
        return out
    for c, y in run.channels.items():
        d = np.diff(np.asarray(y, float)[sel])
        out[c] = float(1.4826 * np.median(np.abs(d - np.median(d))) / np.sqrt(2.0))
    return out


def fit_gains(rds, traces_by_run, offsets, fixed: set, sigma: float = GAIN_PRIOR_SIGMA,
              noise: dict | None = None) -> dict:
    """Closed-form per-channel gains shared by all runs, with a Gaussian prior N(1, sigma)
    weighed against data of per-sample noise ``noise[channel]`` (range units; estimated
    from the data, NOISE_REF where unknown)."""
    num, den = {}, {}
    for rd, tr, off in zip(rds, traces_by_run, offsets):
        tq = rd.t - off
        for c in rd.y:
            m = tr[c].at(tq) / rd.scale[c]
            d = rd.y[c] / rd.scale[c]
            num[c] = num.get(c, 0.0) + float(m @ d)
            den[c] = den.get(c, 0.0) + float(m @ m)
    gains = {}
    for c in num:
        w = ((noise or {}).get(c, NOISE_REF) / sigma) ** 2
        g = 1.0 if c in fixed else (num[c] + w) / (den[c] + w)
        gains[c] = float(np.clip(g, *GAIN_BOUNDS))
    return gains


def profile_nuisance(rds, traces_by_run, fixed_gains: set, gains: dict | None = None,
                     n_iter: int = 2, noise: dict | None = None):
    """Alternate per-run offsets and campaign gains. With ``gains`` given they are held
    (validate runs use the calibrate gains). Returns (residuals, offsets, gains, prior)."""
    hold = gains is not None
    gains = dict(gains or {})
    offsets = [rd.offset0_s for rd in rds]
    for _ in range(1 if hold else n_iter):
        offsets = [best_offset(rd, tr, gains) for rd, tr in zip(rds, traces_by_run)]
        if not hold:
            gains = fit_gains(rds, traces_by_run, offsets, fixed_gains, noise=noise)
    if hold:
        offsets = [best_offset(rd, tr, gains) for rd, tr in zip(rds, traces_by_run)]
    res = [run_residuals(rd, tr, o, gains) for rd, tr, o in zip(rds, traces_by_run, offsets)]
    noise = noise or {}
    prior = np.array([noise.get(c, NOISE_REF) * (g - 1.0) / GAIN_PRIOR_SIGMA for c, g in sorted(gains.items())
                      if c not in fixed_gains]) if not hold else np.zeros(0)
    return res, offsets, gains, prior
