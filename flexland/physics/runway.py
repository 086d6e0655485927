"""Runway unevenness as filtered band-limited white noise (seed 004 §2.2, ISO 8608:2016).

ISO 8608 classifies a road/runway by its displacement PSD over spatial frequency n
[cycles/m]: G_d(n) = G_d(n0) (n / n0)^-2 with n0 = 0.1 cycles/m; class B has the geometric
mean G_d(n0) = 64e-6 m^3 (range 32e-6 .. 128e-6). Travelled at speed V the elevation seen
by the tyre has the temporal one-sided PSD G(f) = G_d(f / V) / V = G_d(n0) n0^2 V / f^2.

The paper generates it with a first-order filter driven by white noise w(t) (eq 9):

    dx/dt = -2 pi f0 x + 2 pi n0 sqrt(G_d(n0) V) w(t),

f0 = 0.1 Hz the lower cut-off ("time frequency" of eq 9; it keeps the variance finite),
w(t) of unit one-sided PSD. The printed eq 9 drops the factor n0 that belongs to the
ISO 8608 PSD (with it missing the profile would be 10x rougher than class B, an RMS of
0.18 m); the standard form above is what reproduces class B and what the tests check:

    G_x(f) = b^2 / (a^2 + (2 pi f)^2),  a = 2 pi f0,  b = 2 pi n0 sqrt(G_d(n0) V),

which equals the ISO 8608 PSD for f >> f0. The process is sampled exactly (the filter is an
Ornstein-Uhlenbeck process: x_{k+1} = phi x_k + sigma sqrt(1 - phi^2) xi_k, phi = e^{-a dt},
sigma^2 = b^2 / (4 a), started from its stationary distribution) on a grid dt = 1 / (2 f_max):
f_max is the band limit of the white noise. Physically the tyre footprint averages out
wavelengths shorter than its length, so f_max = V / (shortest wavelength). Between samples
the elevation is linear, so its rate is piecewise constant. Same seed -> same runway.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# ISO 8608:2016 Table: geometric-mean G_d(n0) [m^3] of the road classes, n0 = 0.1 cycles/m
ISO8608_GD_N0_M3 = {"A": 16e-6, "B": 64e-6, "C": 256e-6, "D": 1024e-6, "E": 4096e-6,
                    "F": 16384e-6, "G": 65536e-6, "H": 262144e-6}
ISO8608_N0_CYC_M = 0.1


@dataclass(frozen=True)
class RunwayParams:
    gd_n0_m3: float = 64e-6  # G_d(n0), class B
    n0_cyc_m: float = ISO8608_N0_CYC_M
    speed_m_s: float = 33.3  # V = 120 km/h
    lower_cutoff_hz: float = 0.1  # f0
    max_frequency_hz: float = 100.0  # band limit of the white noise

    def filter_coefficients(self) -> tuple[float, float]:
        """(a, b) of dx/dt = -a x + b w."""
        a = 2.0 * math.pi * self.lower_cutoff_hz
        b = 2.0 * math.pi * self.n0_cyc_m * math.sqrt(self.gd_n0_m3 * self.speed_m_s)
        return a, b

    @property
    def sample_interval_s(self) -> float:
        return 0.5 / self.max_frequency_hz


def iso8608_spatial_psd_m3(n, gd_n0_m3: float, n0_cyc_m: float = ISO8608_N0_CYC_M,
                           waviness: float = 2.0):
    """ISO 8608 displacement PSD G_d(n) = G_d(n0) (n / n0)^-w [m^3] at spatial frequency n."""
    return gd_n0_m3 * (np.asarray(n, dtype=float) / n0_cyc_m) ** (-waviness)


def iso8608_temporal_psd_m2_hz(f, p: RunwayParams):
    """The ISO 8608 PSD seen at speed V as a one-sided temporal PSD [m^2/Hz]."""
    f = np.asarray(f, dtype=float)
    return iso8608_spatial_psd_m3(f / p.speed_m_s, p.gd_n0_m3, p.n0_cyc_m) / p.speed_m_s


def filter_psd_m2_hz(f, p: RunwayParams):
    """One-sided PSD of the eq-9 filter output, b^2 / (a^2 + (2 pi f)^2) [m^2/Hz]."""
    a, b = p.filter_coefficients()
    w = 2.0 * math.pi * np.asarray(f, dtype=float)
    return b * b / (a * a + w * w)


def stationary_std_m(p: RunwayParams) -> float:
    """RMS elevation of the filter output, sqrt(b^2 / (4 a))."""
    a, b = p.filter_coefficients()
    return b / (2.0 * math.sqrt(a))


@dataclass(frozen=True)
class RunwayProfile:
    """Sampled elevation, zero at t = 0 (the tyre just touches at touchdown)."""

    time_s: np.ndarray
    elevation_m: np.ndarray

    def elevation(self, t):
        return np.interp(t, self.time_s, self.elevation_m)

    def rate(self, t):
        """Slope of the linear interpolation (piecewise constant) [m/s]."""
        t = np.asarray(t, dtype=float)
        dt = self.time_s[1] - self.time_s[0]
        k = np.clip(np.floor(t / dt).astype(int), 0, len(self.time_s) - 2)
        return (self.elevation_m[k + 1] - self.elevation_m[k]) / dt

    def segment_times(self, t_end: float) -> np.ndarray:
        """Sample instants (kinks of the profile) in [0, t_end], both ends included."""
        ts = self.time_s[self.time_s < t_end]
        return np.append(ts, t_end) if ts[-1] < t_end else ts


def sample_filter(p: RunwayParams, n: int, seed: int) -> np.ndarray:
    """n exact samples of the stationary eq-9 process at interval ``p.sample_interval_s``."""
    a, _ = p.filter_coefficients()
    dt = p.sample_interval_s
    sigma = stationary_std_m(p)
    phi = math.exp(-a * dt)
    rng = np.random.default_rng(seed)
    xi = rng.standard_normal(n)
    from scipy.signal import lfilter

    x0 = sigma * xi[0]
    kick = sigma * math.sqrt(1.0 - phi * phi)
    rest, _ = lfilter([kick], [1.0, -phi], xi[1:], zi=[phi * x0])
    return np.concatenate([[x0], rest])


def runway_profile(duration_s: float, p: RunwayParams, seed: int) -> RunwayProfile:
    """A seeded runway for t in [0, duration_s] (one extra sample beyond), shifted so that
    its elevation is zero at touchdown."""
    dt = p.sample_interval_s
    n = int(math.ceil(duration_s / dt)) + 2
    x = sample_filter(p, n, seed)
    return RunwayProfile(np.arange(n) * dt, x - x[0])


def flat_runway(duration_s: float) -> RunwayProfile:
    return RunwayProfile(np.array([0.0, max(duration_s, 1e-3) * 2.0]), np.zeros(2))
