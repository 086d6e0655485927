"""Seed 004 force laws alone: ESA stiffness from Shore hardness (eqs 14-21), ESA and tyre
spring-dampers (branch-free, tyre never pulls), ISO 8608 runway (PSD against theory)."""
import math

import numpy as np
import pytest
from scipy.signal import welch

from flexland.physics import elastomer as el
from flexland.physics import runway as rw
from flexland.physics import tyre as ty

PAPER_ESA = el.CapsuleESA(shore_a=65.0, length_m=0.200, width_m=0.128, height_m=0.100)


# --- ESA stiffness from Shore hardness -------------------------------------------------
def test_capsule_relations_reproduce_paper_intermediate_values():
    a, b = PAPER_ESA.rectangle_m()
    assert a * 1e3 == pytest.approx(300.53, abs=0.01)  # §3.2.2: a = 300.53 mm
    assert b == 0.128
    assert PAPER_ESA.shape_coefficient() == pytest.approx(5.210, abs=5e-4)  # i = 5.210
    assert PAPER_ESA.shear_modulus_pa() / 1e6 == pytest.approx(0.822, abs=5e-4)  # G
    assert PAPER_ESA.compression_modulus_pa() / 1e6 == pytest.approx(4.284, abs=1e-3)  # E_c


def test_esa_stiffness_65A_is_1648_n_per_mm():
    k = PAPER_ESA.compression_stiffness_n_m()
    assert k / 1e3 == pytest.approx(1648.0, abs=1.0)  # N/mm, §3.2.2 and Table 1 k1
    # eq 21: K_c = 234.5 exp(0.03 HA) N/mm for this block, at any hardness
    for ha in (50.0, 65.0, 80.0):
        k_ha = el.CapsuleESA(ha, 0.2, 0.128, 0.1).compression_stiffness_n_m()
        assert k_ha / 1e3 == pytest.approx(234.5 * math.exp(0.03 * ha), rel=1e-3)


def test_esa_stiffness_grows_with_hardness_and_shape_factor():
    soft = el.CapsuleESA(55.0, 0.2, 0.128, 0.1).compression_stiffness_n_m()
    assert soft < PAPER_ESA.compression_stiffness_n_m()
    tall = el.CapsuleESA(65.0, 0.2, 0.128, 0.2).compression_stiffness_n_m()
    # doubling h more than halves K_c: the shape factor (bulging restraint) drops too
    assert tall < 0.5 * PAPER_ESA.compression_stiffness_n_m()


def test_esa_law_linear_below_knee_and_stiffening_above():
    p_lin = el.ESAParams(1.648e6, 1648.0)
    p_st = el.ESAParams(1.648e6, 1648.0, knee_m=0.04, stiffening_n_m2=8e6)
    s = np.linspace(-0.02, 0.08, 201)
    np.testing.assert_allclose(el.esa_elastic_force_n(s, p_lin), 1.648e6 * s)
    below = s <= 0.04
    np.testing.assert_allclose(el.esa_elastic_force_n(s[below], p_st), 1.648e6 * s[below])
    assert np.all(el.esa_elastic_force_n(s[~below], p_st) > 1.648e6 * s[~below])
    # tangent continuous at the knee, growing above it
    kt = el.tangent_stiffness_n_m(np.array([0.039, 0.041, 0.06]), p_st)
    assert kt[0] == pytest.approx(1.648e6) and kt[1] == pytest.approx(1.648e6 + 2 * 8e6 * 0.001)
    assert kt[2] == pytest.approx(1.648e6 + 2 * 8e6 * 0.02)
    # damper: c v, dissipating
    assert el.esa_force_n(0.01, 2.0, p_lin) == pytest.approx(1.648e4 + 3296.0)
    assert np.all(el.esa_dissipated_power_w(np.linspace(-3, 3, 7), p_lin) >= 0)


def test_esa_energy_is_the_integral_of_the_elastic_force():
    p = el.ESAParams(1.648e6, 0.0, knee_m=0.04, stiffening_n_m2=8e6)
    s = np.linspace(0.0, 0.09, 9001)
    f = el.esa_elastic_force_n(s, p)
    work = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(s))])
    np.testing.assert_allclose(el.esa_elastic_energy_j(s, p), work, rtol=1e-6, atol=1e-6)


# --- tyre -----------------------------------------------------------------------------
TYRE = ty.TyreParams(693_900.0, 7000.0)


def test_tyre_is_table1_spring_damper_in_contact():
    assert ty.tyre_force_n(0.02, 0.5, TYRE) == pytest.approx(693_900 * 0.02 + 7000 * 0.5)
    assert ty.tyre_force_n(0.02, 0.0, TYRE) == pytest.approx(13_878.0)


def test_tyre_never_pulls():
    d = np.linspace(-0.05, 0.05, 101)[:, None]
    v = np.linspace(-5.0, 5.0, 101)[None, :]
    f = ty.tyre_force_n(d, v, TYRE)
    assert np.all(f >= 0.0)
    assert np.all(f[d[:, 0] < 0] == 0.0)  # airborne: no force even when closing in
    # fast rebound: the damper would pull, the tyre lifts off instead
    assert ty.tyre_force_n(0.01, -2.0, TYRE) == 0.0
    assert np.all(ty.tyre_dissipated_power_w(d, v, TYRE) >= -1e-9)


def test_tyre_and_esa_laws_are_branch_free_for_the_symbolic_path():
    """The laws only call the xp namespace: run them through a recorder that fails on any
    Python truth test of a value (what exudyn.symbolic would silently drop)."""

    class Sym:
        def __init__(self, v):
            self.v = float(v)

        def __bool__(self):
            raise AssertionError("Python branch on a state value")

        def _w(self, o):
            return o.v if isinstance(o, Sym) else o

        def __add__(self, o): return Sym(self.v + self._w(o))
        __radd__ = __add__
        def __sub__(self, o): return Sym(self.v - self._w(o))
        def __rsub__(self, o): return Sym(self._w(o) - self.v)
        def __mul__(self, o): return Sym(self.v * self._w(o))
        __rmul__ = __mul__
        def __neg__(self): return Sym(-self.v)

    class XP:
        maximum = staticmethod(lambda a, b: Sym(max(Sym(0)._w(a), Sym(0)._w(b))))
        sign = staticmethod(lambda a: Sym(np.sign(Sym(0)._w(a))))

    p = el.ESAParams(1.648e6, 1648.0, 0.04, 8e6)
    for s, v in ((0.05, 1.0), (-0.01, -2.0)):
        assert el.esa_force_n(Sym(s), Sym(v), p, XP).v == pytest.approx(el.esa_force_n(s, v, p))
    for d, v in ((0.02, 0.5), (-0.01, 3.0), (0.01, -2.0)):
        assert ty.tyre_force_n(Sym(d), Sym(v), TYRE, XP).v == pytest.approx(ty.tyre_force_n(d, v, TYRE))


# --- runway ---------------------------------------------------------------------------
RUNWAY = rw.RunwayParams()  # class B, V = 33.3 m/s, f0 = 0.1 Hz, band 100 Hz


def test_runway_class_b_and_filter_matches_iso8608_above_cutoff():
    assert rw.ISO8608_GD_N0_M3["B"] == RUNWAY.gd_n0_m3 == 64e-6
    f = np.array([1.0, 5.0, 20.0])
    np.testing.assert_allclose(rw.filter_psd_m2_hz(f, RUNWAY), rw.iso8608_temporal_psd_m2_hz(f, RUNWAY),
                               rtol=0.011)  # (f0 / f)^2 <= 1 %
    # spatial PSD at n0 is G_d(n0)
    assert rw.iso8608_spatial_psd_m3(0.1, 64e-6) == pytest.approx(64e-6)


def test_runway_sample_psd_matches_theory():
    prof = rw.runway_profile(4000.0, RUNWAY, seed=11)
    fs = 1.0 / RUNWAY.sample_interval_s
    f, pxx = welch(prof.elevation_m, fs=fs, nperseg=2**15)
    for lo, hi in ((0.5, 2.0), (2.0, 8.0), (8.0, 25.0)):
        band = (f >= lo) & (f < hi)
        ratio = np.mean(pxx[band]) / np.mean(rw.filter_psd_m2_hz(f[band], RUNWAY))
        assert ratio == pytest.approx(1.0, abs=0.1), (lo, hi, ratio)
        # ...and in spatial terms against ISO 8608 class B itself
        n = f[band] / RUNWAY.speed_m_s
        iso = rw.iso8608_spatial_psd_m3(n, 64e-6)
        assert np.mean(pxx[band] * RUNWAY.speed_m_s) / np.mean(iso) == pytest.approx(1.0, abs=0.12)
    # stationary RMS sqrt(b^2 / 4a) (18 mm for class B at 33.3 m/s, f0 = 0.1 Hz)
    assert rw.stationary_std_m(RUNWAY) == pytest.approx(0.0183, abs=2e-4)
    assert np.std(prof.elevation_m) == pytest.approx(rw.stationary_std_m(RUNWAY), rel=0.15)


def test_runway_seeded_zero_at_touchdown_and_piecewise_linear():
    a = rw.runway_profile(1.0, RUNWAY, seed=3)
    b = rw.runway_profile(1.0, RUNWAY, seed=3)
    c = rw.runway_profile(1.0, RUNWAY, seed=4)
    np.testing.assert_array_equal(a.elevation_m, b.elevation_m)
    assert not np.allclose(a.elevation_m, c.elevation_m)
    assert a.elevation(0.0) == 0.0 and a.time_s[-1] >= 1.0
    t = np.linspace(0.0, 0.99, 500)
    h = 1e-7
    np.testing.assert_allclose(a.rate(t + 2 * h), (a.elevation(t + 3 * h) - a.elevation(t + h)) / (2 * h),
                               rtol=1e-5, atol=1e-9)
