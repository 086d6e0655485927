"""Sea-landing environment of seed 000 §4: deck heave and pitch from white noise through
shaping filters (eqs 12-13, US Essex carrier, sea state 5) and crosswind loads (eq 18).

The filters are driven by unit-intensity continuous white noise (two-sided PSD 1 per rad/s
convention of the paper's shaping-filter method), realised as a band-limited sequence of
variance 1/dt. Outputs: heave [m] and pitch [rad]: for unit white noise the filters give a heave RMS of
1.70 m and a pitch RMS of 0.0299 rad (1.7 deg), plausible for sea state 5, so eq 13 is read
as radians (documented assumption).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal

# eq 12: dh/WN = 0.354 s (s + 0.04) / ((s^2 + 0.16 s + 0.4^2)(s^2 + 0.22 s + 0.55^2))
HEAVE_NUM = np.polymul([0.354, 0.0], [1.0, 0.04])
HEAVE_DEN = np.polymul([1.0, 0.16, 0.4**2], [1.0, 0.22, 0.55**2])
# eq 13: dtheta/WN = 0.00583 s / ((s^2 + 0.22 s + 0.55^2)(s^2 + 0.384 s + 0.64^2))
PITCH_NUM = np.array([0.00583, 0.0])
PITCH_DEN = np.polymul([1.0, 0.22, 0.55**2], [1.0, 0.384, 0.64**2])


def shaping_filter_std(num, den, n_omega: int = 200_001, omega_max: float = 50.0) -> float:
    """Stationary standard deviation of the filter output for unit white noise:
    sigma^2 = (1 / 2 pi) * integral |H(j w)|^2 dw over (-inf, inf)."""
    w = np.linspace(0.0, omega_max, n_omega)
    _, h = signal.freqs(num, den, worN=w)
    return float(np.sqrt(2.0 * np.trapezoid(np.abs(h) ** 2, w) / (2.0 * np.pi)))


def deck_motion(duration_s: float, dt_s: float, seed: int, warmup_s: float = 600.0):
    """Heave [m] and pitch [rad] time histories on t = 0..duration (stationary: the filters
    run ``warmup_s`` before t = 0). Same seed -> same history."""
    rng = np.random.default_rng(seed)
    n_warm = int(round(warmup_s / dt_s))
    n = int(round(duration_s / dt_s)) + 1
    t = np.arange(n_warm + n) * dt_s
    noise = rng.standard_normal((2, t.size)) / np.sqrt(dt_s)
    out = []
    for (num, den), wn in zip(((HEAVE_NUM, HEAVE_DEN), (PITCH_NUM, PITCH_DEN)), noise):
        sysd = signal.cont2discrete((num, den), dt_s, method="bilinear")
        b, a = np.squeeze(sysd[0]), sysd[1]
        out.append(signal.lfilter(b, a, wn))
    heave, pitch = (y[n_warm:] for y in out)
    return t[:n], heave, pitch


@dataclass(frozen=True)
class WindParams:
    air_density_kg_m3: float
    wind_speed_m_s: float
    force_coefficient: float  # C_F
    moment_coefficient: float  # C_m
    reference_area_m2: float  # S
    reference_length_m: float  # L


def wind_load(p: WindParams) -> tuple[float, float]:
    """Eq 18: F = C_F q S [N], m = C_m q L S [N m], q = rho V^2 / 2."""
    q = 0.5 * p.air_density_kg_m3 * p.wind_speed_m_s**2
    return (p.force_coefficient * q * p.reference_area_m2,
            p.moment_coefficient * q * p.reference_length_m * p.reference_area_m2)
